// SPDX-License-Identifier: GPL-2.0-only
// The files of the fractures command. See fractures_files.h.
#include "output/fractures_files.h"

#include <cmath>
#include <fstream>

#include "core/format.h"
#include "output/files.h"

namespace bga {

void write_fracture_counts(const std::string &dir, const std::vector<IntervalCount> &counts,
                           const PeakResult &peaks)
{
  std::ofstream o = open_output(dir + "/fractures_per_interval.csv");
  o << "step_begin,step_end,total,tensile,shear,shear_share,energy,cumulative,peak\n";
  int64_t cum = 0;
  std::vector<int> peak_of(counts.size(), 0);
  for (size_t p = 0; p < peaks.peaks.size(); ++p)
    peak_of[static_cast<size_t>(peaks.peaks[p].index)] = static_cast<int>(p + 1);
  for (size_t k = 0; k < counts.size(); ++k) {
    const auto &c = counts[k];
    cum += c.total;
    o << c.step_begin << ',' << c.step_end << ',' << c.total << ',' << c.tensile << ',' << c.shear
      << ',' << csv_num(c.shear_share) << ',' << csv_num(c.energy) << ',' << cum << ','
      << peak_of[k] << '\n';
  }
}

void write_fracture_peaks(const std::string &dir, const std::vector<IntervalCount> &counts,
                          const PeakResult &peaks)
{
  std::ofstream o = open_output(dir + "/peaks.csv");
  o << "peak,step_begin,step_end,total,shear_share,extent_begin,extent_end,extent_total,"
       "threshold,median,sigma\n";
  for (size_t p = 0; p < peaks.peaks.size(); ++p) {
    const Peak &q = peaks.peaks[p];
    const auto &c = counts[static_cast<size_t>(q.index)];
    int64_t ext = 0;
    for (int64_t k = q.first; k <= q.last; ++k) ext += counts[static_cast<size_t>(k)].total;
    o << p + 1 << ',' << c.step_begin << ',' << c.step_end << ',' << c.total << ','
      << csv_num(c.shear_share) << ',' << counts[static_cast<size_t>(q.first)].step_begin << ','
      << counts[static_cast<size_t>(q.last)].step_end << ',' << ext << ','
      << csv_num(peaks.threshold) << ',' << csv_num(peaks.median) << ',' << csv_num(peaks.sigma)
      << '\n';
  }
}

void write_fracture_events(const std::string &dir, const std::vector<FractureEvent> &ev,
                           const IntervalGrid &grid)
{
  std::ofstream o = open_output(dir + "/fracture_events.csv");
  o << "step,interval,mode,x,y,z,energy\n";
  for (const auto &e : ev)
    o << e.step << ',' << grid.index(e.step) << ',' << e.mode << ',' << csv_num(e.x) << ','
      << csv_num(e.y) << ',' << csv_num(e.z) << ',' << csv_num(e.energy) << '\n';
}

void write_fracture_strain_correlation(const std::string &dir, const StrainCorrelation &corr)
{
  std::ofstream o = open_output(dir + "/fracture_strain_correlation.csv");
  std::ofstream oc = open_output(dir + "/fracture_strain_cells.csv");
  o << "step_begin,step_end,n_cells,n_fractures,pearson,spearman\n";
  oc << "step_end,count,mean_strain\n";
  for (const IncrementCorrelation &inc : corr.increments) {
    const CellCorrelation &cc = inc.cells;
    o << inc.begin << ',' << inc.end << ',' << cc.n_cells << ',' << cc.n_fractures << ','
      << csv_num(cc.pearson) << ',' << csv_num(cc.spearman) << '\n';
    for (size_t j = 0; j < cc.counts.size(); ++j)
      oc << inc.end << ',' << csv_num(cc.counts[j]) << ',' << csv_num(cc.mean_strain[j]) << '\n';
  }
}

void write_fractures_summary(const std::string &dir, const FracturesSummary &s,
                             const std::vector<FractureEvent> &ev,
                             const std::vector<IntervalCount> &counts, const PeakResult &peaks,
                             const StrainCorrelation &corr)
{
  std::ofstream o = open_output(dir + "/summary.txt");
  int64_t nt = 0, ns = 0;
  for (const auto &e : ev) (e.mode == 2 ? ns : nt)++;
  o << "fracture file: " << s.file << "\n"
    << "header blocks: " << s.info.header_blocks
    << ", superseded events dropped: " << s.info.superseded << "\n"
    << "events: " << ev.size() << " (tensile " << nt << ", shear " << ns << ", shear share "
    << csv_num(ev.empty() ? std::nan("") : static_cast<double>(ns) / ev.size()) << ")\n"
    << "interval: " << s.intervals.grid.interval << " steps (" << s.intervals.source << "), origin "
    << s.intervals.grid.origin << ", " << s.intervals.grid.count << " intervals\n"
    << "peak threshold: median " << csv_num(peaks.median) << " + " << s.peak_k << " x sigma "
    << csv_num(peaks.sigma) << " = " << csv_num(peaks.threshold) << ", min separation "
    << s.peak_sep << " intervals\n";
  for (size_t p = 0; p < peaks.peaks.size(); ++p) {
    const auto &c = counts[static_cast<size_t>(peaks.peaks[p].index)];
    o << "peak " << p + 1 << ": steps " << c.step_begin << "-" << c.step_end << ", " << c.total
      << " fractures, shear share " << csv_num(c.shear_share) << "\n";
  }
  if (s.strain_dumps > 0)
    o << "fracture/strain (" << s.column << ") correlation, cell " << csv_num(corr.cell)
      << ", pooled over " << s.strain_dumps << " strain increments: pearson "
      << csv_num(corr.pearson) << ", spearman " << csv_num(corr.spearman) << "\n";
}

}    // namespace bga
