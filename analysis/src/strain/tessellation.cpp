// SPDX-License-Identifier: GPL-2.0-only
// CGAL Delaunay triangulations with vertex info = particle row index.
#include "strain/tessellation.h"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <vector>
#ifdef __linux__
#include <sys/mman.h>
#endif

// ---- Memory of the triangulations. The page faults of ~0.6 GB of fresh memory are a
// large part of a 1M-point construction on VMs (bench/analysis/README.md): the cell and
// vertex blocks of
// the triangulation containers come from an arena of 64 MB chunks with transparent huge
// pages, released as a whole when the tessellation is done. The serial containers get
// it through CGAL_ALLOCATOR (this is the only translation unit that includes CGAL); the
// concurrent ones name tbb::scalable_allocator, specialised below for our vertex and
// cell types.
namespace bga::tess_memory {

class Arena {
 public:
  Arena() = default;
  Arena(const Arena &) = delete;
  Arena &operator=(const Arena &) = delete;
  ~Arena()
  {
    for (const Chunk &c : chunks_) release(c);
  }
  void *allocate(size_t bytes)
  {
    bytes = (bytes + 63) & ~size_t(63);
    std::lock_guard<std::mutex> lock(mutex_);
    if (chunks_.empty() || chunks_.back().used + bytes > chunks_.back().size) add_chunk(bytes);
    Chunk &c = chunks_.back();
    void *p = c.base + c.used;
    c.used += bytes;
    return p;
  }
  bool owns(const void *p)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const char *q = static_cast<const char *>(p);
    for (const Chunk &c : chunks_)
      if (q >= c.base && q < c.base + c.size) return true;
    return false;
  }

 private:
  struct Chunk {
    char *base = nullptr;
    size_t size = 0, used = 0;
    char *map = nullptr;    // the allocation (base: its first 2 MB boundary)
  };
  static constexpr size_t kHuge = size_t(2) << 20, kChunk = size_t(64) << 20;
  void add_chunk(size_t bytes)
  {
    Chunk c;
    c.size = (std::max(bytes, kChunk) + kHuge - 1) & ~(kHuge - 1);
    c.map = static_cast<char *>(std::malloc(c.size + kHuge));
    if (!c.map) throw std::bad_alloc();
    // 2 MB aligned (a huge page can only back an aligned 2 MB range)
    c.base =
        reinterpret_cast<char *>((reinterpret_cast<uintptr_t>(c.map) + kHuge - 1) & ~(kHuge - 1));
#ifdef __linux__
    madvise(c.base, c.size, MADV_HUGEPAGE);
#endif
    try {
      chunks_.push_back(c);
    } catch (...) {
      release(c);
      throw;
    }
  }
  static void release(const Chunk &c)
  {
    std::free(c.map);
  }
  std::mutex mutex_;
  std::vector<Chunk> chunks_;
};

// The arena of the 3D tessellation being built (null: plain operator new); delaunay_3d
// builds one at a time.
inline std::atomic<Arena *> current_arena{nullptr};

// Stateless allocator: from the current arena if there is one.
template <class T> struct Allocator {
  using value_type = T;
  Allocator() noexcept = default;
  template <class U> Allocator(const Allocator<U> &) noexcept {}
  T *allocate(size_t n)
  {
    if (Arena *a = current_arena.load(std::memory_order_acquire))
      return static_cast<T *>(a->allocate(n * sizeof(T)));
    return static_cast<T *>(::operator new(n * sizeof(T)));
  }
  void deallocate(T *p, size_t) noexcept
  {
    Arena *a = current_arena.load(std::memory_order_acquire);
    if (a && a->owns(p)) return;    // freed with the arena
    ::operator delete(p);
  }
  template <class U> bool operator==(const Allocator<U> &) const noexcept { return true; }
  template <class U> bool operator!=(const Allocator<U> &) const noexcept { return false; }
};

// Installs an arena for the lifetime of one construction (the triangulation must be
// destroyed before it).
class ArenaScope {
 public:
  ArenaScope() { current_arena.store(&arena_, std::memory_order_release); }
  ~ArenaScope() { current_arena.store(nullptr, std::memory_order_release); }
  ArenaScope(const ArenaScope &) = delete;
  ArenaScope &operator=(const ArenaScope &) = delete;

