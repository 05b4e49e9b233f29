// SPDX-License-Identifier: GPL-2.0-only
#include "core/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace bga {

namespace {
  const double NaN = std::numeric_limits<double>::quiet_NaN();
}    // namespace

double median(std::vector<double> v)
{
  if (v.empty()) return NaN;
  size_t n = v.size();
  std::nth_element(v.begin(), v.begin() + static_cast<long>(n / 2), v.end());
  double hi = v[n / 2];
  if (n % 2 == 1) return hi;
  double lo = *std::max_element(v.begin(), v.begin() + static_cast<long>(n / 2));
  return 0.5 * (lo + hi);
}

double mad_sigma(const std::vector<double> &v)
{
  if (v.empty()) return NaN;
  double m = median(v);
  std::vector<double> d(v.size());
  for (size_t i = 0; i < v.size(); ++i) d[i] = std::abs(v[i] - m);
  return 1.4826 * median(d);
}

double pearson(const std::vector<double> &a, const std::vector<double> &b)
{
  const size_t n = std::min(a.size(), b.size());
  if (n < 3) return NaN;
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= static_cast<double>(n);
  mb /= static_cast<double>(n);
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    double da = a[i] - ma, db = b[i] - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (!(saa > 0.0) || !(sbb > 0.0)) return NaN;
  return sab / std::sqrt(saa * sbb);
}

std::vector<double> ranks(const std::vector<double> &v)
{
  const size_t n = v.size();
  std::vector<size_t> o(n);
  std::iota(o.begin(), o.end(), 0);
  std::stable_sort(o.begin(), o.end(), [&](size_t a, size_t b) {
    return v[a] < v[b];
  });
  std::vector<double> r(n);
  size_t i = 0;
  while (i < n) {
    size_t j = i;
    while (j + 1 < n && v[o[j + 1]] == v[o[i]]) ++j;
    double avg = 0.5 * (static_cast<double>(i) + static_cast<double>(j)) + 1.0;
    for (size_t t = i; t <= j; ++t) r[o[t]] = avg;
    i = j + 1;
  }
  return r;
}

double spearman(const std::vector<double> &a, const std::vector<double> &b)
{
  const size_t n = std::min(a.size(), b.size());
  std::vector<double> aa(a.begin(), a.begin() + static_cast<long>(n));
  std::vector<double> bb(b.begin(), b.begin() + static_cast<long>(n));
  return pearson(ranks(aa), ranks(bb));
}

}    // namespace bga
