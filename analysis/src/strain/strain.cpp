// SPDX-License-Identifier: GPL-2.0-only
#include "strain/strain.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <limits>
#include <mutex>
#include <thread>

#include "core/big_buffer.h"
#include "core/parallel.h"

namespace bga {

namespace {

  inline bool excluded_type(const std::vector<int> &ex, int32_t t)
  {
    for (int e : ex)
      if (e == t) return true;
    return false;
  }

  // One tetrahedron. Returns flag; fills eps/gl (6 each), vol and circumradius.
  inline uint8_t cell3(const double *ref, const double *cur, const int32_t *v, double min_q,
                       double &vol, double &rcirc, double *eps, double *gl)
  {
    Eigen::Matrix3d Dm, Du;
    const double *X0 = ref + 3 * static_cast<size_t>(v[0]);
    const double *x0 = cur + 3 * static_cast<size_t>(v[0]);
    for (int j = 0; j < 3; ++j) {
      const double *X = ref + 3 * static_cast<size_t>(v[j + 1]);
      const double *x = cur + 3 * static_cast<size_t>(v[j + 1]);
      for (int i = 0; i < 3; ++i) {
        Dm(i, j) = X[i] - X0[i];
        Du(i, j) = (x[i] - X[i]) - (x0[i] - X0[i]);    // u_j - u_0
      }
    }
    // mean squared edge length over the 6 edges
    Eigen::Vector3d a = Dm.col(0), b = Dm.col(1), c = Dm.col(2);
    double l2 = (a.squaredNorm() + b.squaredNorm() + c.squaredNorm() + (b - a).squaredNorm() +
                 (c - a).squaredNorm() + (c - b).squaredNorm()) /
        6.0;
    double det = Dm.determinant();
    vol = std::fabs(det) / 6.0;
    // quality: 6 sqrt(2) V / l_rms^3 (1 for the regular tetrahedron)
    double q = (l2 > 0) ? 6.0 * std::sqrt(2.0) * vol / (l2 * std::sqrt(l2)) : 0.0;
    if (!(q >= min_q) || q == 0.0) {
      rcirc = std::numeric_limits<double>::infinity();
      return CELL_DEGENERATE;
    }
    Eigen::Vector3d oc = (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) +
                          c.squaredNorm() * a.cross(b)) /
        (2.0 * det);
    rcirc = oc.norm();
    Eigen::Matrix3d H = Du * Dm.inverse();
    Eigen::Matrix3d E = 0.5 * (H + H.transpose());
    Eigen::Matrix3d G = E + 0.5 * H.transpose() * H;
    eps[0] = E(0, 0);
    eps[1] = E(1, 1);
    eps[2] = E(2, 2);
    eps[3] = E(0, 1);
    eps[4] = E(0, 2);
    eps[5] = E(1, 2);
    gl[0] = G(0, 0);
    gl[1] = G(1, 1);
    gl[2] = G(2, 2);
    gl[3] = G(0, 1);
    gl[4] = G(0, 2);
    gl[5] = G(1, 2);
    return CELL_VALID;
  }

  // One triangle in the x-z plane (components 0 and 2).
  inline uint8_t cell2(const double *ref, const double *cur, const int32_t *v, double min_q,
                       double &area, double &rcirc, double *eps, double *gl)
  {
    Eigen::Matrix2d Dm, Du;
    const double *X0 = ref + 3 * static_cast<size_t>(v[0]);
    const double *x0 = cur + 3 * static_cast<size_t>(v[0]);
    for (int j = 0; j < 2; ++j) {
      const double *X = ref + 3 * static_cast<size_t>(v[j + 1]);
      const double *x = cur + 3 * static_cast<size_t>(v[j + 1]);
      for (int i = 0; i < 2; ++i) {
        int k = 2 * i;    // x -> 0, z -> 2
        Dm(i, j) = X[k] - X0[k];
        Du(i, j) = (x[k] - X[k]) - (x0[k] - X0[k]);
      }
    }
    Eigen::Vector2d a = Dm.col(0), b = Dm.col(1);
    double la = a.norm(), lb = b.norm(), lc = (b - a).norm();
    double l2 = (la * la + lb * lb + lc * lc) / 3.0;
    double det = Dm.determinant();
    area = std::fabs(det) / 2.0;
    double q = (l2 > 0) ? 4.0 * area / (std::sqrt(3.0) * l2) : 0.0;
    if (!(q >= min_q) || q == 0.0) {
      rcirc = std::numeric_limits<double>::infinity();
      return CELL_DEGENERATE;
    }
    rcirc = la * lb * lc / (4.0 * area);
    Eigen::Matrix2d H = Du * Dm.inverse();
    Eigen::Matrix2d E = 0.5 * (H + H.transpose());
    Eigen::Matrix2d G = E + 0.5 * H.transpose() * H;
    eps[0] = E(0, 0);
    eps[1] = 0;
    eps[2] = E(1, 1);
    eps[3] = 0;
    eps[4] = E(0, 1);
    eps[5] = 0;
    gl[0] = G(0, 0);
    gl[1] = 0;
    gl[2] = G(1, 1);
    gl[3] = 0;
    gl[4] = G(0, 1);
    gl[5] = 0;
    return CELL_VALID;
  }

}    // namespace

