// SPDX-License-Identifier: GPL-2.0-only
// One dump frame as the strain computation uses it: the frame and its unwrapped
// positions, radii and types, checked.
#pragma once
#include <cstdint>
#include <vector>

#include "io/frame.h"

namespace bga {

struct StrainFrame {
  Frame frame;
  std::vector<double> pos;       // unwrapped positions, 3 per row
  std::vector<double> radius;    // empty if no radius (or diameter) column
  std::vector<int32_t> type;     // empty if no type column
};

// Largest accepted |coordinate|: cell volumes (~ length^3, up to (2e100)^3 = 8e300) and
// every product of the strain computation stay finite doubles.
constexpr double kMaxCoordinate = 1e100;

// Fills pos, radius and type of s from s.frame. InputError for a coordinate or radius
// beyond kMaxCoordinate, a bad radius, too many atoms, or (need_types) no type column.
void load_strain_frame(StrainFrame &s, bool need_types);

}    // namespace bga
