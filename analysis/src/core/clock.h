// SPDX-License-Identifier: GPL-2.0-only
// Monotonic wall clock for progress reports, and the BGA_PROFILE phase timer.
#pragma once
#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace bga {

// Seconds on a monotonic clock (differences only).
inline double now_s()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// With BGA_PROFILE set in the environment, prints the wall time of phase `what` (since t)
// on stderr (benchmarking aid); sets t to now.
inline void profile(const char *what, double &t)
{
  static const bool on = std::getenv("BGA_PROFILE") != nullptr;
  double t1 = now_s();
  if (on) std::fprintf(stderr, "[profile] %-28s %7.3f s\n", what, t1 - t);
  t = t1;
}

}    // namespace bga
