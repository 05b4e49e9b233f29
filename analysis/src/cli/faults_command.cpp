// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze faults: options, then detection and tracking per frame, activity of
// every fault in every frame, fracture density, and the files.
// Methods and outputs: doc/analysis_fractures_faults.md.
#include "cli/faults_command.h"

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "core/errors.h"
#include "faults/fault_series.h"
#include "faults/faults.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"
#include "output/faults_files.h"
#include "output/files.h"
#include "output/plot.h"

namespace bga {

const char *const kFaultsUsage =
    "usage: bondgran-analyze faults --strain DIR [--fractures FILE] [options] --out DIR\n"
    "\n"
    "Detects localised shear bands (faults) on the x-z section of each strain increment,\n"
    "tracks them through the frames, and (with --fractures) measures fracture density\n"
    "against distance from each fault.\n"
    "  --strain DIR        strain dumps of 'bondgran-analyze strain' (DIR/particles.*.dump,\n"
    "                      or a file / '*' pattern)\n"
    "  --fractures FILE    bondgran/fracture event file\n"
    "  --out DIR           output directory (created)\n"
    "  --strain-column C   per-particle measure (default shear)\n"
    "  --cell H            grid cell (default 2 x median particle diameter; x extent/200\n"
    "                      without a radius column)\n"
    "  --k K               hot cells: mean > median + K * robust sigma (default 3)\n"
    "  --min-cells N       minimum cells per fault (default 6)\n"
    "  --min-length L      minimum fault length (default 5 cells)\n"
    "  --min-dip DEG       flatter bands are not reported (default 10)\n"
    "  --halfwidth W       half-width of a fault strip (default 2 cells)\n"
    "  --track-dx D        tracking: max change of x_floor (default 5 cells)\n"
    "  --track-dip DEG     tracking: max change of dip (default 10)\n"
    "  --active-ratio R    active: shear share >= R x volume share of the strip (default 2)\n"
    "  --dist-bin B        distance bin of the density profile (default 1 cell)\n"
    "  --dist-max D        largest distance of the profile (default 15 cells)\n"
    "  --max-cells N       largest grid (cells) accepted (default 4000000)\n"
    "  --max-line-bytes N  longest accepted text line (default 1048576)\n"
    "  --no-plots          CSV only\n"
    "outputs: faults.csv faults_summary.csv shear_grid.<step>.csv summary.txt\n"
    "         fault_fracture_density.csv (with --fractures), PNGs\n";

namespace {

  double positive(ArgReader &args)
  {
    double d = args.number();
    if (!(d > 0)) throw UsageError(args.arg() + " must be positive");
    return d;
  }

}    // namespace

FaultsCommandOptions parse_faults_options(int argc, char **argv)
{
  FaultsCommandOptions opt;
  FaultParams &prm = opt.params;
  ArgReader args(argc, argv);
  while (args.next()) {
    const std::string &a = args.arg();
    if (a == "--help" || a == "-h") {
      opt.help = true;
      return opt;
    } else if (a == "--out")
      opt.out = args.value();
    else if (a == "--strain")
      opt.strain = args.value();
    else if (a == "--fractures")
      opt.fractures = args.value();
    else if (a == "--strain-column")
      opt.column = args.value();
    else if (a == "--cell")
      prm.cell = positive(args);
    else if (a == "--k") {
      prm.k = args.number();
      if (!(prm.k >= 0)) throw UsageError("--k must be >= 0");
    } else if (a == "--min-cells") {
      int64_t n = args.integer();
      if (n < 2 || n > 1000000) throw UsageError("--min-cells must be in 2..1000000");
      prm.min_cells = static_cast<int>(n);
    } else if (a == "--min-length")
      prm.min_length = positive(args);
    else if (a == "--min-dip") {
      prm.min_dip = args.number();
      if (!(prm.min_dip >= 0 && prm.min_dip < 90)) throw UsageError("--min-dip must be in [0, 90)");
    } else if (a == "--halfwidth")
      prm.halfwidth = positive(args);
    else if (a == "--track-dx")
      prm.track_dx = positive(args);
    else if (a == "--track-dip")
      prm.track_dip = positive(args);
    else if (a == "--active-ratio")
      prm.active_ratio = positive(args);
    else if (a == "--dist-bin")
      opt.dist_bin = positive(args);
    else if (a == "--dist-max")
      opt.dist_max = positive(args);
    else if (a == "--max-cells") {
      opt.max_cells = args.integer();
      if (opt.max_cells < 1) throw UsageError("--max-cells must be positive");
    } else if (a == "--max-line-bytes") {
      opt.max_line = args.integer();
      if (opt.max_line < 64) throw UsageError("--max-line-bytes must be >= 64");
    } else if (args.is_option())
      args.unknown_option();
    else
      throw UsageError("unexpected argument " + a);
  }
  if (opt.strain.empty()) throw UsageError("--strain DIR is required");
  if (opt.out.empty()) throw UsageError("--out DIR is required");
  return opt;
}

int run_faults(const FaultsCommandOptions &opt)
{
  std::vector<FractureEvent> ev;
  if (!opt.fractures.empty())
    ev = read_fractures(opt.fractures, nullptr, static_cast<size_t>(opt.max_line));
  std::vector<ParticleStrainXZ> frames =
      read_strain_dumps(opt.strain, opt.column, static_cast<size_t>(opt.max_line));

  const double h = opt.params.cell > 0 ? opt.params.cell : default_fault_cell(frames.front());
  const FaultParams p = resolve_params(opt.params, h);
  const double dist_bin = opt.dist_bin > 0 ? opt.dist_bin : h;
  const double dist_max = opt.dist_max > 0 ? opt.dist_max : 15.0 * h;
  if (!(dist_max / dist_bin <= 1e6))
    throw UsageError("--dist-max / --dist-bin must be at most 1e6 bins");

  make_output_dir(opt.out);
  const std::vector<int64_t> begin = increment_begins(frames);
  // pass 1: detection and tracking (each frame's grid written as it is made)
  const FaultSeries series = detect_fault_series(
      frames, p, opt.max_cells,
      [&](const ParticleStrainXZ &f, const StrainGrid &g, const FrameFaults &ff) {
        write_shear_grid(opt.out, f, g, ff);
      });
  // pass 2: activity of every fault in every frame
  const auto activity = fault_activity(series, frames, ev, begin, p);
  const bool with_fractures = !opt.fractures.empty();
  write_faults_csv(opt.out, frames, activity, with_fractures);
  const std::vector<size_t> ref = reference_frames(activity, series.tracks.size());
  write_faults_summary_csv(opt.out, frames, activity, ref, with_fractures);
  if (with_fractures)
    write_fault_density_csv(
        opt.out, frames, ref,
        fault_density_profiles(frames, activity, ref, ev, dist_bin, dist_max, p, opt.max_cells));
  write_faults_summary_txt(opt.out, opt.strain, opt.column, p, frames, series, activity);
  std::cout << "faults: " << frames.size() << " frames, " << series.tracks.size()
            << " faults tracked -> " << opt.out << "\n";
  run_plot("faults.py", {opt.out});
  return 0;
}

}    // namespace bga
