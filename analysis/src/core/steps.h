// SPDX-License-Identifier: GPL-2.0-only
// Overflow-safe arithmetic on timesteps (int64 steps of any value, as files may hold).
#pragma once
#include <cstdint>
#include <vector>

namespace bga {

// a - b and a + b saturated to the int64 range.
inline int64_t sat_sub(int64_t a, int64_t b)
{
  int64_t r;
  if (!__builtin_sub_overflow(a, b, &r)) return r;
  return b > 0 ? INT64_MIN : INT64_MAX;
}

inline int64_t sat_add(int64_t a, int64_t b)
{
  int64_t r;
  if (!__builtin_add_overflow(a, b, &r)) return r;
  return b > 0 ? INT64_MAX : INT64_MIN;
}

// (a - b) as a double, exact up to rounding even when a - b overflows int64.
inline double step_diff(int64_t a, int64_t b)
{
  return static_cast<double>(static_cast<__int128>(a) - b);
}

// Median of the differences of consecutive steps, rounded (INT64_MAX if it does not fit);
// 0 for fewer than two steps. The spacing of a series of dumps.
int64_t median_step_spacing(const std::vector<int64_t> &steps);

}    // namespace bga
