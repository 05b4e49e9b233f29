// SPDX-License-Identifier: GPL-2.0-only
#include "events/events.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bga {

double bin_magnitude(double m, double dm)
{
  return std::round(m / dm) * dm;
}

std::vector<MagnitudeBin> magnitude_frequency(const std::vector<double> &mags, double dm)
{
  std::vector<MagnitudeBin> bins;
  if (mags.empty()) return bins;
  int64_t lo = std::numeric_limits<int64_t>::max(), hi = std::numeric_limits<int64_t>::min();
  std::vector<int64_t> idx;
  idx.reserve(mags.size());
  for (double m : mags) {
    const int64_t k = static_cast<int64_t>(std::llround(m / dm));
    idx.push_back(k);
    lo = std::min(lo, k);
    hi = std::max(hi, k);
  }
  bins.resize(static_cast<size_t>(hi - lo + 1));
  for (size_t b = 0; b < bins.size(); b++) bins[b].m = static_cast<double>(lo + (int64_t) b) * dm;
  for (int64_t k : idx) bins[static_cast<size_t>(k - lo)].count++;
  int64_t cum = 0;
  for (size_t b = bins.size(); b-- > 0;) {
    cum += bins[b].count;
    bins[b].cumulative = cum;
  }
  return bins;
}

double completeness_max_curvature(const std::vector<double> &mags, double dm)
{
  const std::vector<MagnitudeBin> bins = magnitude_frequency(mags, dm);
  if (bins.empty()) return std::numeric_limits<double>::quiet_NaN();
  size_t best = 0;
  for (size_t b = 1; b < bins.size(); b++)
    if (bins[b].count > bins[best].count) best = b;
  return bins[best].m;
}

BValue b_value(const std::vector<double> &mags, double mc, double dm)
{
  BValue r;
  r.mc = mc;
  const double mcb = bin_magnitude(mc, dm);
  std::vector<double> sel;
  for (double m : mags) {
    const double mb = bin_magnitude(m, dm);
    if (mb >= mcb - 1e-9 * dm) sel.push_back(mb);
  }
  r.n = static_cast<int64_t>(sel.size());
  if (r.n < 2) return r;
  double sum = 0.0;
  for (double m : sel) sum += m;
  r.mean = sum / static_cast<double>(r.n);
  const double denom = r.mean - (mcb - 0.5 * dm);
  if (!(denom > 0.0)) return r;
  r.b = std::log10(std::exp(1.0)) / denom;
  r.err_aki = r.b / std::sqrt(static_cast<double>(r.n));
  double ss = 0.0;
  for (double m : sel) ss += (m - r.mean) * (m - r.mean);
  r.err_shi_bolt = 2.30 * r.b * r.b *
      std::sqrt(ss / (static_cast<double>(r.n) * (static_cast<double>(r.n) - 1)));
  r.a = std::log10(static_cast<double>(r.n)) + r.b * mcb;
  r.ok = true;
  return r;
}

std::vector<BWindow> b_value_windows(const std::vector<int64_t> &steps,
                                     const std::vector<double> &mags, double mc, double dm,
                                     int64_t size, int64_t shift)
{
  std::vector<BWindow> out;
  if (size < 2 || shift < 1) return out;
  const double mcb = bin_magnitude(mc, dm);
  std::vector<size_t> above;
  for (size_t k = 0; k < mags.size(); k++)
    if (bin_magnitude(mags[k], dm) >= mcb - 1e-9 * dm) above.push_back(k);
  for (size_t s = 0; s + (size_t) size <= above.size(); s += (size_t) shift) {
    BWindow w;
    w.first = (int64_t) above[s];
    w.last = (int64_t) above[s + size - 1];
    w.step_first = steps[above[s]];
    w.step_last = steps[above[s + size - 1]];
    w.median = (int64_t) above[s + size / 2];
    w.step_median = steps[above[s + size / 2]];
    std::vector<double> m;
    for (size_t k = s; k < s + (size_t) size; k++) m.push_back(mags[above[k]]);
    w.b = b_value(m, mc, dm);
    out.push_back(w);
  }
  return out;
}

double segment_distance(double x, double z, double x0, double z0, double x1, double z1)
{
  const double dx = x1 - x0, dz = z1 - z0;
  const double len2 = dx * dx + dz * dz;
  double t = len2 > 0.0 ? ((x - x0) * dx + (z - z0) * dz) / len2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  const double px = x0 + t * dx - x, pz = z0 + t * dz - z;
  return std::sqrt(px * px + pz * pz);
}

}    // namespace bga
