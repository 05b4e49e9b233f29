// SPDX-License-Identifier: GPL-2.0-only
// Delaunay tessellation of particle centres (CGAL, the only translation unit using it).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bga {

struct Tessellation {
  int dim = 3;                  // 3: tetrahedra, 2: triangles
  std::vector<int32_t> cells;   // (dim+1) point indices per finite cell
  size_t ncells() const { return cells.size() / static_cast<size_t>(dim + 1); }
  size_t duplicates = 0;        // points dropped because they coincide with another one
};

// 3D Delaunay of n points (3 doubles each). Cells are positively oriented.
// Fewer than 4 affinely independent points give an empty tessellation.
Tessellation delaunay_3d(const double* xyz, size_t n);

// 2D Delaunay of n points given as 3D positions projected on the x-z plane
// (components 0 and 2 of each triplet). Triangles are counter-clockwise in (x,z).
Tessellation delaunay_2d_xz(const double* xyz, size_t n);

}  // namespace bga
