// SPDX-License-Identifier: GPL-2.0-only
// Delaunay tessellation of particle centres (CGAL, the only translation unit using it).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bga {

struct Tessellation {
  int dim = 3;                   // 3: tetrahedra, 2: triangles
  std::vector<int32_t> cells;    // (dim+1) point indices per finite cell
  size_t ncells() const { return cells.size() / static_cast<size_t>(dim + 1); }
  size_t duplicates = 0;    // points dropped because they coincide with another one
};

// 3D Delaunay of n points (3 doubles each). Cells are positively oriented and in a
// canonical order that depends on the input only (not on the thread count): each cell
// starts with its smallest index, followed by the other three in cyclic order from
// their smallest (an even permutation, so orientation is kept); cells are sorted
// lexicographically. With TBB (BGA_HAVE_TBB) the construction runs on `threads`
// threads (0: all hardware threads; 1: serial). The Delaunay tessellation with CGAL's
// symbolic perturbation is unique, so the result is the same for any thread count;
// inputs with coincident points are tessellated serially (which duplicate keeps its
// row would otherwise depend on the thread schedule).
// Fewer than 4 affinely independent points give an empty tessellation. Constructions
// (3D and 2D) from several threads run one after the other.
Tessellation delaunay_3d(const double *xyz, size_t n, int threads = 0);

// 2D Delaunay of n points given as 3D positions projected on the x-z plane
// (components 0 and 2 of each triplet). Triangles are counter-clockwise in (x,z).
Tessellation delaunay_2d_xz(const double *xyz, size_t n);

// true if delaunay_3d can use several threads (built with TBB)
bool parallel_tessellation_available();

}    // namespace bga
