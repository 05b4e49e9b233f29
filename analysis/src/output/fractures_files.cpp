// SPDX-License-Identifier: GPL-2.0-only
// The files of the fractures command. See fractures_files.h.
#include "output/fractures_files.h"

#include <cmath>
#include <fstream>

#include "core/format.h"
#include "output/files.h"

namespace bga {

void write_fracture_counts(const std::string &dir, const std::vector<IntervalCount> &counts,
                           const DetrendedPeaks &peaks, const WallRecord &wall)
{
  std::ofstream o = open_output(dir + "/fractures_per_interval.csv");
  o << "step_begin,step_end,total,tensile,shear,shear_share,energy,cumulative,peak,baseline,"
       "threshold,shortening_begin,shortening_end\n";
  int64_t cum = 0;
  std::vector<int> peak_of(counts.size(), 0);
  for (size_t p = 0; p < peaks.peaks.size(); ++p)
    for (int64_t k = peaks.peaks[p].first; k <= peaks.peaks[p].last; ++k)
      peak_of[static_cast<size_t>(k)] = static_cast<int>(p + 1);
  for (size_t k = 0; k < counts.size(); ++k) {
    const auto &c = counts[k];
    cum += c.total;
    o << c.step_begin << ',' << c.step_end << ',' << c.total << ',' << c.tensile << ',' << c.shear
      << ',' << csv_num(c.shear_share) << ',' << csv_num(c.energy) << ',' << cum << ','
      << peak_of[k] << ',' << csv_num(peaks.baseline[k]) << ','
      << csv_num(peaks.baseline[k] + peaks.k * peaks.sigma[k]) << ','
      << csv_num(wall.shortening_at(c.step_begin)) << ',' << csv_num(wall.shortening_at(c.step_end))
      << '\n';
  }
}

void write_fracture_peaks(const std::string &dir, const std::vector<IntervalCount> &counts,
                          const DetrendedPeaks &peaks, const WallRecord &wall)
{
  std::ofstream o = open_output(dir + "/peaks.csv");
  o << "peak,first_step,last_step,first_shortening,last_shortening,max_step,max_count,baseline,"
       "excess,significance,total,shear_share\n";
  for (size_t p = 0; p < peaks.peaks.size(); ++p) {
    const DetrendedPeak &q = peaks.peaks[p];
    int64_t tot = 0, sh = 0;
    for (int64_t k = q.first; k <= q.last; ++k) {
      tot += counts[static_cast<size_t>(k)].total;
      sh += counts[static_cast<size_t>(k)].shear;
    }
    const int64_t s0 = counts[static_cast<size_t>(q.first)].step_begin;
    const int64_t s1 = counts[static_cast<size_t>(q.last)].step_end;
    o << p + 1 << ',' << s0 << ',' << s1 << ',' << csv_num(wall.shortening_at(s0)) << ','
      << csv_num(wall.shortening_at(s1)) << ',' << counts[static_cast<size_t>(q.index)].step_end
      << ',' << csv_num(q.value) << ',' << csv_num(q.baseline) << ',' << csv_num(q.excess) << ','
      << csv_num(q.significance) << ',' << tot << ','
      << csv_num(tot ? static_cast<double>(sh) / tot : std::nan("")) << '\n';
  }
}

void write_fracture_events(const std::string &dir, const std::vector<FractureEvent> &ev,
                           const IntervalGrid &grid, const WallRecord &wall)
{
  std::ofstream o = open_output(dir + "/fracture_events.csv");
  o << "step,interval,mode,x,y,z,energy,shortening\n";
  for (const auto &e : ev)
    o << e.step << ',' << grid.index(e.step) << ',' << e.mode << ',' << csv_num(e.x) << ','
      << csv_num(e.y) << ',' << csv_num(e.z) << ',' << csv_num(e.energy) << ','
      << csv_num(wall.shortening_at(e.step)) << '\n';
}

void write_fracture_strain_correlation(const std::string &dir, const StrainCorrelation &corr,
                                       const WallRecord &wall)
{
  std::ofstream o = open_output(dir + "/fracture_strain_correlation.csv");
  std::ofstream oc = open_output(dir + "/fracture_strain_cells.csv");
  o << "step_begin,step_end,n_cells,n_fractures,pearson,spearman,shortening_end\n";
  oc << "step_end,count,mean_strain\n";
  for (const IncrementCorrelation &inc : corr.increments) {
    const CellCorrelation &cc = inc.cells;
    o << inc.begin << ',' << inc.end << ',' << cc.n_cells << ',' << cc.n_fractures << ','
      << csv_num(cc.pearson) << ',' << csv_num(cc.spearman) << ','
      << csv_num(wall.shortening_at(inc.end)) << '\n';
    for (size_t j = 0; j < cc.counts.size(); ++j)
      oc << inc.end << ',' << csv_num(cc.counts[j]) << ',' << csv_num(cc.mean_strain[j]) << '\n';
  }
}

void write_fractures_summary(const std::string &dir, const FracturesSummary &s,
                             const std::vector<FractureEvent> &ev,
                             const std::vector<IntervalCount> &counts, const DetrendedPeaks &peaks,
                             const StrainCorrelation &corr)
{
  std::ofstream o = open_output(dir + "/summary.txt");
  int64_t nt = 0, ns = 0;
  for (const auto &e : ev) (e.mode == FractureEvent::kShear ? ns : nt)++;
  o << "fracture file: " << s.file << "\n"
    << "header blocks: " << s.info.header_blocks
    << ", superseded events dropped: " << s.info.superseded << "\n"
    << "events: " << ev.size() << " (tensile " << nt << ", shear " << ns << ", shear share "
    << csv_num(ev.empty() ? std::nan("") : static_cast<double>(ns) / ev.size()) << ")\n"
    << "interval: " << s.intervals.grid.interval << " steps (" << s.intervals.source << "), origin "
    << s.intervals.grid.origin << ", " << s.intervals.grid.count << " intervals\n"
    << "peaks: count above the running median of " << s.peak_window << " intervals by more than "
    << csv_num(peaks.k) << " x max(residual sigma " << csv_num(peaks.residual_sigma)
    << ", sqrt(median)); gaps of up to " << s.peak_gap << " intervals inside a peak\n";
  for (size_t p = 0; p < peaks.peaks.size(); ++p) {
    const DetrendedPeak &q = peaks.peaks[p];
    const auto &a = counts[static_cast<size_t>(q.first)];
    const auto &b = counts[static_cast<size_t>(q.last)];
    o << "peak " << p + 1 << ": steps " << a.step_begin << "-" << b.step_end << ", largest count "
      << csv_num(q.value) << " over a background of " << csv_num(q.baseline) << ", "
      << csv_num(q.excess) << " fractures above it\n";
  }
  if (s.strain_dumps > 0)
    o << "fracture/strain (" << s.column << ") correlation, cell " << csv_num(corr.cell)
      << ", pooled over " << s.strain_dumps << " strain increments: pearson "
      << csv_num(corr.pearson) << ", spearman " << csv_num(corr.spearman) << "\n";
}

}    // namespace bga
