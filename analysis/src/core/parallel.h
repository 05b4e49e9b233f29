// SPDX-License-Identifier: GPL-2.0-only
// Fork-join over contiguous slices of an index range (std::thread; no pool).
#pragma once
#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace bga {

// Number of threads for `threads` (0: the hardware concurrency, at least 1).
inline int thread_count(int threads)
{
  return threads > 0 ? threads
                     : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

// Runs f(k, begin, end) for the slices k = 0..nt-1 of [0, n) (slice k is
// [n*k/nt, n*(k+1)/nt)), on nt threads, the calling one doing slice 0; nt is reduced so
// that every slice has at least min_per_slice items (serial below that). Returns the
// number of slices used. An exception thrown by f in any slice is rethrown (the first
// slice's first) after all threads are joined.
template <class F> int parallel_slices(int nt, size_t n, size_t min_per_slice, const F &f)
{
  if (nt > 1 && n / static_cast<size_t>(nt) < min_per_slice)
    nt = static_cast<int>(std::max<size_t>(1, n / std::max<size_t>(min_per_slice, 1)));
  if (nt <= 1) {
    f(0, size_t(0), n);
    return 1;
  }
  std::vector<std::exception_ptr> err(static_cast<size_t>(nt));
  auto run = [&](int k) {
    try {
      f(k, n * static_cast<size_t>(k) / nt, n * static_cast<size_t>(k + 1) / nt);
    } catch (...) {
      err[static_cast<size_t>(k)] = std::current_exception();
    }
  };
  std::vector<std::thread> th;
  for (int k = 1; k < nt; ++k) th.emplace_back(run, k);
  run(0);
  for (auto &t : th) t.join();
  for (auto &e : err)
    if (e) std::rethrow_exception(e);
  return nt;
}

}    // namespace bga
