// SPDX-License-Identifier: GPL-2.0-only
#include "fractures/fracture_peaks.h"

#include "core/statistics.h"

#include <algorithm>
#include <cmath>

namespace bga {

DetrendedPeaks find_peaks_detrended(const std::vector<double> &s, int window, double k, int min_gap)
{
  DetrendedPeaks r;
  r.k = k;
  const int64_t n = static_cast<int64_t>(s.size());
  if (n == 0) return r;
  int half = std::max(1, window / 2);
  r.baseline.resize(s.size());
  std::vector<double> win;
  for (int64_t i = 0; i < n; ++i) {
    int64_t a = std::max<int64_t>(0, i - half), b = std::min<int64_t>(n - 1, i + half);
    win.assign(s.begin() + a, s.begin() + b + 1);
    r.baseline[i] = median(win);
  }
  std::vector<double> res(s.size());
  for (int64_t i = 0; i < n; ++i) res[i] = s[i] - r.baseline[i];
  r.residual_sigma = mad_sigma(res);
  r.sigma.resize(s.size());
  std::vector<char> above(s.size(), 0);
  for (int64_t i = 0; i < n; ++i) {
    r.sigma[i] = std::max(r.residual_sigma, std::sqrt(std::max(r.baseline[i], 1.0)));
    above[i] = res[i] > k * r.sigma[i];
  }
  for (int64_t i = 0; i < n;) {
    if (!above[i]) {
      ++i;
      continue;
    }
    DetrendedPeak p;
    p.first = i;
    int64_t j = i, last = i;
    while (j < n) {
      if (above[j]) {
        last = j;
        ++j;
        continue;
      }
      int64_t g = j;
      while (g < n && !above[g]) ++g;
      if (g < n && g - j <= min_gap) {
        j = g;
        continue;
      }
      break;
    }
    p.last = last;
    p.index = p.first;
    for (int64_t m = p.first; m <= p.last; ++m) {
      if (s[m] > s[p.index]) p.index = m;
      p.excess += res[m];
      p.significance = std::max(p.significance, res[m] / r.sigma[m]);
    }
    p.value = s[p.index];
    p.baseline = r.baseline[p.index];
    r.peaks.push_back(p);
    i = last + 1;
  }
  return r;
}

}    // namespace bga
