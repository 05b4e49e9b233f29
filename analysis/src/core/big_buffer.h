// SPDX-License-Identifier: GPL-2.0-only
// Large buffers: reservation with transparent huge pages (fewer page faults when the
// multi-hundred-megabyte arrays of a 1M-particle frame are filled).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>
#ifdef __linux__
#include <sys/mman.h>
#endif

namespace bga {

// Reserves capacity for n elements (no initialisation) and, on Linux, asks for
// transparent huge pages on the block: far fewer page faults when it is filled.
template <class T> void reserve_big(std::vector<T> &v, size_t n)
{
  if (v.capacity() >= n) return;
  v.reserve(n);
#ifdef __linux__
  const uintptr_t huge = uintptr_t(2) << 20;
  uintptr_t b = reinterpret_cast<uintptr_t>(v.data()), e = b + n * sizeof(T);
  uintptr_t ab = (b + huge - 1) & ~(huge - 1), ae = e & ~(huge - 1);
  if (ae > ab) madvise(reinterpret_cast<void *>(ab), ae - ab, MADV_HUGEPAGE);
#endif
}

// resize after reserve_big (value-initialises the new elements)
template <class T> void assign_big(std::vector<T> &v, size_t n, const T &value)
{
  v.clear();
  reserve_big(v, n);
  v.assign(n, value);
}

}    // namespace bga
