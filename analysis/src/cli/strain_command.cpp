// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze strain: options, then the loop over the pairs of frames. Reading
// (io/), tessellation and strain (strain/) and the files (output/strain_files.h) are
// done by the areas below.
#include "cli/strain_command.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "cli/args.h"
#include "core/clock.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "io/dump_reader.h"
#include "io/prefetch.h"
#include "output/files.h"
#include "output/plot.h"
#include "output/strain_files.h"
#include "strain/strain.h"
#include "strain/strain_frame.h"
#include "strain/tessellation.h"

namespace bga {

const char *const kStrainUsage =
    "usage: bondgran-analyze strain [--increment | --cumulative] [--2d] [--exclude-types LIST]\n"
    "                               [options] --out DIR DUMP...\n"
    "\n"
    "  DUMP...            LAMMPS dumps: text, .gz or .bin; several files or a '*' series\n"
    "  --increment        strain between consecutive frames (default)\n"
    "  --cumulative       strain of every frame relative to the reference frame\n"
    "  --reference STEP   reference frame for --cumulative (default: the first frame)\n"
    "  --2d               project on the x-z plane, triangles, plane strain\n"
    "  --exclude-types L  exclude cells touching atoms of these types (comma list)\n"
    "  --alpha F          exclude cells whose circumradius > F * mean vertex radius (default 3;\n"
    "                     without a radius column the radius is half the mean nearest-neighbour\n"
    "                     distance; 0 disables)\n"
    "  --min-quality Q    cells with shape quality < Q are degenerate (default 1e-3; 1 = regular)\n"
    "  --all-cells        write flagged cells to the .vtu too (with a 'flag' array)\n"
    "  --no-vtu           do not write .vtu/.pvd files\n"
    "  --green-lagrange   also write the Green-Lagrange tensor (dump columns glxx..glyz glj2,\n"
    "                     .vtu arrays green_lagrange); glvol = tr(E) and glshear are always "
    "written\n"
    "  --bin-columns L    column names for old binary dumps without names (comma list)\n"
    "  --any-order        use the frames in the order given (default: files ordered by the\n"
    "                     TIMESTEP of their first frame, and a frame whose step is not above\n"
    "                     the previous one is an error)\n"
    "  --max-line-bytes N longest accepted text line (default 1048576)\n"
    "  --every N          use every N-th frame only (default 1)\n"
    "  --threads N        threads for parsing the first frame, the tessellation, the cell loop\n"
    "                     and the particle dump (default: all cores; the output does not\n"
    "                     depend on N)\n"
    "  --out DIR          output directory (created)\n"
    "  --quiet            no progress or per-frame report on stderr\n"
    "  --no-plots         do not make the PNG maps\n"
    "\n"
    "writes DIR/strain.pvd, DIR/strain.<step>.vtu, DIR/particles.<step>.dump,\n"
    "DIR/strain_summary.csv and DIR/strain_map.<step>.png (<step>: the later frame).\n";

StrainCommandOptions parse_strain_options(int argc, char **argv)
{
  StrainCommandOptions opt;
  bool inc = false;
  ArgReader args(argc, argv);
  while (args.next()) {
    const std::string &a = args.arg();
    if (a == "--help" || a == "-h") {
      opt.help = true;
      return opt;
    } else if (a == "--increment")
      inc = true;
    else if (a == "--cumulative")
      opt.cumulative = true;
    else if (a == "--2d")
      opt.two_d = true;
    else if (a == "--all-cells")
      opt.all_cells = true;
    else if (a == "--no-vtu")
      opt.vtu = false;
    else if (a == "--green-lagrange")
      opt.green_lagrange = true;
    else if (a == "--quiet" || a == "-q")
      opt.quiet = true;
    else if (a == "--any-order")
      opt.any_order = true;
    else if (a == "--max-line-bytes") {
      double v = args.number();
      if (v < 64 || v != std::floor(v) || v > 1e15)
        throw UsageError("--max-line-bytes needs an integer >= 64");
      opt.max_line = static_cast<size_t>(v);
    } else if (a == "--out")
      opt.out = args.value();
    else if (a == "--alpha") {
      opt.params.alpha = args.number();
      if (opt.params.alpha < 0) throw UsageError("--alpha must be >= 0");
    } else if (a == "--min-quality") {
      opt.params.min_quality = args.number();
      if (opt.params.min_quality < 0 || opt.params.min_quality >= 1)
        throw UsageError("--min-quality must be in [0,1)");
    } else if (a == "--reference") {
      // an int64 step, parsed exactly (a double loses steps above 2^53 and 1e300 does
      // not fit int64)
      std::string v = args.value();
      auto r = std::from_chars(v.data(), v.data() + v.size(), opt.reference);
      if (r.ec != std::errc() || r.ptr != v.data() + v.size())
        throw UsageError("--reference needs an integer step (int64), got '" + v + "'");
      opt.have_reference = true;
    } else if (a == "--every") {
      double v = args.number();
      if (v < 1 || v != std::floor(v) || v > 1e9)
        throw UsageError("--every needs a positive integer");
      opt.every = static_cast<int>(v);
    } else if (a == "--threads") {
      double v = args.number();
      if (v < 1 || v != std::floor(v) || v > 1024)
        throw UsageError("--threads needs a positive integer");
      opt.threads = static_cast<int>(v);
    } else if (a == "--exclude-types") {
      auto items = split_list(args.value());
      if (items.empty()) throw UsageError("--exclude-types needs a list such as 3,4");
      for (const auto &t : items) {
        int v = 0;
        auto r = std::from_chars(t.data(), t.data() + t.size(), v);
        if (r.ec != std::errc() || r.ptr != t.data() + t.size())
          throw UsageError("bad atom type '" + t + "' in --exclude-types");
        opt.params.exclude_types.push_back(v);
      }
    } else if (a == "--bin-columns") {
      opt.bin_columns = split_list(args.value());
    } else if (args.is_option()) {
      args.unknown_option();
    } else {
      opt.dumps.push_back(a);
    }
  }
  if (inc && opt.cumulative) throw UsageError("--increment and --cumulative are exclusive");
  if (opt.have_reference && !opt.cumulative) throw UsageError("--reference needs --cumulative");
  if (opt.out.empty()) throw UsageError("--out DIR is required");
  if (opt.dumps.empty()) throw UsageError("no dump file given");
  return opt;
}

int run_strain(const StrainCommandOptions &opt)
{
  make_output_dir(opt.out);
  DumpReader reader(opt.dumps, opt.quiet);
  if (!opt.bin_columns.empty()) reader.set_binary_columns(opt.bin_columns);
  reader.set_max_line_bytes(opt.max_line);
  if (!opt.any_order) {
    reader.sort_files_by_first_step();
    reader.set_require_increasing_steps(true);
  }
  const bool need_types = !opt.params.exclude_types.empty();
  const int threads = thread_count(opt.threads);
  // the first frame is on the critical path: parsed by all threads; the later ones are
  // read by one thread while the previous pair is computed
  reader.set_parse_threads(threads);

  // the first frame (or the requested reference)
  PhaseClock pc;
  auto ref = std::make_unique<StrainFrame>();
  auto cur = std::make_unique<StrainFrame>();
  bool got = false;
  while ((got = reader.next(ref->frame))) {
    if (!opt.have_reference || ref->frame.step == opt.reference) break;
  }
  if (!got) {
    if (opt.have_reference)
      throw InputError("reference step " + std::to_string(opt.reference) +
                       " not found in the dumps");
    throw InputError("no frame in the dumps");
  }
  load_strain_frame(*ref, need_types);
  reader.set_parse_threads(1);
  profile("read: first frame", pc);

  auto tessellate = [&](const StrainFrame &s) {
    return opt.two_d ? delaunay_2d_xz(s.pos.data(), s.frame.natoms())
                     : delaunay_3d(s.pos.data(), s.frame.natoms(), opt.threads);
  };
  auto check_tessellation = [&](const StrainFrame &s, const Tessellation &t) {
    if (t.ncells() == 0)
      throw InputError(s.frame.where() + ": no Delaunay cell (fewer than " +
                       std::to_string(opt.two_d ? 3 : 4) + " particles, or all " +
                       (opt.two_d ? "collinear in x-z" : "coplanar") + ")");
  };

  StrainFileOptions files;
  files.dir = opt.out;
  files.vtu = opt.vtu;
  files.all_cells = opt.all_cells;
  files.two_d = opt.two_d;
  files.green_lagrange = opt.green_lagrange;
  files.threads = threads;
  StrainCollection collection(opt.out);
  StrainSummaryCsv summary(opt.out);
  std::vector<std::string> dumps_out;
  StrainParams params = opt.params;
  params.keep_cell_green_lagrange = opt.green_lagrange;
  params.threads = opt.threads;

  // The next used frame (honouring --every) is read in a second thread: the first one
  // while the reference is tessellated, the later ones while the previous pair is
  // computed and written. A reference is tessellated only once a later frame is known
  // to exist (except the first: its tessellation overlaps the first read).
  Prefetch<StrainFrame> ahead([&](StrainFrame &s) {
    PhaseClock rc;
    for (int k = 0; k < opt.every; ++k)
      if (!reader.next(s.frame)) return false;
    load_strain_frame(s, need_types);
    profile("read: next frame (thread)", rc);
    return true;
  });
  Tessellation tess;
  bool have_tess = false;
  double t_tess = 0;
  size_t pairs = 0;
  ahead.start();
  for (bool first = true;; first = false) {
    if (!have_tess) {
      if (!first && !ahead.take(cur)) break;
      double t0 = now_s();
      try {
        tess = tessellate(*ref);
      } catch (...) {
        if (first) ahead.wait();
        throw;
      }
      t_tess = now_s() - t0;
      profile("tessellation (all)", pc);
      have_tess = true;
      if (first && !ahead.take(cur)) break;
    } else if (!ahead.take(cur)) {
      break;
    }
    profile("wait for the next frame", pc);
    ahead.start();    // the frame after cur, read while this pair is computed and written
    check_tessellation(*ref, tess);
    check_same_ids(ref->frame, cur->frame);
    double t1 = now_s();
    DelaunayStrain strain =
        compute_strain(tess, ref->pos.data(), cur->pos.data(), ref->frame.natoms(),
                       ref->radius.empty() ? nullptr : ref->radius.data(),
                       ref->type.empty() ? nullptr : ref->type.data(), params);
    profile("strain", pc);
    check_valid_cells(strain, tess, *ref, *cur);
    profile("check cells", pc);
    double t2 = now_s();
    const std::string tag = std::to_string(cur->frame.step);
    write_strain_files(files, *ref, *cur, tess, strain, tag);
    double t3 = now_s();
    ++pairs;
    summary.add(cur->frame, ref->frame, strain);
    profile("output (all) + summary", pc);
    if (!opt.quiet)
      std::fprintf(stderr,
                   "strain: step %lld vs %lld: %zu cells, %zu valid; excluded %zu open (alpha), "
                   "%zu degenerate, "
                   "%zu by type; %zu/%zu particles valid [tessellation %.2f s, strain %.2f s, "
                   "output %.2f s]\n",
                   static_cast<long long>(cur->frame.step), static_cast<long long>(ref->frame.step),
                   strain.ncells(), strain.count[CELL_VALID], strain.count[CELL_OPEN],
                   strain.count[CELL_DEGENERATE], strain.count[CELL_TYPE], strain.particles_valid,
                   cur->frame.natoms(), t_tess, t2 - t1, t3 - t2);
    if (opt.vtu) collection.add(cur->frame.step, tag);
    dumps_out.push_back(opt.out + "/particles." + tag + ".dump");
    if (!opt.cumulative) {
      std::swap(ref, cur);    // the later frame is the next reference; cur is recycled
      have_tess = false;
    }
  }
  if (pairs == 0)
    throw InputError("need at least two frames (got one: " + ref->frame.where() + ")");
  if (opt.vtu) collection.finish();
  std::vector<std::string> plot_args{"--out", opt.out};
  if (opt.two_d) plot_args.push_back("--2d");
  plot_args.insert(plot_args.end(), dumps_out.begin(), dumps_out.end());
  run_plot("strain_map.py", plot_args);
  return 0;
}

}    // namespace bga
