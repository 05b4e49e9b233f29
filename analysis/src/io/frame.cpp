// SPDX-License-Identifier: GPL-2.0-only
// Frame: column look-up, error locations and unwrapped positions. See frame.h.
#include "io/frame.h"

#include <cmath>
#include <cstdio>

#include "core/errors.h"

namespace bga {

int Frame::col(const std::string &name) const
{
  for (size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

std::string Frame::where() const
{
  return "file " + source + ", frame " + std::to_string(index) + " (step " + std::to_string(step) +
      ")";
}

std::string Frame::row_where(size_t row) const
{
  size_t r = row < row_index.size() ? row_index[row] : row;
  return where() +
      (binary ? ", row " + std::to_string(r) : ", line " + std::to_string(first_row_line + r));
}

namespace {
  // Names the first non-finite coordinate of row i (computed from the columns c, the
  // image flags im if used, and the box).
  [[noreturn]] void bad_position(const Frame &f, size_t i, const double *p, const int c[3],
                                 const int *im)
  {
    int k = 0;
    while (k < 2 && std::isfinite(p[k])) ++k;
    std::string cols = f.columns[c[k]];
    if (im)
      cols += " and the image flags " + f.columns[im[0]] + " " + f.columns[im[1]] + " " +
          f.columns[im[2]];
    char v[40];
    std::snprintf(v, sizeof v, "%g", p[k]);
    throw InputError(f.row_where(i) + ": non-finite coordinate " + std::string(1, "xyz"[k]) +
                     " = " + v + " computed from column " + cols + " (atom " +
                     std::to_string(f.id[i]) + ")");
  }
}    // namespace

std::vector<double> Frame::positions() const
{
  const size_t n = id.size(), nc = columns.size();
  const double lx = box.hi[0] - box.lo[0], ly = box.hi[1] - box.lo[1], lz = box.hi[2] - box.lo[2];
  const double xy = box.xy, xz = box.xz, yz = box.yz;
  std::vector<double> p(3 * n);
  auto triplet = [&](const char *a, const char *b, const char *c, int out[3]) {
    out[0] = col(a);
    out[1] = col(b);
    out[2] = col(c);
    return out[0] >= 0 && out[1] >= 0 && out[2] >= 0;
  };
  int c[3], im[3];
  bool have_image = triplet("ix", "iy", "iz", im);
  if (triplet("xu", "yu", "zu", c)) {
    for (size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) p[3 * i + k] = data[i * nc + c[k]];
    // (raw coordinates are checked finite by the reader)
  } else if (triplet("x", "y", "z", c)) {
    for (size_t i = 0; i < n; ++i) {
      const double *r = &data[i * nc];
      double x = r[c[0]], y = r[c[1]], z = r[c[2]];
      if (have_image) {
        double ix = r[im[0]], iy = r[im[1]], iz = r[im[2]];
        x += ix * lx + iy * xy + iz * xz;
        y += iy * ly + iz * yz;
        z += iz * lz;
      }
      p[3 * i] = x;
      p[3 * i + 1] = y;
      p[3 * i + 2] = z;
      // one test per row: the sum of finite values is finite unless it overflows
      if (!std::isfinite(x + y + z) && !(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)))
        bad_position(*this, i, &p[3 * i], c, have_image ? im : nullptr);
    }
  } else {
    bool unwrapped = triplet("xsu", "ysu", "zsu", c);
    if (!unwrapped && !triplet("xs", "ys", "zs", c))
      throw InputError(
          where() + ": missing coordinate columns (need x y z, xu yu zu, xs ys zs or xsu ysu zsu)");
    for (size_t i = 0; i < n; ++i) {
      const double *r = &data[i * nc];
      double s0 = r[c[0]], s1 = r[c[1]], s2 = r[c[2]];
      if (!unwrapped && have_image) {
        s0 += r[im[0]];
        s1 += r[im[1]];
        s2 += r[im[2]];
      }
      double *q = &p[3 * i];
      q[0] = box.lo[0] + s0 * lx + s1 * xy + s2 * xz;
      q[1] = box.lo[1] + s1 * ly + s2 * yz;
      q[2] = box.lo[2] + s2 * lz;
      if (!std::isfinite(q[0] + q[1] + q[2]) &&
          !(std::isfinite(q[0]) && std::isfinite(q[1]) && std::isfinite(q[2])))
        bad_position(*this, i, q, c, !unwrapped && have_image ? im : nullptr);
    }
  }
  return p;
}

}    // namespace bga
