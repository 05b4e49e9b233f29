// SPDX-License-Identifier: GPL-2.0-only
// A run's faults through its strain increments: detection in every frame,
// tracking, names (F1, F2, ... forethrusts and B1, B2, ... backthrusts in order
// of birth) and, with a fracture log, the fractures of each fault in each frame
// and the pooled fracture density around the faults.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "faults/fault_fractures.h"
#include "faults/fault_scan.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"
#include "io/wall_record.h"

namespace bga {

// The fractures of one band in one frame's increment.
struct BandFractures {
  int64_t near = 0, near_tensile = 0, near_shear = 0;    // within the band's half-width
  int64_t associated = 0;                                // nearest to this band, within dist_max
  double median_distance = 0.0;                          // of the associated ones [m], NaN if none
};

struct FaultHistory {
  std::vector<int64_t> begin;       // per frame: the increment's first step
  std::vector<double> wall_x;       // per frame: the moving wall [m]
  std::vector<BandFrame> frames;    // per frame: the bands, tracked
  std::vector<FaultTrack> tracks;
  std::vector<std::string> names;    // per track
  // with fractures
  std::vector<std::vector<BandFractures>> fractures;    // per frame, per band
  std::vector<int> fracture_peak;         // per track: frame of most fractures near it, -1
  std::vector<int64_t> fracture_total;    // per track: fractures near it, all frames
  DensityProfile density{1.0, 1.0};
  double cell = 0.0, halfwidth = 0.0, dist_max = 0.0;
};

// `wall` may be empty: the wall is then at the smallest particle x of each frame.
// dist_max <= 0: 15 cells. InputError if a frame's raster would exceed max_cells.
FaultHistory fault_history(const std::vector<ParticleStrainXZ> &fields,
                           const std::vector<FractureEvent> &ev, const WallRecord &wall,
                           const BandParams &band, const TrackParams &track, double dist_max,
                           int64_t max_cells);

}    // namespace bga
