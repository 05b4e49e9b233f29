// SPDX-License-Identifier: GPL-2.0-only
// Default caps of the inputs: a file or a command line that would exceed one is an
// error naming the option that raises it (doc/reliability.md, section bondgran-analyze).
#pragma once
#include <cstddef>
#include <cstdint>

namespace bga {

// One text line (dump or fracture log), --max-line-bytes: a corrupt file cannot make
// the reader buffer gigabytes. LAMMPS rows are < 1 KB even with hundreds of columns.
constexpr size_t kDefaultMaxLineBytes = size_t(1) << 20;
// Step intervals of the fracture count series, --max-intervals.
constexpr int64_t kDefaultMaxIntervals = 1000000;
// Cells of an x-z grid (fracture/strain correlation, fault detection), --max-cells.
constexpr int64_t kDefaultMaxCells = 4000000;

}    // namespace bga
