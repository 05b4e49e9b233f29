// SPDX-License-Identifier: GPL-2.0-only
// Synthetic inputs for the fractures/faults tests: random quasi-2D packings
// with planted shear bands, fracture files and strain dumps.
#pragma once

#include "core/format.h"
#include "core/statistics.h"
#include "faults/fault_geometry.h"
#include "fractures/fractures.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace synth {

constexpr double kPi = 3.14159265358979323846;

// Jittered-lattice packing of an L x H x-z section (y random in [0, 4]).
struct Packing {
  std::vector<double> x, y, z, r;
  double zmin = 0;
};

inline Packing packing(std::mt19937 &rng, double L = 600, double H = 45, double s = 1.5)
{
  std::uniform_real_distribution<double> jit(-0.3 * s, 0.3 * s), ry(0.0, 4.0), rr(0.6, 0.75);
  Packing p;
  int nx = static_cast<int>(L / s), nz = static_cast<int>(H / s);
  for (int iz = 0; iz < nz; ++iz)
    for (int ix = 0; ix < nx; ++ix) {
      p.x.push_back((ix + 0.5) * s + jit(rng));
      p.z.push_back((iz + 0.5) * s + jit(rng));
      p.y.push_back(ry(rng));
      p.r.push_back(rr(rng));
    }
  p.zmin = p.z[0];
  for (double z : p.z) p.zmin = std::min(p.zmin, z);
  return p;
}

// A planted band: centre line through (x_floor, zmin) with dip `dip` degrees;
// dir = -1 dips toward -x (rises toward +x), +1 toward +x.
struct Band {
  double x_floor, dip, width, value;
  int dir;
  double dist(double x, double z, double zmin) const
  {
    double a = dip * kPi / 180.0;
    double ux = (dir < 0 ? 1.0 : -1.0) * std::cos(a), uz = std::sin(a);
    return std::abs(-(x - x_floor) * uz + (z - zmin) * ux);
  }
};

inline bga::ParticleStrainXZ field_with_bands(const Packing &p, const std::vector<Band> &bands,
                                              std::mt19937 &rng, double bg = 0.001,
                                              double spikes = 0.01)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  bga::ParticleStrainXZ f;
  f.x = p.x;
  f.z = p.z;
  f.r = p.r;
  f.valid.assign(p.x.size(), 1);
  f.value.resize(p.x.size());
  for (size_t i = 0; i < p.x.size(); ++i) {
    double v = bg * (1.0 + 0.5 * u(rng));
    for (const auto &b : bands)
      if (b.dist(p.x[i], p.z[i], p.zmin) < 0.5 * b.width) v = b.value * (1.0 + 0.2 * u(rng));
    if (u01(rng) < spikes) v = 0.02 * (1.0 + 0.2 * u(rng));    // isolated noisy particles
    f.value[i] = v;
  }
  return f;
}

inline void write_strain_dump(const std::string &path, int64_t step, const Packing &p,
                              const bga::ParticleStrainXZ &f)
{
  std::ofstream o(path);
  o << "ITEM: TIMESTEP\n"
    << step << "\nITEM: NUMBER OF ATOMS\n"
    << p.x.size() << "\nITEM: BOX BOUNDS ff ff ff\n0 600\n0 4\n0 200\n"
    << "ITEM: ATOMS id type x y z radius exx eyy ezz exy exz eyz evol j2 shear valid\n";
  o.precision(12);
  for (size_t i = 0; i < p.x.size(); ++i)
    o << i + 1 << " 1 " << p.x[i] << ' ' << p.y[i] << ' ' << p.z[i] << ' ' << p.r[i]
      << " 0 0 0 0 0 0 0 " << f.value[i] * f.value[i] << ' ' << f.value[i] << ' '
      << (f.valid.empty() ? 1 : int(f.valid[i])) << '\n';
}

inline const char *kFractureHeader =
    "# bondgran/fracture events, fix frac group all, units si\n"
    "# columns: step time id1 id2 mode x y z nx ny nz fn fs d0 energy\n"
    "# mode 1 = tensile, 2 = shear; (x,y,z) contact point; (nx,ny,nz) unit contact normal from "
    "id2 to id1; fn, fs normal and tangential force magnitudes just before rupture; d0 bond "
    "reference distance; energy elastic energy released\n";

inline std::string event_line(int64_t step, int64_t id1, int64_t id2, int mode, double x, double y,
                              double z, double energy = 1.0)
{
  std::ostringstream s;
  s.precision(12);
  s << step << ' ' << step * 1e-4 << ' ' << id1 << ' ' << id2 << ' ' << mode << ' ' << x << ' ' << y
    << ' ' << z << " 1 0 0 1e5 2e4 1.4 " << energy << '\n';
  return s.str();
}

// Runs the CLI; returns the exit status; stderr goes to `err_path`.
inline int run_cli(const std::string &args, const std::string &err_path)
{
  std::string cmd = std::string(BGA_EXE) + " " + args + " --no-plots > /dev/null 2> " + err_path;
  int rc = std::system(cmd.c_str());
  if (rc == -1 || !WIFEXITED(rc)) return -1;
  return WEXITSTATUS(rc);
}

inline std::string slurp(const std::string &path)
{
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// CSV with a header line -> rows of string fields.
inline std::vector<std::vector<std::string>> read_csv(const std::string &path,
                                                      std::vector<std::string> *header)
{
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string t;
    while (std::getline(ss, t, ',')) f.push_back(t);
    if (first) {
      if (header) *header = f;
      first = false;
    } else {
      rows.push_back(f);
    }
  }
  return rows;
}

inline int col(const std::vector<std::string> &header, const std::string &name)
{
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

}    // namespace synth
