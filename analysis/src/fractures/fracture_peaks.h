// SPDX-License-Identifier: GPL-2.0-only
// Peaks of a fracture-count series on a decaying background: the background is
// a running median, a peak is a run of intervals standing clearly above it.
// Method: doc/analysis_fractures_faults.md, "Fracture peaks".
#pragma once

#include <cstdint>
#include <vector>

namespace bga {

struct DetrendedPeak {
  int64_t first = 0, last = 0;    // extent (interval indices, inclusive)
  int64_t index = 0;              // interval of the largest count in the extent
  double value = 0.0;             // that count
  double baseline = 0.0;          // the running median there
  double excess = 0.0;            // sum over the extent of count - baseline
  double significance = 0.0;      // largest (count - baseline) / sigma in the extent
};

struct DetrendedPeaks {
  std::vector<double> baseline;    // running median, one per interval
  std::vector<double> sigma;       // noise scale per interval
  double residual_sigma = 0.0;     // 1.4826 MAD of count - baseline over the series
  double k = 0.0;                  // the threshold factor used
  std::vector<DetrendedPeak> peaks;
};

// series: counts per interval. window: running-median length in intervals (odd,
// >= 3; truncated at the ends). An interval is above the background when
// count - baseline > k * sigma_i, sigma_i = max(residual_sigma, sqrt(max(baseline, 1)))
// (the larger of the series' robust scatter and Poisson noise). Runs of such
// intervals separated by at most min_gap intervals below it are one peak.
DetrendedPeaks find_peaks_detrended(const std::vector<double> &series, int window, double k,
                                    int min_gap);

}    // namespace bga
