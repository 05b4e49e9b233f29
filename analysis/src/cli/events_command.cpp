// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze events: options, then read the catalogue (and the record, the
// faults), compute the magnitude-frequency distribution, Mc, the b-values, the rates,
// the distances from the faults, write, plot. Methods: doc/analysis_events.md.
#include "cli/events_command.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "cli/args.h"
#include "core/errors.h"
#include "core/format.h"
#include "events/events.h"
#include "io/event_catalogue.h"
#include "output/events_files.h"
#include "output/files.h"
#include "output/plot.h"

namespace bga {

const char *const kEventsUsage =
    "usage: bondgran-analyze events [options] --out DIR CATALOGUE\n"
    "\n"
    "Statistics of the acoustic-emission event catalogue of fix bondgran/fracture\n"
    "(keyword events).\n"
    "  --out DIR            output directory (created)\n"
    "  --record FILE        the deck's record file ('# step ...' header naming the columns:\n"
    "                       the triaxial ${out}.txt, the sandbox's sandbox.txt)\n"
    "  --column NAME        its strain column (eps1 of the triaxial record; default\n"
    "                       shortening): rates and b-values against it\n"
    "  --wall FILE          same as --record FILE --column shortening\n"
    "  --stress-column NAME a stress column of the record (q_MPa): its peak is marked\n"
    "  --dm D               magnitude bin (default 0.1)\n"
    "  --mc M               completeness magnitude (default: maximum curvature)\n"
    "  --window N           events above Mc per b-value window (default: n/8, within\n"
    "                       [50, 500], at most n)\n"
    "  --shift K            windows move by K events (default window/4)\n"
    "  --intervals N        intervals of the event rate (default 40)\n"
    "  --faults FILE        faults.csv of 'bondgran-analyze faults': distance of each event\n"
    "                       from the faults of the nearest frame (x-z section)\n"
    "  --near D             an event within D of a fault is near it (default 3, length units)\n"
    "  --max-line-bytes N   longest accepted text line (default 1048576)\n"
    "  --no-plots           CSV only\n"
    "outputs: events.csv events_mfd.csv events_bvalue.csv events_rate.csv summary.txt\n"
    "         events_faults.csv (with --faults), events_mfd.png events_bvalue.png\n"
    "         events_map.png\n";

EventsCommandOptions parse_events_options(int argc, char **argv)
{
  EventsCommandOptions opt;
  ArgReader args(argc, argv);
  while (args.next()) {
    const std::string &a = args.arg();
    if (a == "--help" || a == "-h") {
      opt.help = true;
      return opt;
    } else if (a == "--out")
      opt.out = args.value();
    else if (a == "--record")
      opt.record = args.value();
    else if (a == "--column")
      opt.column = args.value();
    else if (a == "--wall") {
      opt.record = args.value();
      if (opt.column.empty()) opt.column = "shortening";
    } else if (a == "--stress-column")
      opt.stress = args.value();
    else if (a == "--faults")
      opt.faults = args.value();
    else if (a == "--near") {
      opt.near = args.number();
      if (!(opt.near > 0)) throw UsageError("--near must be positive");
    } else if (a == "--dm") {
      opt.dm = args.number();
      if (!(opt.dm > 0) || opt.dm > 2) throw UsageError("--dm must be in (0, 2]");
    } else if (a == "--mc")
      opt.mc = args.number();
    else if (a == "--window") {
      opt.window = args.integer();
      if (opt.window < 2) throw UsageError("--window must be at least 2 events");
    } else if (a == "--shift") {
      opt.shift = args.integer();
      if (opt.shift < 1) throw UsageError("--shift must be positive");
    } else if (a == "--intervals") {
      opt.intervals = args.integer();
      if (opt.intervals < 1 || opt.intervals > 1000000)
        throw UsageError("--intervals must be in [1, 1000000]");
    } else if (a == "--max-line-bytes") {
      opt.max_line = args.integer();
      if (opt.max_line < 64) throw UsageError("--max-line-bytes must be >= 64");
    } else if (args.is_option())
      args.unknown_option();
    else if (!opt.file.empty())
      throw UsageError("more than one catalogue given");
    else
      opt.file = a;
  }
  if (opt.out.empty()) throw UsageError("--out DIR is required");
  if (opt.file.empty()) throw UsageError("no event catalogue given");
  if (!opt.record.empty() && opt.column.empty()) opt.column = "shortening";
  if (opt.record.empty() && (!opt.column.empty() || !opt.stress.empty()))
    throw UsageError("--column and --stress-column need --record FILE");
  return opt;
}

int run_events(const EventsCommandOptions &opt)
{
  const size_t max_line = static_cast<size_t>(opt.max_line);
  EventsResult r;
  r.file = opt.file;
  r.record = opt.record;
  r.strain_column = opt.column;
  r.stress_column = opt.stress;
  r.faults = opt.faults;
  r.near = opt.near;
  r.dm = opt.dm;
  r.events = read_event_catalogue(opt.file, &r.info, max_line);
  if (r.events.empty()) throw InputError("the catalogue " + opt.file + " has no events");

  StepSeries strain, stress;
  if (!opt.record.empty()) {
    strain = read_step_series(opt.record, opt.column, max_line);
    if (!opt.stress.empty()) stress = read_step_series(opt.record, opt.stress, max_line);
  }
  for (const AEEvent &e : r.events) r.strain.push_back(strain.at(e.step));
  r.peak_strain = r.peak_stress = std::nan("");
  if (!stress.empty()) {
    size_t best = 0;
    for (size_t k = 1; k < stress.value.size(); k++)
      if (stress.value[k] > stress.value[best]) best = k;
    r.peak_stress = stress.value[best];
    r.peak_strain = strain.at(stress.step[best]);
  }

  // magnitudes of the events with a moment (M0 > 0)
  std::vector<double> mags;
  std::vector<int64_t> steps;
  std::vector<size_t> with_moment;
  for (size_t k = 0; k < r.events.size(); k++)
    if (r.events[k].m0 > 0) {
      mags.push_back(r.events[k].mw);
      steps.push_back(r.events[k].step);
      with_moment.push_back(k);
    }
  if (mags.size() < 2)
    throw InputError("the catalogue " + opt.file + " has fewer than 2 events with a moment");
  r.mfd = magnitude_frequency(mags, opt.dm);
  if (std::isfinite(opt.mc)) {
    r.mc = opt.mc;
    r.mc_method = "given";
  } else {
    r.mc = completeness_max_curvature(mags, opt.dm);
    r.mc_method = "maximum curvature, Wiemer & Wyss 2000, no correction";
  }
  r.b = b_value(mags, r.mc, opt.dm);
  int64_t nabove = r.b.n;
  r.window = opt.window > 0 ? opt.window
                            : std::max<int64_t>(50, std::min<int64_t>(500, nabove / 8));
  r.window = std::min(r.window, nabove);
  r.shift = opt.shift > 0 ? opt.shift : std::max<int64_t>(1, r.window / 4);
  // window indices refer to the events with a moment: map back to the catalogue
  r.windows = b_value_windows(steps, mags, r.mc, opt.dm, r.window, r.shift);
  for (BWindow &w : r.windows) {
    w.first = (int64_t) with_moment[(size_t) w.first];
    w.last = (int64_t) with_moment[(size_t) w.last];
    w.median = (int64_t) with_moment[(size_t) w.median];
  }

  // rates over equal step intervals from the first to the last event
  const int64_t s0 = r.events.front().step, s1 = r.events.back().step + 1;
  const int64_t nint = std::min<int64_t>(opt.intervals, std::max<int64_t>(1, s1 - s0));
  const double width = (double) (s1 - s0) / (double) nint;
  r.intervals.resize((size_t) nint);
  for (int64_t k = 0; k < nint; k++) {
    auto &iv = r.intervals[(size_t) k];
    iv.step_begin = s0 + (int64_t) std::llround(k * width);
    iv.step_end = s0 + (int64_t) std::llround((k + 1) * width);
    iv.strain_begin = strain.at(iv.step_begin);
    iv.strain_end = strain.at(iv.step_end);
    iv.stress_end = stress.at(iv.step_end);
  }
  for (const AEEvent &e : r.events) {
    int64_t k = (int64_t) ((double) (e.step - s0) / width);
    k = std::min(std::max<int64_t>(k, 0), nint - 1);
    while (k > 0 && e.step < r.intervals[(size_t) k].step_begin) k--;
    while (k + 1 < nint && e.step >= r.intervals[(size_t) k].step_end) k++;
    auto &iv = r.intervals[(size_t) k];
    iv.events++;
    iv.ruptures += e.nbreaks;
    iv.moment += e.m0;
  }

  // distance from the faults of the nearest frame
  r.fault_distance.assign(r.events.size(), std::nan(""));
  r.fault_name.assign(r.events.size(), "");
  if (!opt.faults.empty()) {
    const std::vector<FaultSegment> segs = read_fault_segments(opt.faults, max_line);
    std::map<int64_t, std::vector<const FaultSegment *>> frames;
    for (const FaultSegment &f : segs) frames[f.step].push_back(&f);
    std::vector<double> mnear, mfar;
    for (size_t k = 0; k < r.events.size(); k++) {
      const AEEvent &e = r.events[k];
      if (frames.empty()) break;
      // the frame nearest in step (the earlier on a tie)
      auto it = frames.lower_bound(e.step);
      if (it == frames.end() ||
          (it != frames.begin() && e.step - std::prev(it)->first <= it->first - e.step))
        it = std::prev(it);
      double best = HUGE_VAL;
      std::string name;
      for (const FaultSegment *f : it->second) {
        const double d = segment_distance(e.x, e.z, f->x0, f->z0, f->x1, f->z1);
        if (d < best) {
          best = d;
          name = f->fault;
        }
      }
      if (!std::isfinite(best)) continue;
      r.fault_distance[k] = best;
      r.fault_name[k] = name;
      const bool near = best <= opt.near;
      (near ? r.n_near : r.n_far)++;
      (near ? r.moment_near : r.moment_far) += e.m0;
      if (e.m0 > 0) (near ? mnear : mfar).push_back(e.mw);
    }
    r.b_near = b_value(mnear, r.mc, opt.dm);
    r.b_far = b_value(mfar, r.mc, opt.dm);
  }

  make_output_dir(opt.out);
  write_events_files(opt.out, r);
  std::cout << "events: " << r.events.size() << " events, Mc " << csv_num(r.mc) << ", b "
            << csv_num(r.b.b) << " +- " << csv_num(r.b.err_aki) << " (n " << r.b.n << "), "
            << r.windows.size() << " windows -> " << opt.out << "\n";
  run_plot("events.py", {opt.out});
  return 0;
}

}    // namespace bga
