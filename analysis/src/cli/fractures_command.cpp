// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze fractures: options, then read, choose the intervals, count, find the
// peaks, write, correlate with the strain dumps, write.
// Methods and outputs: doc/analysis_fractures_faults.md.
#include "cli/fractures_command.h"

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "core/errors.h"
#include "core/format.h"
#include "fractures/fracture_peaks.h"
#include "fractures/fractures.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"
#include "io/wall_record.h"
#include "output/files.h"
#include "output/fractures_files.h"
#include "output/plot.h"

namespace bga {

const char *const kFracturesUsage =
    "usage: bondgran-analyze fractures [options] --out DIR FILE\n"
    "\n"
    "Statistics of a bondgran/fracture event file FILE.\n"
    "  --out DIR            output directory (created)\n"
    "  --interval STEPS     interval length (default: spacing of the strain dumps with\n"
    "                       --strain, else 1/50 of the step range rounded to 1,2,2.5,5 x 10^k)\n"
    "  --strain DIR         strain dumps of 'bondgran-analyze strain' (DIR/particles.*.dump,\n"
    "                       or a file / '*' pattern): fracture-strain correlation per dump\n"
    "  --strain-column C    per-particle strain measure to correlate (default shear)\n"
    "  --cell H             x-z cell size of the correlation grid (default 4 x the median\n"
    "                       particle diameter, or 1/100 of the x extent without radii)\n"
    "  --wall FILE          the deck's wall record (sandbox.txt: step, wall_x, shortening):\n"
    "                       shortening columns in the CSV files, figures in % shortening\n"
    "  --peak-window N      peaks: running median of N intervals is the background (odd,\n"
    "                       default 9)\n"
    "  --peak-k K           peaks: count > background + K x max(robust sigma of the\n"
    "                       residuals, sqrt(background)) (default 2.5)\n"
    "  --peak-gap N         peaks: up to N intervals below the threshold inside one peak\n"
    "                       (default 1)\n"
    "  --max-intervals N    largest number of intervals accepted (default 1000000)\n"
    "  --max-cells N        largest correlation grid (cells) accepted (default 4000000)\n"
    "  --max-line-bytes N   longest accepted text line (default 1048576)\n"
    "  --no-plots           CSV only\n"
    "outputs: fractures_per_interval.csv peaks.csv fracture_events.csv summary.txt\n"
    "         fracture_strain_correlation.csv fracture_strain_cells.csv (with --strain), PNGs\n";

FracturesCommandOptions parse_fractures_options(int argc, char **argv)
{
  FracturesCommandOptions opt;
  ArgReader args(argc, argv);
  while (args.next()) {
    const std::string &a = args.arg();
    if (a == "--help" || a == "-h") {
      opt.help = true;
      return opt;
    } else if (a == "--out")
      opt.out = args.value();
    else if (a == "--interval") {
      opt.interval = args.integer();
      if (opt.interval <= 0) throw UsageError("--interval must be positive");
    } else if (a == "--strain")
      opt.strain = args.value();
    else if (a == "--strain-column")
      opt.column = args.value();
    else if (a == "--cell") {
      opt.cell = args.number();
      if (!(opt.cell > 0)) throw UsageError("--cell must be positive");
    } else if (a == "--peak-k") {
      opt.peak_k = args.number();
      if (!(opt.peak_k >= 0)) throw UsageError("--peak-k must be >= 0");
    } else if (a == "--peak-window") {
      opt.peak_window = args.integer();
      if (opt.peak_window < 3 || opt.peak_window % 2 == 0 || opt.peak_window > 100001)
        throw UsageError("--peak-window must be an odd number of intervals, 3 to 100001");
    } else if (a == "--peak-gap") {
      opt.peak_gap = args.integer();
      if (opt.peak_gap < 0 || opt.peak_gap > 1000000) throw UsageError("--peak-gap must be >= 0");
    } else if (a == "--wall") {
      opt.wall = args.value();
    } else if (a == "--max-intervals") {
      opt.max_intervals = args.integer();
      if (opt.max_intervals < 1) throw UsageError("--max-intervals must be positive");
    } else if (a == "--max-cells") {
      opt.max_cells = args.integer();
      if (opt.max_cells < 1) throw UsageError("--max-cells must be positive");
    } else if (a == "--max-line-bytes") {
      opt.max_line = args.integer();
      if (opt.max_line < 64) throw UsageError("--max-line-bytes must be >= 64");
    } else if (args.is_option())
      args.unknown_option();
    else if (!opt.file.empty())
      throw UsageError("more than one fracture file given");
    else
      opt.file = a;
  }
  if (opt.out.empty()) throw UsageError("--out DIR is required");
  if (opt.file.empty()) throw UsageError("no fracture file given");
  return opt;
}

int run_fractures(const FracturesCommandOptions &opt)
{
  FracturesSummary summary;
  summary.file = opt.file;
  summary.column = opt.column;
  summary.peak_k = opt.peak_k;
  summary.peak_window = opt.peak_window;
  summary.peak_gap = opt.peak_gap;
  WallRecord wall;
  if (!opt.wall.empty()) wall = read_wall_record(opt.wall, static_cast<size_t>(opt.max_line));
  const std::vector<FractureEvent> ev =
      read_fractures(opt.file, &summary.info, static_cast<size_t>(opt.max_line));
  if (summary.info.superseded > 0)
    std::cerr << "fractures: note: " << summary.info.superseded
              << " events superseded by a restarted block were dropped\n";
  std::vector<ParticleStrainXZ> dumps;
  if (!opt.strain.empty())
    dumps = read_strain_dumps(opt.strain, opt.column, static_cast<size_t>(opt.max_line));
  summary.strain_dumps = dumps.size();

  std::vector<int64_t> dump_steps;
  for (const auto &f : dumps) dump_steps.push_back(f.step);
  try {
    summary.intervals = choose_intervals(ev, dump_steps, opt.interval, opt.max_intervals);
  } catch (const InputError &e) {
    // name the input whose steps made the grid
    throw InputError("fracture file " + opt.file +
                     (opt.strain.empty() ? "" : " and strain dumps " + opt.strain) + ": " +
                     e.what());
  }
  const IntervalGrid &grid = summary.intervals.grid;
  const std::vector<IntervalCount> counts = count_per_interval(ev, grid);
  std::vector<double> series;
  for (const auto &c : counts) series.push_back(static_cast<double>(c.total));
  const DetrendedPeaks peaks = find_peaks_detrended(series, static_cast<int>(opt.peak_window),
                                                    opt.peak_k, static_cast<int>(opt.peak_gap));

  make_output_dir(opt.out);
  write_fracture_counts(opt.out, counts, peaks, wall);
  write_fracture_peaks(opt.out, counts, peaks, wall);
  write_fracture_events(opt.out, ev, grid, wall);
  const StrainCorrelation corr =
      correlate_increments(dumps, ev, grid.interval, opt.cell, opt.max_cells);
  if (!dumps.empty()) write_fracture_strain_correlation(opt.out, corr, wall);
  write_fractures_summary(opt.out, summary, ev, counts, peaks, corr);

  std::cout << "fractures: " << ev.size() << " events, " << counts.size() << " intervals of "
            << grid.interval << " steps, " << peaks.peaks.size() << " peaks";
  if (!dumps.empty()) std::cout << ", pooled spearman " << csv_num(corr.spearman);
  std::cout << " -> " << opt.out << "\n";
  run_plot("fractures.py", {opt.out});
  return 0;
}

}    // namespace bga
