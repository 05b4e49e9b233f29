// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze faults: per frame the faults (localised shear bands) with
// polarity, dip, trace, distance from the moving wall, throw and activity;
// tracked through the frames with birth and death; with --fractures, the
// fractures of every fault and fracture density against distance from the
// faults. Methods and outputs: doc/analysis_fractures_faults.md.
#include "commands.h"
#include "errors.h"
#include "fault_fractures.h"
#include "fault_scan.h"
#include "faults.h"
#include "plot.h"
#include "wall_record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace bga {

namespace {

const char* kFaultsHelp =
    "usage: bondgran-analyze faults --strain DIR [--wall FILE] [--fractures FILE] [options] --out DIR\n"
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

std::ofstream open_out(const std::string& path)
{
  std::ofstream o(path);
  if (!o) throw InputError("cannot write " + path);
  return o;
}

double positive(const std::string& opt, const std::string& v)
{
  double d = option_double(opt, v);
  if (!(d > 0)) throw UsageError(opt + " must be positive");
  return d;
}

double in_range(const std::string& opt, const std::string& v, double lo, double hi)
{
  double d = option_double(opt, v);
  if (!(d >= lo && d <= hi))
    throw UsageError(opt + " must be in [" + csv_num(lo) + ", " + csv_num(hi) + "]");
  return d;
}

std::vector<double> percent_list(const std::string& opt, const std::string& v)
{
  std::vector<double> out;
  std::stringstream ss(v);
  for (std::string t; std::getline(ss, t, ',');) {
    if (t.empty()) continue;
    double d = option_double(opt, t);
    if (!(d >= 0 && d <= 100)) throw UsageError(opt + ": " + t + " is not a shortening in %");
    out.push_back(d / 100.0);
  }
  if (out.empty()) throw UsageError(opt + " needs a comma list of shortenings in %");
  return out;
}

struct Options {
  std::string out, strain, fractures, wall, column = "shear";
  BandParams band;
  TrackParams track;
  double dist_max = 0, min_area = 0;
  std::vector<double> at;    // fractions
  int64_t max_cells = kDefaultMaxCells, max_line = int64_t(1) << 20;
  bool plots = true;
};

Options parse(int argc, char** argv, bool& help)
{
  Options o;
  help = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      help = true;
      return o;
    } else if (a == "--out") o.out = val();
    else if (a == "--strain") o.strain = val();
    else if (a == "--fractures") o.fractures = val();
    else if (a == "--wall") o.wall = val();
    else if (a == "--at-shortening") o.at = percent_list(a, val());
    else if (a == "--strain-column") o.column = val();
    else if (a == "--cell") o.band.cell = positive(a, val());
    else if (a == "--k-sigma") o.band.k_sigma = in_range(a, val(), 0.0, 100.0);
    else if (a == "--contrast") o.band.contrast = in_range(a, val(), 1.0, 100.0);
    else if (a == "--flank") o.band.flank = in_range(a, val(), 1.0, 100.0);
    else if (a == "--min-fraction") o.band.min_fraction = in_range(a, val(), 0.0, 1.0);
    else if (a == "--min-height") o.band.min_height = in_range(a, val(), 0.0, 1.0);
    else if (a == "--min-dip") o.band.min_dip = in_range(a, val(), 1.0, 89.0);
    else if (a == "--max-dip") o.band.max_dip = in_range(a, val(), 1.0, 89.0);
    else if (a == "--separation") o.band.separation = in_range(a, val(), 0.0, 1000.0);
    else if (a == "--halfwidth") o.band.halfwidth = in_range(a, val(), 0.25, 100.0);
    else if (a == "--track-dx") o.track.dx = positive(a, val());
    else if (a == "--track-dip") o.track.ddip = positive(a, val());
    else if (a == "--max-gap") o.track.max_gap = static_cast<int>(in_range(a, val(), 0, 1000));
    else if (a == "--dist-max") o.dist_max = positive(a, val());
    else if (a == "--min-area") o.min_area = positive(a, val());
    else if (a == "--max-cells") {
      o.max_cells = option_int(a, val());
      if (o.max_cells < 1) throw UsageError("--max-cells must be positive");
    } else if (a == "--max-line-bytes") {
      o.max_line = option_int(a, val());
      if (o.max_line < 64) throw UsageError("--max-line-bytes must be >= 64");
    } else if (a == "--no-plots") o.plots = false;
    else throw UsageError("unexpected argument " + a);
  }
  if (o.strain.empty()) throw UsageError("--strain DIR is required");
  if (o.out.empty()) throw UsageError("--out DIR is required");
  if (!(o.band.min_dip < o.band.max_dip)) throw UsageError("--min-dip must be below --max-dip");
  if (!o.at.empty() && o.wall.empty()) throw UsageError("--at-shortening needs --wall FILE");
  return o;
}