 private:
  Arena arena_;
};

}    // namespace bga::tess_memory

#define CGAL_ALLOCATOR(T) bga::tess_memory::Allocator<T>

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
#include <tbb/version.h>
#endif

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <utility>

#include "core/big_buffer.h"
#include "core/clock.h"
#include "core/parallel.h"

namespace bga::tess_memory {

// Vertex and cell bases of the 3D triangulations: CGAL's, under our own names so that
// tbb::scalable_allocator can be specialised for them (below).
template <class GT, class Vb = CGAL::Triangulation_vertex_base_with_info_3<int32_t, GT>>
class Vertex : public Vb {
 public:
  using Vb::Vb;
  template <class TDS2> struct Rebind_TDS {
    using Vb2 = typename Vb::template Rebind_TDS<TDS2>::Other;
    using Other = Vertex<GT, Vb2>;
  };
};
template <class GT, class Cb = CGAL::Delaunay_triangulation_cell_base_3<GT>>
class Cell : public Cb {
 public:
  using Cb::Cb;
  template <class TDS2> struct Rebind_TDS {
    using Cb2 = typename Cb::template Rebind_TDS<TDS2>::Other;
    using Other = Cell<GT, Cb2>;
  };
};

}    // namespace bga::tess_memory

// (oneTBB 2021+: scalable_allocator is tbb::detail::d1::scalable_allocator; with an older
// TBB the concurrent containers keep tbbmalloc, same result)
#if defined(BGA_HAVE_TBB) && TBB_INTERFACE_VERSION >= 12000
// CGAL's concurrent triangulation containers allocate through tbb::scalable_allocator;
// for our vertex and cell types it is the arena allocator.
namespace tbb::detail::d1 {
template <class GT, class B>
class scalable_allocator<bga::tess_memory::Vertex<GT, B>> :
    public bga::tess_memory::Allocator<bga::tess_memory::Vertex<GT, B>> {
 public:
  scalable_allocator() noexcept = default;
  template <class U> scalable_allocator(const scalable_allocator<U> &) noexcept {}
  template <class U> struct rebind {
    using other = scalable_allocator<U>;
  };
};
template <class GT, class B>
class scalable_allocator<bga::tess_memory::Cell<GT, B>> :
    public bga::tess_memory::Allocator<bga::tess_memory::Cell<GT, B>> {
 public:
  scalable_allocator() noexcept = default;
  template <class U> scalable_allocator(const scalable_allocator<U> &) noexcept {}
  template <class U> struct rebind {
    using other = scalable_allocator<U>;
  };
};
}    // namespace tbb::detail::d1
#endif

namespace bga {

namespace {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb3 = tess_memory::Vertex<K>;
  using Cb3 = tess_memory::Cell<K>;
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

