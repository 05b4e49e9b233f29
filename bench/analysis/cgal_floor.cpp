// SPDX-License-Identifier: GPL-2.0-only
// Benchmark helper of bench/analysis/run.sh (not a test): the physical floor of
// `bondgran-analyze strain` on this machine.
//   bga_cgal_floor DUMP [REPS]
// reads the first frame of DUMP (the reference frame of the strain benchmark) and times
//   - memory bandwidth: read (sum), copy (memcpy) and triad (a = b + s c) over 3 x 256 MB
//     arrays, best of REPS, and the first-touch rate of fresh anonymous memory;
//   - CGAL's own Delaunay_triangulation_3 of the frame's positions, built the way the
//     tool builds it (Epick kernel, vertex info = row index, range insertion of
//     (point, info) pairs, which CGAL spatially sorts): serial with CGAL's default
//     allocator, and (with TBB) Parallel_tag on 2 threads with the tool's
//     Spatial_lock_grid_3<Tag_non_blocking>(bbox, 50); median of REPS, wall and CPU.
// Prints CSV rows `metric,value,unit` on stdout.
//   bga_cgal_floor --reuse DUMP
// for each pair of consecutive frames of DUMP: builds the Delaunay triangulation of the
// earlier frame, moves its vertices to the later positions and counts the cells that
// are no longer positively oriented and the interior facets that are no longer locally
// Delaunay (the opposite vertex strictly inside the circumsphere, exact predicates):
// the reference tessellation can be reused for the next increment only if both are 0.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#ifdef BGA_HAVE_TBB
#include <CGAL/Spatial_lock_grid_3.h>
#include <tbb/global_control.h>
#endif
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "io/dump_reader.h"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int32_t, K>;
using Cb = CGAL::Delaunay_triangulation_cell_base_3<K>;
using DT = CGAL::Delaunay_triangulation_3<K, CGAL::Triangulation_data_structure_3<Vb, Cb>>;
#ifdef BGA_HAVE_TBB
using Lock = CGAL::Spatial_lock_grid_3<CGAL::Tag_non_blocking>;
using DTp = CGAL::Delaunay_triangulation_3<
    K, CGAL::Triangulation_data_structure_3<Vb, Cb, CGAL::Parallel_tag>, CGAL::Default, Lock>;
#endif

double now_s()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpu_s()
{
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}    // namespace

namespace {

int reuse_counts(const std::string &dump)
{
  bga::DumpReader rd({dump});
  bga::Frame f;
  std::vector<std::vector<double>> frames;
  std::vector<int64_t> steps;
  while (rd.next(f)) {
    frames.push_back(f.positions());
    steps.push_back(f.step);
  }
  std::printf("metric,value,unit\n");
  for (size_t k = 0; k + 1 < frames.size(); ++k) {
    const std::vector<double> &p0 = frames[k], &p1 = frames[k + 1];
    const size_t n = p0.size() / 3;
    std::vector<std::pair<K::Point_3, int32_t>> pts;
    pts.reserve(n);
    for (size_t i = 0; i < n; ++i)
      pts.emplace_back(K::Point_3(p0[3 * i], p0[3 * i + 1], p0[3 * i + 2]),
                       static_cast<int32_t>(i));
    DT dt(pts.begin(), pts.end());
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
      size_t i = static_cast<size_t>(v->info());
      v->set_point(K::Point_3(p1[3 * i], p1[3 * i + 1], p1[3 * i + 2]));
    }
    size_t inverted = 0, non_delaunay = 0, cells = 0, on_sphere = 0;
    auto orient = K().orientation_3_object();
    auto side = K().side_of_oriented_sphere_3_object();
    for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c) {
      ++cells;
      if (orient(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                 c->vertex(3)->point()) != CGAL::POSITIVE)
        ++inverted;
      for (int j = 0; j < 4; ++j) {
        auto nb = c->neighbor(j);
        if (dt.is_infinite(nb) || nb < c) continue;    // each interior facet once
        auto q = nb->vertex(nb->index(c))->point();
        auto s = side(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                      c->vertex(3)->point(), q);
        if (s == CGAL::ON_POSITIVE_SIDE) ++non_delaunay;
        if (s == CGAL::ON_ORIENTED_BOUNDARY) ++on_sphere;
      }
    }
    std::string tag = "step" + std::to_string(steps[k]) + "_to_" + std::to_string(steps[k + 1]);
    std::printf("reuse_%s_cells,%zu,\n", tag.c_str(), cells);
    std::printf("reuse_%s_inverted_cells,%zu,\n", tag.c_str(), inverted);
    std::printf("reuse_%s_non_delaunay_facets,%zu,\n", tag.c_str(), non_delaunay);
    std::printf("reuse_%s_cospherical_facets,%zu,\n", tag.c_str(), on_sphere);
    std::fflush(stdout);
  }
  return 0;
}

}    // namespace

