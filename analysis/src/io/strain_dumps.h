// SPDX-License-Identifier: GPL-2.0-only
// Reader of the per-particle strain dumps written by `bondgran-analyze strain`
// (particles.<step>.dump), as x-z sections: the input of fractures/ and faults/.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/limits.h"

namespace bga {

// The per-particle strain measure of one strain dump (`bondgran-analyze strain`
// output), projected on the x-z section. (Not bga::DelaunayStrain of strain/strain.h,
// the per-cell and per-particle result of compute_strain.)
struct ParticleStrainXZ {
  int64_t step = 0;                      // step of the later frame (end of the increment)
  std::vector<double> x, z, r, value;    // r may be empty (no radius column)
  std::vector<char> valid;
  std::vector<int> type;    // atom types (the layers), empty without a type column
  std::string where;        // "file F, frame K (step S)" (empty if not read from a file)
};

// Median particle diameter (2 x median radius), or NaN without radii.
double median_diameter(const ParticleStrainXZ &f);

// Reads the per-particle strain dumps of `strain DIR`: DIR/particles.*.dump if
// `dir_or_pattern` is a directory, else a file name or '*' pattern. Keeps x, z
// (unwrapped positions), radius (if present; finite and >= 0), `column` (InputError
// if absent) and valid (if present). Files are ordered by the step of their first
// frame; steps must increase. Lines are capped at max_line_bytes.
std::vector<ParticleStrainXZ> read_strain_dumps(const std::string &dir_or_pattern,
                                                const std::string &column,
                                                size_t max_line_bytes = kDefaultMaxLineBytes);

}    // namespace bga
