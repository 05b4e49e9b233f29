// SPDX-License-Identifier: GPL-2.0-only
// Strain of homogeneous (affine) deformations applied to a random packing.
//
// For x = F X + c every non-degenerate cell has exactly H = F - I; the computed H
// differs only by rounding: |dH| <~ eps_mach * |x| / l * cond(Dm), with |x| <= 20,
// edge l ~ 1 and cond(Dm) <= ~1e3 for cells of quality >= 1e-3, i.e. ~1e-12.
// The required tolerance 1e-10 therefore holds with two orders of margin.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "strain/strain.h"
#include "strain/tessellation.h"
#include "test_util.h"

using namespace bga;

namespace {

const double kTol = 1e-10;
const double LO[3] = {0, 0, 0}, HI[3] = {14, 14, 14};
const double DMIN = 0.9;

struct Packing {
  std::vector<double> X;
  std::vector<double> radius;
  size_t n = 0;
};

const Packing &packing()
{
  static Packing p = [] {
    Packing q;
    q.X = bga_test::random_packing(8000, LO, HI, DMIN, 42);
    q.n = q.X.size() / 3;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(0.40, 0.45);
    for (size_t i = 0; i < q.n; ++i) q.radius.push_back(U(rng));
    return q;
  }();
  return p;
}

std::vector<double> deform(const Eigen::Matrix3d &F, const std::vector<double> &X)
{
  std::vector<double> x(X.size());
  const Eigen::Vector3d c(0.3, -0.2, 0.1);
  for (size_t i = 0; i < X.size() / 3; ++i) {
    Eigen::Vector3d v = F * Eigen::Vector3d(X[3 * i], X[3 * i + 1], X[3 * i + 2]) + c;
    for (int k = 0; k < 3; ++k) x[3 * i + k] = v[k];
  }
  return x;
}

void to6(const Eigen::Matrix3d &m, double *t)
{
  t[0] = m(0, 0);
  t[1] = m(1, 1);
  t[2] = m(2, 2);
  t[3] = m(0, 1);
  t[4] = m(0, 2);
  t[5] = m(1, 2);
}

bool interior(const double *X, const int32_t *v, int nv, double margin)
{
  for (int k = 0; k < nv; ++k)
    for (int d = 0; d < 3; ++d) {
      double c = X[3 * size_t(v[k]) + d];
      if (c < LO[d] + margin || c > HI[d] - margin) return false;
    }
  return true;
}

// Checks every valid cell and every valid particle against the imposed F; returns the
// strain field for further checks.
DelaunayStrain check_affine(const Eigen::Matrix3d &F, const char *what)
{
  const Packing &p = packing();
  Tessellation t = delaunay_3d(p.X.data(), p.n);
  EXPECT_GT(t.ncells(), 4 * p.n);
  std::vector<double> x = deform(F, p.X);
  StrainParams opt;
  DelaunayStrain sf = compute_strain(t, p.X.data(), x.data(), p.n, p.radius.data(), nullptr, opt);
  Eigen::Matrix3d H = F - Eigen::Matrix3d::Identity();
  Eigen::Matrix3d E = 0.5 * (H + H.transpose());
  Eigen::Matrix3d G = 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity());
  double e6[6], g6[6];
  to6(E, e6);
  to6(G, g6);
  // independent J2 from the deviator matrix
  Eigen::Matrix3d dev = E - E.trace() / 3.0 * Eigen::Matrix3d::Identity();
  double j2 = 0.5 * (dev.array() * dev.array()).sum();
  double maxerr = 0, maxgerr = 0;
  size_t interior_cells = 0, interior_valid = 0;
  for (size_t c = 0; c < sf.ncells(); ++c) {
    const int32_t *v = &t.cells[4 * c];
    if (interior(p.X.data(), v, 4, 2.0)) {
      ++interior_cells;
      interior_valid += sf.flag[c] == CELL_VALID;
    }
    for (int k = 0; k < 6; ++k) {
      EXPECT_TRUE(std::isfinite(sf.eps[6 * c + k]));
      EXPECT_TRUE(std::isfinite(sf.gl[6 * c + k]));
    }
    if (sf.flag[c] != CELL_VALID) continue;
    for (int k = 0; k < 6; ++k) {
      maxerr = std::max(maxerr, std::fabs(sf.eps[6 * c + k] - e6[k]));
      maxgerr = std::max(maxgerr, std::fabs(sf.gl[6 * c + k] - g6[k]));
    }
    EXPECT_NEAR(sym_trace(&sf.eps[6 * c]), E.trace(), kTol);
    EXPECT_NEAR(sym_j2(&sf.eps[6 * c]), j2, kTol);
  }
  EXPECT_LT(maxerr, kTol) << what;
  EXPECT_LT(maxgerr, kTol) << what;
  // random packing: interior cells are kept (only rare slivers may be flagged)
  EXPECT_GT(interior_cells, 1000u);
  EXPECT_GE(double(interior_valid), 0.97 * double(interior_cells)) << what;
  // per-particle volume-weighted averages of identical tensors are that tensor
  size_t pv = 0;
  double perr = 0;
  for (size_t i = 0; i < p.n; ++i) {
    if (!sf.p_valid[i]) continue;
    ++pv;
    for (int k = 0; k < 6; ++k) {
      perr = std::max(perr, std::fabs(sf.p_eps[6 * i + k] - e6[k]));
      perr = std::max(perr, std::fabs(sf.p_gl[6 * i + k] - g6[k]));
    }
  }
  EXPECT_LT(perr, kTol) << what << " per-particle";
  EXPECT_GT(pv, 0.8 * p.n);
  EXPECT_EQ(sf.count[0] + sf.count[1] + sf.count[2] + sf.count[3], sf.ncells());
  return sf;
}

}    // namespace

