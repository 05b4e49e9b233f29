// SPDX-License-Identifier: GPL-2.0-only
// The particle dump of the strain command and the writing of one pair's files. See
// strain_files.h.
#include "output/strain_files.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "core/clock.h"
#include "core/errors.h"
#include "io/dump_writer.h"

namespace bga {

const char *const kStrainDefinitions =
    "bondgran-analyze strain. Small strain eps = (H + H^T)/2 and Green-Lagrange strain\n"
    "E = (F^T F - I)/2 from the displacement gradient H = F - I of each Delaunay cell.\n"
    "evol = tr(eps) = exx+eyy+ezz (the study's volumetric strain; NOTE: OVITO reports tr(E)/3).\n"
    "j2 = dev:dev/2 with dev = eps - evol/3 I; shear = sqrt(j2). Tensor components, not\n"
    "engineering shear strains. Positive evol = dilation.";

namespace {

  // Names the first non-finite output value of particle i.
  [[noreturn]] void bad_output(const Frame &f, const Frame &ref, size_t i, const double *e,
                               const double *g, const double *d0, const double *d1)
  {
    const char *en[6] = {"exx", "eyy", "ezz", "exy", "exz", "eyz"};
    std::string what = "j2";
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(static_cast<float>(d1[k] - d0[k])))
        what = std::string("displacement ") + "xyz"[k];
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(static_cast<float>(g[k]))) what = std::string("gl") + (en[k] + 1);
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(static_cast<float>(e[k]))) what = en[k];
    throw InputError(f.row_where(i) + ": the strain output of atom " + std::to_string(f.id[i]) +
                     " (column " + what + ") is not finite (relative to " + ref.where() +
                     "; displacements or strains beyond the float range: coordinates too large?)");
  }

}    // namespace

void check_valid_cells(const DelaunayStrain &s, const Tessellation &tess, const StrainFrame &ref,
                       const StrainFrame &cur)
{
  const int nv = tess.dim + 1;
  const bool gl = !s.gl.empty();
  for (size_t c = 0; c < s.ncells(); ++c) {
    if (s.flag[c] != CELL_VALID) continue;
    double m = std::fabs(s.volume[c]);    // NaN-propagating maximum of |values|
    for (int k = 0; k < 6; ++k)
      m = std::fabs(s.eps[6 * c + k]) > m || std::isnan(s.eps[6 * c + k])
          ? std::fabs(s.eps[6 * c + k])
          : m;
    if (gl)
      for (int k = 0; k < 6; ++k)
        m = std::fabs(s.gl[6 * c + k]) > m || std::isnan(s.gl[6 * c + k])
            ? std::fabs(s.gl[6 * c + k])
            : m;
    if (std::isfinite(static_cast<float>(m))) continue;
    const int32_t *v = &tess.cells[c * nv];
    std::string atoms;
    for (int k = 0; k < nv; ++k) atoms += " " + std::to_string(cur.frame.id[v[k]]);
    throw InputError(cur.frame.row_where(v[0]) +
                     ": the volume or strain of the Delaunay cell of atoms" + atoms +
                     " (relative to " + ref.frame.where() +
                     ") is not finite (columns volume, strain of the .vtu; coordinates too large "
                     "or too small?)");
  }
}

void write_strain_files(const StrainFileOptions &opt, const StrainFrame &ref,
                        const StrainFrame &cur, const Tessellation &tess, const DelaunayStrain &s,
                        const std::string &tag)
{
  const Frame &f = cur.frame;
  const size_t n = f.natoms();
  const bool gl = opt.green_lagrange;
  PhaseClock tp;
  // ---- per-particle scalars (contiguous arrays: evol j2 shear valid glvol glj2 glshear)
  std::vector<double> scalars(7 * n);
  double *evol = &scalars[0], *j2 = &scalars[n], *shear = &scalars[2 * n], *valid = &scalars[3 * n];
  double *glvol = &scalars[4 * n], *glj2 = &scalars[5 * n], *glshear = &scalars[6 * n];
  // every written value must be finite, also as the Float32 of the .vtu
  auto finite_out = [](double v) {
    return std::isfinite(static_cast<float>(v));
  };
  for (size_t i = 0; i < n; ++i) {
    const double *e = &s.p_eps[6 * i];
    const double *g = &s.p_gl[6 * i];
    evol[i] = sym_trace(e);
    j2[i] = sym_j2(e);
    shear[i] = std::sqrt(j2[i]);
    valid[i] = s.p_valid[i];
    glvol[i] = sym_trace(g);
    glj2[i] = sym_j2(g);
    glshear[i] = std::sqrt(glj2[i]);
    const double *d0 = &ref.pos[3 * i];
    const double *d1 = &cur.pos[3 * i];
    // j2 (>= the squares of the deviator's components) and evol bound every component
    if (!finite_out(j2[i]) || !finite_out(evol[i]) || !finite_out(glj2[i]) ||
        !finite_out(glvol[i]) || !finite_out(d1[0] - d0[0]) || !finite_out(d1[1] - d0[1]) ||
        !finite_out(d1[2] - d0[2]))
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
  const int digits = 9;    // of strain values: relative 1e-9 is far below any physical signal
  const char *en[6] = {"exx", "eyy", "ezz", "exy", "exz", "eyz"};
  for (int k = 0; k < 6; ++k) cols.push_back({en[k], &s.p_eps[k], 6, false, digits});
  cols.push_back({"evol", evol, 1, false, digits});
  cols.push_back({"j2", j2, 1, false, digits});
  cols.push_back({"shear", shear, 1, false, digits});
  cols.push_back({"valid", valid, 1, true});
  if (gl) {
    const char *gn[6] = {"glxx", "glyy", "glzz", "glxy", "glxz", "glyz"};
    for (int k = 0; k < 6; ++k) cols.push_back({gn[k], &s.p_gl[k], 6, false, digits});
  }
  cols.push_back({"glvol", glvol, 1, false, digits});
  if (gl) cols.push_back({"glj2", glj2, 1, false, digits});
  cols.push_back({"glshear", glshear, 1, false, digits});
  // the text dump is written by a second thread while the .vtu is assembled
  std::string dump_path = opt.dir + "/particles." + tag + ".dump";
  std::exception_ptr dump_error;
  std::thread dump_thread([&] {
    try {
      PhaseClock td;
      write_text_dump(dump_path, f.step, f.box, f.id, cols, opt.threads);
      profile("output: text dump (thread)", td);
    } catch (...) {
      dump_error = std::current_exception();
    }
  });
  struct Joiner {
    std::thread &t;
    ~Joiner()
    {
      if (t.joinable()) t.join();
    }
  } joiner{dump_thread};

  profile("output: particle scalars", tp);
  if (opt.vtu)
    write_strain_vtu(opt, ref, cur, tess, s, evol, shear, opt.dir + "/strain." + tag + ".vtu", tp);
  dump_thread.join();
  profile("output: wait for text dump", tp);
  if (dump_error) std::rethrow_exception(dump_error);
}

}    // namespace bga
