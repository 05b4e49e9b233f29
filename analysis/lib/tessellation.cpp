// SPDX-License-Identifier: GPL-2.0-only
// CGAL Delaunay triangulations with vertex info = particle row index.
#include "tessellation.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <utility>

namespace bga {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<int32_t, K>;
using Cb3 = CGAL::Delaunay_triangulation_cell_base_3<K>;
using Tds3 = CGAL::Triangulation_data_structure_3<Vb3, Cb3>;
using DT3 = CGAL::Delaunay_triangulation_3<K, Tds3>;

using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<int32_t, K>;
using Fb2 = CGAL::Triangulation_face_base_2<K>;
using Tds2 = CGAL::Triangulation_data_structure_2<Vb2, Fb2>;
using DT2 = CGAL::Delaunay_triangulation_2<K, Tds2>;
}  // namespace

Tessellation delaunay_3d(const double* xyz, size_t n) {
  Tessellation t;
  t.dim = 3;
  std::vector<std::pair<K::Point_3, int32_t>> pts;
  pts.reserve(n);
  for (size_t i = 0; i < n; ++i)
    pts.emplace_back(K::Point_3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]), static_cast<int32_t>(i));
  DT3 dt(pts.begin(), pts.end());  // spatially sorted insertion
  t.duplicates = n - dt.number_of_vertices();
  if (dt.dimension() < 3) return t;
  t.cells.reserve(4 * dt.number_of_finite_cells());
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
    for (int k = 0; k < 4; ++k) t.cells.push_back(c->vertex(k)->info());
  return t;
}

Tessellation delaunay_2d_xz(const double* xyz, size_t n) {
  Tessellation t;
  t.dim = 2;
  std::vector<std::pair<K::Point_2, int32_t>> pts;
  pts.reserve(n);
  for (size_t i = 0; i < n; ++i)
    pts.emplace_back(K::Point_2(xyz[3 * i], xyz[3 * i + 2]), static_cast<int32_t>(i));
  DT2 dt(pts.begin(), pts.end());
  t.duplicates = n - dt.number_of_vertices();
  if (dt.dimension() < 2) return t;
  t.cells.reserve(3 * dt.number_of_faces());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    for (int k = 0; k < 3; ++k) t.cells.push_back(f->vertex(k)->info());
  return t;
}

}  // namespace bga