TEST(StrainAffine, PackingIsDense)
{
  const Packing &p = packing();
  EXPECT_GT(p.n, 900u);
}

TEST(StrainAffine, UniaxialStretch)
{
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 1.01;
  check_affine(F, "stretch");
}

TEST(StrainAffine, SimpleShear)
{
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  const double g = 0.02;
  F(0, 2) = g;    // x += g z
  DelaunayStrain sf = check_affine(F, "simple shear");
  // explicit values: eps_xz = g/2, E_zz = g^2/2, evol = 0, J2 = (g/2)^2
  for (size_t c = 0; c < sf.ncells(); ++c) {
    if (sf.flag[c] != CELL_VALID) continue;
    EXPECT_NEAR(sf.eps[6 * c + 4], g / 2, kTol);
    EXPECT_NEAR(sf.gl[6 * c + 2], g * g / 2, kTol);
    EXPECT_NEAR(sym_trace(&sf.eps[6 * c]), 0.0, kTol);
    EXPECT_NEAR(std::sqrt(sym_j2(&sf.eps[6 * c])), g / 2, kTol);
    break;
  }
}

TEST(StrainAffine, PureShearHasZeroVolumetricStrain)
{
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 1.03;
  F(2, 2) = 0.97;
  DelaunayStrain sf = check_affine(F, "pure shear");
  size_t checked = 0;
  for (size_t c = 0; c < sf.ncells(); ++c) {
    if (sf.flag[c] != CELL_VALID) continue;
    EXPECT_NEAR(sym_trace(&sf.eps[6 * c]), 0.0, kTol);
    // J2 of diag(a,0,-a) = a^2
    EXPECT_NEAR(sym_j2(&sf.eps[6 * c]), 0.03 * 0.03, kTol);
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

TEST(StrainAffine, RigidRotationHasZeroGreenLagrange)
{
  Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  DelaunayStrain sf = check_affine(R, "rotation");
  // Green-Lagrange vanishes; the small strain of a finite rotation does not:
  // sym(R - I) = (cos(t) - 1)(I - n n^T), non-zero for t = 0.5.
  Eigen::Vector3d n = Eigen::Vector3d(1, 2, 3).normalized();
  Eigen::Matrix3d expect =
      (std::cos(0.5) - 1.0) * (Eigen::Matrix3d::Identity() - n * n.transpose());
  size_t checked = 0;
  for (size_t c = 0; c < sf.ncells(); ++c) {
    if (sf.flag[c] != CELL_VALID) continue;
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(sf.gl[6 * c + k], 0.0, kTol);
    EXPECT_NEAR(sf.eps[6 * c + 0], expect(0, 0), kTol);
    EXPECT_GT(std::fabs(sf.eps[6 * c + 0]), 1e-3);
    ++checked;
  }
  EXPECT_GT(checked, 1000u);
}

TEST(StrainAffine, IsotropicCompaction)
{
  Eigen::Matrix3d F = 0.99 * Eigen::Matrix3d::Identity();
  DelaunayStrain sf = check_affine(F, "compaction");
  for (size_t c = 0; c < sf.ncells(); ++c) {
    if (sf.flag[c] != CELL_VALID) continue;
    EXPECT_NEAR(sym_trace(&sf.eps[6 * c]), -0.03, kTol);    // tr, not tr/3 (OVITO)
    EXPECT_NEAR(sym_j2(&sf.eps[6 * c]), 0.0, kTol);
  }
}

TEST(StrainAffine, GeneralDeformation)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.05, 0.05);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) F(i, j) += U(rng);
  check_affine(F, "general");
}

