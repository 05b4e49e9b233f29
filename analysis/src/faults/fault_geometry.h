// SPDX-License-Identifier: GPL-2.0-only
// Geometry of a straight fault trace on the x-z section and of the material it
// cuts: signed distance and position along the trace, the material as columns,
// and the exact area of a strip beside a trace inside the material (for
// fracture density against distance from a fault). Detection: faults/fault_scan.h.
#pragma once

#include <cstdint>
#include <vector>

#include "core/limits.h"
#include "io/strain_dumps.h"

namespace bga {

// A straight fault on the x-z section. The line passes through
// (x_floor, z_floor) with unit direction (ux, uz), uz >= 0 (pointing up).
// Its extent is t in [tmin, tmax] (distance along the line from the floor point).
struct FaultLine {
  double x_floor = 0, z_floor = 0;
  double ux = 0, uz = 1;
  double tmin = 0, tmax = 0;
  double dip_deg() const;    // positive angle from horizontal, 0..90
  int dip_dir() const;       // -1: dips toward -x (the line rises toward +x); +1: toward +x
  double length() const { return tmax - tmin; }
  // signed perpendicular distance (> 0 on the hanging-wall side, i.e. above
  // the line) and position along the line
  double distance(double x, double z) const;
  double along(double x, double z) const;
};

// Material region of a frame as columns of width h: column c covers
// x in [x0 + c h, x0 + (c+1) h], z in [zbot, top[c]] (top NaN = empty).
struct MaterialColumns {
  double x0 = 0, h = 1, zbot = 0;
  std::vector<double> top;
};
MaterialColumns material_columns(const ParticleStrainXZ &f, double h,
                                 int64_t max_cells = kDefaultMaxCells);

// Area of the region {t in [tmin, tmax], d in [d0, d1]} (d signed, see
// FaultLine::distance) intersected with the material (exact polygon clipping).
double strip_area(const FaultLine &L, double d0, double d1, const MaterialColumns &m);

}    // namespace bga
