// SPDX-License-Identifier: GPL-2.0-only
// std::FILE owned by a std::unique_ptr (closed when it goes out of scope).
#pragma once
#include <cstdio>
#include <memory>

namespace bga {

struct FileCloser {
  void operator()(std::FILE *f) const
  {
    if (f) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

}    // namespace bga