TEST(StrainAlpha, FreeSurfaceNotchCellsExcluded)
{
  // packing with a V-shaped valley cut into its top (a folded free surface)
  const Packing &p = packing();
  auto in_notch = [](const double *x, double margin) {
    // valley: z > 9 + |x - 7| (walls at 45 degrees), whole y range
    return x[2] - margin * std::sqrt(2.0) > 9.0 + std::fabs(x[0] - 7.0);
  };
  std::vector<double> X, r;
  for (size_t i = 0; i < p.n; ++i)
    if (!in_notch(&p.X[3 * i], 0.0)) {
      X.insert(X.end(), &p.X[3 * i], &p.X[3 * i] + 3);
      r.push_back(p.radius[i]);
    }
  const size_t n = r.size();
  Tessellation t = delaunay_3d(X.data(), n);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = 0.01;
  std::vector<double> x = deform(F, X);
  for (int with_radius = 0; with_radius < 2; ++with_radius) {
    DelaunayStrain sf = compute_strain(t, X.data(), x.data(), n, with_radius ? r.data() : nullptr,
                                       nullptr, StrainParams());
    size_t notch_cells = 0, bulk = 0, bulk_valid = 0;
    for (size_t c = 0; c < sf.ncells(); ++c) {
      const int32_t *v = &t.cells[4 * c];
      double cen[3] = {0, 0, 0};
      for (int k = 0; k < 4; ++k)
        for (int d = 0; d < 3; ++d) cen[d] += 0.25 * X[3 * size_t(v[k]) + d];
      // centroid well inside the empty valley: the cell spans empty space
      if (in_notch(cen, 1.0)) {
        ++notch_cells;
        EXPECT_NE(sf.flag[c], CELL_VALID) << "cell spanning the valley kept";
      }
      // cells well below the surface are kept
      bool deep = interior(X.data(), v, 4, 2.0);
      for (int k = 0; k < 4 && deep; ++k) deep = !in_notch(&X[3 * size_t(v[k])], -2.0);
      if (deep) {
        ++bulk;
        bulk_valid += sf.flag[c] == CELL_VALID;
      }
    }
    EXPECT_GT(notch_cells, 10u);
    EXPECT_GT(bulk, 500u);
    EXPECT_GE(double(bulk_valid), 0.97 * double(bulk));
    EXPECT_GT(sf.count[CELL_OPEN], notch_cells / 2);
    if (!with_radius) {
      // mean nearest-neighbour distance of a saturated packing lies in [dmin, 2 dmin)
      EXPECT_GE(sf.length_scale, 0.5 * DMIN);
      EXPECT_LT(sf.length_scale, DMIN);
    }
  }
}

TEST(StrainDegenerate, FlatCellsFlaggedNeverNaN)
{
  // a perfect cubic lattice: 8 co-spherical points per cube give flat tetrahedra
  std::vector<double> X;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        X.push_back(i);
        X.push_back(j);
        X.push_back(k);
      }
  const size_t n = X.size() / 3;
  Tessellation t = delaunay_3d(X.data(), n);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(1, 1) = 1.02;
  std::vector<double> x = deform(F, X);
  DelaunayStrain sf = compute_strain(t, X.data(), x.data(), n, nullptr, nullptr, StrainParams());
  size_t flat = 0;
  for (size_t c = 0; c < sf.ncells(); ++c) {
    for (int k = 0; k < 6; ++k) ASSERT_TRUE(std::isfinite(sf.eps[6 * c + k]));
    if (sf.volume[c] < 1e-12) {
      ++flat;
      EXPECT_EQ(sf.flag[c], CELL_DEGENERATE);
    }
    if (sf.flag[c] == CELL_VALID) { EXPECT_NEAR(sf.eps[6 * c + 1], 0.02, kTol); }
  }
  EXPECT_EQ(sf.count[CELL_DEGENERATE], flat);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 6; ++k) ASSERT_TRUE(std::isfinite(sf.p_eps[6 * i + k]));
  // all points coplanar: no cell at all
  std::vector<double> P;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      P.push_back(i);
      P.push_back(j);
      P.push_back(0.0);
    }
  EXPECT_EQ(delaunay_3d(P.data(), P.size() / 3).ncells(), 0u);
}

