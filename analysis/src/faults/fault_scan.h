// SPDX-License-Identifier: GPL-2.0-only
// Faults as localised shear bands on the x-z section of a quasi-2D sandbox:
// detection by a line scan over the shear-strain increment (ridge test against
// both flanks), refinement, throw from the layering, activity, and tracking
// through the frames with birth and death. Method: doc/analysis_fractures_faults.md,
// "Faults".
//
// Conventions: x along the shortening, z up, the moving wall at the low-x end
// pushing toward +x. A forethrust dips toward the moving wall (its trace rises
// toward +x from the detachment), a backthrust dips away from it (rises toward -x).
#pragma once

#include <cstdint>
#include <vector>

namespace bga {

struct ParticleStrainXZ;

struct BandParams {
  double cell = 0.0;        // raster cell [m]; 0: 1.25 x the median particle diameter
  double min_dip = 15.0;    // dips scanned [deg]: flatter bands are the detachment
  double max_dip = 75.0;
  double dip_step = 1.0;
  double k_sigma = 2.0;         // ridge sample: value > median + k_sigma x robust sigma
  double contrast = 1.2;        // ... and > contrast x the larger of the two flanks
  double flank = 3.0;           // flank offset across the band [cells]
  double min_fraction = 0.6;    // ridge samples / samples from the detachment to the tip
  double min_contrast = 0.0;    // mean excess over the flanks along the trace / robust sigma
  int min_run = 3;              // ridge samples count only in runs of at least this many
  double min_height = 0.4;      // tip height above the detachment / local layer thickness
  double separation = 4.0;      // same-polarity traces closer than this (median) are one [cells]
  double halfwidth = 2.0;       // strip half-width for refinement and activity [cells]
  double smooth = 0.7;          // Gaussian smoothing of the raster [cells]
};

// One fault in one frame. The trace is the segment from the floor point
// (x_floor, z_floor) on the detachment to the tip, along the unit vector (ux, uz),
// uz > 0; it lies inside the material by construction.
struct Band {
  int polarity = 0;    // +1 forethrust, -1 backthrust
  double dip = 0.0;    // [deg]
  double x_floor = 0.0, z_floor = 0.0;
  double ux = 0.0, uz = 1.0;
  double length = 0.0;    // floor point to tip [m]
  double x_tip = 0.0, z_tip = 0.0;
  double ridge_fraction = 0.0;
  double score = 0.0;        // integrated excess over the flanks along the trace [strain x m]
  double contrast = 0.0;     // score / length / the frame's robust sigma
  double activity = 0.0;     // the band strip's share of the frame's shear (volume weighted)
  double throw_v = 0.0;      // throw: height of the layer interfaces in the hanging wall minus
                             // in the footwall, beside the trace (median over interfaces) [m]
  double dip_slip = 0.0;     // throw / sin(dip): the offset along the trace [m], + = thrust sense
  int interfaces = 0;        // layer interfaces the offset was measured on (0: no throw)
  double dist_wall = 0.0;    // x_floor minus the moving wall's position [m]
  int track = -1;            // fault id after tracking (0-based), -1 before
  // signed distance (> 0 above the trace, the hanging wall) and position along it
  double distance(double x, double z) const;
  double along(double x, double z) const;
};

struct BandFrame {
  int64_t step = 0;
  double cell = 0.0, median = 0.0, sigma = 0.0, threshold = 0.0, z_floor = 0.0;
  int candidates = 0;         // lines that passed the ridge test before suppression
  std::vector<Band> bands;    // by decreasing score
};

// The raster cell of a frame: p.cell, else 1.25 x its median particle diameter
// (NaN without a radius column: detect_bands then uses 1/200 of the x extent).
double band_cell(const ParticleStrainXZ &f, const BandParams &p);

// Detects the faults of one frame. f.type (may be empty: no throw) holds the
// particles' layers (atom types, increasing upward).
BandFrame detect_bands(const ParticleStrainXZ &f, const BandParams &p);

// Tracking. A band continues a track of the same polarity last seen at most
// `max_gap` frames before, if its floor point moved by at most `dx` either in
// the lab or relative to the moving wall (a forethrust's floor point stays with
// the foreland, a backthrust's rides with the hinterland) and its dip by at
// most `ddip`; matches are made greedily by cost, best first.
struct TrackParams {
  double dx = 0.0;       // [m]; 0: 8 cells
  double ddip = 10.0;    // [deg]
  int max_gap = 1;
};

struct FaultTrack {
  int id = 0;
  int polarity = 0;
  int birth_frame = 0, death_frame = 0;    // indices into the frames passed to track()
  int64_t birth_step = 0, death_step = 0;
  int frames = 0;    // frames in which it was detected
  Band last;         // geometry at its last detection
  double peak_activity = 0.0;
  int peak_frame = 0;
  double max_throw = 0.0;
};

// Assigns band.track for the bands of frame `frame` and updates `tracks`.
void track_bands(std::vector<FaultTrack> &tracks, BandFrame &fr, int frame, const TrackParams &p);

}    // namespace bga
