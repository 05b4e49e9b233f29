// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze strain: Delaunay strain (increments or cumulative) between dump frames.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "commands.h"
#include "dump_reader.h"
#include "dump_writer.h"
#include "errors.h"
#include "plot.h"
#include "strain.h"
#include "tessellation.h"
#include "vtk_writer.h"

namespace bga {

namespace {

const char* kStrainUsage =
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
    "                     .vtu arrays green_lagrange); glvol = tr(E) and glshear are always written\n"
    "  --bin-columns L    column names for old binary dumps without names (comma list)\n"
    "  --any-order        use the frames in the order given (default: files ordered by the\n"
    "                     TIMESTEP of their first frame, and a frame whose step is not above\n"
    "                     the previous one is an error)\n"
    "  --max-line-bytes N longest accepted text line (default 1048576)\n"
    "  --every N          use every N-th frame only (default 1)\n"
    "  --threads N        threads for the tessellation and the cell loop (default: all cores;\n"
    "                     the output does not depend on N)\n"
    "  --out DIR          output directory (created)\n"
    "  --quiet            no progress or per-frame report on stderr\n"
    "  --no-plots         do not make the PNG maps\n"
    "\n"
    "writes DIR/strain.pvd, DIR/strain.<step>.vtu, DIR/particles.<step>.dump,\n"
    "DIR/strain_summary.csv and DIR/strain_map.<step>.png (<step>: the later frame).\n";

const char* kDefinitions =
    "bondgran-analyze strain. Small strain eps = (H + H^T)/2 and Green-Lagrange strain\n"
    "E = (F^T F - I)/2 from the displacement gradient H = F - I of each Delaunay cell.\n"
    "evol = tr(eps) = exx+eyy+ezz (the study's volumetric strain; NOTE: OVITO reports tr(E)/3).\n"
    "j2 = dev:dev/2 with dev = eps - evol/3 I; shear = sqrt(j2). Tensor components, not\n"
    "engineering shear strains. Positive evol = dilation.";

double parse_num(const std::string& opt, const char* s) {
  char* end = nullptr;
  double v = std::strtod(s, &end);
  if (!s[0] || *end || !std::isfinite(v)) throw UsageError("bad number '" + std::string(s) + "' for " + opt);
  return v;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  size_t i = 0;
  while (i <= s.size()) {
    size_t j = s.find(',', i);
    if (j == std::string::npos) j = s.size();
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j + 1;
  }
  return out;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// BGA_PROFILE=1: wall time of the phases on stderr (benchmarking aid)
void profile(const char* what, double& t) {
  static const bool on = std::getenv("BGA_PROFILE") != nullptr;
  double t1 = now_s();
  if (on) std::fprintf(stderr, "[profile] %-28s %7.3f s\n", what, t1 - t);
  t = t1;
}

struct Options {
  bool cumulative = false, two_d = false, all_cells = false, vtu = true, quiet = false;
  bool green_lagrange = false;
  bool have_reference = false;
  bool any_order = false;
  size_t max_line = kDefaultMaxLineBytes;
  int64_t reference = 0;
  int every = 1;
  int threads = 0;  // 0: hardware concurrency
  StrainOptions so;
  std::string out;
  std::vector<std::string> dumps;
  std::vector<std::string> bin_columns;
};

int nthreads(const Options& o) {
  return o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

Options parse_args(int argc, char** argv, bool& help) {
  Options o;
  bool inc = false;
  help = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto val = [&]() -> const char* {
      if (i + 1 >= argc) throw UsageError("option " + a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      help = true;
      return o;
    } else if (a == "--increment") inc = true;
    else if (a == "--cumulative") o.cumulative = true;
    else if (a == "--2d") o.two_d = true;
    else if (a == "--all-cells") o.all_cells = true;
    else if (a == "--no-vtu") o.vtu = false;
    else if (a == "--green-lagrange") o.green_lagrange = true;
    else if (a == "--quiet" || a == "-q") o.quiet = true;
    else if (a == "--any-order") o.any_order = true;
    else if (a == "--max-line-bytes") {
      double v = parse_num(a, val());
      if (v < 64 || v != std::floor(v) || v > 1e15) throw UsageError("--max-line-bytes needs an integer >= 64");
      o.max_line = static_cast<size_t>(v);
    }
    else if (a == "--out") o.out = val();
    else if (a == "--alpha") {
      o.so.alpha = parse_num(a, val());
      if (o.so.alpha < 0) throw UsageError("--alpha must be >= 0");
    } else if (a == "--min-quality") {
      o.so.min_quality = parse_num(a, val());
      if (o.so.min_quality < 0 || o.so.min_quality >= 1) throw UsageError("--min-quality must be in [0,1)");
    } else if (a == "--reference") {
      // an int64 step, parsed exactly (a double loses steps above 2^53 and 1e300 does
      // not fit int64)
      std::string v = val();
      auto r = std::from_chars(v.data(), v.data() + v.size(), o.reference);
      if (r.ec != std::errc() || r.ptr != v.data() + v.size())
        throw UsageError("--reference needs an integer step (int64), got '" + v + "'");
      o.have_reference = true;
    } else if (a == "--every") {
      double v = parse_num(a, val());
      if (v < 1 || v != std::floor(v) || v > 1e9) throw UsageError("--every needs a positive integer");
      o.every = static_cast<int>(v);
    } else if (a == "--threads") {
      double v = parse_num(a, val());
      if (v < 1 || v != std::floor(v) || v > 1024) throw UsageError("--threads needs a positive integer");
      o.threads = static_cast<int>(v);
    } else if (a == "--exclude-types") {
      std::string s = val();
      auto items = split_list(s);
      if (items.empty()) throw UsageError("--exclude-types needs a list such as 3,4");
      for (const auto& t : items) {
        int v = 0;
        auto r = std::from_chars(t.data(), t.data() + t.size(), v);
        if (r.ec != std::errc() || r.ptr != t.data() + t.size())
          throw UsageError("bad atom type '" + t + "' in --exclude-types");
        o.so.exclude_types.push_back(v);
      }
    } else if (a == "--bin-columns") {
      o.bin_columns = split_list(val());
    } else if (a.size() > 1 && a[0] == '-') {
      throw UsageError("unknown option " + a);
    } else {
      o.dumps.push_back(a);
    }
  }
  if (inc && o.cumulative) throw UsageError("--increment and --cumulative are exclusive");
  if (o.have_reference && !o.cumulative) throw UsageError("--reference needs --cumulative");
  if (o.out.empty()) throw UsageError("--out DIR is required");
  if (o.dumps.empty()) throw UsageError("no dump file given");
  return o;
}

// Data of one frame used by the strain computation
struct State {
  Frame frame;
  std::vector<double> pos;
  std::vector<double> radius;  // empty if no radius column
  std::vector<int32_t> type;   // empty if no type column
};

// Largest accepted |coordinate|: cell volumes (~ length^3, up to (2e100)^3 = 8e300) and
// every product of the strain computation stay finite doubles.
constexpr double kMaxCoordinate = 1e100;

void load_state(State& s, bool need_types) {
  const Frame& f = s.frame;
  s.pos = f.positions();
  double m = 0;
  for (double v : s.pos) m = std::max(m, std::fabs(v));
  if (m > kMaxCoordinate) {
    size_t k = 0;
    while (std::fabs(s.pos[k]) <= kMaxCoordinate) ++k;
    char v[40];
    std::snprintf(v, sizeof v, "%g", s.pos[k]);
    throw InputError(f.row_where(k / 3) + ": coordinate " + "xyz"[k % 3] + " = " + v + " of atom " +
                     std::to_string(f.id[k / 3]) + " (column " + "xyz"[k % 3] +
                     " or the columns it is computed from) is too large: |coordinates| above 1e100 would make "
                     "the cell volumes (~ length^3) non-finite");
  }
  s.radius.clear();
  s.type.clear();
  int cr = f.col("radius"), cd = f.col("diameter"), ct = f.col("type");
  if (cr >= 0 || cd >= 0) {
    s.radius.resize(f.natoms());
    for (size_t i = 0; i < f.natoms(); ++i) {
      double r = cr >= 0 ? f.get(i, cr) : 0.5 * f.get(i, cd);
      if (!std::isfinite(r) || r < 0 || r > kMaxCoordinate)
        throw InputError(f.row_where(i) + ": bad radius of atom " + std::to_string(f.id[i]) + " in column " +
                         (cr >= 0 ? "radius" : "diameter"));
      s.radius[i] = r;
    }
  }
  if (ct >= 0) {
    s.type.resize(f.natoms());
    // (the reader checked that the type column holds int32 integers)
    for (size_t i = 0; i < f.natoms(); ++i) s.type[i] = static_cast<int32_t>(f.get(i, ct));
  } else if (need_types) {
    throw InputError(f.where() + ": --exclude-types given but the dump has no 'type' column");
  }
  if (f.natoms() > static_cast<size_t>(INT32_MAX)) throw InputError(f.where() + ": too many atoms");
}

// VTK symmetric tensor order XX YY ZZ XY YZ XZ from ours xx yy zz xy xz yz
template <class T>
inline void to_vtk_order(const double* t, T* o) {
  o[0] = static_cast<T>(t[0]); o[1] = static_cast<T>(t[1]); o[2] = static_cast<T>(t[2]);
  o[3] = static_cast<T>(t[3]); o[4] = static_cast<T>(t[5]); o[5] = static_cast<T>(t[4]);
}

// Names the first non-finite output value of particle i.
[[noreturn]] void bad_output(const Frame& f, const Frame& ref, size_t i, const double* e, const double* g,
                             const double* d0, const double* d1) {
  const char* en[6] = {"exx", "eyy", "ezz", "exy", "exz", "eyz"};
  std::string what = "j2";
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(static_cast<float>(d1[k] - d0[k]))) what = std::string("displacement ") + "xyz"[k];
  for (int k = 0; k < 6; ++k)
    if (!std::isfinite(static_cast<float>(g[k]))) what = std::string("gl") + (en[k] + 1);
  for (int k = 0; k < 6; ++k)
    if (!std::isfinite(static_cast<float>(e[k]))) what = en[k];
  throw InputError(f.row_where(i) + ": the strain output of atom " + std::to_string(f.id[i]) + " (column " + what +
                   ") is not finite (relative to " + ref.where() +
                   "; displacements or strains beyond the float range: coordinates too large?)");
}

void write_outputs(const Options& o, const State& ref, const State& cur, const Tessellation& tess,
                   const StrainField& sf, const std::string& tag) {
  const Frame& f = cur.frame;
  const size_t n = f.natoms();
  const bool gl = o.green_lagrange;
  double tp = now_s();
  // ---- per-particle scalars (contiguous arrays: evol j2 shear valid glvol glj2 glshear)
  std::vector<double> ps(7 * n);
  double *evol = &ps[0], *j2 = &ps[n], *shear = &ps[2 * n], *valid = &ps[3 * n];
  double *glvol = &ps[4 * n], *glj2 = &ps[5 * n], *glshear = &ps[6 * n];
  // every written value must be finite, also as the Float32 of the .vtu
  auto finite_out = [](double v) { return std::isfinite(static_cast<float>(v)); };
  for (size_t i = 0; i < n; ++i) {
    const double* e = &sf.p_eps[6 * i];
    const double* g = &sf.p_gl[6 * i];
    evol[i] = sym_trace(e);
    j2[i] = sym_j2(e);
    shear[i] = std::sqrt(j2[i]);
    valid[i] = sf.p_valid[i];
    glvol[i] = sym_trace(g);
    glj2[i] = sym_j2(g);
    glshear[i] = std::sqrt(glj2[i]);
    const double* d0 = &ref.pos[3 * i];
    const double* d1 = &cur.pos[3 * i];
    // j2 (>= the squares of the deviator's components) and evol bound every component
    if (!finite_out(j2[i]) || !finite_out(evol[i]) || !finite_out(glj2[i]) || !finite_out(glvol[i]) ||
        !finite_out(d1[0] - d0[0]) || !finite_out(d1[1] - d0[1]) || !finite_out(d1[2] - d0[2]))
      bad_output(f, ref.frame, i, e, g, d0, d1);
  }
  std::vector<DumpColumn> cols;
  std::vector<double> typed;
  if (!cur.type.empty()) {
    typed.assign(cur.type.begin(), cur.type.end());
    cols.push_back({"type", typed.data(), 1, true});
  }
  cols.push_back({"x", &cur.pos[0], 3, false});
  cols.push_back({"y", &cur.pos[1], 3, false});
  cols.push_back({"z", &cur.pos[2], 3, false});
  if (!cur.radius.empty()) cols.push_back({"radius", cur.radius.data(), 1, false});
  const int D = 9;  // digits of strain values: relative 1e-9 is far below any physical signal
  const char* en[6] = {"exx", "eyy", "ezz", "exy", "exz", "eyz"};
  for (int k = 0; k < 6; ++k) cols.push_back({en[k], &sf.p_eps[k], 6, false, D});
  cols.push_back({"evol", evol, 1, false, D});
  cols.push_back({"j2", j2, 1, false, D});
  cols.push_back({"shear", shear, 1, false, D});
  cols.push_back({"valid", valid, 1, true});
  if (gl) {
    const char* gn[6] = {"glxx", "glyy", "glzz", "glxy", "glxz", "glyz"};
    for (int k = 0; k < 6; ++k) cols.push_back({gn[k], &sf.p_gl[k], 6, false, D});
  }
  cols.push_back({"glvol", glvol, 1, false, D});
  if (gl) cols.push_back({"glj2", glj2, 1, false, D});
  cols.push_back({"glshear", glshear, 1, false, D});
  // the text dump is written by a second thread while the .vtu is assembled
  std::string dump_path = o.out + "/particles." + tag + ".dump";
  std::exception_ptr dump_error;
  std::thread dump_thread([&] {
    try {
      double td = now_s();
      write_text_dump(dump_path, f.step, f.box, f.id, cols, nthreads(o));
      profile("output: text dump (thread)", td);
    } catch (...) {
      dump_error = std::current_exception();
    }
  });
  struct Joiner {
    std::thread& t;
    ~Joiner() {
      if (t.joinable()) t.join();
    }
  } joiner{dump_thread};

  profile("output: particle scalars", tp);
  if (o.vtu) {
    // ---- VTU: selected cells (valid only unless --all-cells), Float32 data. The cell
    // arrays are generated chunk by chunk while writing (no full-size copies).
    const int nv = tess.dim + 1;
    const size_t nc = sf.ncells();
    const size_t m = o.all_cells ? nc : sf.count[CELL_VALID];
    std::vector<uint32_t> sel;  // written cell -> cell (valid cells only)
    if (!o.all_cells) {
      sel.resize(m);
      size_t i = 0;
      for (size_t c = 0; c < nc; ++c)
        if (sf.flag[c] == CELL_VALID) sel[i++] = static_cast<uint32_t>(c);
    }
    auto cell_of = [&](size_t i) -> size_t { return o.all_cells ? i : sel[i]; };
    std::vector<double> pts2d;
    const double* pts = cur.pos.data();
    if (o.two_d) {
      pts2d = cur.pos;
      for (size_t k = 0; k < n; ++k) pts2d[3 * k + 1] = 0.0;
      pts = pts2d.data();
    }
    const std::vector<std::string> tn = {"XX", "YY", "ZZ", "XY", "YZ", "XZ"};
    VtuWriter w;
    w.set_comment(std::string(kDefinitions) + "\nstep " + std::to_string(f.step) + " relative to step " +
                  std::to_string(ref.frame.step) + "; points are the positions at step " + std::to_string(f.step) +
                  (o.two_d ? " projected on the x-z plane (y = 0)" : "") + ".\ncells: " + std::to_string(nc) +
                  ", valid " + std::to_string(sf.count[CELL_VALID]) + ", open (alpha) " +
                  std::to_string(sf.count[CELL_OPEN]) + ", degenerate " +
                  std::to_string(sf.count[CELL_DEGENERATE]) + ", excluded type " +
                  std::to_string(sf.count[CELL_TYPE]) +
                  (o.all_cells ? "; all cells written (flag 0 valid, 1 open, 2 degenerate, 3 type)"
                               : "; only valid cells written"));
    w.set_points(pts, n);
    w.set_cells_generated(m, nv, tess.dim == 3 ? VTK_TETRA : VTK_TRIANGLE, [&](size_t i0, size_t k, void* out) {
      int32_t* q = static_cast<int32_t*>(out);
      for (size_t i = 0; i < k; ++i) {
        const int32_t* v = &tess.cells[cell_of(i0 + i) * nv];
        for (int j = 0; j < nv; ++j) *q++ = v[j];
      }
    });
    w.add_point_data("id", f.id.data(), 1);
    if (!cur.type.empty()) w.add_point_data("type", cur.type.data(), 1);
    if (!cur.radius.empty()) w.add_point_data_f32("radius", cur.radius.data(), 1);
    w.add_point_data_generated("displacement", "Float32", 3, [&](size_t i0, size_t k, void* out) {
      float* q = static_cast<float*>(out);
      for (size_t j = 3 * i0; j < 3 * (i0 + k); ++j) *q++ = static_cast<float>(cur.pos[j] - ref.pos[j]);
    });
    w.add_point_data_generated("strain", "Float32", 6, [&](size_t i0, size_t k, void* out) {
      float* q = static_cast<float*>(out);
      for (size_t i = i0; i < i0 + k; ++i, q += 6) to_vtk_order(&sf.p_eps[6 * i], q);
    }, tn);
    if (gl)
      w.add_point_data_generated("green_lagrange", "Float32", 6, [&](size_t i0, size_t k, void* out) {
        float* q = static_cast<float*>(out);
        for (size_t i = i0; i < i0 + k; ++i, q += 6) to_vtk_order(&sf.p_gl[6 * i], q);
      }, tn);
    w.add_point_data_f32("evol", evol, 1);
    w.add_point_data_f32("shear", shear, 1);
    w.add_point_data(std::string("valid"), sf.p_valid.data(), 1);
    w.add_cell_data_generated("strain", "Float32", 6, [&](size_t i0, size_t k, void* out) {
      float* q = static_cast<float*>(out);
      for (size_t i = i0; i < i0 + k; ++i, q += 6) to_vtk_order(&sf.eps[6 * cell_of(i)], q);
    }, tn);
    if (gl)
      w.add_cell_data_generated("green_lagrange", "Float32", 6, [&](size_t i0, size_t k, void* out) {
        float* q = static_cast<float*>(out);
        for (size_t i = i0; i < i0 + k; ++i, q += 6) to_vtk_order(&sf.gl[6 * cell_of(i)], q);
      }, tn);
    w.add_cell_data_generated("evol", "Float32", 1, [&](size_t i0, size_t k, void* out) {
      float* q = static_cast<float*>(out);
      for (size_t i = i0; i < i0 + k; ++i) *q++ = static_cast<float>(sym_trace(&sf.eps[6 * cell_of(i)]));
    });
    w.add_cell_data_generated("shear", "Float32", 1, [&](size_t i0, size_t k, void* out) {
      float* q = static_cast<float*>(out);
      for (size_t i = i0; i < i0 + k; ++i) *q++ = static_cast<float>(std::sqrt(sym_j2(&sf.eps[6 * cell_of(i)])));
    });
    w.add_cell_data_generated("volume", "Float32", 1, [&](size_t i0, size_t k, void* out) {
      float* q = static_cast<float*>(out);
      for (size_t i = i0; i < i0 + k; ++i) *q++ = static_cast<float>(sf.volume[cell_of(i)]);
    });
    if (o.all_cells) w.add_cell_data("flag", sf.flag.data(), 1);
    profile("output: vtu arrays", tp);
    w.write(o.out + "/strain." + tag + ".vtu");
    profile("output: vtu write", tp);
  }
  dump_thread.join();
  profile("output: wait for text dump", tp);
  if (dump_error) std::rethrow_exception(dump_error);
}

// Valid cells must have a finite volume and strain (they are written and averaged).
void check_cells(const StrainField& sf, const Tessellation& tess, const State& ref, const State& cur) {
  const int nv = tess.dim + 1;
  const bool gl = !sf.gl.empty();
  for (size_t c = 0; c < sf.ncells(); ++c) {
    if (sf.flag[c] != CELL_VALID) continue;
    double m = std::fabs(sf.volume[c]);  // NaN-propagating maximum of |values|
    for (int k = 0; k < 6; ++k) m = std::fabs(sf.eps[6 * c + k]) > m || std::isnan(sf.eps[6 * c + k]) ? std::fabs(sf.eps[6 * c + k]) : m;
    if (gl)
      for (int k = 0; k < 6; ++k) m = std::fabs(sf.gl[6 * c + k]) > m || std::isnan(sf.gl[6 * c + k]) ? std::fabs(sf.gl[6 * c + k]) : m;
    if (std::isfinite(static_cast<float>(m))) continue;
    const int32_t* v = &tess.cells[c * nv];
    std::string atoms;
    for (int k = 0; k < nv; ++k) atoms += " " + std::to_string(cur.frame.id[v[k]]);
    throw InputError(cur.frame.row_where(v[0]) + ": the volume or strain of the Delaunay cell of atoms" + atoms +
                     " (relative to " + ref.frame.where() +
                     ") is not finite (columns volume, strain of the .vtu; coordinates too large or too small?)");
  }
}

}  // namespace

int cmd_strain(int argc, char** argv) {
  bool help = false;
  Options o = parse_args(argc, argv, help);
  if (help) {
    std::fputs(kStrainUsage, stdout);
    return 0;
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec || !std::filesystem::is_directory(o.out))
    throw InputError("cannot create output directory " + o.out + (ec ? ": " + ec.message() : ""));

  DumpReader reader(o.dumps, o.quiet);
  if (!o.bin_columns.empty()) reader.set_binary_columns(o.bin_columns);
  reader.set_max_line_bytes(o.max_line);
  if (!o.any_order) {
    reader.sort_files_by_first_step();
    reader.set_require_increasing_steps(true);
  }
  const bool need_types = !o.so.exclude_types.empty();

  auto ref = std::make_unique<State>();
  auto cur = std::make_unique<State>();
  // first frame (or the requested reference)
  bool got = false;
  while ((got = reader.next(ref->frame))) {
    if (!o.have_reference || ref->frame.step == o.reference) break;
  }
  if (!got) {
    if (o.have_reference) throw InputError("reference step " + std::to_string(o.reference) + " not found in the dumps");
    throw InputError("no frame in the dumps");
  }
  load_state(*ref, need_types);

  auto build = [&](const State& s) {
    return o.two_d ? delaunay_2d_xz(s.pos.data(), s.frame.natoms())
                   : delaunay_3d(s.pos.data(), s.frame.natoms(), o.threads);
  };
  Tessellation tess;
  bool have_tess = false;
  double t_tess = 0;
  auto check_tess = [&](const State& s, const Tessellation& t) {
    if (t.ncells() == 0)
      throw InputError(s.frame.where() + ": no Delaunay cell (fewer than " + std::to_string(o.two_d ? 3 : 4) +
                       " particles, or all " + (o.two_d ? "collinear in x-z" : "coplanar") + ")");
  };

  std::vector<std::pair<double, std::string>> pvd;
  std::vector<std::string> dumps_out;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> csv(std::fopen((o.out + "/strain_summary.csv").c_str(), "w"),
                                                      &std::fclose);
  if (!csv) throw InputError("cannot write " + o.out + "/strain_summary.csv");
  std::fprintf(csv.get(),
               "step,ref_step,cells,valid,open,degenerate,excluded_type,particles,particles_valid,mean_evol,"
               "mean_shear\n");
  StrainOptions so = o.so;
  so.keep_cell_green_lagrange = o.green_lagrange;
  so.threads = o.threads;
  size_t pairs = 0;
  // reads the next used frame (honouring --every) into s; runs in a second thread
  // while the reference frame is tessellated
  auto read_next = [&](State* s) -> bool {
    for (int k = 0; k < o.every; ++k)
      if (!reader.next(s->frame)) return false;
    load_state(*s, need_types);
    return true;
  };
  // The next frame is read in a second thread: the first one while the reference is
  // tessellated, the later ones while the previous pair is computed and written (into
  // `spare`). A reference is tessellated only once a later frame is known to exist.
  auto spare = std::make_unique<State>();
  std::future<bool> next = std::async(std::launch::async, read_next, cur.get());
  for (bool first = true;; first = false) {
    if (!have_tess) {
      if (!first && !next.get()) break;
      double t0 = now_s();
      try {
        tess = build(*ref);
      } catch (...) {
        if (first) next.wait();
        throw;
      }
      t_tess = now_s() - t0;
      have_tess = true;
      if (first && !next.get()) break;
    } else if (!next.get()) {
      break;
    }
    // cur is loaded: read the frame after it while this pair is computed and written
    next = std::async(std::launch::async, read_next, spare.get());
    check_tess(*ref, tess);
    check_same_ids(ref->frame, cur->frame);
    double t1 = now_s();
    StrainField sf = compute_strain(tess, ref->pos.data(), cur->pos.data(), ref->frame.natoms(),
                                    ref->radius.empty() ? nullptr : ref->radius.data(),
                                    ref->type.empty() ? nullptr : ref->type.data(), so);
    check_cells(sf, tess, *ref, *cur);
    double t2 = now_s();
    std::string tag = std::to_string(cur->frame.step);
    write_outputs(o, *ref, *cur, tess, sf, tag);
    double t3 = now_s();
    ++pairs;
    // summary
    double se = 0, ss = 0, sw = 0;
    for (size_t c = 0; c < sf.ncells(); ++c) {
      if (sf.flag[c] != CELL_VALID) continue;
      se += sf.volume[c] * sym_trace(&sf.eps[6 * c]);
      ss += sf.volume[c] * std::sqrt(sym_j2(&sf.eps[6 * c]));
      sw += sf.volume[c];
    }
    if (sw > 0 && !(std::isfinite(se / sw) && std::isfinite(ss / sw) && std::isfinite(sw)))
      throw InputError(cur->frame.where() + ": the mean strain of the frame (strain_summary.csv, columns "
                       "mean_evol, mean_shear) is not finite (cell volumes or strains too large)");
    std::fprintf(csv.get(), "%lld,%lld,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%.10g,%.10g\n",
                 static_cast<long long>(cur->frame.step), static_cast<long long>(ref->frame.step), sf.ncells(),
                 sf.count[CELL_VALID], sf.count[CELL_OPEN], sf.count[CELL_DEGENERATE], sf.count[CELL_TYPE],
                 cur->frame.natoms(), sf.particles_valid, sw > 0 ? se / sw : 0.0, sw > 0 ? ss / sw : 0.0);
    std::fflush(csv.get());
    if (!o.quiet)
      std::fprintf(stderr,
                   "strain: step %lld vs %lld: %zu cells, %zu valid; excluded %zu open (alpha), %zu degenerate, "
                   "%zu by type; %zu/%zu particles valid [tessellation %.2f s, strain %.2f s, output %.2f s]\n",
                   static_cast<long long>(cur->frame.step), static_cast<long long>(ref->frame.step), sf.ncells(),
                   sf.count[CELL_VALID], sf.count[CELL_OPEN], sf.count[CELL_DEGENERATE], sf.count[CELL_TYPE],
                   sf.particles_valid, cur->frame.natoms(), t_tess, t2 - t1, t3 - t2);
    if (o.vtu) {
      pvd.emplace_back(static_cast<double>(cur->frame.step), "strain." + tag + ".vtu");
      write_pvd(o.out + "/strain.pvd", pvd, kDefinitions);
    }
    dumps_out.push_back(o.out + "/particles." + tag + ".dump");
    if (!o.cumulative) {
      std::swap(ref, cur);  // cur now holds the old reference, no longer needed
      have_tess = false;
    }
    std::swap(cur, spare);  // the frame being read becomes the current one
  }
  if (pairs == 0) throw InputError("need at least two frames (got one: " + ref->frame.where() + ")");
  if (o.vtu && pvd.empty()) write_pvd(o.out + "/strain.pvd", pvd, kDefinitions);
  std::vector<std::string> pargs{"--out", o.out};
  if (o.two_d) pargs.push_back("--2d");
  pargs.insert(pargs.end(), dumps_out.begin(), dumps_out.end());
  run_plot("strain_map.py", pargs);
  return 0;
}

}  // namespace bga
