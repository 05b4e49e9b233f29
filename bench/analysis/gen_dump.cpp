// SPDX-License-Identifier: GPL-2.0-only
// Benchmark helper for bondgran-analyze (not a test).
//   bga_bench_gen gen N FRAMES OUT.dump   N particles (jittered cubic packing, radius 0.5,
//                                         spacing 1), FRAMES frames each deformed by a small
//                                         shear plus noise; text dump, columns id type x y z radius
//   bga_bench_gen read [--threads T] FILE...  parse with DumpReader (T parse threads, default
//                                         1), print MB/s and frames
//   bga_bench_gen tess N THREADS [REPS]   time delaunay_3d of N jittered-cubic points (the
//                                         packing of `gen`) with THREADS threads: wall and CPU
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "core/errors.h"
#include "io/dump_reader.h"
#include "io/dump_writer.h"
#include "strain/tessellation.h"

static double now_s()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

static double cpu_s()
{
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// jittered cubic packing of `gen` (same generator and seed, first frame)
static std::vector<double> cubic_points(size_t n)
{
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> J(-0.2, 0.2);
  std::vector<double> pos(3 * n);
  for (size_t i = 0; i < n; ++i) {
    size_t a = i % side, b = (i / side) % side, c = i / (size_t(side) * side);
    pos[3 * i] = a + J(rng);
    pos[3 * i + 1] = b + J(rng);
    pos[3 * i + 2] = c + J(rng);
  }
  return pos;
}

int main(int argc, char **argv)
{
  std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "gen" && argc == 5) {
      const size_t n = std::strtoull(argv[2], nullptr, 10);
      const int frames = std::atoi(argv[3]);
      const std::string out = argv[4];
      const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
      std::mt19937_64 rng(1);
      std::uniform_real_distribution<double> J(-0.2, 0.2), noise(-1e-3, 1e-3);
      std::vector<double> pos(3 * n), rad(n, 0.5), type(n, 1.0);
      std::vector<int64_t> ids(n);
      for (size_t i = 0; i < n; ++i) {
        size_t a = i % side, b = (i / side) % side, c = i / (size_t(side) * side);
        pos[3 * i] = a + J(rng);
        pos[3 * i + 1] = b + J(rng);
        pos[3 * i + 2] = c + J(rng);
        ids[i] = static_cast<int64_t>(i + 1);
        if (c == 0) type[i] = 2;
      }
      bga::Box box;
      for (int k = 0; k < 3; ++k) {
        box.lo[k] = -1;
        box.hi[k] = side + 1;
        box.bflags[k] = "ff";
      }
      std::remove(out.c_str());
      for (int f = 0; f < frames; ++f) {
        std::string tmp = out + ".part";
        std::vector<bga::DumpColumn> cols = {{"type", type.data(), 1, true},
                                             {"x", &pos[0], 3, false},
                                             {"y", &pos[1], 3, false},
                                             {"z", &pos[2], 3, false},
                                             {"radius", rad.data(), 1, false}};
        bga::write_text_dump(tmp, 1000 * f, box, ids, cols);
        std::string cmd = "cat '" + tmp + "' >> '" + out + "' && rm '" + tmp + "'";
        if (std::system(cmd.c_str()) != 0) return 1;
        for (size_t i = 0; i < n; ++i) {    // next frame: shear x += 1e-3 z, plus noise
          pos[3 * i] += 1e-3 * pos[3 * i + 2] + noise(rng);
          pos[3 * i + 1] += noise(rng);
          pos[3 * i + 2] += -5e-4 * pos[3 * i + 2] + noise(rng);
        }
      }
      return 0;
    }
    if (mode == "tess" && (argc == 4 || argc == 5)) {
      const size_t n = std::strtoull(argv[2], nullptr, 10);
      const int threads = std::atoi(argv[3]);
      const int reps = argc == 5 ? std::atoi(argv[4]) : 1;
      std::vector<double> pos = cubic_points(n);
      for (int r = 0; r < reps; ++r) {
        double t0 = now_s(), c0 = cpu_s();
        bga::Tessellation t = bga::delaunay_3d(pos.data(), n, threads);
        double t1 = now_s(), c1 = cpu_s();
        std::printf("tess %zu points, %d threads: %zu cells, %.3f s wall, %.3f s CPU\n", n, threads,
                    t.ncells(), t1 - t0, c1 - c0);
      }
      return 0;
    }
    if (mode == "read" && argc >= 3) {
      int threads = 1, first = 2;
      if (std::string(argv[2]) == "--threads" && argc >= 5) {
        threads = std::atoi(argv[3]);
        first = 4;
      }
      std::vector<std::string> files(argv + first, argv + argc);
      uint64_t bytes = 0;
      for (const auto &f : files) bytes += std::filesystem::file_size(f);
      double t0 = now_s();
      bga::DumpReader r(files);
      r.set_parse_threads(threads);
      bga::Frame f;
      size_t frames = 0, atoms = 0;
      while (r.next(f)) {
        ++frames;
        atoms += f.natoms();
      }
      double dt = now_s() - t0;
      std::printf("read %zu frames, %zu atom rows, %.1f MB in %.3f s: %.1f MB/s\n", frames, atoms,
                  bytes / 1e6, dt, bytes / 1e6 / dt);
      return 0;
    }
  } catch (const std::exception &e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  std::fprintf(
      stderr,
      "usage: bga_bench_gen gen N FRAMES OUT.dump | read [--threads T] FILE... | tess N THREADS "
      "[REPS]\n");
  return 2;
}
