// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze faults: the command line and the run.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/limits.h"
#include "faults/fault_scan.h"

namespace bga {

struct FaultsCommandOptions {
  bool help = false;          // --help: print kFaultsUsage, nothing else
  std::string out, strain;    // --out DIR, --strain DIR
  std::string fractures;      // --fractures FILE, may be empty
  std::string wall;           // --wall FILE (the deck's wall record), may be empty
  std::string column = "shear";
  BandParams band;
  TrackParams track;
  double dist_max = 0, min_area = 0;    // 0: 15 cells, 50 cells^2
  std::vector<double> at;               // --at-shortening, as fractions
  int64_t max_cells = kDefaultMaxCells;
  int64_t max_line = static_cast<int64_t>(kDefaultMaxLineBytes);
  bool plots = true;
};

extern const char *const kFaultsUsage;

FaultsCommandOptions parse_faults_options(int argc, char **argv);
int run_faults(const FaultsCommandOptions &opt);

}    // namespace bga
