// SPDX-License-Identifier: GPL-2.0-only
// Fracture (bond-break) event statistics for bondgran-analyze fractures: new
// fractures per step interval, the peaks of the count series, and per-cell fracture
// counts correlated with strain increments on an x-z grid. The events come from
// io/fracture_log.h, the strain from io/strain_dumps.h. Methods:
// doc/analysis_fractures_faults.md.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/limits.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"

namespace bga {

// One step interval (step_begin, step_end]. The very first interval of a
// series also contains step_begin itself (so that events at the origin step
// are counted).
struct IntervalCount {
  int64_t step_begin = 0, step_end = 0;
  int64_t total = 0, tensile = 0, shear = 0;
  double shear_share = 0.0;    // shear / total, NaN when total == 0
  double energy = 0.0;         // sum of released energy
};

// A regular series of intervals: origin, origin+interval, ...
struct IntervalGrid {
  int64_t origin = 0;
  int64_t interval = 1;
  int64_t count = 0;    // number of intervals
  // Index of the interval containing `step`, or -1 if outside.
  int64_t index(int64_t step) const;
};

// Round a positive value to the nearest number of the form {1,2,2.5,5} x 10^k
// (at least 1).
int64_t nice_interval(double raw);

// Regular grid of intervals covering [first, last]: origin = floor(first /
// interval) * interval (floor division), enough intervals to contain `last`.
// Overflow-safe: InputError if the grid would begin before INT64_MIN or end after
// INT64_MAX, or hold more than max_count intervals (the message names --max-intervals).
IntervalGrid make_interval_grid(int64_t first, int64_t last, int64_t interval,
                                int64_t max_count = INT64_MAX);
// Checks a grid (origin, interval, count) fits: InputError as above.
void check_interval_grid(const IntervalGrid &g, int64_t max_count);

// The intervals of the count series, and how their length was chosen:
//   interval > 0                given: a grid from make_interval_grid over the events and
//                               the strain dumps (from the first dump step - interval)
//   else, >= 2 dump steps       "strain dump spacing": their median spacing, the
//                               intervals ending at the dump steps
//   else                        "1/50 of the step range", rounded by nice_interval
// InputError (naming --max-intervals) beyond max_intervals or the int64 step range.
struct IntervalChoice {
  IntervalGrid grid;
  std::string source;    // "given", "strain dump spacing" or "1/50 of the step range"
};
IntervalChoice choose_intervals(const std::vector<FractureEvent> &ev,
                                const std::vector<int64_t> &dump_steps, int64_t interval,
                                int64_t max_intervals);

// Count events per interval of `grid` (events outside the grid are ignored).
std::vector<IntervalCount> count_per_interval(const std::vector<FractureEvent> &ev,
                                              const IntervalGrid &grid);
// Count events per explicit interval list (each (begin, end]; the first one
// also includes its begin step). Intervals must be sorted and disjoint.
std::vector<IntervalCount> count_per_interval(const std::vector<FractureEvent> &ev,
                                              const std::vector<std::pair<int64_t, int64_t>> &iv);

// Per-cell comparison of fracture counts and mean strain on an x-z grid.
struct CellCorrelation {
  int64_t n_cells = 0;        // cells with at least one valid particle
  int64_t n_fractures = 0;    // fractures falling into those cells
  double pearson = 0, spearman = 0;
  std::vector<double> counts, mean_strain;    // per used cell (for pooling)
};
// Grid cells of size `cell` anchored at (x0, z0); cells without a valid
// particle are excluded; fractures outside used cells are not counted.
// At most max_cells grid cells may span the particles (InputError naming --max-cells).
CellCorrelation correlate_cells(const ParticleStrainXZ &f, const std::vector<FractureEvent> &ev,
                                double cell, double x0, double z0,
                                int64_t max_cells = kDefaultMaxCells);

// The correlation for every strain increment (begin, end]: begin is the previous
// dump's step, for the first dump end - interval. The grid is anchored at the minimum x
// and z over all dumps; cell <= 0 takes 4 x the median particle diameter of the first
// dump (or its x extent / 100 without radii, or 1).
struct IncrementCorrelation {
  int64_t begin = 0, end = 0;
  CellCorrelation cells;
};
struct StrainCorrelation {
  double cell = 0;    // the cell size used
  std::vector<IncrementCorrelation> increments;
  double pearson = 0, spearman = 0;    // pooled over all increments' cells
};
StrainCorrelation correlate_increments(const std::vector<ParticleStrainXZ> &dumps,
                                       const std::vector<FractureEvent> &ev, int64_t interval,
                                       double cell, int64_t max_cells = kDefaultMaxCells);

}    // namespace bga
