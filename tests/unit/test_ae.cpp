// BONDGRAN - unit tests of the acoustic-emission algebra (bondgran_ae.h) against
// answers derived by hand
// SPDX-License-Identifier: GPL-2.0-only
#include "bondgran_ae.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace BondGranAE;

namespace {

Rupture rupture(std::int64_t step, double time, Tag a, Tag b, int mode, double x, double y = 0.0,
                double z = 0.0)
{
  Rupture r;
  r.step = step;
  r.time = time;
  r.id1 = a;
  r.id2 = b;
  r.mode = mode;
  r.x[0] = x;
  r.x[1] = y;
  r.x[2] = z;
  return r;
}

ContactSample contact(Tag p, Tag o, double fx, double fy, double fz, double cx, double cy,
                      double cz)
{
  ContactSample s;
  s.p = p;
  s.o = o;
  s.f[0] = fx;
  s.f[1] = fy;
  s.f[2] = fz;
  s.c[0] = cx;
  s.c[1] = cy;
  s.c[2] = cz;
  return s;
}

Tensor diag(double a, double b, double c)
{
  Tensor t;
  t.m[0][0] = a;
  t.m[1][1] = b;
  t.m[2][2] = c;
  return t;
}

}    // namespace

// ----------------------------------------------------------------- algebra
TEST(AEAlgebra, ScalarMomentOfDoubleCoupleIsItsEigenvalue)
{
  Tensor t;
  t.m[0][2] = t.m[2][0] = 3.0e6;    // eigenvalues (3e6, 0, -3e6)
  EXPECT_DOUBLE_EQ(scalar_moment(t), 3.0e6);
  // a uniaxial dipole m: sqrt(m^2/2)
  EXPECT_DOUBLE_EQ(scalar_moment(diag(2.0, 0.0, 0.0)), std::sqrt(2.0));
}

TEST(AEAlgebra, MomentMagnitudeHanksKanamoriSI)
{
  EXPECT_NEAR(moment_magnitude(1.0e9), 2.0 / 3.0 * 9.0 - 6.07, 1e-12);
  EXPECT_NEAR(moment_magnitude(1.0), -6.07, 1e-12);
  // one magnitude unit = a factor 10^1.5 in moment
  EXPECT_NEAR(moment_magnitude(std::pow(10.0, 1.5) * 4.2e5) - moment_magnitude(4.2e5), 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(moment_magnitude(0.0)));
}

TEST(AEAlgebra, EigenvaluesOfRotatedDiagonal)
{
  // R diag(5, 2, -1) R^T with R a rotation by 30 degrees about z then 40 about x
  const double a = M_PI / 6, b = 2 * M_PI / 9;
  const double Rz[3][3] = {{cos(a), -sin(a), 0}, {sin(a), cos(a), 0}, {0, 0, 1}};
  const double Rx[3][3] = {{1, 0, 0}, {0, cos(b), -sin(b)}, {0, sin(b), cos(b)}};
  double R[3][3] = {};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) R[i][j] += Rx[i][k] * Rz[k][j];
  const double d[3] = {5.0, 2.0, -1.0};
  Tensor t;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) t.m[i][j] += R[i][k] * d[k] * R[j][k];
  double ev[3];
  eigenvalues(t, ev);
  EXPECT_NEAR(ev[0], 5.0, 1e-12);
  EXPECT_NEAR(ev[1], 2.0, 1e-12);
  EXPECT_NEAR(ev[2], -1.0, 1e-12);
}

