// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze strain: Delaunay strain (increments or cumulative) between dump frames.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/limits.h"
#include "strain/strain.h"

namespace bga {

struct StrainCommandOptions {
  bool help = false;          // --help: print kStrainUsage, nothing else
  bool cumulative = false;    // else increments between consecutive frames
  bool have_reference = false;
  int64_t reference = 0;    // --reference STEP (with --cumulative)
  bool two_d = false, all_cells = false, vtu = true, green_lagrange = false, quiet = false;
  bool any_order = false;
  size_t max_line = kDefaultMaxLineBytes;
  int every = 1;
  int threads = 0;        // 0: hardware concurrency
  StrainParams params;    // alpha, min_quality, exclude_types
  std::string out;
  std::vector<std::string> dumps;
  std::vector<std::string> bin_columns;
};

extern const char *const kStrainUsage;

// argv[0] is "strain". UsageError on a bad command line.
StrainCommandOptions parse_strain_options(int argc, char **argv);
// Runs the command; returns the exit status (0) or throws InputError.
int run_strain(const StrainCommandOptions &opt);

}    // namespace bga
