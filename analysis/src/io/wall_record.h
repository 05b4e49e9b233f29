// SPDX-License-Identifier: GPL-2.0-only
// The deck's record of the moving wall (inputs/sandbox/in.sandbox writes it as
// sandbox.txt): a '#' header line naming the columns, then one row per record
// step. The analysis uses the columns step, wall_x and shortening to express
// time as shortening and positions as distance from the moving wall.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bga {

struct WallRecord {
  std::vector<int64_t> step;         // increasing
  std::vector<double> wall_x;        // moving wall position [m]
  std::vector<double> shortening;    // fraction of the initial length
  bool empty() const { return step.empty(); }
  // Linear interpolation in step; clamped to the first/last record; NaN for an
  // empty record (no --wall: the shortening columns hold nan).
  double shortening_at(int64_t s) const;
  double wall_at(int64_t s) const;
  // Step of the record nearest to shortening `f` (fraction).
  int64_t step_at_shortening(double f) const;
};

// Reads FILE. InputError naming the file and line on a missing column, a bad
// number, or steps that do not increase; lines longer than max_line_bytes are refused.
WallRecord read_wall_record(const std::string &path, size_t max_line_bytes = size_t(1) << 20);

}    // namespace bga
