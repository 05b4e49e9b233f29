// SPDX-License-Identifier: GPL-2.0-only
// The .vtu of the strain command: which cells, which point and cell arrays. See
// strain_files.h (and analysis/README.md, section Output).
#include <cmath>
#include <string>
#include <vector>

#include "core/clock.h"
#include "output/strain_files.h"
#include "output/vtk_writer.h"

namespace bga {

namespace {

  // VTK symmetric tensor order XX YY ZZ XY YZ XZ from ours xx yy zz xy xz yz
  template <class T> inline void to_vtk_order(const double *t, T *o)
  {
    o[0] = static_cast<T>(t[0]);
    o[1] = static_cast<T>(t[1]);
    o[2] = static_cast<T>(t[2]);
    o[3] = static_cast<T>(t[3]);
    o[4] = static_cast<T>(t[5]);
    o[5] = static_cast<T>(t[4]);
  }

}    // namespace

void write_strain_vtu(const StrainFileOptions &opt, const StrainFrame &ref, const StrainFrame &cur,
                      const Tessellation &tess, const DelaunayStrain &s, const double *evol,
                      const double *shear, const std::string &path, PhaseClock &tp)
{
  const Frame &f = cur.frame;
  const size_t n = f.natoms();
  const bool gl = opt.green_lagrange;
  // ---- VTU: selected cells (valid only unless --all-cells), Float32 data. The cell
  // arrays are generated chunk by chunk while writing (no full-size copies).
  const int nv = tess.dim + 1;
  const size_t nc = s.ncells();
  const size_t m = opt.all_cells ? nc : s.count[CELL_VALID];
  std::vector<uint32_t> sel;    // written cell -> cell (valid cells only)
  if (!opt.all_cells) {
    sel.resize(m);
    size_t i = 0;
    for (size_t c = 0; c < nc; ++c)
      if (s.flag[c] == CELL_VALID) sel[i++] = static_cast<uint32_t>(c);
  }
  auto cell_of = [&](size_t i) -> size_t {
    return opt.all_cells ? i : sel[i];
  };
  std::vector<double> pts2d;
  const double *pts = cur.pos.data();
  if (opt.two_d) {
    pts2d = cur.pos;
    for (size_t k = 0; k < n; ++k) pts2d[3 * k + 1] = 0.0;
    pts = pts2d.data();
  }
  const std::vector<std::string> tn = {"XX", "YY", "ZZ", "XY", "YZ", "XZ"};
  VtuWriter w;
  w.set_comment(
      std::string(kStrainDefinitions) + "\nstep " + std::to_string(f.step) + " relative to step " +
      std::to_string(ref.frame.step) + "; points are the positions at step " +
      std::to_string(f.step) + (opt.two_d ? " projected on the x-z plane (y = 0)" : "") +
      ".\ncells: " + std::to_string(nc) + ", valid " + std::to_string(s.count[CELL_VALID]) +
      ", open (alpha) " + std::to_string(s.count[CELL_OPEN]) + ", degenerate " +
      std::to_string(s.count[CELL_DEGENERATE]) + ", excluded type " +
      std::to_string(s.count[CELL_TYPE]) +
      (opt.all_cells ? "; all cells written (flag 0 valid, 1 open, 2 degenerate, 3 type)"
                     : "; only valid cells written"));
  w.set_points(pts, n);
  w.set_cells_generated(m, nv, tess.dim == 3 ? VTK_TETRA : VTK_TRIANGLE,
                        [&](size_t i0, size_t k, void *out) {
                          int32_t *q = static_cast<int32_t *>(out);
                          for (size_t i = 0; i < k; ++i) {
                            const int32_t *v = &tess.cells[cell_of(i0 + i) * nv];
                            for (int j = 0; j < nv; ++j) *q++ = v[j];
                          }
                        });
  w.add_point_data("id", f.id.data(), 1);
  if (!cur.type.empty()) w.add_point_data("type", cur.type.data(), 1);
  if (!cur.radius.empty()) w.add_point_data_f32("radius", cur.radius.data(), 1);
  w.add_point_data_generated("displacement", "Float32", 3, [&](size_t i0, size_t k, void *out) {
    float *q = static_cast<float *>(out);
    for (size_t j = 3 * i0; j < 3 * (i0 + k); ++j)
      *q++ = static_cast<float>(cur.pos[j] - ref.pos[j]);
  });
  w.add_point_data_generated(
      "strain", "Float32", 6,
      [&](size_t i0, size_t k, void *out) {
        float *q = static_cast<float *>(out);
        for (size_t i = i0; i < i0 + k; ++i, q += 6) to_vtk_order(&s.p_eps[6 * i], q);
      },
      tn);
  if (gl)
    w.add_point_data_generated(
        "green_lagrange", "Float32", 6,
        [&](size_t i0, size_t k, void *out) {
          float *q = static_cast<float *>(out);
          for (size_t i = i0; i < i0 + k; ++i, q += 6) to_vtk_order(&s.p_gl[6 * i], q);
        },
        tn);
  w.add_point_data_f32("evol", evol, 1);
  w.add_point_data_f32("shear", shear, 1);
  w.add_point_data(std::string("valid"), s.p_valid.data(), 1);
  w.add_cell_data_generated(
      "strain", "Float32", 6,
      [&](size_t i0, size_t k, void *out) {
        float *q = static_cast<float *>(out);
        for (size_t i = i0; i < i0 + k; ++i, q += 6) to_vtk_order(&s.eps[6 * cell_of(i)], q);
      },
      tn);
  if (gl)
    w.add_cell_data_generated(
        "green_lagrange", "Float32", 6,
        [&](size_t i0, size_t k, void *out) {
          float *q = static_cast<float *>(out);
          for (size_t i = i0; i < i0 + k; ++i, q += 6) to_vtk_order(&s.gl[6 * cell_of(i)], q);
        },
        tn);
  w.add_cell_data_generated("evol", "Float32", 1, [&](size_t i0, size_t k, void *out) {
    float *q = static_cast<float *>(out);
    for (size_t i = i0; i < i0 + k; ++i)
      *q++ = static_cast<float>(sym_trace(&s.eps[6 * cell_of(i)]));
  });
  w.add_cell_data_generated("shear", "Float32", 1, [&](size_t i0, size_t k, void *out) {
    float *q = static_cast<float *>(out);
    for (size_t i = i0; i < i0 + k; ++i)
      *q++ = static_cast<float>(std::sqrt(sym_j2(&s.eps[6 * cell_of(i)])));
  });
  w.add_cell_data_generated("volume", "Float32", 1, [&](size_t i0, size_t k, void *out) {
    float *q = static_cast<float *>(out);
    for (size_t i = i0; i < i0 + k; ++i) *q++ = static_cast<float>(s.volume[cell_of(i)]);
  });
  if (opt.all_cells) w.add_cell_data("flag", s.flag.data(), 1);
  profile("output: vtu arrays", tp);
  w.write(path);
  profile("output: vtu write", tp);
}

}    // namespace bga
