// SPDX-License-Identifier: GPL-2.0-only
// Output files of bondgran-analyze events (doc/analysis_events.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "events/events.h"
#include "io/event_catalogue.h"

namespace bga {

// Everything the command computed, for the files and the summary.
struct EventsResult {
  std::string file, record, strain_column, stress_column, faults;
  CatalogueInfo info;
  std::vector<AEEvent> events;    // time order
  std::vector<double> strain;     // per event (NaN without a record)
  double dm = 0.1;
  double mc = 0.0;
  std::string mc_method;
  BValue b;
  int64_t window = 0, shift = 0;
  std::vector<BWindow> windows;
  std::vector<MagnitudeBin> mfd;
  // rate per interval
  struct Interval {
    int64_t step_begin = 0, step_end = 0;
    double strain_begin = 0, strain_end = 0, stress_end = 0;
    int64_t events = 0, ruptures = 0;
    double moment = 0.0;
  };
  std::vector<Interval> intervals;
  double peak_strain = 0.0, peak_stress = 0.0;    // of the stress column (NaN if none)
  // near the faults (with --faults)
  double near = 0.0;
  std::vector<double> fault_distance;    // per event (NaN without faults)
  std::vector<std::string> fault_name;
  int64_t n_near = 0, n_far = 0;
  double moment_near = 0.0, moment_far = 0.0;
  BValue b_near, b_far;
};

void write_events_files(const std::string &dir, const EventsResult &r);

}    // namespace bga