  // Finite cells of dt, canonicalised and sorted: one walk through CGAL's cell container
  // collects the row indices, then `threads` threads canonicalise their slices, count
  // the first indices, place their cells (counting sort by the first index; slot ranges
  // per thread from the counts) and sort buckets (lexicographic). Output independent of
  // the thread count.
  template <class DT> void extract_cells(const DT &dt, size_t n, int threads, Tessellation &t)
  {
    PhaseClock t0;
    const size_t nc = dt.number_of_finite_cells();
    std::vector<Tet> raw;
    reserve_big(raw, nc);
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
      raw.push_back(Tet{{c->vertex(0)->info(), c->vertex(1)->info(), c->vertex(2)->info(),
                         c->vertex(3)->info()}});
    profile("tessellation: extract (walk)", t0);
    const int nt = std::max(1, std::min(threads, 8));
    std::vector<std::vector<size_t>> count(static_cast<size_t>(nt));
    const int used = parallel_slices(nt, nc, 100000, [&](int k, size_t c0, size_t c1) {
      std::vector<size_t> &cnt = count[static_cast<size_t>(k)];
      cnt.assign(n, 0);
      for (size_t c = c0; c < c1; ++c) {
        const Tet &q = raw[c];
        raw[c] = canonical_tet(q.v[0], q.v[1], q.v[2], q.v[3]);
        ++cnt[static_cast<size_t>(raw[c].v[0])];
      }
    });
    // start[i]: first slot of bucket i; slot ranges of the slices within a bucket follow
    // the slice order (count[k][i] becomes slice k's next slot in bucket i)
    std::vector<size_t> start(n + 1, 0);
    for (size_t i = 0; i < n; ++i) {
      size_t s = start[i];
      for (int k = 0; k < used; ++k) {
        size_t m = count[static_cast<size_t>(k)][i];
        count[static_cast<size_t>(k)][i] = s;
        s += m;
      }
      start[i + 1] = s;
    }
    t.cells.clear();
    reserve_big(t.cells, 4 * nc);
    t.cells.resize(4 * nc);
    Tet *out = reinterpret_cast<Tet *>(t.cells.data());
    parallel_slices(used, nc, 100000, [&](int k, size_t c0, size_t c1) {
      std::vector<size_t> &slot = count[static_cast<size_t>(k)];
      for (size_t c = c0; c < c1; ++c) out[slot[static_cast<size_t>(raw[c].v[0])]++] = raw[c];
    });
    std::vector<Tet>().swap(raw);
    parallel_slices(used, n, 10000, [&](int, size_t i0, size_t i1) {
      for (size_t i = i0; i < i1; ++i)
        if (start[i + 1] - start[i] > 1) std::sort(out + start[i], out + start[i + 1], tet_less);
    });
    profile("tessellation: canonical sort", t0);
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

  Tessellation delaunay_3d_serial(const double *xyz, size_t n, int threads)
  {
    Tessellation t;
    t.dim = 3;
    tess_memory::ArenaScope arena;    // (declared before dt: outlives it)
    DT3 dt;
    {
      PhaseClock t0;
      std::vector<Pt3> pts = make_points(xyz, n);
      dt.insert(pts.begin(), pts.end());
      profile("tessellation: CGAL insert", t0);    // spatially sorted insertion
    }
    t.duplicates = n - dt.number_of_vertices();
    if (dt.dimension() < 3) return t;
    extract_cells(dt, n, threads, t);
    return t;
  }

#ifdef BGA_HAVE_TBB
  // Parallel construction; false (t untouched) if the input has coincident points.
  bool delaunay_3d_parallel(const double *xyz, size_t n, int threads, Tessellation &t)
  {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism,
                           static_cast<size_t>(threads));
    CGAL::Bbox_3 bb;
    for (size_t i = 0; i < n; ++i)
      bb += CGAL::Bbox_3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], xyz[3 * i], xyz[3 * i + 1],
                         xyz[3 * i + 2]);
    Lock3 lock(bb, 50);
    tess_memory::ArenaScope arena;    // (declared before dt: outlives it)
    DT3p dt(&lock);
    {
      PhaseClock t0;
      std::vector<Pt3> pts = make_points(xyz, n);
      dt.insert(pts.begin(), pts.end());
      profile("tessellation: CGAL insert", t0);
    }
    if (dt.number_of_vertices() != n) return false;
    t.dim = 3;
    t.duplicates = 0;
    if (dt.dimension() < 3) return true;
    extract_cells(dt, n, threads, t);
    return true;
  }
#endif

}    // namespace

namespace {
  // One construction at a time: the containers' allocator finds the arena of a 3D
  // construction in a process-wide pointer (the TBB workers allocate too), which a
  // concurrent construction would otherwise use.
  std::mutex &construction_mutex()
  {
    static std::mutex m;
    return m;
  }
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
  std::lock_guard<std::mutex> lock(construction_mutex());
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
#ifdef BGA_HAVE_TBB
  if (threads > 1 && n >= 1000) {
    Tessellation t;
    if (delaunay_3d_parallel(xyz, n, threads, t)) return t;
  }
#endif
  return delaunay_3d_serial(xyz, n, threads);
}

Tessellation delaunay_2d_xz(const double *xyz, size_t n)
{
  std::lock_guard<std::mutex> lock(construction_mutex());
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
