// SPDX-License-Identifier: GPL-2.0-only
// The files of `bondgran-analyze fractures` (doc/analysis_fractures_faults.md, outputs):
// fractures_per_interval.csv, peaks.csv, fracture_events.csv,
// fracture_strain_correlation.csv, fracture_strain_cells.csv, summary.txt.
// InputError "cannot write PATH" if one cannot be written.
#pragma once
#include <string>
#include <vector>

#include "fractures/fracture_peaks.h"
#include "fractures/fractures.h"
#include "io/fracture_log.h"
#include "io/wall_record.h"

namespace bga {

// DIR/fractures_per_interval.csv: counts, cumulative count and peak number per interval.
void write_fracture_counts(const std::string &dir, const std::vector<IntervalCount> &counts,
                           const DetrendedPeaks &peaks, const WallRecord &wall);
// DIR/peaks.csv: each peak, its extent and the threshold.
void write_fracture_peaks(const std::string &dir, const std::vector<IntervalCount> &counts,
                          const DetrendedPeaks &peaks, const WallRecord &wall);
// DIR/fracture_events.csv: each event with its interval index in `grid`.
void write_fracture_events(const std::string &dir, const std::vector<FractureEvent> &ev,
                           const IntervalGrid &grid, const WallRecord &wall);
// DIR/fracture_strain_correlation.csv (one line per increment) and
// DIR/fracture_strain_cells.csv (one line per used cell).
void write_fracture_strain_correlation(const std::string &dir, const StrainCorrelation &corr,
                                       const WallRecord &wall);

// What summary.txt reports.
struct FracturesSummary {
  std::string file;    // the fracture file
  FractureReadInfo info;
  IntervalChoice intervals;
  double peak_k = 0;
  int64_t peak_window = 0, peak_gap = 0;
  std::string column;         // the strain measure correlated
  size_t strain_dumps = 0;    // 0: no correlation
};
// DIR/summary.txt.
void write_fractures_summary(const std::string &dir, const FracturesSummary &s,
                             const std::vector<FractureEvent> &ev,
                             const std::vector<IntervalCount> &counts, const DetrendedPeaks &peaks,
                             const StrainCorrelation &corr);

}    // namespace bga
