// SPDX-License-Identifier: GPL-2.0-only
// The files of `bondgran-analyze faults` (doc/analysis_fractures_faults.md, outputs):
// shear_grid.<step>.csv, faults.csv, faults_summary.csv, fault_fracture_density.csv,
// summary.txt. InputError "cannot write PATH" if one cannot be written.
#pragma once
#include <string>
#include <vector>

#include "faults/fault_series.h"
#include "faults/faults.h"
#include "io/strain_dumps.h"

namespace bga {

// DIR/shear_grid.<step>.csv: the grid of one frame (header line with its geometry,
// threshold and median, then nz rows of nx values).
void write_shear_grid(const std::string &dir, const ParticleStrainXZ &frame, const StrainGrid &g,
                      const FrameFaults &faults);

// DIR/faults.csv: every tracked fault in every frame (with_fractures: the fractures of
// its strip).
void write_faults_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &frames,
                      const std::vector<std::vector<FaultActivity>> &activity, bool with_fractures);

// DIR/faults_summary.csv: one line per fault (detection, activity, its reference frame ref[t]).
void write_faults_summary_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &frames,
                              const std::vector<std::vector<FaultActivity>> &activity,
                              const std::vector<size_t> &ref, bool with_fractures);

// DIR/fault_fracture_density.csv: the density profile of every fault (fault_density_profiles).
void write_fault_density_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &frames,
                             const std::vector<size_t> &ref,
                             const std::vector<std::vector<DensityBin>> &profiles);

// DIR/summary.txt: parameters, then per frame the detection and the active faults.
void write_faults_summary_txt(const std::string &dir, const std::string &strain,
                              const std::string &column, const FaultParams &p,
                              const std::vector<ParticleStrainXZ> &frames,
                              const FaultSeries &series,
                              const std::vector<std::vector<FaultActivity>> &activity);

}    // namespace bga
