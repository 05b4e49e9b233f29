// SPDX-License-Identifier: GPL-2.0-only
// Robust statistics and correlation coefficients (used by fractures/ and faults/).
#pragma once
#include <vector>

namespace bga {

double median(std::vector<double> v);              // NaN for empty input
double mad_sigma(const std::vector<double> &v);    // 1.4826 * median |v - median|

// Correlation coefficients; NaN when fewer than 3 pairs or zero variance.
double pearson(const std::vector<double> &a, const std::vector<double> &b);
std::vector<double> ranks(const std::vector<double> &v);    // 1-based, ties averaged
double spearman(const std::vector<double> &a, const std::vector<double> &b);

}    // namespace bga
