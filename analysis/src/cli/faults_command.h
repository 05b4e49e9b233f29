// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze faults: shear-band (fault) detection, tracking, and fracture density
// against distance from the faults. Methods and outputs: doc/analysis_fractures_faults.md.
#pragma once
#include <cstdint>
#include <string>

#include "core/limits.h"
#include "faults/faults.h"

namespace bga {

struct FaultsCommandOptions {
  bool help = false;          // --help: print kFaultsUsage, nothing else
  std::string out, strain;    // --out DIR, --strain DIR
  std::string fractures;      // --fractures FILE (fracture density), may be empty
  std::string column = "shear";
  FaultParams params;                   // lengths 0: defaults in cells (faults/faults.h)
  double dist_bin = 0, dist_max = 0;    // 0: 1 cell, 15 cells
  int64_t max_cells = kDefaultMaxCells;
  int64_t max_line = static_cast<int64_t>(kDefaultMaxLineBytes);
};

extern const char *const kFaultsUsage;

// argv[0] is "faults". UsageError on a bad command line.
FaultsCommandOptions parse_faults_options(int argc, char **argv);
// Runs the command; returns the exit status (0) or throws InputError.
int run_faults(const FaultsCommandOptions &opt);

}    // namespace bga
