// SPDX-License-Identifier: GPL-2.0-only
// Faults over a series of strain increments: detection and tracking frame by frame,
// then the activity of every tracked fault in every frame (bondgran-analyze faults).
// Methods: doc/analysis_fractures_faults.md.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "faults/faults.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"

namespace bga {

// Grid cell when none is given: 2 x the median particle diameter of the first frame,
// or its x extent / 200 without radii. InputError if neither is positive.
double default_fault_cell(const ParticleStrainXZ &first);

// Begin step of each increment (begin, end = frame step]: the previous frame's step,
// for the first frame its step minus the median spacing of the frames (INT64_MIN for a
// single frame).
std::vector<int64_t> increment_begins(const std::vector<ParticleStrainXZ> &frames);

// Detected faults of each frame and the tracks joining them.
struct FaultSeries {
  std::vector<FrameFaults> frames;        // per frame
  std::vector<std::vector<int>> track;    // per frame and segment: its track id (1-based)
  std::vector<TrackState> tracks;         // track id - 1
};

// Pass 1: each frame rasterised with cells of p.cell (InputError naming --max-cells
// beyond max_cells), its faults detected and matched to the tracks. on_grid (if set)
// sees every frame's grid and result as it is made.
using GridObserver = std::function<void(const ParticleStrainXZ &frame, const StrainGrid &grid,
                                        const FrameFaults &faults)>;
FaultSeries detect_fault_series(const std::vector<ParticleStrainXZ> &frames, const FaultParams &p,
                                int64_t max_cells, const GridObserver &on_grid = nullptr);

// One tracked fault in one frame.
struct FaultActivity {
  FaultLine line;    // detected in this frame, else from the nearest frame that has it
  bool detected = false;
  StripShare share;            // of its strip (half-width p.halfwidth, padded by half a cell)
  double concentration = 0;    // share / vol_share (NaN without volume)
  bool active = false;         // concentration >= p.active_ratio
  bool dominant = false;       // the largest positive share of the frame
  int64_t fractures = 0;       // fractures of the increment in its strip
};

// Pass 2: activity[k][t] of track t in frame k. ev sorted by step; begin from
// increment_begins.
std::vector<std::vector<FaultActivity>> fault_activity(const FaultSeries &s,
                                                       const std::vector<ParticleStrainXZ> &frames,
                                                       const std::vector<FractureEvent> &ev,
                                                       const std::vector<int64_t> &begin,
                                                       const FaultParams &p);

// Per track, the frame of its largest shear share (the reference of its summary and of
// its fracture density profile; the earliest on ties).
std::vector<size_t> reference_frames(const std::vector<std::vector<FaultActivity>> &activity,
                                     size_t ntracks);

// Per track, the density of fractures (ev) against distance from its line in its
// reference frame ref[t]: bins of width `bin` up to dmax, the material of that frame as
// columns of width p.cell.
std::vector<std::vector<DensityBin>>
fault_density_profiles(const std::vector<ParticleStrainXZ> &frames,
                       const std::vector<std::vector<FaultActivity>> &activity,
                       const std::vector<size_t> &ref, const std::vector<FractureEvent> &ev,
                       double bin, double dmax, const FaultParams &p, int64_t max_cells);

}    // namespace bga