std::string dir_of(const std::string& pattern)
{
  // the strain directory (the figures read its .vtu files)
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p(pattern);
  if (!fs::is_directory(p, ec)) p = p.parent_path();
  if (p.empty()) p = ".";
  fs::path a = fs::absolute(p, ec);
  return ec ? p.string() : a.lexically_normal().string();
}

}    // namespace

int cmd_faults(int argc, char** argv)
{
  bool help = false;
  Options opt = parse(argc, argv, help);
  if (help) {
    std::fputs(kFaultsHelp, stdout);
    return 0;
  }
  std::vector<FractureEvent> ev;
  if (!opt.fractures.empty())
    ev = read_fractures(opt.fractures, nullptr, static_cast<size_t>(opt.max_line));
  WallRecord wall;
  if (!opt.wall.empty()) wall = read_wall_record(opt.wall, static_cast<size_t>(opt.max_line));
  std::vector<ParticleStrainXZ> fields =
      read_strain_fields(opt.strain, opt.column, static_cast<size_t>(opt.max_line));
  const std::string sdir = dir_of(opt.strain);
  make_output_dir(opt.out);

  const size_t nf = fields.size();
  std::vector<int64_t> begin(nf);
  {
    int64_t spacing = nf > 1 ? fields[1].step - fields[0].step : 0;
    for (size_t k = 0; k < nf; ++k)
      begin[k] = k > 0 ? fields[k - 1].step : sat_sub(fields[0].step, spacing);
  }
  auto shortening = [&](int64_t s) { return wall.empty() ? std::nan("") : wall.shortening_at(s); };

  // ---- detection and tracking
  std::vector<BandFrame> frames(nf);
  std::vector<double> wall_x(nf);
  std::vector<FaultTrack> tracks;
  for (size_t k = 0; k < nf; ++k) {
    const ParticleStrainXZ& f = fields[k];
    {
      // the raster must stay within --max-cells
      auto mx = std::minmax_element(f.x.begin(), f.x.end());
      auto mz = std::minmax_element(f.z.begin(), f.z.end());
      double h = opt.band.cell > 0 ? opt.band.cell : 1.25 * median_diameter(f);
      if (std::isfinite(h) && h > 0) {
        double cells = ((*mx.second - *mx.first) / h + 1) * ((*mz.second - *mz.first) / h + 1);
        if (!(cells <= static_cast<double>(opt.max_cells)))
          throw InputError(f.where + ": the raster of cell " + csv_num(h) + " m has " + csv_num(cells) +
                           " cells, more than --max-cells " + std::to_string(opt.max_cells) +
                           " (give a larger --cell, or raise --max-cells)");
      }
      wall_x[k] = wall.empty() ? *mx.first : wall.wall_at(f.step);
    }
    frames[k] = detect_bands(f, opt.band);
    for (Band& b : frames[k].bands) b.dist_wall = b.x_floor - wall_x[k];
    track_bands(tracks, frames[k], static_cast<int>(k), opt.track);
  }
  // names: F1, F2, ... and B1, B2, ... in order of birth
  std::vector<std::string> name(tracks.size());
  {
    int nfw = 0, nbk = 0;
    for (size_t t = 0; t < tracks.size(); ++t)
      name[t] = tracks[t].polarity > 0 ? "F" + std::to_string(++nfw) : "B" + std::to_string(++nbk);
  }
  const double h = nf ? frames[0].cell : 1.0;
  const double hw = opt.band.halfwidth * h;
  const double dmax = opt.dist_max > 0 ? opt.dist_max : 15.0 * h;
  const double min_area = opt.min_area > 0 ? opt.min_area : 50.0 * h * h;

  // ---- frames selected for the figures
  std::vector<char> selected(nf, 0);
  if (!opt.at.empty()) {
    for (double a : opt.at) {
      size_t best = 0;
      for (size_t k = 1; k < nf; ++k)
        if (std::abs(shortening(fields[k].step) - a) < std::abs(shortening(fields[best].step) - a))
          best = k;
      selected[best] = 1;
    }
  } else if (nf) {
    int want = static_cast<int>(std::min<size_t>(4, nf));
    for (int j = 1; j <= want; ++j) selected[(nf - 1) * j / want] = 1;
  }

  // ---- fractures of each frame's increment, per band
  auto by_step = [](const FractureEvent& e, int64_t s) { return e.step <= s; };
  struct FaultFrame {
    int64_t near = 0, near_tensile = 0, near_shear = 0, assoc = 0;
    double median_distance = std::nan("");
  };
  std::vector<std::vector<FaultFrame>> ffr(nf);
  DensityProfile profile(0.5 * h, dmax);
  for (size_t k = 0; k < nf && !ev.empty(); ++k) {
    const auto& bands = frames[k].bands;
    ffr[k].assign(bands.size(), FaultFrame());
    size_t lo = std::lower_bound(ev.begin(), ev.end(), begin[k], by_step) - ev.begin();
    size_t hi = std::lower_bound(ev.begin(), ev.end(), fields[k].step, by_step) - ev.begin();
    std::vector<std::vector<double>> dist(bands.size());
    std::vector<const FractureEvent*> mine;
    for (size_t j = lo; j < hi; ++j) {
      const FractureEvent& e = ev[j];
      mine.push_back(&e);
      double d = 0;
      int b = nearest_band(bands, e.x, e.z, dmax, d);
      if (b < 0) continue;
      dist[b].push_back(std::abs(d));
      if (std::abs(d) <= hw && bands[b].along(e.x, e.z) >= 0 &&
          bands[b].along(e.x, e.z) <= bands[b].length) {
        ffr[k][b].near += 1;
        (e.mode == 2 ? ffr[k][b].near_shear : ffr[k][b].near_tensile) += 1;
      }
    }
    for (size_t b = 0; b < bands.size(); ++b) {
      ffr[k][b].assoc = static_cast<int64_t>(dist[b].size());
      if (!dist[b].empty()) ffr[k][b].median_distance = median(dist[b]);
    }
    if (!bands.empty()) {
      Material m = material_columns(fields[k], h, opt.max_cells);
      profile.accumulate(bands, m, mine);
    }
  }

  // ---- files
  {
    std::ofstream o = open_out(opt.out + "/frames.csv");
    o << "step,ref_step,shortening,ref_shortening,wall_x,faults,median,sigma,threshold,cell,"
         "selected,vtu\n";
    for (size_t k = 0; k < nf; ++k) {
      std::string vtu = sdir + "/strain." + std::to_string(fields[k].step) + ".vtu";
      std::ifstream probe(vtu);
      o << fields[k].step << ',' << begin[k] << ',' << csv_num(shortening(fields[k].step)) << ','
        << csv_num(shortening(begin[k])) << ',' << csv_num(wall_x[k]) << ','
        << frames[k].bands.size() << ',' << csv_num(frames[k].median) << ','
        << csv_num(frames[k].sigma) << ',' << csv_num(frames[k].threshold) << ','
        << csv_num(frames[k].cell) << ',' << int(selected[k]) << ',' << (probe ? vtu : "") << '\n';
    }
  }
  {
    std::ofstream o = open_out(opt.out + "/faults.csv");
    o << "step,shortening,fault,polarity,dip,x_floor,z_floor,dist_wall,x_tip,z_tip,length,throw,"
         "dip_slip,interfaces,activity,ridge_fraction,score";
    if (!ev.empty()) o << ",fractures_near,fractures_near_tensile,fractures_near_shear";
    o << '\n';
    for (size_t k = 0; k < nf; ++k)
      for (size_t i = 0; i < frames[k].bands.size(); ++i) {
        const Band& b = frames[k].bands[i];
        o << fields[k].step << ',' << csv_num(shortening(fields[k].step)) << ',' << name[b.track]
          << ',' << (b.polarity > 0 ? "forethrust" : "backthrust") << ',' << csv_num(b.dip) << ','
          << csv_num(b.x_floor) << ',' << csv_num(b.z_floor) << ',' << csv_num(b.dist_wall) << ','
          << csv_num(b.x_tip) << ',' << csv_num(b.z_tip) << ',' << csv_num(b.length) << ','
          << (b.interfaces ? csv_num(b.throw_v) : "nan") << ','
          << (b.interfaces ? csv_num(b.dip_slip) : "nan") << ',' << b.interfaces << ','
          << csv_num(b.activity) << ',' << csv_num(b.ridge_fraction) << ',' << csv_num(b.score);
        if (!ev.empty())
          o << ',' << ffr[k][i].near << ',' << ffr[k][i].near_tensile << ',' << ffr[k][i].near_shear;
        o << '\n';
      }
  }
  // per fault: the frame of most fractures on it (its fracture peak) against the
  // frame of its largest activity
  std::vector<int> frac_peak(tracks.size(), -1);
  std::vector<int64_t> frac_total(tracks.size(), 0);
  if (!ev.empty()) {
    std::vector<int64_t> best(tracks.size(), -1);
    for (size_t k = 0; k < nf; ++k)
      for (size_t i = 0; i < frames[k].bands.size(); ++i) {
        int t = frames[k].bands[i].track;
        frac_total[t] += ffr[k][i].near;
        if (ffr[k][i].near > best[t]) {
          best[t] = ffr[k][i].near;
          frac_peak[t] = static_cast<int>(k);
        }
      }
  }
  {
    std::ofstream o = open_out(opt.out + "/fault_tracks.csv");
    o << "fault,polarity,birth_step,birth_shortening,death_step,death_shortening,frames,dip,"
         "x_floor_birth,dist_wall_birth,max_throw,peak_activity,peak_step,peak_shortening,"
         "fractures_near,fracture_peak_step,fracture_peak_shortening,lag_shortening\n";
    for (size_t t = 0; t < tracks.size(); ++t) {
      const FaultTrack& tr = tracks[t];
      std::vector<double> dips;
      const Band* first = nullptr;
      for (size_t k = 0; k < nf; ++k)
        for (const Band& b : frames[k].bands)
          if (b.track == tr.id) {
            dips.push_back(b.dip);
            if (!first) first = &b;
          }
      int64_t pk = fields[tr.peak_frame].step;
      o << name[t] << ',' << (tr.polarity > 0 ? "forethrust" : "backthrust") << ',' << tr.birth_step
        << ',' << csv_num(shortening(tr.birth_step)) << ',' << tr.death_step << ','
        << csv_num(shortening(tr.death_step)) << ',' << tr.frames << ',' << csv_num(median(dips))
        << ',' << csv_num(first->x_floor) << ',' << csv_num(first->dist_wall) << ','
        << csv_num(tr.max_throw) << ',' << csv_num(tr.peak_activity) << ',' << pk << ','
        << csv_num(shortening(pk));
      if (!ev.empty() && frac_peak[t] >= 0) {
        int64_t fs = fields[frac_peak[t]].step;
        o << ',' << frac_total[t] << ',' << fs << ',' << csv_num(shortening(fs)) << ','
          << csv_num(shortening(pk) - shortening(fs));
      } else {
        o << ",0,,nan,nan";
      }
      o << '\n';
    }
  }
  if (!ev.empty()) {
    std::ofstream o = open_out(opt.out + "/fault_fractures.csv");
    o << "step,shortening,fault,since_birth,fractures,median_distance,fractures_near\n";
    for (size_t k = 0; k < nf; ++k)
      for (size_t i = 0; i < frames[k].bands.size(); ++i) {
        const Band& b = frames[k].bands[i];
        double sb = shortening(fields[k].step) - shortening(tracks[b.track].birth_step);
        o << fields[k].step << ',' << csv_num(shortening(fields[k].step)) << ',' << name[b.track]
          << ',' << csv_num(sb) << ',' << ffr[k][i].assoc << ','
          << csv_num(ffr[k][i].median_distance) << ',' << ffr[k][i].near << '\n';
      }
    std::ofstream d = open_out(opt.out + "/fault_fracture_density.csv");
    d << "side,d_lo,d_hi,count,area,density,ci_lo,ci_hi\n";
    for (int side : {0, +1, -1}) {
      const char* sname = side == 0 ? "both" : side > 0 ? "hanging" : "foot";
      for (const auto& b : profile.finish(side, side == 0 ? min_area : 0.5 * min_area)) {
        double lo = 0, hi = 0;
        poisson_interval(b.count, lo, hi);
        d << sname << ',' << csv_num(b.d_lo) << ',' << csv_num(b.d_hi) << ',' << csv_num(b.count)
          << ',' << csv_num(b.area) << ',' << csv_num(b.density()) << ',' << csv_num(lo / b.area)
          << ',' << csv_num(hi / b.area) << '\n';
      }
    }
    double r, rlo, rhi, nn, nfar;
    profile.ratio(hw, 0.4 * dmax, dmax, r, rlo, rhi, nn, nfar);
    std::ofstream q = open_out(opt.out + "/fault_fracture_ratio.csv");
    q << "near_max,far_min,far_max,fractures_near,fractures_far,ratio,ci_lo,ci_hi\n"
      << csv_num(hw) << ',' << csv_num(0.4 * dmax) << ',' << csv_num(dmax) << ',' << csv_num(nn)
      << ',' << csv_num(nfar) << ',' << csv_num(r) << ',' << csv_num(rlo) << ',' << csv_num(rhi)
      << '\n';
  }
  {
    std::ofstream o = open_out(opt.out + "/summary.txt");
    o << "strain: " << opt.strain << " (" << nf << " frames, column " << opt.column << ")\n"
      << "cell " << csv_num(h) << " m, k_sigma " << opt.band.k_sigma << ", contrast "
      << opt.band.contrast << ", min_fraction " << opt.band.min_fraction << ", min_height "
      << opt.band.min_height << ", dips " << opt.band.min_dip << "-" << opt.band.max_dip << "\n"
      << tracks.size() << " faults tracked\n";
    for (size_t k = 0; k < nf; ++k) {
      o << "step " << fields[k].step;
      if (!wall.empty()) o << " (" << csv_num(100.0 * shortening(fields[k].step)) << " %)";
      o << ": " << frames[k].bands.size() << " faults";
      for (const Band& b : frames[k].bands)
        o << " [" << name[b.track] << " dip " << csv_num(std::round(b.dip * 10) / 10) << ", "
          << csv_num(std::round(b.dist_wall)) << " m from the wall, activity "
          << csv_num(std::round(b.activity * 1000) / 1000) << "]";
      o << '\n';
    }
  }
  std::cout << "faults: " << nf << " frames, " << tracks.size() << " faults tracked -> " << opt.out
            << "\n";
  if (opt.plots) run_plot("faults.py", {opt.out});
  return 0;
}

}    // namespace bga
