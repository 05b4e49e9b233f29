// SPDX-License-Identifier: GPL-2.0-only
// CGAL Delaunay triangulations with vertex info = particle row index.
#include "strain/tessellation.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#ifdef BGA_HAVE_TBB
#include <CGAL/Spatial_lock_grid_3.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/scalable_allocator.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <utility>

#include "core/big_buffer.h"

namespace bga {

namespace {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<int32_t, K>;
  using Cb3 = CGAL::Delaunay_triangulation_cell_base_3<K>;
  using Tds3 = CGAL::Triangulation_data_structure_3<Vb3, Cb3>;
  using DT3 = CGAL::Delaunay_triangulation_3<K, Tds3>;
#ifdef BGA_HAVE_TBB
  using Tds3p = CGAL::Triangulation_data_structure_3<Vb3, Cb3, CGAL::Parallel_tag>;
  using Lock3 = CGAL::Spatial_lock_grid_3<CGAL::Tag_non_blocking>;
  using DT3p = CGAL::Delaunay_triangulation_3<K, Tds3p, CGAL::Default, Lock3>;
#endif

  using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<int32_t, K>;
  using Fb2 = CGAL::Triangulation_face_base_2<K>;
  using Tds2 = CGAL::Triangulation_data_structure_2<Vb2, Fb2>;
  using DT2 = CGAL::Delaunay_triangulation_2<K, Tds2>;

  using Pt3 = std::pair<K::Point_3, int32_t>;

  // BGA_PROFILE=1: wall time of the phases on stderr (benchmarking aid)
  void profile(const char *what, std::chrono::steady_clock::time_point &t)
  {
    static const bool on = std::getenv("BGA_PROFILE") != nullptr;
    auto t1 = std::chrono::steady_clock::now();
    if (on)
      std::fprintf(stderr, "[profile] %-28s %7.3f s\n", what,
                   std::chrono::duration<double>(t1 - t).count());
    t = t1;
  }

  struct Tet {
    int32_t v[4];
  };

  // Even permutation of (a,b,c,d) with the smallest index first, then the other three
  // rotated cyclically so that the smallest of them comes second: a canonical form of
  // the oriented tetrahedron.
  inline Tet canonical_tet(int32_t a, int32_t b, int32_t c, int32_t d)
  {
    int32_t m = std::min(std::min(a, b), std::min(c, d));
    int32_t x, y, z;
    if (m == a) {
      x = b;
      y = c;
      z = d;
    } else if (m == b) {
      x = a;
      y = d;
      z = c;
    }    // (a b)(c d)
    else if (m == c) {
      x = d;
      y = a;
      z = b;
    }    // (a c)(b d)
    else {
      x = c;
      y = b;
      z = a;
    }    // (a d)(b c)
    if (y < x && y < z) return Tet{{m, y, z, x}};
    if (z < x && z < y) return Tet{{m, z, x, y}};
    return Tet{{m, x, y, z}};
  }

  inline bool tet_less(const Tet &p, const Tet &q)
  {
    if (p.v[1] != q.v[1]) return p.v[1] < q.v[1];
    if (p.v[2] != q.v[2]) return p.v[2] < q.v[2];
    return p.v[3] < q.v[3];
  }

  // Finite cells of dt, canonicalised and sorted (counting sort by the first index,
  // then lexicographic within a bucket).
  template <class DT> void extract_cells(const DT &dt, size_t n, Tessellation &t)
  {
    auto t0 = std::chrono::steady_clock::now();
    const size_t nc = dt.number_of_finite_cells();
    std::vector<Tet> tmp;
    reserve_big(tmp, nc);
    std::vector<size_t> start(n + 1, 0);
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
      Tet q = canonical_tet(c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
                            c->vertex(3)->info());
      ++start[static_cast<size_t>(q.v[0]) + 1];
      tmp.push_back(q);
    }
    for (size_t i = 0; i < n; ++i) start[i + 1] += start[i];
    t.cells.clear();
    reserve_big(t.cells, 4 * tmp.size());
    t.cells.resize(4 * tmp.size());
    Tet *out = reinterpret_cast<Tet *>(t.cells.data());
    {
      std::vector<size_t> pos(start.begin(), start.end() - 1);
      for (const Tet &q : tmp) out[pos[q.v[0]]++] = q;
    }
    std::vector<Tet>().swap(tmp);
    for (size_t i = 0; i < n; ++i)
      if (start[i + 1] - start[i] > 1) std::sort(out + start[i], out + start[i + 1], tet_less);
    profile("tessellation: extract, sort", t0);
  }

  std::vector<Pt3> make_points(const double *xyz, size_t n)
  {
    std::vector<Pt3> pts;
    reserve_big(pts, n);
    for (size_t i = 0; i < n; ++i)
      pts.emplace_back(K::Point_3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]),
                       static_cast<int32_t>(i));
    return pts;
  }

  Tessellation delaunay_3d_serial(const double *xyz, size_t n)
  {
    Tessellation t;
    t.dim = 3;
    DT3 dt;
    {
      std::vector<Pt3> pts = make_points(xyz, n);
      auto t0 = std::chrono::steady_clock::now();
      dt.insert(pts.begin(), pts.end());
      profile("tessellation: CGAL insert", t0);    // spatially sorted insertion
    }
    t.duplicates = n - dt.number_of_vertices();
    if (dt.dimension() < 3) return t;
    extract_cells(dt, n, t);
    return t;
  }

#ifdef BGA_HAVE_TBB
  // Parallel construction; false (t untouched) if the input has coincident points.
  bool delaunay_3d_parallel(const double *xyz, size_t n, int threads, Tessellation &t)
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism,
                           static_cast<size_t>(threads));
    // CGAL's concurrent containers allocate through tbbmalloc: huge pages (when the
    // system offers them) save most of the page faults of the ~0.6 GB of cells
    scalable_allocation_mode(TBBMALLOC_USE_HUGE_PAGES, 1);
    CGAL::Bbox_3 bb;
    for (size_t i = 0; i < n; ++i)
      bb += CGAL::Bbox_3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], xyz[3 * i], xyz[3 * i + 1],
                         xyz[3 * i + 2]);
    Lock3 lock(bb, 50);
    DT3p dt(&lock);
    {
      std::vector<Pt3> pts = make_points(xyz, n);
      auto t0 = std::chrono::steady_clock::now();
      dt.insert(pts.begin(), pts.end());
      profile("tessellation: CGAL insert", t0);
    }
    if (dt.number_of_vertices() != n) return false;
    t.dim = 3;
    t.duplicates = 0;
    if (dt.dimension() < 3) return true;
    extract_cells(dt, n, t);
    return true;
  }
#endif

}    // namespace

bool parallel_tessellation_available()
{
#ifdef BGA_HAVE_TBB
  return true;
#else
  return false;
#endif
}

Tessellation delaunay_3d(const double *xyz, size_t n, int threads)
{
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#ifdef BGA_HAVE_TBB
  if (threads > 1 && n >= 1000) {
    Tessellation t;
    if (delaunay_3d_parallel(xyz, n, threads, t)) return t;
  }
#endif
  return delaunay_3d_serial(xyz, n);
}

Tessellation delaunay_2d_xz(const double *xyz, size_t n)
{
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

}    // namespace bga
