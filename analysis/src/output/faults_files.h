// SPDX-License-Identifier: GPL-2.0-only
// The files of `bondgran-analyze faults` (formats: doc/analysis_fractures_faults.md).
#pragma once

#include <string>
#include <vector>

#include "faults/fault_history.h"
#include "io/strain_dumps.h"
#include "io/wall_record.h"

namespace bga {

// frames.csv; `selected` marks the frames drawn as sections, `strain_dir` holds
// the strain.<step>.vtu files the figures read.
void write_fault_frames_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                            const FaultHistory &H, const WallRecord &wall,
                            const std::vector<char> &selected, const std::string &strain_dir);
// faults.csv (one row per fault and frame) and fault_tracks.csv (one per fault)
void write_faults_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                      const FaultHistory &H, const WallRecord &wall);
void write_fault_tracks_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                            const FaultHistory &H, const WallRecord &wall);
// with fractures: fault_fractures.csv, fault_fracture_density.csv, fault_fracture_ratio.csv
void write_fault_fracture_files(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                                const FaultHistory &H, const WallRecord &wall, double min_area);
// summary.txt
void write_faults_summary_txt(const std::string &dir, const std::string &strain,
                              const std::vector<ParticleStrainXZ> &fields, const FaultHistory &H,
                              const WallRecord &wall, const BandParams &band);

}    // namespace bga