TEST(StrainTypes, CellsTouchingExcludedTypesAreExcluded)
{
  const Packing &p = packing();
  Tessellation t = delaunay_3d(p.X.data(), p.n);
  std::vector<int32_t> type(p.n, 1);
  for (size_t i = 0; i < p.n; ++i) {
    if (p.X[3 * i + 2] < 1.0) type[i] = 2;    // floor
    if (p.X[3 * i] < 1.0) type[i] = 3;        // piston
  }
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 0.99;
  std::vector<double> x = deform(F, p.X);
  StrainParams opt;
  opt.exclude_types = {2, 3};
  DelaunayStrain sf =
      compute_strain(t, p.X.data(), x.data(), p.n, p.radius.data(), type.data(), opt);
  DelaunayStrain ref =
      compute_strain(t, p.X.data(), x.data(), p.n, p.radius.data(), type.data(), StrainParams());
  size_t touching_valid_before = 0;
  for (size_t c = 0; c < sf.ncells(); ++c) {
    bool touches = false;
    for (int k = 0; k < 4; ++k) touches |= type[t.cells[4 * c + k]] != 1;
    if (touches) {
      EXPECT_NE(sf.flag[c], CELL_VALID);
      touching_valid_before += ref.flag[c] == CELL_VALID;
    } else {
      EXPECT_EQ(sf.flag[c], ref.flag[c]);
    }
  }
  EXPECT_GT(touching_valid_before, 100u);
  // order of the criteria: degenerate, then type, then alpha
  EXPECT_EQ(sf.count[CELL_VALID], ref.count[CELL_VALID] - touching_valid_before);
  EXPECT_GE(sf.count[CELL_TYPE], touching_valid_before);
  EXPECT_EQ(sf.count[CELL_DEGENERATE], ref.count[CELL_DEGENERATE]);
  for (size_t i = 0; i < p.n; ++i)
    if (type[i] != 1) { EXPECT_EQ(sf.p_valid[i], 0) << "wall particle " << i; }
}

TEST(Strain2D, PlaneStrainInXZ)
{
  // quasi-2D slab: thin in y, deformation in the x-z plane only
  const double lo[3] = {0, 0, 0}, hi[3] = {20, 1.0, 10};
  std::vector<double> X = bga_test::random_packing(3000, lo, hi, 0.5, 11);
  const size_t n = X.size() / 3;
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 0.98;
  F(0, 2) = 0.03;
  F(2, 0) = -0.01;
  F(2, 2) = 1.015;
  std::vector<double> x = deform(F, X);
  Tessellation t = delaunay_2d_xz(X.data(), n);
  ASSERT_EQ(t.dim, 2);
  ASSERT_GT(t.ncells(), n);
  StrainParams opt;
  opt.alpha = 0;    // projected slab: the 2D tessellation is fine-grained; test exactness only
  DelaunayStrain sf = compute_strain(t, X.data(), x.data(), n, nullptr, nullptr, opt);
  Eigen::Matrix3d H = F - Eigen::Matrix3d::Identity();
  Eigen::Matrix3d E = 0.5 * (H + H.transpose());
  size_t valid = 0;
  for (size_t c = 0; c < sf.ncells(); ++c) {
    if (sf.flag[c] != CELL_VALID) continue;
    ++valid;
    const double *e = &sf.eps[6 * c];
    EXPECT_NEAR(e[0], E(0, 0), kTol);
    EXPECT_NEAR(e[2], E(2, 2), kTol);
    EXPECT_NEAR(e[4], E(0, 2), kTol);
    EXPECT_EQ(e[1], 0.0);
    EXPECT_EQ(e[3], 0.0);
    EXPECT_EQ(e[5], 0.0);
    EXPECT_NEAR(sym_trace(e), E(0, 0) + E(2, 2), kTol);
    // plane-strain deviator includes dev_yy = -evol/3
    double m = (E(0, 0) + E(2, 2)) / 3;
    double j2 = 0.5 * ((E(0, 0) - m) * (E(0, 0) - m) + m * m + (E(2, 2) - m) * (E(2, 2) - m)) +
        E(0, 2) * E(0, 2);
    EXPECT_NEAR(sym_j2(e), j2, kTol);
  }
  EXPECT_GT(valid, sf.ncells() / 2);
}

