// SPDX-License-Identifier: GPL-2.0-only
// Reader of the strain command's particle dumps. See strain_dumps.h.
#include "io/strain_dumps.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include "core/errors.h"
#include "core/format.h"
#include "core/statistics.h"
#include "io/dump_reader.h"

namespace bga {

std::vector<ParticleStrainXZ> read_strain_dumps(const std::string &dir_or_pattern,
                                                const std::string &column, size_t max_line_bytes)
{
  std::string pat = dir_or_pattern;
  std::error_code ec;
  if (std::filesystem::is_directory(dir_or_pattern, ec)) pat = dir_or_pattern + "/particles.*.dump";
  DumpReader rd({pat}, true);
  rd.set_max_line_bytes(max_line_bytes);
  rd.sort_files_by_first_step();
  std::vector<ParticleStrainXZ> out;
  Frame f;
  while (rd.next(f)) {
    ParticleStrainXZ s;
    s.step = f.step;
    s.where = f.where();
    int cv = f.col(column);
    if (cv < 0)
      throw InputError(f.where() + ": no column '" + column + "' (is this a strain dump?)");
    int cr = f.col("radius");
    int cval = f.col("valid");
    int ctype = f.col("type");
    std::vector<double> pos = f.positions();
    const size_t n = f.natoms();
    s.x.resize(n);
    s.z.resize(n);
    s.value.resize(n);
    if (cr >= 0) s.r.resize(n);
    if (cval >= 0) s.valid.resize(n);
    if (ctype >= 0) s.type.resize(n);
    for (size_t i = 0; i < n; ++i) {
      s.x[i] = pos[3 * i];
      s.z[i] = pos[3 * i + 2];
      s.value[i] = f.get(i, cv);
      // the strain command writes values in the float range; NaN marks no value
      if (std::fabs(s.value[i]) > 3.4028234663852886e38)
        throw InputError(f.row_where(i) + ": strain value " + csv_num(s.value[i]) + " in column " +
                         column + " is out of range (|value| <= 3.4e38)");
      if (cr >= 0) {
        s.r[i] = f.get(i, cr);
        if (!(s.r[i] >= 0 && s.r[i] <= 1e100))
          throw InputError(f.row_where(i) + ": bad radius " + csv_num(s.r[i]) +
                           " in column radius");
      }
      if (cval >= 0) s.valid[i] = f.get(i, cval) != 0.0 && std::isfinite(s.value[i]);
      if (ctype >= 0) {
        double t = f.get(i, ctype);
        if (!(t >= 0 && t <= 1e9 && t == std::floor(t)))
          throw InputError(f.row_where(i) + ": bad atom type " + csv_num(t) + " in column type");
        s.type[i] = static_cast<int>(t);
      }
    }
    if (!out.empty() && s.step <= out.back().step)
      throw InputError(f.where() + ": strain dump steps are not increasing");
    out.push_back(std::move(s));
  }
  if (out.empty()) throw InputError("no strain frames in " + dir_or_pattern);
  return out;
}

double median_diameter(const ParticleStrainXZ &f)
{
  if (f.r.empty()) return std::numeric_limits<double>::quiet_NaN();
  return 2.0 * median(f.r);
}

}    // namespace bga
