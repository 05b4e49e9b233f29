// SPDX-License-Identifier: GPL-2.0-only
// Fracture (bond-break) event statistics for bondgran-analyze.
//
// Reads the event file written by `fix bondgran/fracture`, counts new
// fractures per step interval, finds the peaks of the count series and
// correlates per-cell fracture counts with strain increments on an x-z grid.
// The methods are documented in doc/analysis_fractures_faults.md.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace bga {

// One line of a bondgran/fracture file.
struct FractureEvent {
    int64_t step = 0;
    double time = 0.0;
    int64_t id1 = 0, id2 = 0;
    int mode = 0; // 1 tensile, 2 shear
    double x = 0, y = 0, z = 0;
    double nx = 0, ny = 0, nz = 0;
    double fn = 0, fs = 0, d0 = 0, energy = 0;
};

struct FractureReadInfo {
    int header_blocks = 0;       // number of "# columns:" header lines seen
    int64_t superseded = 0;      // events dropped because a later block restarted earlier
};

// Parse a fracture file. Comment lines (first non-blank character '#') and
// blank lines are skipped anywhere. A data line must have exactly 15 fields:
// integer step, float time, integer id1 id2 mode (mode 1 or 2), 10 floats.
// Throws InputError("<name>:<line>: ...") on a malformed line.
// Restart handling: when a new header block starts and its first event has a
// step <= the last step already read, the earlier events with step >= that
// first step are dropped (they belong to a run that was restarted from an
// earlier point) and counted in info->superseded.
// The result is sorted by (step, id1, id2).
// A line longer than max_line_bytes is an InputError naming --max-line-bytes.
std::vector<FractureEvent> parse_fractures(std::istream& in, const std::string& name,
                                           FractureReadInfo* info = nullptr,
                                           size_t max_line_bytes = size_t(1) << 20);
std::vector<FractureEvent> read_fractures(const std::string& path,
                                          FractureReadInfo* info = nullptr,
                                          size_t max_line_bytes = size_t(1) << 20);

// One step interval (step_begin, step_end]. The very first interval of a
// series also contains step_begin itself (so that events at the origin step
// are counted).
struct IntervalCount {
    int64_t step_begin = 0, step_end = 0;
    int64_t total = 0, tensile = 0, shear = 0;
    double shear_share = 0.0; // shear / total, NaN when total == 0
    double energy = 0.0;      // sum of released energy
};

// A regular series of intervals: origin, origin+interval, ...
struct IntervalGrid {
    int64_t origin = 0;
    int64_t interval = 1;
    int64_t count = 0; // number of intervals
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
void check_interval_grid(const IntervalGrid& g, int64_t max_count);

// Default caps (options --max-intervals and --max-cells).
constexpr int64_t kDefaultMaxIntervals = 1000000;
constexpr int64_t kDefaultMaxCells = 4000000;

// Count events per interval of `grid` (events outside the grid are ignored).
std::vector<IntervalCount> count_per_interval(const std::vector<FractureEvent>& ev,
                                              const IntervalGrid& grid);
// Count events per explicit interval list (each (begin, end]; the first one
// also includes its begin step). Intervals must be sorted and disjoint.
std::vector<IntervalCount> count_per_interval(const std::vector<FractureEvent>& ev,
                                              const std::vector<std::pair<int64_t, int64_t>>& iv);

// Robust statistics.
double median(std::vector<double> v);            // NaN for empty input
double mad_sigma(const std::vector<double>& v);  // 1.4826 * median |v - median|

// Peak detection on a count series (see doc): a peak is an interval whose
// value is a local maximum (>= left neighbour, > right neighbour; plateaus
// are represented by their first interval) and exceeds threshold
// = median + k * sigma, sigma = 1.4826 MAD, or, when MAD is 0, 1.2533 x the
// mean absolute deviation from the median. Among peaks closer than
// `min_separation` intervals only the highest is kept (earlier wins ties).
// Each peak's extent is the maximal run of intervals above the threshold
// around it.
struct Peak {
    int64_t index = 0;       // interval index of the maximum
    double value = 0.0;
    int64_t first = 0, last = 0; // extent (interval indices, inclusive)
};
struct PeakResult {
    double median = 0, sigma = 0, threshold = 0;
    std::vector<Peak> peaks;
};
PeakResult find_peaks(const std::vector<double>& series, double k, int64_t min_separation);

// Correlation coefficients; NaN when fewer than 3 pairs or zero variance.
double pearson(const std::vector<double>& a, const std::vector<double>& b);
std::vector<double> ranks(const std::vector<double>& v); // 1-based, ties averaged
double spearman(const std::vector<double>& a, const std::vector<double>& b);

// The per-particle strain measure of one strain dump (`bondgran-analyze strain`
// output), projected on the x-z section. (Not bga::StrainField of strain.h, the
// per-cell result of compute_strain: one name per type, see doc/reliability-analysis.md.)
struct ParticleStrainXZ {
    int64_t step = 0;        // step of the later frame (end of the increment)
    std::vector<double> x, z, r, value; // r may be empty (no radius column)
    std::vector<char> valid;
    std::vector<int> type;   // atom types (layers), empty without a type column
    std::string where;       // "file F, frame K (step S)" (empty if not read from a file)
};

// Per-cell comparison of fracture counts and mean strain on an x-z grid.
struct CellCorrelation {
    int64_t n_cells = 0;      // cells with at least one valid particle
    int64_t n_fractures = 0;  // fractures falling into those cells
    double pearson = 0, spearman = 0;
    std::vector<double> counts, mean_strain; // per used cell (for pooling)
};
// Grid cells of size `cell` anchored at (x0, z0); cells without a valid
// particle are excluded; fractures outside used cells are not counted.
// At most max_cells grid cells may span the particles (InputError naming --max-cells).
CellCorrelation correlate_cells(const ParticleStrainXZ& f, const std::vector<FractureEvent>& ev,
                                double cell, double x0, double z0, int64_t max_cells = kDefaultMaxCells);

// ------------------------------------------------------------ shared I/O
// Reads the per-particle strain dumps of `strain DIR`: DIR/particles.*.dump if
// `dir_or_pattern` is a directory, else a file name or '*' pattern. Keeps x, z
// (unwrapped positions), radius (if present; finite and >= 0), `column` (InputError
// if absent) and valid (if present). Files are ordered by the step of their first
// frame; steps must increase. Lines are capped at max_line_bytes.
std::vector<ParticleStrainXZ> read_strain_fields(const std::string& dir_or_pattern,
                                                 const std::string& column,
                                                 size_t max_line_bytes = size_t(1) << 20);

// Number formatting for CSV: %.10g, "nan" for NaN.
std::string csv_num(double v);

// Command-line number parsing: UsageError naming the option on bad input.
double option_double(const std::string& opt, const std::string& value);
int64_t option_int(const std::string& opt, const std::string& value);

// Overflow-safe step arithmetic: a - b and a + b saturated to the int64 range.
int64_t sat_sub(int64_t a, int64_t b);
int64_t sat_add(int64_t a, int64_t b);
// (a - b) as a double, exact up to rounding even when a - b overflows int64.
inline double step_diff(int64_t a, int64_t b) { return static_cast<double>(static_cast<__int128>(a) - b); }

// Create directory (and parents); InputError on failure.
void make_output_dir(const std::string& dir);

} // namespace bga
