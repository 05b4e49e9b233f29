// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze fractures: statistics of bondgran/fracture event files.
// Methods and outputs: doc/analysis_fractures_faults.md.
#pragma once
#include <cstdint>
#include <string>

#include "core/limits.h"

namespace bga {

struct FracturesCommandOptions {
  bool help = false;        // --help: print kFracturesUsage, nothing else
  std::string out, file;    // --out DIR, the fracture file
  std::string strain;       // --strain DIR (fracture/strain correlation)
  std::string wall;         // --wall FILE (the deck's wall record): shortening columns
  std::string column = "shear";
  int64_t interval = 0;       // 0: chosen (strain dump spacing, or 1/50 of the step range)
  double cell = 0;            // 0: chosen from the particle diameter
  double peak_k = 2.5;        // peaks: count > running median + peak_k x sigma
  int64_t peak_window = 9;    // running-median length [intervals], odd
  int64_t peak_gap = 1;       // intervals below the threshold inside one peak
  int64_t max_intervals = kDefaultMaxIntervals, max_cells = kDefaultMaxCells;
  int64_t max_line = static_cast<int64_t>(kDefaultMaxLineBytes);
};

extern const char *const kFracturesUsage;

// argv[0] is "fractures". UsageError on a bad command line.
FracturesCommandOptions parse_fractures_options(int argc, char **argv);
// Runs the command; returns the exit status (0) or throws InputError.
int run_fractures(const FracturesCommandOptions &opt);

}    // namespace bga
