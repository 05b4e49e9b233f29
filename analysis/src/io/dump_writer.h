// SPDX-License-Identifier: GPL-2.0-only
// Writer of LAMMPS-style text dumps (readable by OVITO, LAMMPS tools and DumpReader).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "io/frame.h"

namespace bga {

struct DumpColumn {
  std::string name;
  const double *data = nullptr;    // value of row i at data[i * stride]
  size_t stride = 1;
  bool integer = false;    // print as an integer
  int digits = 10;         // significant digits of non-integer values
};

// Writes one frame "ITEM: TIMESTEP ... ITEM: ATOMS id <columns>" (ids first).
// Rows are formatted in blocks by `threads` threads and written in order (the file
// does not depend on the thread count).
// Throws InputError (naming the path) if the file cannot be written.
void write_text_dump(const std::string &path, int64_t step, const Box &box,
                     const std::vector<int64_t> &ids, const std::vector<DumpColumn> &cols,
                     int threads = 1);

}    // namespace bga
