// SPDX-License-Identifier: GPL-2.0-only
// Fault (localised shear band) detection, fitting and tracking on the x-z
// section of a quasi-2D sandbox, and fracture density against distance from
// a fault. Methods: doc/analysis_fractures_faults.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/limits.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"

namespace bga {

// Parameters. Lengths given as 0 take the documented default in units of the
// grid cell (which itself defaults to 2 x the median particle diameter).
struct FaultParams {
  double cell = 0.0;            // grid cell size h
  double k = 3.0;               // hot cell: mean > median + k * sigma (robust, over cells)
  int min_cells = 6;            // minimum cells of a fault segment
  double min_length = 0.0;      // minimum segment length (default 5 h)
  double min_dip = 10.0;        // flatter segments (e.g. the basal detachment) are not faults
  double halfwidth = 0.0;       // half-width of the strip a fault occupies (default 2 h)
  int max_segments = 6;         // segments extracted per connected component
  double merge_dip = 5.0;       // collinear merge: dip difference [deg]
  double merge_gap = 0.0;       // collinear merge: along-line gap (default 4 h)
  double track_dx = 0.0;        // tracking: max change of x_floor (default 5 h)
  double track_dip = 10.0;      // tracking: max change of dip [deg]
  double active_ratio = 2.0;    // active: shear share >= ratio x volume share of its strip
};

// Regular x-z grid of per-cell mean values of the strain measure (NaN = no valid
// particle).
struct StrainGrid {
  double x0 = 0, z0 = 0, h = 1;
  double x1 = 0, z1 = 0;    // maximum x and z of the particle centres
  int nx = 0, nz = 0;
  std::vector<double> value;    // nz rows of nx, value[iz * nx + ix]
  std::vector<int> n;           // particles per cell
  double cx(int ix) const { return x0 + (ix + 0.5) * h; }
  double cz(int iz) const { return z0 + (iz + 0.5) * h; }
};

// Grid covering the particles of `f` with cells of size h anchored at the
// minimum x and z of the particle centres.
// InputError (naming --max-cells) if the grid would have more than max_cells cells.
StrainGrid rasterise(const ParticleStrainXZ &f, double h, int64_t max_cells = kDefaultMaxCells);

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

struct FaultSegment {
  FaultLine line;
  double weight = 0.0;    // sum of cell excess (value - median) of its cells
  int ncells = 0;
  int component = -1;        // connected component of hot cells it came from
  std::vector<int> cells;    // cell indices (iz * nx + ix)
};

struct FrameFaults {
  double median = 0, sigma = 0, threshold = 0;
  double z_floor = 0;
  int hot_cells = 0, components = 0, rejected_flat = 0;
  std::vector<FaultSegment> segments;
};

// Effective parameters (defaults resolved) for cell size h.
FaultParams resolve_params(const FaultParams &p, double h);

// Detect the faults of one frame on grid `g` (see the doc for the method).
// z_floor: the minimum z of the particle centres (x_floor is measured there).
FrameFaults detect_faults(const StrainGrid &g, double z_floor, const FaultParams &p);

// Weighted least-squares line through points. x_on_z: regress x on z (used
// for steep lines: unbiased for bands bounded by horizontal surfaces); else z
// on x. The result is anchored at z = z_floor. Returns false if degenerate.
bool fit_line(const std::vector<double> &x, const std::vector<double> &z,
              const std::vector<double> &w, bool x_on_z, double z_floor, FaultLine &out);

// ---------------------------------------------------------------- tracking
struct TrackState {
  int id = 0;
  FaultLine line;    // last detected geometry
  int64_t first_step = 0, last_step = 0;
};

// Matches segments of one frame to existing tracks (greedy by normalised
// distance in x_floor and dip, same dip direction), creating new tracks for
// unmatched segments. Returns for each segment the track id.
std::vector<int> match_tracks(std::vector<TrackState> &tracks,
                              const std::vector<FaultSegment> &segs, int64_t step,
                              const FaultParams &p);

// Shear share of a strip |d| <= halfwidth, t in [tmin - pad, tmax + pad]:
// share = sum w_i s_i / sum w_i s_i (all valid particles), vol_share = same
// with s_i = 1; weights w_i = r_i^3 (1 without radii).
struct StripShare {
  double share = 0, vol_share = 0;
};
StripShare strip_share(const ParticleStrainXZ &f, const FaultLine &L, double halfwidth, double pad);

// ---------------------------------------------------------------- density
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

struct DensityBin {
  double d_lo = 0, d_hi = 0;
  int64_t count = 0, count_hw = 0, count_fw = 0;
  double area = 0, area_hw = 0, area_fw = 0;
  double density() const;
  double density_hw() const;
  double density_fw() const;
};
// Fractures (x, z) against |distance| from L, bins of width `bin` up to dmax,
// only fractures with t in [tmin, tmax]; hanging wall = d > 0.
std::vector<DensityBin> density_profile(const FaultLine &L, const std::vector<FractureEvent> &ev,
                                        double bin, double dmax, const MaterialColumns &m);

}    // namespace bga