double mean_nearest_neighbour_distance(const Tessellation &tess, const double *xyz, size_t n)
{
  const int nv = tess.dim + 1;
  const size_t nc = tess.ncells();
  std::vector<double> dmin(n, std::numeric_limits<double>::infinity());
  auto d2 = [&](int32_t i, int32_t j) {
    double s = 0;
    for (int k = 0; k < 3; ++k) {
      if (tess.dim == 2 && k == 1) continue;
      double d = xyz[3 * size_t(i) + k] - xyz[3 * size_t(j) + k];
      s += d * d;
    }
    return s;
  };
  for (size_t c = 0; c < nc; ++c) {
    const int32_t *v = &tess.cells[c * nv];
    for (int i = 0; i < nv; ++i)
      for (int j = i + 1; j < nv; ++j) {
        double d = d2(v[i], v[j]);
        if (d > 0) {
          dmin[v[i]] = std::min(dmin[v[i]], d);
          dmin[v[j]] = std::min(dmin[v[j]], d);
        }
      }
  }
  double s = 0;
  size_t m = 0;
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(dmin[i])) {
      s += std::sqrt(dmin[i]);
      ++m;
    }
  return m ? s / m : 0.0;
}

DelaunayStrain compute_strain(const Tessellation &tess, const double *ref, const double *cur,
                              size_t n, const double *radius, const int32_t *type,
                              const StrainParams &opt)
{
  DelaunayStrain sf;
  sf.dim = tess.dim;
  sf.tess = &tess;
  const int nv = tess.dim + 1;
  const size_t nc = tess.ncells();
  const int nt = opt.threads > 0
      ? opt.threads
      : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  // (the huge-page hint of assign_big keeps the first touch of these arrays cheap)
  assign_big(sf.flag, nc, uint8_t(CELL_VALID));
  assign_big(sf.volume, nc, 0.0);
  assign_big(sf.eps, 6 * nc, 0.0);
  const bool keep_gl = opt.keep_cell_green_lagrange;
  if (keep_gl) assign_big(sf.gl, 6 * nc, 0.0);
  // the per-particle Green-Lagrange average uses the cell tensor right after it is
  // computed, so it is stored per cell only if asked for

  if (!radius && opt.alpha > 0)
    sf.length_scale = 0.5 * mean_nearest_neighbour_distance(tess, ref, n);
  const bool use_types = type && !opt.exclude_types.empty();

  // One cell: flag, volume, eps and gl (gl may point to scratch).
  auto eval_cell = [&](size_t c, double &vol, double *e, double *g) -> uint8_t {
    const int32_t *v = &tess.cells[c * nv];
    double rc = 0;
    uint8_t fl = tess.dim == 3 ? cell3(ref, cur, v, opt.min_quality, vol, rc, e, g)
                               : cell2(ref, cur, v, opt.min_quality, vol, rc, e, g);
    if (fl == CELL_VALID && use_types) {
      for (int k = 0; k < nv; ++k)
        if (excluded_type(opt.exclude_types, type[v[k]])) fl = CELL_TYPE;
    }
    if (fl == CELL_VALID && opt.alpha > 0) {
      double r = 0;
      if (radius) {
        for (int k = 0; k < nv; ++k) r += radius[v[k]];
        r /= nv;
      } else {
        r = sf.length_scale;
      }
      if (rc > opt.alpha * r) fl = CELL_OPEN;
    }
    if (fl != CELL_VALID) {
      std::fill(e, e + 6, 0.0);
      std::fill(g, g + 6, 0.0);
    }
    return fl;
  };

  // ---- one pass over the cells. Each thread owns a slice [lo, hi) of particles and the
  // cells whose first index is in it (delaunay_3d cells start with their smallest index
  // and are sorted by it; other cell lists are done by one thread). It evaluates and
  // stores its cells, re-evaluates (without storing) the earlier cells touching its
  // particles, and adds the valid ones to its particles in cell order: every particle
  // sums its cells in the same order whatever the number of threads, so the results
  // are bitwise identical.
  assign_big(sf.p_eps, 6 * n, 0.0);
  assign_big(sf.p_gl, 6 * n, 0.0);
  assign_big(sf.p_valid, n, uint8_t(0));
  std::vector<double> w;
  assign_big(w, n, 0.0);
  // cells are sorted by their smallest index iff sorted_first: true for delaunay_3d
  bool sorted_first = true;
  for (size_t c = 0; c < nc && sorted_first; ++c) {
    const int32_t *v = &tess.cells[c * nv];
    for (int k = 1; k < nv; ++k) sorted_first &= v[0] < v[k];
    if (c > 0) sorted_first &= tess.cells[(c - 1) * nv] <= v[0];
  }
  std::mutex count_mutex;
  auto particle_range = [&](size_t p0, size_t p1) {
    const int32_t lo = static_cast<int32_t>(p0), hi = static_cast<int32_t>(p1);
    size_t cnt[4] = {0, 0, 0, 0};
    // owned cells: [c_lo, c_hi) (by first index when sorted, else all for one thread)
    size_t c_lo = 0, c_hi = nc;
    if (sorted_first) {
      auto first_at_least = [&](int32_t x) {
        size_t a = 0, b = nc;
        while (a < b) {
          size_t m = (a + b) / 2;
          if (tess.cells[m * nv] < x)
            a = m + 1;
          else
            b = m;
        }
        return a;
      };
      c_lo = first_at_least(lo);
      c_hi = p1 >= n ? nc : first_at_least(hi);
    } else if (p0 > 0) {
      c_lo = c_hi = nc;    // unsorted cells: the first slice evaluates and stores all cells
    }
    const size_t c_end = sorted_first ? c_hi : nc;
    for (size_t c = 0; c < c_end; ++c) {
      const int32_t *v = &tess.cells[c * nv];
      const bool own = c >= c_lo && c < c_hi;
      if (!own) {
        bool touches = false;
        for (int k = 0; k < nv; ++k) touches |= (v[k] >= lo && v[k] < hi);
        if (!touches) continue;
      }
      double vol = 0, etmp[6], gtmp[6];
      double *e = own ? &sf.eps[6 * c] : etmp;
      double *g = own && keep_gl ? &sf.gl[6 * c] : gtmp;
      uint8_t fl = eval_cell(c, vol, e, g);
      if (own) {
        sf.volume[c] = vol;
        sf.flag[c] = fl;
        ++cnt[fl];
      }
      if (fl != CELL_VALID) continue;
      for (int k = 0; k < nv; ++k) {
        if (v[k] < lo || v[k] >= hi) continue;
        size_t p = static_cast<size_t>(v[k]);
        w[p] += vol;
        double *pe = &sf.p_eps[6 * p];
        double *pg = &sf.p_gl[6 * p];
        for (int j = 0; j < 6; ++j) {
          pe[j] += vol * e[j];
          pg[j] += vol * g[j];
        }
      }
    }
    {
      std::lock_guard<std::mutex> lk(count_mutex);
      for (int k = 0; k < 4; ++k) sf.count[k] += cnt[k];
    }
    size_t m = 0;
    for (size_t p = p0; p < p1; ++p) {
      if (w[p] > 0) {
        sf.p_valid[p] = 1;
        ++m;
        double inv = 1.0 / w[p];
        for (int j = 0; j < 6; ++j) {
          sf.p_eps[6 * p + j] *= inv;
          sf.p_gl[6 * p + j] *= inv;
        }
      }
    }
    return m;
  };
  std::atomic<size_t> valid_particles{0};
  // unsorted cells (2D) are evaluated by one thread
  parallel_slices(sorted_first ? nt : 1, n, 50000, [&](int, size_t p0, size_t p1) {
    valid_particles += particle_range(p0, p1);
  });
  sf.particles_valid = valid_particles;
  return sf;
}

ValidCellSums valid_cell_sums(const DelaunayStrain &s)
{
  ValidCellSums r;
  for (size_t c = 0; c < s.ncells(); ++c) {
    if (s.flag[c] != CELL_VALID) continue;
    r.evol += s.volume[c] * sym_trace(&s.eps[6 * c]);
    r.shear += s.volume[c] * std::sqrt(sym_j2(&s.eps[6 * c]));
    r.volume += s.volume[c];
  }
  return r;
}

}    // namespace bga
