// SPDX-License-Identifier: GPL-2.0-only
// Monotonic wall clock for progress reports, and the BGA_PROFILE phase timer.
#pragma once
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace bga {

// Seconds on a monotonic clock (differences only).
inline double now_s()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// CPU time of the process (all threads, user + system), seconds.
inline double process_cpu_s()
{
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// With BGA_PROFILE set in the environment, prints the wall time of phase `what` (since t)
// on stderr, and the CPU time the whole process used meanwhile (other threads included,
// e.g. a prefetching reader): benchmarking aid; sets t to now (when enabled).
struct PhaseClock {
  double wall = now_s(), cpu = process_cpu_s();
};
inline void profile(const char *what, PhaseClock &t)
{
  static const bool on = std::getenv("BGA_PROFILE") != nullptr;
  if (!on) return;
  PhaseClock t1;
  std::fprintf(stderr, "[profile] %-30s %7.3f s wall, process CPU %7.3f s\n", what,
               t1.wall - t.wall, t1.cpu - t.cpu);
  t = t1;
}

}    // namespace bga
