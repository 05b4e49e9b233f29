// SPDX-License-Identifier: GPL-2.0-only
#include "faults/fault_fractures.h"

#include "faults/fault_geometry.h"
#include "io/fracture_log.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bga {

FaultLine trace_line(const Band &b)
{
  FaultLine L;
  L.x_floor = b.x_floor;
  L.z_floor = b.z_floor;
  L.ux = b.ux;
  L.uz = b.uz;
  L.tmin = 0.0;
  L.tmax = b.length;
  return L;
}

int nearest_band(const std::vector<Band> &bands, double x, double z, double dmax, double &d)
{
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < bands.size(); ++i) {
    const Band &b = bands[i];
    double t = b.along(x, z);
    if (t < -dmax || t > b.length + dmax) continue;
    double s = b.distance(x, z);
    if (std::abs(s) <= dmax && std::abs(s) < bd) {
      bd = std::abs(s);
      best = static_cast<int>(i);
      d = s;
    }
  }
  return best;
}

namespace {

  // P(X <= k) for X ~ Poisson(mu), k >= 0 an integer (terms summed in log space)
  double poisson_cdf(int64_t k, double mu)
  {
    if (mu <= 0) return 1.0;
    double term = -mu, sum = 0.0;    // log of e^-mu mu^j / j!
    for (int64_t j = 0; j <= k; ++j) {
      if (j > 0) term += std::log(mu) - std::log(static_cast<double>(j));
      sum += std::exp(term);
    }
    return std::min(1.0, sum);
  }

  // mu with poisson_cdf(k, mu) = p (decreasing in mu), by bisection
  double poisson_mu(int64_t k, double p)
  {
    double lo = 0.0, hi = std::max(10.0, 2.0 * static_cast<double>(k) + 20.0);
    for (int it = 0; it < 200; ++it) {
      double mid = 0.5 * (lo + hi);
      (poisson_cdf(k, mid) > p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

}    // namespace

void poisson_interval(double k, double &lo, double &hi)
{
  // exact (Garwood) for counts up to 1000: lo solves P(X >= k | lo) = 0.025, hi
  // solves P(X <= k | hi) = 0.025; Byar's approximation above (relative error < 1e-3)
  const double z = 1.959963984540054;
  if (k <= 0) {
    lo = 0.0;
    hi = -std::log(0.025);
    return;
  }
  if (k <= 1000) {
    int64_t n = static_cast<int64_t>(std::llround(k));
    lo = poisson_mu(n - 1, 0.975);
    hi = poisson_mu(n, 0.025);
    return;
  }
  double a = 1.0 - 1.0 / (9.0 * k) - z / (3.0 * std::sqrt(k));
  lo = k * a * a * a;
  double k1 = k + 1.0;
  double b = 1.0 - 1.0 / (9.0 * k1) + z / (3.0 * std::sqrt(k1));
  hi = k1 * b * b * b;
}

DensityProfile::DensityProfile(double bin, double dmax) : bin_(bin), dmax_(dmax)
{
  size_t n = static_cast<size_t>(std::ceil(dmax / bin - 1e-9));
  cnt_hw_.assign(n, 0.0);
  cnt_fw_.assign(n, 0.0);
  area_hw_.assign(n, 0.0);
  area_fw_.assign(n, 0.0);
}

void DensityProfile::accumulate(const std::vector<Band> &bands, const MaterialColumns &m,
                                const std::vector<const FractureEvent *> &ev)
{
  const size_t n = cnt_hw_.size();
  // areas: the strip of each bin beside each band's trace, inside the material
  // (bands of one frame may overlap near their common root; the overlap is
  // counted for each band, as its fractures are counted for their nearest band)
  for (const Band &b : bands) {
    FaultLine L = trace_line(b);
    for (size_t i = 0; i < n; ++i) {
      double d0 = i * bin_, d1 = std::min(dmax_, (i + 1) * bin_);
      area_hw_[i] += strip_area(L, d0, d1, m);
      area_fw_[i] += strip_area(L, -d1, -d0, m);
    }
  }
  for (const FractureEvent *e : ev) {
    // along the trace only (the strips' areas are measured over the trace)
    double d = 0;
    int best = -1;
    double bd = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < bands.size(); ++i) {
      double t = bands[i].along(e->x, e->z);
      if (t < 0 || t > bands[i].length) continue;
      double s = bands[i].distance(e->x, e->z);
      if (std::abs(s) < dmax_ && std::abs(s) < bd) {
        bd = std::abs(s);
        best = static_cast<int>(i);
        d = s;
      }
    }
    if (best < 0) continue;
    size_t i = std::min(n - 1, static_cast<size_t>(std::abs(d) / bin_));
    (d >= 0 ? cnt_hw_ : cnt_fw_)[i] += 1.0;
  }
}

std::vector<DensityProfile::Bin> DensityProfile::finish(int side, double min_area) const
{
  std::vector<Bin> out;
  Bin cur;
  bool open = false;
  for (size_t i = 0; i < cnt_hw_.size(); ++i) {
    double c = (side >= 0 ? cnt_hw_[i] : 0.0) + (side <= 0 ? cnt_fw_[i] : 0.0);
    double a = (side >= 0 ? area_hw_[i] : 0.0) + (side <= 0 ? area_fw_[i] : 0.0);
    if (!open) {
      cur = Bin();
      cur.d_lo = i * bin_;
      open = true;
    }
    cur.d_hi = std::min(dmax_, (i + 1) * bin_);
    cur.count += c;
    cur.area += a;
    if (cur.area >= min_area) {
      out.push_back(cur);
      open = false;
    }
  }
  // a last bin short of the minimum area joins the previous one
  if (open && cur.area > 0) {
    if (!out.empty()) {
      out.back().d_hi = cur.d_hi;
      out.back().count += cur.count;
      out.back().area += cur.area;
    } else {
      out.push_back(cur);
    }
  }
  return out;
}

void DensityProfile::ratio(double near, double far0, double far1, double &r, double &lo, double &hi,
                           double &n_near, double &n_far) const
{
  double an = 0, af = 0;
  n_near = n_far = 0;
  for (size_t i = 0; i < cnt_hw_.size(); ++i) {
    double d0 = i * bin_, d1 = (i + 1) * bin_;
    double c = cnt_hw_[i] + cnt_fw_[i], a = area_hw_[i] + area_fw_[i];
    if (d1 <= near + 1e-9) {
      n_near += c;
      an += a;
    } else if (d0 >= far0 - 1e-9 && d1 <= far1 + 1e-9) {
      n_far += c;
      af += a;
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r = lo = hi = nan;
  if (!(an > 0 && af > 0) || n_near + n_far <= 0) return;
  double n = n_near + n_far, p = n_near / n, z = 1.959963984540054;
  double den = 1 + z * z / n, c = (p + z * z / (2 * n)) / den;
  double w = z * std::sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den;
  auto odds = [&](double q) {
    return q >= 1 ? std::numeric_limits<double>::infinity() : q / (1 - q) * af / an;
  };
  r = n_far > 0 ? (n_near / an) / (n_far / af) : std::numeric_limits<double>::infinity();
  lo = odds(std::max(0.0, c - w));
  hi = odds(std::min(1.0, c + w));
}

}    // namespace bga
