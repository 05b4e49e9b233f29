// SPDX-License-Identifier: GPL-2.0-only
// Helpers shared by the analysis tests (header only).
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace bga_test {

// Fresh, empty work directory BGA_TESTWORK/<name>.
// A fresh directory for this process: ctest runs the cases of one test binary
// as separate processes in parallel, so the name carries the process id.
inline std::string workdir(const std::string &name)
{
  std::filesystem::path p =
      std::filesystem::path(BGA_TESTWORK) / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p.string();
}

inline void write_file(const std::string &path, const std::string &text)
{
  std::ofstream f(path, std::ios::binary);
  f << text;
}

inline std::string read_file(const std::string &path)
{
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

struct RunResult {
  int status = -1;
  std::string err;    // stderr
};

// Runs a shell command, stderr captured; returns the exit status.
inline RunResult run(const std::string &cmd, const std::string &errfile)
{
  RunResult r;
  int s = std::system((cmd + " 2>" + errfile).c_str());
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  r.err = read_file(errfile);
  return r;
}

// Random points with a minimum separation (dart throwing on a grid), in [lo,hi]^3.
inline std::vector<double> random_packing(size_t target, const double lo[3], const double hi[3],
                                          double dmin, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> p;
  const double cell = dmin;
  int n[3];
  for (int k = 0; k < 3; ++k) n[k] = std::max(1, static_cast<int>((hi[k] - lo[k]) / cell) + 1);
  std::vector<std::vector<size_t>> grid(static_cast<size_t>(n[0]) * n[1] * n[2]);
  auto gidx = [&](int i, int j, int k) {
    return (static_cast<size_t>(i) * n[1] + j) * n[2] + k;
  };
  size_t tries = 0;
  while (p.size() / 3 < target && tries < 200 * target) {
    ++tries;
    double x[3];
    int g[3];
    for (int k = 0; k < 3; ++k) {
      x[k] = lo[k] + U(rng) * (hi[k] - lo[k]);
      g[k] = std::min(n[k] - 1, static_cast<int>((x[k] - lo[k]) / cell));
    }
    bool ok = true;
    for (int a = std::max(0, g[0] - 1); ok && a <= std::min(n[0] - 1, g[0] + 1); ++a)
      for (int b = std::max(0, g[1] - 1); ok && b <= std::min(n[1] - 1, g[1] + 1); ++b)
        for (int c = std::max(0, g[2] - 1); ok && c <= std::min(n[2] - 1, g[2] + 1); ++c)
          for (size_t q : grid[gidx(a, b, c)]) {
            double d2 = 0;
            for (int k = 0; k < 3; ++k) d2 += (p[3 * q + k] - x[k]) * (p[3 * q + k] - x[k]);
            if (d2 < dmin * dmin) {
              ok = false;
              break;
            }
          }
    if (!ok) continue;
    grid[gidx(g[0], g[1], g[2])].push_back(p.size() / 3);
    p.insert(p.end(), x, x + 3);
  }
  return p;
}

// Text dump frame (dump custom style) from positions; extra columns appended.
inline std::string text_frame(long step, const std::vector<double> &pos,
                              const std::vector<long> &ids, const std::vector<int> &types,
                              const std::vector<double> &radius, const double lo[3],
                              const double hi[3])
{
  std::string s = "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" +
      std::to_string(ids.size()) + "\nITEM: BOX BOUNDS ff ff ff\n";
  char buf[256];
  for (int k = 0; k < 3; ++k) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g\n", lo[k], hi[k]);
    s += buf;
  }
  s += "ITEM: ATOMS id type x y z radius\n";
  for (size_t i = 0; i < ids.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%ld %d %.17g %.17g %.17g %.17g\n", ids[i], types[i], pos[3 * i],
                  pos[3 * i + 1], pos[3 * i + 2], radius[i]);
    s += buf;
  }
  return s;
}

}    // namespace bga_test
