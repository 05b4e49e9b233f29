// SPDX-License-Identifier: GPL-2.0-only
#include "faults/fault_geometry.h"

#include "core/errors.h"
#include "core/format.h"
#include "core/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace bga {

namespace {
  const double NaN = std::numeric_limits<double>::quiet_NaN();
  const double kPi = 3.14159265358979323846;
  inline double deg(double rad)
  {
    return rad * 180.0 / kPi;
  }
  inline double rad(double d)
  {
    return d * kPi / 180.0;
  }
}    // namespace

// ------------------------------------------------------------------ geometry
double FaultLine::dip_deg() const
{
  return deg(std::atan2(std::abs(uz), std::abs(ux)));
}

int FaultLine::dip_dir() const
{
  if (ux > 0) return -1;
  if (ux < 0) return +1;
  return 0;
}

double FaultLine::distance(double x, double z) const
{
  // unit normal with non-negative z component: d > 0 above the line
  double s = ux >= 0 ? 1.0 : -1.0;
  double nx = -uz * s, nz = ux * s;
  if (ux == 0.0) {
    nx = -1.0;
    nz = 0.0;
  }
  return (x - x_floor) * nx + (z - z_floor) * nz;
}

double FaultLine::along(double x, double z) const
{
  return (x - x_floor) * ux + (z - z_floor) * uz;
}

MaterialColumns material_columns(const ParticleStrainXZ &f, double h, int64_t max_cells)
{
  MaterialColumns m;
  m.h = h;
  if (f.x.empty()) return m;
  double xmin = std::numeric_limits<double>::max(), xmax = -xmin, zb = xmin;
  for (size_t i = 0; i < f.x.size(); ++i) {
    double r = f.r.empty() ? 0.0 : f.r[i];
    xmin = std::min(xmin, f.x[i] - r);
    xmax = std::max(xmax, f.x[i] + r);
    zb = std::min(zb, f.z[i] - r);
  }
  m.x0 = xmin;
  m.zbot = zb;
  const double ncd = std::floor((xmax - xmin) / h) + 1;
  if (!(ncd <= static_cast<double>(max_cells)))
    throw InputError((f.where.empty() ? "step " + std::to_string(f.step) : f.where) + ": " +
                     csv_num(ncd) + " material columns of width " + csv_num(h) +
                     ", more than --max-cells " + std::to_string(max_cells) +
                     " (give a larger --cell, or raise --max-cells)");
  size_t nc = static_cast<size_t>(ncd);
  m.top.assign(nc, NaN);
  for (size_t i = 0; i < f.x.size(); ++i) {
    double r = f.r.empty() ? 0.0 : f.r[i];
    // a particle covers the columns its diameter spans
    size_t c0 = static_cast<size_t>(std::max(0.0, std::floor((f.x[i] - r - xmin) / h)));
    size_t c1 = std::min(nc - 1, static_cast<size_t>(std::floor((f.x[i] + r - xmin) / h)));
    for (size_t c = c0; c <= c1; ++c) {
      double t = f.z[i] + r;
      if (!(m.top[c] >= t)) m.top[c] = t;
    }
  }
  return m;
}

namespace {
  using Poly = std::vector<std::pair<double, double>>;

  // Clip polygon by half-plane a*x + b*z <= c (Sutherland-Hodgman).
  Poly clip(const Poly &in, double a, double b, double c)
  {
    Poly out;
    const size_t n = in.size();
    for (size_t i = 0; i < n; ++i) {
      const auto &P = in[i];
      const auto &Q = in[(i + 1) % n];
      double fp = a * P.first + b * P.second - c, fq = a * Q.first + b * Q.second - c;
      if (fp <= 0) out.push_back(P);
      if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
        double s = fp / (fp - fq);
        out.push_back({P.first + s * (Q.first - P.first), P.second + s * (Q.second - P.second)});
      }
    }
    return out;
  }

  double poly_area(const Poly &p)
  {
    double a = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      const auto &P = p[i];
      const auto &Q = p[(i + 1) % p.size()];
      a += P.first * Q.second - Q.first * P.second;
    }
    return 0.5 * std::abs(a);
  }
}    // namespace

double strip_area(const FaultLine &L, double d0, double d1, const MaterialColumns &m)
{
  double s = L.ux >= 0 ? 1.0 : -1.0;
  double nx = -L.uz * s, nz = L.ux * s;
  if (L.ux == 0.0) {
    nx = -1.0;
    nz = 0.0;
  }
  auto P = [&](double t, double d) {
    return std::make_pair(L.x_floor + t * L.ux + d * nx, L.z_floor + t * L.uz + d * nz);
  };
  Poly rect{P(L.tmin, d0), P(L.tmax, d0), P(L.tmax, d1), P(L.tmin, d1)};
  double pxmin = rect[0].first, pxmax = pxmin;
  for (const auto &q : rect) {
    pxmin = std::min(pxmin, q.first);
    pxmax = std::max(pxmax, q.first);
  }
  double area = 0;
  for (size_t c = 0; c < m.top.size(); ++c) {
    if (!std::isfinite(m.top[c])) continue;
    double xa = m.x0 + c * m.h, xb = xa + m.h;
    if (xb < pxmin || xa > pxmax) continue;
    Poly q = clip(rect, -1, 0, -xa);    // x >= xa
    q = clip(q, 1, 0, xb);              // x <= xb
    q = clip(q, 0, -1, -m.zbot);        // z >= zbot
    q = clip(q, 0, 1, m.top[c]);        // z <= top
    if (q.size() >= 3) area += poly_area(q);
  }
  return area;
}

}    // namespace bga
