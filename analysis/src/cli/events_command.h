// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze events: statistics of the acoustic-emission event catalogue of
// fix bondgran/fracture (keyword events). Methods and outputs: doc/analysis_events.md.
#pragma once
#include <cmath>
#include <cstdint>
#include <string>

#include "core/limits.h"

namespace bga {

struct EventsCommandOptions {
  bool help = false;
  std::string out, file;         // --out DIR, the catalogue
  std::string record, column;    // --record FILE --column NAME (strain of each step)
  std::string stress;            // --stress-column NAME (of the record; its peak)
  std::string faults;            // --faults FILE (faults.csv of bondgran-analyze faults)
  double near = 3.0;             // --near D: an event within D of a fault is near it
  double dm = 0.1;               // --dm: magnitude bin
  double mc = std::nan("");      // --mc: completeness magnitude (default max. curvature)
  int64_t window = 0;            // --window N events per b-value window (0: chosen)
  int64_t shift = 0;             // --shift K (0: window / 4)
  int64_t intervals = 40;        // --intervals N (event rate)
  int64_t max_line = static_cast<int64_t>(kDefaultMaxLineBytes);
};

extern const char *const kEventsUsage;

// argv[0] is "events". UsageError on a bad command line.
EventsCommandOptions parse_events_options(int argc, char **argv);
// Runs the command; returns the exit status (0) or throws InputError.
int run_events(const EventsCommandOptions &opt);

}    // namespace bga
