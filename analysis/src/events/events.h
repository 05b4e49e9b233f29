// SPDX-License-Identifier: GPL-2.0-only
// Statistics of acoustic-emission magnitudes (bondgran-analyze events): the
// magnitude-frequency distribution, the completeness magnitude by maximum curvature,
// the maximum-likelihood b-value with its uncertainties, b-values over sliding
// windows of events, event rates per interval and the distance of events from
// fault segments. Methods: doc/analysis_events.md.
#pragma once

#include <cstdint>
#include <vector>

namespace bga {

// Magnitudes rounded to bins of width dm centred on multiples of dm (a catalogue's
// magnitude resolution): round(m / dm) * dm.
double bin_magnitude(double m, double dm);

struct MagnitudeBin {
  double m = 0.0;            // bin centre
  int64_t count = 0;         // events in [m - dm/2, m + dm/2)
  int64_t cumulative = 0;    // events with magnitude >= m - dm/2
};
// Bins from the smallest to the largest magnitude (every bin, empty ones too).
std::vector<MagnitudeBin> magnitude_frequency(const std::vector<double> &mags, double dm);

// Maximum curvature (Wiemer & Wyss 2000): the centre of the most populated bin of the
// non-cumulative distribution (the smaller on a tie); NaN without magnitudes.
double completeness_max_curvature(const std::vector<double> &mags, double dm);

struct BValue {
  int64_t n = 0;                // events with binned magnitude >= mc
  double mc = 0.0;              // completeness magnitude used
  double mean = 0.0;            // mean binned magnitude of those
  double b = 0.0;               // Aki (1965) with Utsu's bin correction
  double err_aki = 0.0;         // b / sqrt(n)
  double err_shi_bolt = 0.0;    // Shi & Bolt (1982)
  double a = 0.0;               // log10 N(>= mc) + b mc
  bool ok = false;              // n >= 2 and mean above mc - dm/2
};
// b = log10(e) / (mean(M) - (mc - dm/2)) over the binned magnitudes M >= mc
// (Aki 1965; Utsu 1965 for binned magnitudes);
// sigma_Shi&Bolt = 2.30 b^2 sqrt(sum (M - mean)^2 / (n (n - 1))).
BValue b_value(const std::vector<double> &mags, double mc, double dm);

struct BWindow {
  int64_t first = 0, last = 0;    // indices (in the time order) of the window's events
  int64_t median = 0;             // index of its middle event
  int64_t step_first = 0, step_last = 0;
  int64_t step_median = 0;
  BValue b;
};
// Windows of `size` consecutive events with magnitude >= mc (time order), moved by
// `shift` events; each window's b-value at the common mc.
std::vector<BWindow> b_value_windows(const std::vector<int64_t> &steps,
                                     const std::vector<double> &mags, double mc, double dm,
                                     int64_t size, int64_t shift);

// Distance from point (x, z) to the segment (x0, z0)-(x1, z1).
double segment_distance(double x, double z, double x0, double z0, double x1, double z1);

}    // namespace bga
