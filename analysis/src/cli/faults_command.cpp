// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze faults: options, then the faults of every frame
// (faults/fault_history.h) and the files. Methods and outputs:
// doc/analysis_fractures_faults.md.
#include "cli/faults_command.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>
#include <vector>

#include "cli/args.h"
#include "core/errors.h"
#include "core/format.h"
#include "faults/fault_history.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"
#include "io/wall_record.h"
#include "output/faults_files.h"
#include "output/files.h"
#include "output/plot.h"

namespace bga {

const char *const kFaultsUsage =
    "usage: bondgran-analyze faults --strain DIR [--wall FILE] [--fractures FILE] [options] --out "
    "DIR\n"
    "\n"
    "Finds the faults of every strain increment on the x-z section: straight shear bands\n"
    "rooted on the detachment (the floor) that carry a clear excess of the shear-strain\n"
    "increment over both flanks along most of their length. Gives each its polarity\n"
    "(forethrust: dips toward the moving wall at low x; backthrust), dip, trace from the\n"
    "detachment to its tip, distance from the moving wall, throw measured on the layer\n"
    "boundaries (atom types) and activity (share of the frame's shear); tracks them\n"
    "through the frames (birth, death) and relates the fractures to them.\n"
    "  --strain DIR          strain dumps of 'bondgran-analyze strain --increment'\n"
    "                        (DIR/particles.*.dump, or a file / '*' pattern); the figures\n"
    "                        use DIR/strain.<step>.vtu\n"
    "  --wall FILE           the deck's wall record (sandbox.txt: columns step, wall_x,\n"
    "                        shortening): time as shortening, distances from the wall\n"
    "                        (default: the wall at the smallest particle x, time in steps)\n"
    "  --fractures FILE      bondgran/fracture event file\n"
    "  --out DIR             output directory (created)\n"
    "  --at-shortening LIST  frames for the section figures, in % shortening (comma list,\n"
    "                        nearest frame; needs --wall; default: four frames evenly spread)\n"
    "  --strain-column C     per-particle measure (default shear = sqrt(J2))\n"
    "  --cell H              raster cell [m] (default 1.25 x the median particle diameter)\n"
    "  --k-sigma K           ridge: value > median + K robust sigma (default 2)\n"
    "  --contrast C          ridge: value > C x both flanks (default 1.2)\n"
    "  --flank F             flank offset [cells] (default 3)\n"
    "  --min-fraction F      ridge share of the trace (default 0.6)\n"
    "  --min-height F        tip height / local layer thickness (default 0.4)\n"
    "  --min-dip, --max-dip  dips scanned [deg] (default 15, 75)\n"
    "  --separation S        same-polarity bands closer than S cells are one (default 4)\n"
    "  --halfwidth W         band half-width for activity and fractures [cells] (default 2)\n"
    "  --track-dx D          tracking: floor-point move [m] (default 8 cells)\n"
    "  --track-dip DEG       tracking: dip change (default 10)\n"
    "  --max-gap N           tracking: frames a fault may go undetected (default 1)\n"
    "  --dist-max D          fractures within D of a plane belong to it; density profile\n"
    "                        range [m] (default 15 cells)\n"
    "  --min-area A          density bins hold at least A m2 of section (default 50 cells)\n"
    "  --max-cells N         largest raster accepted (cells, default 4000000)\n"
    "  --max-line-bytes N    longest accepted text line (default 1048576)\n"
    "  --no-plots            CSV only\n"
    "outputs: frames.csv faults.csv fault_tracks.csv summary.txt; with --fractures also\n"
    "         fault_fractures.csv fault_fracture_density.csv; PNGs (section.<pct>.png,\n"
    "         faults_timeline.png, fault_fracture_*.png)\n";

namespace {

  double positive(ArgReader &args)
  {
    double d = args.number();
    if (!(d > 0)) throw UsageError(args.arg() + " must be positive");
    return d;
  }

  double in_range(ArgReader &args, double lo, double hi)
  {
    double d = args.number();
    if (!(d >= lo && d <= hi))
      throw UsageError(args.arg() + " must be in [" + csv_num(lo) + ", " + csv_num(hi) + "]");
    return d;
  }

  std::vector<double> percent_list(ArgReader &args)
  {
    const std::string opt = args.arg();
    std::vector<double> out;
    for (const std::string &t : split_list(args.value())) {
      double d = option_double(opt, t);
      if (!(d >= 0 && d <= 100)) throw UsageError(opt + ": " + t + " is not a shortening in %");
      out.push_back(d / 100.0);
    }
    if (out.empty()) throw UsageError(opt + " needs a comma list of shortenings in %");
    return out;
  }

