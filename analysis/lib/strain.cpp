// SPDX-License-Identifier: GPL-2.0-only
#include "strain.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#include <thread>

#include "memory_util.h"

namespace bga {

namespace {

inline bool excluded_type(const std::vector<int>& ex, int32_t t) {
  for (int e : ex)
    if (e == t) return true;
  return false;
}

// One tetrahedron. Returns flag; fills eps/gl (6 each), vol and circumradius.
inline uint8_t cell3(const double* ref, const double* cur, const int32_t* v, double min_q, double& vol,
                     double& rcirc, double* eps, double* gl) {
  Eigen::Matrix3d Dm, Du;
  const double* X0 = ref + 3 * static_cast<size_t>(v[0]);
  const double* x0 = cur + 3 * static_cast<size_t>(v[0]);
  for (int j = 0; j < 3; ++j) {
    const double* X = ref + 3 * static_cast<size_t>(v[j + 1]);
    const double* x = cur + 3 * static_cast<size_t>(v[j + 1]);
    for (int i = 0; i < 3; ++i) {
      Dm(i, j) = X[i] - X0[i];
      Du(i, j) = (x[i] - X[i]) - (x0[i] - X0[i]);  // u_j - u_0
    }
  }
  // mean squared edge length over the 6 edges
  Eigen::Vector3d a = Dm.col(0), b = Dm.col(1), c = Dm.col(2);
  double l2 = (a.squaredNorm() + b.squaredNorm() + c.squaredNorm() + (b - a).squaredNorm() +
               (c - a).squaredNorm() + (c - b).squaredNorm()) / 6.0;
  double det = Dm.determinant();
  vol = std::fabs(det) / 6.0;
  // quality: 6 sqrt(2) V / l_rms^3 (1 for the regular tetrahedron)
  double q = (l2 > 0) ? 6.0 * std::sqrt(2.0) * vol / (l2 * std::sqrt(l2)) : 0.0;
  if (!(q >= min_q) || q == 0.0) {
    rcirc = std::numeric_limits<double>::infinity();
    return CELL_DEGENERATE;
  }
  Eigen::Vector3d oc = (a.squaredNorm() * b.cross(c) + b.squaredNorm() * c.cross(a) +
                        c.squaredNorm() * a.cross(b)) / (2.0 * det);
  rcirc = oc.norm();
  Eigen::Matrix3d H = Du * Dm.inverse();
  Eigen::Matrix3d E = 0.5 * (H + H.transpose());
  Eigen::Matrix3d G = E + 0.5 * H.transpose() * H;
  eps[0] = E(0, 0); eps[1] = E(1, 1); eps[2] = E(2, 2);
  eps[3] = E(0, 1); eps[4] = E(0, 2); eps[5] = E(1, 2);
  gl[0] = G(0, 0); gl[1] = G(1, 1); gl[2] = G(2, 2);
  gl[3] = G(0, 1); gl[4] = G(0, 2); gl[5] = G(1, 2);
  return CELL_VALID;
}

// One triangle in the x-z plane (components 0 and 2).
inline uint8_t cell2(const double* ref, const double* cur, const int32_t* v, double min_q, double& area,
                     double& rcirc, double* eps, double* gl) {
  Eigen::Matrix2d Dm, Du;
  const double* X0 = ref + 3 * static_cast<size_t>(v[0]);
  const double* x0 = cur + 3 * static_cast<size_t>(v[0]);
  for (int j = 0; j < 2; ++j) {
    const double* X = ref + 3 * static_cast<size_t>(v[j + 1]);
    const double* x = cur + 3 * static_cast<size_t>(v[j + 1]);
    for (int i = 0; i < 2; ++i) {
      int k = 2 * i;  // x -> 0, z -> 2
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
  eps[0] = E(0, 0); eps[1] = 0; eps[2] = E(1, 1);
  eps[3] = 0; eps[4] = E(0, 1); eps[5] = 0;
  gl[0] = G(0, 0); gl[1] = 0; gl[2] = G(1, 1);
  gl[3] = 0; gl[4] = G(0, 1); gl[5] = 0;
  return CELL_VALID;
}

}  // namespace

double mean_nearest_neighbour_distance(const Tessellation& tess, const double* xyz, size_t n) {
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
    const int32_t* v = &tess.cells[c * nv];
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

StrainField compute_strain(const Tessellation& tess, const double* ref, const double* cur, size_t n,
                           const double* radius, const int32_t* type, const StrainOptions& opt) {
  StrainField sf;
  sf.dim = tess.dim;
  sf.tess = &tess;
  const int nv = tess.dim + 1;
  const size_t nc = tess.ncells();
  assign_big(sf.flag, nc, uint8_t(CELL_VALID));
  assign_big(sf.volume, nc, 0.0);
  assign_big(sf.eps, 6 * nc, 0.0);
  const bool keep_gl = opt.keep_cell_green_lagrange;
  if (keep_gl) assign_big(sf.gl, 6 * nc, 0.0);
  // per-particle accumulation needs the Green-Lagrange tensor of each valid cell; when
  // it is not kept it is recomputed from the strain pass below (cheap)

  if (!radius && opt.alpha > 0) sf.length_scale = 0.5 * mean_nearest_neighbour_distance(tess, ref, n);
  const bool use_types = type && !opt.exclude_types.empty();

  auto cell_range = [&](size_t c0, size_t c1) {
  for (size_t c = c0; c < c1; ++c) {
    const int32_t* v = &tess.cells[c * nv];
    double vol = 0, rc = 0;
    double* e = &sf.eps[6 * c];
    double gtmp[6];
    double* g = keep_gl ? &sf.gl[6 * c] : gtmp;
    uint8_t fl = tess.dim == 3 ? cell3(ref, cur, v, opt.min_quality, vol, rc, e, g)
                               : cell2(ref, cur, v, opt.min_quality, vol, rc, e, g);
    sf.volume[c] = vol;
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
    sf.flag[c] = fl;
  }
  };
  // cells are independent: two threads for large tessellations
  if (nc > 200000) {
    std::thread t(cell_range, nc / 2, nc);
    cell_range(0, nc / 2);
    t.join();
  } else {
    cell_range(0, nc);
  }
  for (size_t c = 0; c < nc; ++c) ++sf.count[sf.flag[c]];

  // per-particle volume-weighted averages
  assign_big(sf.p_eps, 6 * n, 0.0);
  assign_big(sf.p_gl, 6 * n, 0.0);
  assign_big(sf.p_valid, n, uint8_t(0));
  std::vector<double> w(n, 0.0);
  for (size_t c = 0; c < nc; ++c) {
    if (sf.flag[c] != CELL_VALID) continue;
    const int32_t* v = &tess.cells[c * nv];
    const double vol = sf.volume[c];
    const double* e = &sf.eps[6 * c];
    double gtmp[6], etmp[6], vtmp, rtmp;
    const double* g = gtmp;
    if (keep_gl) {
      g = &sf.gl[6 * c];
    } else if (tess.dim == 3) {
      cell3(ref, cur, v, 0.0, vtmp, rtmp, etmp, gtmp);
    } else {
      cell2(ref, cur, v, 0.0, vtmp, rtmp, etmp, gtmp);
    }
    for (int k = 0; k < nv; ++k) {
      size_t p = static_cast<size_t>(v[k]);
      w[p] += vol;
      double* pe = &sf.p_eps[6 * p];
      double* pg = &sf.p_gl[6 * p];
      for (int j = 0; j < 6; ++j) {
        pe[j] += vol * e[j];
        pg[j] += vol * g[j];
      }
    }
  }
  for (size_t p = 0; p < n; ++p) {
    if (w[p] > 0) {
      sf.p_valid[p] = 1;
      ++sf.particles_valid;
      double inv = 1.0 / w[p];
      for (int j = 0; j < 6; ++j) {
        sf.p_eps[6 * p + j] *= inv;
        sf.p_gl[6 * p + j] *= inv;
      }
    }
  }
  return sf;
}

}  // namespace bga
