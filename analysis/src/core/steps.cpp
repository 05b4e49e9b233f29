// SPDX-License-Identifier: GPL-2.0-only
#include "core/steps.h"

#include <cmath>

#include "core/statistics.h"

namespace bga {

int64_t median_step_spacing(const std::vector<int64_t> &steps)
{
  if (steps.size() < 2) return 0;
  std::vector<double> d;
  for (size_t k = 1; k < steps.size(); ++k) d.push_back(step_diff(steps[k], steps[k - 1]));
  const double md = median(d);
  return md < 9.2e18 ? static_cast<int64_t>(std::llround(md)) : INT64_MAX;
}

}    // namespace bga