int main(int argc, char **argv)
{
  if (argc == 3 && std::string(argv[1]) == "--reuse") {
    try {
      return reuse_counts(argv[2]);
    } catch (const std::exception &e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 1;
    }
  }
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: bga_cgal_floor DUMP [REPS] | --reuse DUMP\n");
    return 2;
  }
  const std::string dump = argv[1];
  const int reps = argc == 3 ? std::max(1, std::atoi(argv[2])) : 3;
  try {
    // ---- memory bandwidth (warm arrays)
    const size_t nb = size_t(32) << 20;    // doubles per array (256 MB)
    std::vector<double> a(nb, 1.0), b(nb, 2.0), c(nb, 0.5);
    double best_read = 0, best_copy = 0, best_triad = 0, sink = 0;
    for (int r = 0; r < std::max(reps, 3); ++r) {
      double t0 = now_s(), s0 = 0, s1 = 0, s2 = 0, s3 = 0;    // (4 sums: not add-latency bound)
      for (size_t i = 0; i < nb; i += 4) {
        s0 += b[i];
        s1 += b[i + 1];
        s2 += b[i + 2];
        s3 += b[i + 3];
      }
      double s = s0 + s1 + s2 + s3;
      double t1 = now_s();
      std::memcpy(a.data(), c.data(), nb * sizeof(double));
      double t2 = now_s();
      for (size_t i = 0; i < nb; ++i) a[i] = b[i] + 1.5 * c[i];
      double t3 = now_s();
      sink += s + a[r];
      best_read = std::max(best_read, 8.0 * nb / (t1 - t0) / 1e9);
      best_copy = std::max(best_copy, 16.0 * nb / (t2 - t1) / 1e9);    // read + write
      best_triad = std::max(best_triad, 24.0 * nb / (t3 - t2) / 1e9);
    }
    // first touch of fresh anonymous memory (page faults), 512 MB, best of REPS
    double best_touch = 0;
    for (int r = 0; r < reps; ++r) {
      const size_t n = size_t(512) << 20;
      void *m = mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (m == MAP_FAILED) break;
      double t0 = now_s();
      std::memset(m, 1, n);
      double t1 = now_s();
      munmap(m, n);
      best_touch = std::max(best_touch, n / (t1 - t0) / 1e9);
    }
    std::vector<double>().swap(a);
    std::vector<double>().swap(b);
    std::vector<double>().swap(c);
    std::printf("metric,value,unit\n");
    std::printf("mem_read_bandwidth,%.2f,GB/s\n", best_read);
    std::printf("mem_copy_bandwidth,%.2f,GB/s\n", best_copy);
    std::printf("mem_triad_bandwidth,%.2f,GB/s\n", best_triad);
    std::printf("mem_first_touch_rate,%.3f,GB/s\n", best_touch);
    const double bytes = static_cast<double>(std::filesystem::file_size(dump));
    std::printf("dump_bytes,%.0f,B\n", bytes);
    // reading floor of the strain benchmark: its dump (both frames) read once from memory
    std::printf("read_floor_pair,%.4f,s\n", bytes / (best_read * 1e9));

    // ---- the reference frame's positions
    bga::DumpReader rd({dump});
    bga::Frame f;
    if (!rd.next(f)) throw std::runtime_error("no frame in " + dump);
    const std::vector<double> pos = f.positions();
    const size_t np = f.natoms();
    std::vector<std::pair<K::Point_3, int32_t>> pts;
    pts.reserve(np);
    CGAL::Bbox_3 bb;
    for (size_t i = 0; i < np; ++i) {
      pts.emplace_back(K::Point_3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]),
                       static_cast<int32_t>(i));
      bb += pts.back().first.bbox();
    }
    std::printf("points,%zu,\n", np);
    auto timed = [&](const char *name, auto build) {
      std::vector<double> wall, cpu;
      size_t cells = 0;
      for (int r = 0; r < reps; ++r) {
        double t0 = now_s(), c0 = cpu_s();
        cells = build();
        wall.push_back(now_s() - t0);
        cpu.push_back(cpu_s() - c0);
      }
      std::printf("%s_wall,%.3f,s\n%s_cpu,%.3f,s\n%s_cells,%zu,\n", name, median(wall), name,
                  median(cpu), name, cells);
      std::fflush(stdout);
    };
    // (the triangulation's destruction is not timed)
    std::vector<DT *> keep_serial;
    timed("cgal_delaunay_serial", [&] {
      auto *dt = new DT(pts.begin(), pts.end());
      size_t nc = dt->number_of_finite_cells();
      keep_serial.push_back(dt);
      return nc;
    });
    for (DT *dt : keep_serial) delete dt;
#ifdef BGA_HAVE_TBB
    {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
      std::vector<std::pair<Lock *, DTp *>> keep;
      timed("cgal_delaunay_parallel2", [&] {
        auto *lock = new Lock(bb, 50);
        auto *dt = new DTp(pts.begin(), pts.end(), lock);
        size_t nc = dt->number_of_finite_cells();
        keep.emplace_back(lock, dt);
        return nc;
      });
      for (auto &k : keep) {
        delete k.second;
        delete k.first;
      }
    }
#endif
    if (sink == 42.0) std::printf("#\n");
  } catch (const std::exception &e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