// The tessellation does not depend on the thread count (the parallel CGAL construction
// where built with TBB): same cells in the same (canonical) order, positively oriented,
// also for a perfect lattice (cospherical points, resolved by CGAL's symbolic
// perturbation) and with coincident points.
TEST(Tessellation, SameCellsForAnyThreadCount)
{
  auto orient = [](const std::vector<double> &X, const int32_t *v) {
    Eigen::Matrix3d D;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) D(i, j) = X[3 * size_t(v[j + 1]) + i] - X[3 * size_t(v[0]) + i];
    return D.determinant();
  };
  std::vector<double> lattice;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int k = 0; k < 12; ++k) {
        lattice.push_back(i);
        lattice.push_back(0.5 * j);
        lattice.push_back(k);
      }
  std::vector<double> dup = packing().X;
  dup.insert(dup.end(), dup.begin(), dup.begin() + 30);    // 10 coincident points
  const std::vector<double> *sets[3] = {&packing().X, &lattice, &dup};
  for (const auto *X : sets) {
    const size_t n = X->size() / 3;
    Tessellation t1 = delaunay_3d(X->data(), n, 1);
    Tessellation t2 = delaunay_3d(X->data(), n, 2);
    ASSERT_GT(t1.ncells(), n);
    EXPECT_EQ(t1.cells, t2.cells);
    EXPECT_EQ(t1.duplicates, t2.duplicates);
    for (size_t c = 0; c < t1.ncells(); ++c) {
      const int32_t *v = &t1.cells[4 * c];
      ASSERT_TRUE(v[0] < v[1] && v[0] < v[2] && v[0] < v[3]);
      ASSERT_GE(orient(*X, v), 0.0);
    }
  }
  EXPECT_EQ(delaunay_3d(dup.data(), dup.size() / 3, 2).duplicates, 10u);
}

// A tessellation large enough for the extraction's parallel canonical ordering (slices of
// >= 100,000 cells) and for several arena chunks: the same cells for 1, 2 and 3 threads,
// each cell canonical (smallest index first, positively oriented), sorted, and every
// tetrahedron of the jittered lattice's convex hull covered: the cell volumes add up to the
// volume of the hull (a box minus the jitter, checked against the box with the jitter's
// bound).
TEST(Tessellation, LargeSameCellsForAnyThreadCount)
{
  const int side = 40;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> J(-0.2, 0.2);
  std::vector<double> X;
  for (int k = 0; k < side; ++k)
    for (int j = 0; j < side; ++j)
      for (int i = 0; i < side; ++i) {
        X.push_back(i + J(rng));
        X.push_back(j + J(rng));
        X.push_back(k + J(rng));
      }
  const size_t n = X.size() / 3;
  Tessellation t1 = delaunay_3d(X.data(), n, 1);
  ASSERT_GT(t1.ncells(), 200000u);
  for (int threads : {2, 3}) {
    Tessellation t = delaunay_3d(X.data(), n, threads);
    EXPECT_EQ(t.cells, t1.cells) << threads << " threads";
  }
  double vol = 0;
  for (size_t c = 0; c < t1.ncells(); ++c) {
    const int32_t *v = &t1.cells[4 * c];
    ASSERT_TRUE(v[0] < v[1] && v[0] < v[2] && v[0] < v[3]);
    if (c > 0) {
      const int32_t *u = &t1.cells[4 * (c - 1)];
      ASSERT_TRUE(std::lexicographical_compare(u, u + 4, v, v + 4));
    }
    Eigen::Matrix3d D;
    for (int b = 0; b < 3; ++b)
      for (int a = 0; a < 3; ++a) D(a, b) = X[3 * size_t(v[b + 1]) + a] - X[3 * size_t(v[0]) + a];
    ASSERT_GT(D.determinant(), 0.0);
    vol += D.determinant() / 6.0;
  }
  // the hull lies between the boxes [0.2, side-1.2]^3 and [-0.2, side-0.8]^3
  EXPECT_GT(vol, std::pow(side - 1.4, 3));
  EXPECT_LT(vol, std::pow(side - 0.6, 3));
}
