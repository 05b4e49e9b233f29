// SPDX-License-Identifier: GPL-2.0-only
#include "output/events_files.h"

#include <cmath>

#include "core/format.h"
#include "output/files.h"

namespace bga {

namespace {
  std::string bline(const BValue &b)
  {
    if (!b.ok) return "n " + std::to_string(b.n) + " (too few for a b-value)";
    return "n " + std::to_string(b.n) + ", b " + csv_num(b.b) + " +- " + csv_num(b.err_aki) +
        " (Aki: b/sqrt(n)), +- " + csv_num(b.err_shi_bolt) + " (Shi & Bolt), a " + csv_num(b.a) +
        ", mean magnitude " + csv_num(b.mean);
  }
}    // namespace

void write_events_files(const std::string &dir, const EventsResult &r)
{
  const bool faults = !r.faults.empty();
  {
    std::ofstream o = open_output(dir + "/events.csv");
    o << "step,time,strain,x,y,z,Mw,M0,nbreaks,tensile,shear,iso,dc,clvd,duration";
    if (faults) o << ",fault_distance,fault";
    o << '\n';
    for (size_t k = 0; k < r.events.size(); k++) {
      const AEEvent &e = r.events[k];
      o << e.step << ',' << csv_num(e.time) << ',' << csv_num(r.strain[k]) << ',' << csv_num(e.x)
        << ',' << csv_num(e.y) << ',' << csv_num(e.z) << ',' << csv_num(e.mw) << ','
        << csv_num(e.m0) << ',' << e.nbreaks << ',' << csv_num(e.tensile) << ',' << csv_num(e.shear)
        << ',' << csv_num(e.iso) << ',' << csv_num(e.dc) << ',' << csv_num(e.clvd) << ','
        << csv_num(e.duration);
      if (faults) o << ',' << csv_num(r.fault_distance[k]) << ',' << r.fault_name[k];
      o << '\n';
    }
  }
  {
    std::ofstream o = open_output(dir + "/events_mfd.csv");
    o << "magnitude,count,cumulative\n";
    for (const MagnitudeBin &b : r.mfd)
      o << csv_num(b.m) << ',' << b.count << ',' << b.cumulative << '\n';
  }
  {
    std::ofstream o = open_output(dir + "/events_bvalue.csv");
    o << "window,step_first,step_last,step_median,strain_first,strain_last,strain_median,n,mc,"
         "mean_magnitude,b,err_aki,err_shi_bolt\n";
    for (size_t k = 0; k < r.windows.size(); k++) {
      const BWindow &w = r.windows[k];
      const double nan = std::nan("");
      o << k << ',' << w.step_first << ',' << w.step_last << ',' << w.step_median << ','
        << csv_num(r.strain[(size_t) w.first]) << ',' << csv_num(r.strain[(size_t) w.last]) << ','
        << csv_num(r.strain[(size_t) w.median]) << ',' << w.b.n << ',' << csv_num(w.b.mc) << ','
        << csv_num(w.b.mean) << ',' << csv_num(w.b.ok ? w.b.b : nan) << ','
        << csv_num(w.b.ok ? w.b.err_aki : nan) << ',' << csv_num(w.b.ok ? w.b.err_shi_bolt : nan)
        << '\n';
    }
  }
  {
    std::ofstream o = open_output(dir + "/events_rate.csv");
    o << "step_begin,step_end,strain_begin,strain_end,events,ruptures,moment_sum,stress_end\n";
    for (const auto &iv : r.intervals)
      o << iv.step_begin << ',' << iv.step_end << ',' << csv_num(iv.strain_begin) << ','
        << csv_num(iv.strain_end) << ',' << iv.events << ',' << iv.ruptures << ','
        << csv_num(iv.moment) << ',' << csv_num(iv.stress_end) << '\n';
  }
  if (faults) {
    std::ofstream o = open_output(dir + "/events_faults.csv");
    o << "near_max,events_near,events_far,share_near,moment_near,moment_far,moment_share_near,"
         "b_near,err_near,b_far,err_far\n";
    const double n = (double) (r.n_near + r.n_far), m = r.moment_near + r.moment_far;
    const double nan = std::nan("");
    o << csv_num(r.near) << ',' << r.n_near << ',' << r.n_far << ','
      << csv_num(n > 0 ? r.n_near / n : nan) << ',' << csv_num(r.moment_near) << ','
      << csv_num(r.moment_far) << ',' << csv_num(m > 0 ? r.moment_near / m : nan) << ','
      << csv_num(r.b_near.ok ? r.b_near.b : nan) << ','
      << csv_num(r.b_near.ok ? r.b_near.err_aki : nan) << ','
      << csv_num(r.b_far.ok ? r.b_far.b : nan) << ',' << csv_num(r.b_far.ok ? r.b_far.err_aki : nan)
      << '\n';
  }
  {
    std::ofstream o = open_output(dir + "/summary.txt");
    int64_t nb = 0, nt = 0;
    double mmin = HUGE_VAL, mmax = -HUGE_VAL;
    for (const AEEvent &e : r.events) {
      nb += e.nbreaks;
      nt += (int64_t) std::llround(e.tensile * (double) e.nbreaks);
      if (e.m0 > 0) {
        mmin = std::min(mmin, e.mw);
        mmax = std::max(mmax, e.mw);
      }
    }
    o << "bondgran-analyze events: " << r.file << "\n"
      << "catalogue blocks " << r.info.blocks << ", units " << r.info.units << "\n"
      << "events " << r.events.size() << ", ruptures " << nb << " (tensile " << nt << ")\n"
      << "magnitude range " << csv_num(mmin) << " to " << csv_num(mmax) << ", bin dM "
      << csv_num(r.dm) << "\n"
      << "completeness magnitude Mc " << csv_num(r.mc) << " (" << r.mc_method << ")\n"
      << "b-value (events with Mw >= Mc): " << bline(r.b) << "\n"
      << "sliding windows: " << r.windows.size() << " of " << r.window
      << " events above Mc, moved by " << r.shift << "\n";
    o << "strain_column " << (r.strain_column.empty() ? "none" : r.strain_column)
      << (r.record.empty() ? "" : " (" + r.record + ")") << "\n";
    if (!r.stress_column.empty())
      o << "stress_column " << r.stress_column << ", peak " << csv_num(r.peak_stress)
        << " at strain " << csv_num(r.peak_strain) << "\n";
    if (faults) {
      const double n = (double) (r.n_near + r.n_far), m = r.moment_near + r.moment_far;
      o << "faults " << r.faults << ": within " << csv_num(r.near) << " of a fault of the nearest "
        << "frame: " << r.n_near << " of " << (int64_t) n << " events ("
        << csv_num(n > 0 ? r.n_near / n : 0) << "), moment share "
        << csv_num(m > 0 ? r.moment_near / m : 0) << "\n  near: " << bline(r.b_near)
        << "\n  far: " << bline(r.b_far) << "\n";
    }
  }
}

}    // namespace bga
