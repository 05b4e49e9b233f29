// SPDX-License-Identifier: GPL-2.0-only
#include "strain/strain_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/errors.h"

namespace bga {

void load_strain_frame(StrainFrame &s, bool need_types)
{
  const Frame &f = s.frame;
  s.pos = f.positions();
  double m = 0;
  for (double v : s.pos) m = std::max(m, std::fabs(v));
  if (m > kMaxCoordinate) {
    size_t k = 0;
    while (std::fabs(s.pos[k]) <= kMaxCoordinate) ++k;
    char v[40];
    std::snprintf(v, sizeof v, "%g", s.pos[k]);
    throw InputError(
        f.row_where(k / 3) + ": coordinate " + "xyz"[k % 3] + " = " + v + " of atom " +
        std::to_string(f.id[k / 3]) + " (column " + "xyz"[k % 3] +
        " or the columns it is computed from) is too large: |coordinates| above 1e100 would make "
        "the cell volumes (~ length^3) non-finite");
  }
  s.radius.clear();
  s.type.clear();
  int cr = f.col("radius"), cd = f.col("diameter"), ct = f.col("type");
  if (cr >= 0 || cd >= 0) {
    s.radius.resize(f.natoms());
    for (size_t i = 0; i < f.natoms(); ++i) {
      double r = cr >= 0 ? f.get(i, cr) : 0.5 * f.get(i, cd);
      if (!std::isfinite(r) || r < 0 || r > kMaxCoordinate)
        throw InputError(f.row_where(i) + ": bad radius of atom " + std::to_string(f.id[i]) +
                         " in column " + (cr >= 0 ? "radius" : "diameter"));
      s.radius[i] = r;
    }
  }
  if (ct >= 0) {
    s.type.resize(f.natoms());
    // (the reader checked that the type column holds int32 integers)
    for (size_t i = 0; i < f.natoms(); ++i) s.type[i] = static_cast<int32_t>(f.get(i, ct));
  } else if (need_types) {
    throw InputError(f.where() + ": --exclude-types given but the dump has no 'type' column");
  }
  if (f.natoms() > static_cast<size_t>(INT32_MAX)) throw InputError(f.where() + ": too many atoms");
}

}    // namespace bga
