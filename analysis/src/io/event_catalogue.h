// SPDX-License-Identifier: GPL-2.0-only
// Readers of the acoustic-emission analysis: the event catalogue of fix
// bondgran/fracture (keyword events; format in doc/fix_bondgran_fracture.rst), a
// step series of a deck's record file (a '# step ...' header line naming the
// columns, as the triaxial ${out}.txt and the sandbox's sandbox.txt), and the
// fault segments of 'bondgran-analyze faults' (faults.csv).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bga {

// One line of the catalogue.
struct AEEvent {
  int64_t step = 0;     // of the first rupture
  double time = 0.0;    // of the first rupture
  double x = 0, y = 0, z = 0;
  double mw = 0.0, m0 = 0.0;
  double m[6] = {0, 0, 0, 0, 0, 0};    // Mxx Myy Mzz Mxy Mxz Myz
  int64_t nbreaks = 0;
  double tensile = 0, shear = 0, iso = 0, dc = 0, clvd = 0, duration = 0;
  int64_t closed = 0;
};

struct CatalogueInfo {
  size_t blocks = 0;    // '# columns:' header lines (a restarted run appends one)
  std::string units;    // of the first header line, "" if absent
};

// InputError naming the file and line on a missing column, a bad number or no events.
std::vector<AEEvent> read_event_catalogue(const std::string &path, CatalogueInfo *info,
                                          size_t max_line_bytes = size_t(1) << 20);

// A column of a record file against step.
struct StepSeries {
  std::string name;
  std::vector<int64_t> step;    // increasing
  std::vector<double> value;
  bool empty() const { return step.empty(); }
  // linear interpolation in step, clamped; NaN when empty
  double at(int64_t s) const;
};

// The first '#' line whose first name is "step" names the columns; rows with a step
// not above the previous one (a restarted record) replace the later rows.
StepSeries read_step_series(const std::string &path, const std::string &column,
                            size_t max_line_bytes = size_t(1) << 20);

// One fault of one frame of faults.csv: the segment from its floor point to its tip.
struct FaultSegment {
  int64_t step = 0;
  std::string fault;
  double x0 = 0, z0 = 0, x1 = 0, z1 = 0;
};
std::vector<FaultSegment> read_fault_segments(const std::string &path,
                                              size_t max_line_bytes = size_t(1) << 20);

}    // namespace bga
