// SPDX-License-Identifier: GPL-2.0-only
// One frame of a LAMMPS dump as the reader returns it: box, column names and the atom
// rows sorted by id.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace bga {

struct Box {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};    // lo/hi of the (untilted) box, not bounding box
  double xy = 0, xz = 0, yz = 0;
  bool triclinic = false;
  std::string bflags[3];    // e.g. "pp", "ff", "fs", "mm" (empty if the file had none)
};

struct Frame {
  int64_t step = 0;
  Box box;
  std::string source;                  // file the frame came from
  size_t index = 0;                    // 0-based frame index within `source`
  size_t line = 0;                     // line (text) or byte offset (binary) where the frame starts
  std::vector<std::string> columns;    // column names as in the file
  std::vector<int64_t> id;             // atom ids, sorted ascending
  std::vector<double> data;            // id.size() x columns.size(), row-major, rows sorted by id
  bool binary = false;                 // from a binary dump (rows are named by index, not line)
  size_t first_row_line = 0;           // text: line of the first atom row
  std::vector<size_t> row_index;       // row in the file of each sorted row (empty: same order)
  int col(const std::string &name) const;    // index or -1
  double get(size_t row, int c) const { return data[row * columns.size() + c]; }
  size_t natoms() const { return id.size(); }
  // unwrapped Cartesian positions (from xu / x+image / xsu / xs+image, triclinic aware),
  // 3 per row. Throws InputError if no coordinate triplet exists.
  std::vector<double> positions() const;
  // "file F, frame K (step S)" for error messages
  std::string where() const;
  // where() + ", line L" (text) or ", row R" (binary) of sorted row `row`
  std::string row_where(size_t row) const;
};

}    // namespace bga