TEST(AEAlgebra, DecompositionVavrycuk)
{
  // explosion: all isotropic
  Decomposition d = decompose(diag(1, 1, 1));
  EXPECT_NEAR(d.iso, 1.0, 1e-12);
  EXPECT_NEAR(d.dc, 0.0, 1e-12);
  EXPECT_NEAR(d.clvd, 0.0, 1e-12);
  // implosion: negative isotropic
  d = decompose(diag(-2, -2, -2));
  EXPECT_NEAR(d.iso, -1.0, 1e-12);
  // double couple (1, 0, -1)
  d = decompose(diag(1, 0, -1));
  EXPECT_NEAR(d.dc, 1.0, 1e-12);
  EXPECT_NEAR(d.iso, 0.0, 1e-12);
  EXPECT_NEAR(d.clvd, 0.0, 1e-12);
  // CLVD (2, -1, -1): M_CLVD = 2/3 (2 - 1 + 2) = 2, M_DC = 0
  d = decompose(diag(2, -1, -1));
  EXPECT_NEAR(d.clvd, 1.0, 1e-12);
  EXPECT_NEAR(d.dc, 0.0, 1e-12);
  // uniaxial dipole (m, 0, 0): M_ISO = m/3, deviatoric (2m/3, -m/3, -m/3),
  // M_CLVD = 2/3 (2m/3 - m/3 + 2m/3) = 2m/3, M_DC = 0: iso 1/3, clvd 2/3
  d = decompose(diag(0, 0, 7.0));
  EXPECT_NEAR(d.iso, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(d.clvd, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(d.dc, 0.0, 1e-12);
  // |iso| + |clvd| + dc = 1 for a general tensor
  Tensor g;
  g.m[0][0] = 1.5;
  g.m[1][1] = -0.3;
  g.m[2][2] = 0.4;
  g.m[0][1] = g.m[1][0] = 0.7;
  g.m[1][2] = g.m[2][1] = -0.2;
  d = decompose(g);
  EXPECT_NEAR(std::fabs(d.iso) + std::fabs(d.clvd) + d.dc, 1.0, 1e-12);
  EXPECT_GE(d.dc, 0.0);
}

TEST(AEAlgebra, ShearWaveSpeedUniformStrain)
{
  // three bonds kn = 2, ks = 1, L = 1 and four masses 0.5: sum (2 kn + 3 ks) L^2
  // = 3 * 7 = 21, Vs = sqrt(21 / (30 * 2))
  EXPECT_NEAR(shear_wave_speed(21.0, 2.0), std::sqrt(21.0 / 60.0), 1e-15);
  EXPECT_EQ(shear_wave_speed(0.0, 2.0), 0.0);
}

// ------------------------------------------------------------ clustering
TEST(AEClustering, CloseBreaksWithinWindowFormOneEvent)
{
  Box box;
  Catalogue cat(1.0, 10.0);
  cat.add(rupture(1, 0.0, 1, 2, 1, 0.0), box);
  EXPECT_TRUE(cat.close_before(5.0).empty());
  cat.add(rupture(5, 5.0, 3, 4, 2, 0.8), box);    // 0.8 <= 1, 5 <= 0 + 10
  ASSERT_EQ(cat.open().size(), 1u);
  const Event &e = cat.open()[0];
  EXPECT_EQ(e.ruptures.size(), 2u);
  EXPECT_EQ(e.ntensile(), 1);
  EXPECT_EQ(e.particles.size(), 4u);
  double xc[3];
  e.centroid(box, xc);
  EXPECT_DOUBLE_EQ(xc[0], 0.4);
  // the window runs from the first rupture: open until 0 + 10, whatever joined later
  EXPECT_TRUE(cat.close_before(10.0).empty());
  auto closed = cat.close_before(10.5);
  ASSERT_EQ(closed.size(), 1u);
  EXPECT_EQ(closed[0].step_first, 1);
  EXPECT_TRUE(cat.open().empty());
}

TEST(AEClustering, FarBreaksFormTwoEvents)
{
  Box box;
  Catalogue cat(1.0, 10.0);
  cat.add(rupture(1, 0.0, 1, 2, 1, 0.0), box);
  cat.add(rupture(2, 1.0, 3, 4, 1, 0.0, 1.2), box);    // 1.2 > 1
  EXPECT_EQ(cat.open().size(), 2u);
  auto closed = cat.close_all();
  ASSERT_EQ(closed.size(), 2u);
  EXPECT_EQ(closed[0].step_first, 1);
  EXPECT_EQ(closed[1].step_first, 2);
}

TEST(AEClustering, LateBreakStartsANewEvent)
{
  Box box;
  Catalogue cat(1.0, 10.0);
  cat.add(rupture(1, 0.0, 1, 2, 1, 0.0), box);
  const double t = 10.5;    // after the window of the first
  auto closed = cat.close_before(t);
  EXPECT_EQ(closed.size(), 1u);
  cat.add(rupture(11, t, 3, 4, 1, 0.5), box);
  ASSERT_EQ(cat.open().size(), 1u);
  EXPECT_EQ(cat.open()[0].ruptures.size(), 1u);
  // even without closing first, an expired event is not joined
  Catalogue cat2(1.0, 10.0);
  cat2.add(rupture(1, 0.0, 1, 2, 1, 0.0), box);
  cat2.add(rupture(11, t, 3, 4, 1, 0.5), box);
  EXPECT_EQ(cat2.open().size(), 2u);
}

TEST(AEClustering, LinkingBreakMergesEvents)
{
  Box box;
  Catalogue cat(1.0, 10.0);
  cat.add(rupture(1, 0.0, 1, 2, 1, 0.0), box);
  cat.add(rupture(2, 1.0, 3, 4, 2, 1.8), box);    // 1.8 from the first: its own event
  ASSERT_EQ(cat.open().size(), 2u);
  cat.add(rupture(3, 2.0, 5, 6, 1, 0.9), box);    // 0.9 from both
  ASSERT_EQ(cat.open().size(), 1u);
  const Event &e = cat.open()[0];
  EXPECT_EQ(e.ruptures.size(), 3u);
  EXPECT_EQ(e.step_first, 1);
  EXPECT_EQ(e.ntensile(), 2);
  EXPECT_EQ(e.particles.size(), 6u);
}

TEST(AEClustering, PeriodicMinimumImage)
{
  Box box;
  box.len[0] = 10.0;
  box.periodic[0] = true;
  Catalogue cat(1.0, 10.0);
  cat.add(rupture(1, 0.0, 1, 2, 1, 0.2), box);
  cat.add(rupture(2, 1.0, 3, 4, 1, 9.9), box);    // 0.3 apart through the boundary
  ASSERT_EQ(cat.open().size(), 1u);
  double xc[3];
  cat.open()[0].centroid(box, xc);
  EXPECT_NEAR(xc[0], 0.05, 1e-14);    // mean of 0.2 and -0.1
}

// ------------------------------------------------------- moment tensors
// A single tensile break in a chain 1-2-3-4 along x (centres 0, D, 2D, 3D,
// equal radii, contact points midway) under tension T: bond 2-3 breaks at
// x = 1.5 D. The event's particles are 2 and 3; its contacts are 2-1 (at
// 0.5 D) and 3-4 (at 2.5 D); the broken bond 2-3 is internal. Before: the
// force on 2 from 1 is -T x, on 3 from 4 +T x. After the release the undamped
// particles swing through the reversed forces (+T x on 2, -T x on 3): the
// force on the outside particle changes by dF = -(f - f0) = -2T x at
// R = -D x and +2T x at R = +D x, M_xx = 2 (2 T D) = 4 T D; every other
// component 0. M0 = 4 T D / sqrt 2, iso 1/3, clvd 2/3, dc 0 (a uniaxial
// dipole), positive (the crack pushes its surroundings apart).
TEST(AEMoment, SingleTensileBreak)
{
  const double T = 3.5e6, D = 1.0;
  Box box;
  Catalogue cat(2.0, 1.0);
  cat.add(rupture(10, 0.1, 2, 3, 1, 1.5 * D), box);
  // the break step: the baseline
  std::vector<ContactSample> s0 = {
      contact(2, 1, -T, 0, 0, 0.5 * D, 0, 0), contact(3, 4, T, 0, 0, 2.5 * D, 0, 0),
      // internal contact (a broken bond still touching): ignored
      contact(2, 3, 5.0, 0, 0, 1.5 * D, 0, 0), contact(3, 2, -5.0, 0, 0, 1.5 * D, 0, 0)};
  cat.sample(10, 0.1, s0, box);
  EXPECT_EQ(cat.open()[0].m0_max, 0.0);
  EXPECT_EQ(cat.open()[0].contacts.size(), 2u);
  // halfway: no force
  std::vector<ContactSample> s1 = {contact(2, 1, 0, 0, 0, 0.5 * D, 0, 0),
                                   contact(3, 4, 0, 0, 0, 2.5 * D, 0, 0)};
  cat.sample(11, 0.2, s1, box);
  EXPECT_NEAR(cat.open()[0].m_max.m[0][0], 2 * T * D, 1e-9 * T);
  // the reversal
  std::vector<ContactSample> s2 = {contact(2, 1, T, 0, 0, 0.5 * D, 0, 0),
                                   contact(3, 4, -T, 0, 0, 2.5 * D, 0, 0)};
  cat.sample(12, 0.3, s2, box);
  // back to the baseline: the retained tensor stays the largest
  cat.sample(13, 0.4, s0, box);
  auto closed = cat.close_all();
  ASSERT_EQ(closed.size(), 1u);
  const Event &e = closed[0];
  EXPECT_NEAR(e.m_max.m[0][0], 4 * T * D, 1e-9 * T);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      if (i || j) { EXPECT_EQ(e.m_max.m[i][j], 0.0); }
  EXPECT_NEAR(e.m0_max, 4 * T * D / std::sqrt(2.0), 1e-9 * T);
  EXPECT_DOUBLE_EQ(e.t_max, 0.3);
  EXPECT_NEAR(moment_magnitude(e.m0_max), 2.0 / 3.0 * std::log10(4 * T * D / std::sqrt(2.0)) - 6.07,
              1e-12);
  const Decomposition d = decompose(e.m_max);
  EXPECT_NEAR(d.iso, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(d.clvd, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(d.dc, 0.0, 1e-12);
}

// A single shear break: particles a (tag 1, centre (0,0,h)) and b (tag 2,
// (0,0,-h)) bonded at the origin with shear force S: on a -S x, on b +S x.
// Each is in equilibrium of force and moment with three outside contacts:
// a: +S x at (0,0,2h), +S z at (h,0,h), -S z at (-h,0,h); b: the point
// reflection, -S x at (0,0,-2h), +S z at (h,0,-h), -S z at (-h,0,-h) (sum of
// moments about each centre zero). The break releases all of it: every
// contact force goes to zero, dF = f0 on the outside particles, and
// A_xz = 2hS + 2hS = 4hS, A_zx = 4 hS, A_zz = hS - hS - hS + hS = 0: a pure
// double couple M_xz = M_zx = 4 h S, M0 = 4 h S, dc = 1.
TEST(AEMoment, SingleShearBreak)
{
  const double S = 2.0e6, h = 0.5;
  Box box;
  Catalogue cat(2.0, 1.0);
  cat.add(rupture(3, 0.0, 1, 2, 2, 0, 0, 0), box);
  std::vector<ContactSample> before = {
      contact(1, 10, S, 0, 0, 0, 0, 2 * h), contact(1, 11, 0, 0, S, h, 0, h),
      contact(1, 12, 0, 0, -S, -h, 0, h),   contact(2, 20, -S, 0, 0, 0, 0, -2 * h),
      contact(2, 21, 0, 0, S, h, 0, -h),    contact(2, 22, 0, 0, -S, -h, 0, -h),
      contact(1, 2, -S, 0, 0, 0, 0, 0),     contact(2, 1, S, 0, 0, 0, 0, 0)};
  cat.sample(3, 0.0, before, box);
  // relaxed: no forces (contacts absent from the sample count as zero)
  cat.sample(4, 0.1, {}, box);
  auto closed = cat.close_all();
  ASSERT_EQ(closed.size(), 1u);
  const Tensor &m = closed[0].m_max;
  EXPECT_NEAR(m.m[0][2], 4 * h * S, 1e-9 * S);
  EXPECT_NEAR(m.m[2][0], 4 * h * S, 1e-9 * S);
  EXPECT_NEAR(m.m[2][2], 0.0, 1e-9 * S);
  EXPECT_NEAR(m.m[0][0], 0.0, 1e-9 * S);
  EXPECT_NEAR(closed[0].m0_max, 4 * h * S, 1e-9 * S);
  const Decomposition d = decompose(m);
  EXPECT_NEAR(d.dc, 1.0, 1e-12);
  EXPECT_NEAR(d.iso, 0.0, 1e-12);
  EXPECT_EQ(closed[0].ntensile(), 0);
}

// Two tensile breaks of the chain kind far apart (not clustered) give two
// events of 4 T D each; the same two breaks close together (clustered) share
// the particle between them, whose contact with the other break's particle is
// internal: breaks 2-3 at 1.5 D and 3-4 at 2.5 D of a chain 1-2-3-4-5 release
// the contacts 2-1 (at 0.5 D) and 4-5 (at 3.5 D); the centroid is at 2 D, so
// the arms are -1.5 D and +1.5 D and the reversal gives M_xx = 2 (2T)(1.5 D) = 6 T D.
TEST(AEMoment, TwoBreaksClusteredOrNot)
{
  const double T = 1.0e6, D = 1.0;
  Box box;
  {
    Catalogue cat(2.0, 1.0);
    cat.add(rupture(1, 0.0, 2, 3, 1, 1.5), box);
    cat.add(rupture(1, 0.0, 12, 13, 1, 101.5), box);
    ASSERT_EQ(cat.open().size(), 2u);
    std::vector<ContactSample> s0 = {
        contact(2, 1, -T, 0, 0, 0.5, 0, 0), contact(3, 4, T, 0, 0, 2.5, 0, 0),
        contact(12, 11, -T, 0, 0, 100.5, 0, 0), contact(13, 14, T, 0, 0, 102.5, 0, 0)};
    std::vector<ContactSample> s1 = s0;
    for (auto &c : s1) c.f[0] = -c.f[0];
    cat.sample(1, 0.0, s0, box);
    cat.sample(2, 0.1, s1, box);
    auto closed = cat.close_all();
    ASSERT_EQ(closed.size(), 2u);
    for (const Event &e : closed) EXPECT_NEAR(e.m_max.m[0][0], 4 * T * D, 1e-9 * T);
  }
  {
    Catalogue cat(2.0, 1.0);
    cat.add(rupture(1, 0.0, 2, 3, 1, 1.5), box);
    cat.add(rupture(1, 0.0, 3, 4, 1, 2.5), box);
    ASSERT_EQ(cat.open().size(), 1u);
    std::vector<ContactSample> s0 = {
        contact(2, 1, -T, 0, 0, 0.5, 0, 0), contact(4, 5, T, 0, 0, 3.5, 0, 0),
        contact(3, 2, 0, 0, 0, 1.5, 0, 0), contact(3, 4, 0, 0, 0, 2.5, 0, 0)};
    std::vector<ContactSample> s1 = s0;
    for (auto &c : s1) c.f[0] = -c.f[0];
    cat.sample(1, 0.0, s0, box);
    cat.sample(2, 0.1, s1, box);
    auto closed = cat.close_all();
    ASSERT_EQ(closed.size(), 1u);
    EXPECT_EQ(closed[0].ruptures.size(), 2u);
    EXPECT_EQ(closed[0].contacts.size(), 2u);
    EXPECT_NEAR(closed[0].m_max.m[0][0], 6 * T * D, 1e-9 * T);
  }
}

// A contact that forms during the event starts from zero force; a particle that
// joins later takes its contacts' forces at its joining step as their baseline.
TEST(AEMoment, BaselinesOfLateContactsAndParticles)
{
  Box box;
  Catalogue cat(5.0, 10.0);
  cat.add(rupture(1, 0.0, 1, 2, 1, 0.0), box);
  cat.sample(1, 0.0, {contact(1, 7, 0, 0, -4.0, 0, 0, -1)}, box);
  // a new contact of particle 1 at (1,0,0) with force +3 x on 1
  cat.sample(2, 1.0, {contact(1, 7, 0, 0, -4.0, 0, 0, -1), contact(1, 8, 3.0, 0, 0, 1, 0, 0)}, box);
  // dF on 8 = -3 x at R = (1,0,0): M_xx = -3
  EXPECT_NEAR(cat.open()[0].m_max.m[0][0], -3.0, 1e-14);
  // particle 9 joins at step 3 with a contact force of 100 z: no change yet
  cat.add(rupture(3, 2.0, 2, 9, 1, 0.0), box);
  cat.sample(3, 2.0,
             {contact(1, 7, 0, 0, -4.0, 0, 0, -1), contact(1, 8, 3.0, 0, 0, 1, 0, 0),
              contact(9, 6, 0, 0, 100.0, 0, 0, 2)},
             box);
  const Event &e = cat.open()[0];
  EXPECT_EQ(e.contacts.size(), 3u);
  EXPECT_EQ(e.contacts.at({9, 6}).base[2], 100.0);
  EXPECT_EQ(e.contacts.at({1, 8}).base[0], 0.0);
}

// A rupture front moving steadily (one rupture per time unit, 0.5 apart, radius 1,
// window 3): an event holds the ruptures of its first window only, so the front gives
// events of 4, 4 and 2 ruptures instead of one event growing without end.
TEST(AEClustering, SteadyFrontGivesEventsOfOneWindow)
{
  Box box;
  Catalogue cat(1.0, 3.0);
  for (int k = 0; k < 10; k++) cat.add(rupture(k, (double) k, 2 * k, 2 * k + 1, 1, 0.5 * k), box);
  auto closed = cat.close_all();
  ASSERT_EQ(closed.size(), 3u);
  EXPECT_EQ(closed[0].ruptures.size(), 4u);
  EXPECT_EQ(closed[1].ruptures.size(), 4u);
  EXPECT_EQ(closed[2].ruptures.size(), 2u);
  EXPECT_EQ(closed[1].step_first, 4);
}
