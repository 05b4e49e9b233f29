// SPDX-License-Identifier: GPL-2.0-only
// Reader of the bond-break event file written by `fix bondgran/fracture`.
#pragma once
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/limits.h"

namespace bga {

// One line of a bondgran/fracture file.
struct FractureEvent {
  int64_t step = 0;
  double time = 0.0;
  int64_t id1 = 0, id2 = 0;
  static constexpr int kTensile = 1, kShear = 2;
  int mode = 0;    // kTensile or kShear
  double x = 0, y = 0, z = 0;
  double nx = 0, ny = 0, nz = 0;
  double fn = 0, fs = 0, d0 = 0, energy = 0;
};

struct FractureReadInfo {
  int header_blocks = 0;     // number of "# columns:" header lines seen
  int64_t superseded = 0;    // events dropped because a later block restarted earlier
};

// Parse a fracture file. Comment lines (first non-blank character '#') and
// blank lines are skipped anywhere. A data line must have exactly 15 fields:
// integer step, float time, integer id1 id2 mode (mode 1 or 2), 10 floats.
// Throws InputError("<name>:<line>: ...") on a malformed line.
// Restart handling: when a new header block starts and its first event has a
// step <= the last step already read, the earlier events with step >= that
// first step are dropped (they belong to a run that was restarted from an
// earlier point) and counted in info->superseded.
// The result is sorted by (step, id1, id2).
// A line longer than max_line_bytes is an InputError naming --max-line-bytes.
std::vector<FractureEvent> parse_fractures(std::istream &in, const std::string &name,
                                           FractureReadInfo *info = nullptr,
                                           size_t max_line_bytes = kDefaultMaxLineBytes);
std::vector<FractureEvent> read_fractures(const std::string &path, FractureReadInfo *info = nullptr,
                                          size_t max_line_bytes = kDefaultMaxLineBytes);

}    // namespace bga