  // The strain directory as an absolute path (the figures read its .vtu files).
  std::string strain_dir(const std::string &pattern)
  {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::path p(pattern);
    if (!fs::is_directory(p, ec)) p = p.parent_path();
    if (p.empty()) p = ".";
    fs::path a = fs::absolute(p, ec);
    return ec ? p.string() : a.lexically_normal().string();
  }

}    // namespace

FaultsCommandOptions parse_faults_options(int argc, char **argv)
{
  FaultsCommandOptions o;
  ArgReader args(argc, argv);
  while (args.next()) {
    const std::string &a = args.arg();
    if (a == "--help" || a == "-h") {
      o.help = true;
      return o;
    } else if (a == "--out")
      o.out = args.value();
    else if (a == "--strain")
      o.strain = args.value();
    else if (a == "--fractures")
      o.fractures = args.value();
    else if (a == "--wall")
      o.wall = args.value();
    else if (a == "--at-shortening")
      o.at = percent_list(args);
    else if (a == "--strain-column")
      o.column = args.value();
    else if (a == "--cell")
      o.band.cell = positive(args);
    else if (a == "--k-sigma")
      o.band.k_sigma = in_range(args, 0.0, 100.0);
    else if (a == "--contrast")
      o.band.contrast = in_range(args, 1.0, 100.0);
    else if (a == "--flank")
      o.band.flank = in_range(args, 1.0, 100.0);
    else if (a == "--min-fraction")
      o.band.min_fraction = in_range(args, 0.0, 1.0);
    else if (a == "--min-height")
      o.band.min_height = in_range(args, 0.0, 1.0);
    else if (a == "--min-dip")
      o.band.min_dip = in_range(args, 1.0, 89.0);
    else if (a == "--max-dip")
      o.band.max_dip = in_range(args, 1.0, 89.0);
    else if (a == "--separation")
      o.band.separation = in_range(args, 0.0, 1000.0);
    else if (a == "--halfwidth")
      o.band.halfwidth = in_range(args, 0.25, 100.0);
    else if (a == "--track-dx")
      o.track.dx = positive(args);
    else if (a == "--track-dip")
      o.track.ddip = positive(args);
    else if (a == "--max-gap")
      o.track.max_gap = static_cast<int>(in_range(args, 0.0, 1000.0));
    else if (a == "--dist-max")
      o.dist_max = positive(args);
    else if (a == "--min-area")
      o.min_area = positive(args);
    else if (a == "--max-cells") {
      o.max_cells = args.integer();
      if (o.max_cells < 1) throw UsageError("--max-cells must be positive");
    } else if (a == "--max-line-bytes") {
      o.max_line = args.integer();
      if (o.max_line < 64) throw UsageError("--max-line-bytes must be >= 64");
    } else if (a == "--no-plots")
      o.plots = false;
    else if (args.is_option())
      args.unknown_option();
    else
      throw UsageError("unexpected argument " + a);
  }
  if (o.strain.empty()) throw UsageError("--strain DIR is required");
  if (o.out.empty()) throw UsageError("--out DIR is required");
  if (!(o.band.min_dip < o.band.max_dip)) throw UsageError("--min-dip must be below --max-dip");
  if (!o.at.empty() && o.wall.empty()) throw UsageError("--at-shortening needs --wall FILE");
  return o;
}

int run_faults(const FaultsCommandOptions &opt)
{
  std::vector<FractureEvent> ev;
  if (!opt.fractures.empty())
    ev = read_fractures(opt.fractures, nullptr, static_cast<size_t>(opt.max_line));
  WallRecord wall;
  if (!opt.wall.empty()) wall = read_wall_record(opt.wall, static_cast<size_t>(opt.max_line));
  const std::vector<ParticleStrainXZ> fields =
      read_strain_dumps(opt.strain, opt.column, static_cast<size_t>(opt.max_line));
  const FaultHistory H =
      fault_history(fields, ev, wall, opt.band, opt.track, opt.dist_max, opt.max_cells);
  const size_t nf = fields.size();

  // frames for the section figures: nearest to the requested shortenings, or four
  // evenly spread
  std::vector<char> selected(nf, 0);
  if (!opt.at.empty()) {
    for (double a : opt.at) {
      size_t best = 0;
      for (size_t k = 1; k < nf; ++k)
        if (std::abs(wall.shortening_at(fields[k].step) - a) <
            std::abs(wall.shortening_at(fields[best].step) - a))
          best = k;
      selected[best] = 1;
    }
  } else if (nf) {
    const size_t want = std::min<size_t>(4, nf);
    for (size_t j = 1; j <= want; ++j) selected[(nf - 1) * j / want] = 1;
  }

  make_output_dir(opt.out);
  write_fault_frames_csv(opt.out, fields, H, wall, selected, strain_dir(opt.strain));
  write_faults_csv(opt.out, fields, H, wall);
  write_fault_tracks_csv(opt.out, fields, H, wall);
  if (!ev.empty())
    write_fault_fracture_files(opt.out, fields, H, wall,
                               opt.min_area > 0 ? opt.min_area : 50.0 * H.cell * H.cell);
  write_faults_summary_txt(opt.out, opt.strain, fields, H, wall, opt.band);
  std::cout << "faults: " << nf << " frames, " << H.tracks.size() << " faults tracked -> "
            << opt.out << "\n";
  if (opt.plots) run_plot("faults.py", {opt.out});
  return 0;
}

}    // namespace bga
