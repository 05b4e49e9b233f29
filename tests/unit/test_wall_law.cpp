// BONDGRAN - unit tests of the sphere-wall law (fix wall/bondgran) against analytic answers
// SPDX-License-Identifier: GPL-2.0-only
#include "bondgran_wall_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace BondGran;

namespace {

constexpr double EPS = std::numeric_limits<double>::epsilon();

struct Face {
  int axis;
  double sign;
};
const Face FACES[6] = {{0, 1.0}, {0, -1.0}, {1, 1.0}, {1, -1.0}, {2, 1.0}, {2, -1.0}};

void cross(const double *a, const double *b, double *c)
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

double norm(const double *a)
{
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

WallParams rock_wall()
{
  WallParams p;
  p.kn = 3.75e9;
  p.kt = 1.25e9;
  p.mu = std::tan(18.0 * M_PI / 180.0);
  return p;
}

}    // namespace

// Fn = kn (R - d) along the inward normal; a frictionless wall adds nothing else
TEST(WallLaw, NormalForceAlongInwardNormal)
{
  WallParams p = rock_wall();
  p.mu = 0.0;
  const double R = 0.8, d = 0.75;
  for (const Face &w : FACES) {
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    const double v[3] = {0.3, -0.2, 0.1}, om[3] = {1.0, 2.0, -3.0};
    const double fn = wall_contact(p, w.axis, w.sign, R, d, v, om, nullptr, 1e-4, true, f, t);
    const double expect = p.kn * (R - d);
    EXPECT_NEAR(fn, expect, 4 * EPS * expect);
    for (int k = 0; k < 3; k++) {
      EXPECT_EQ(f[k], k == w.axis ? w.sign * fn : 0.0);
      EXPECT_EQ(t[k], 0.0);
    }
  }
}

// a centre beyond the plane (d < 0) is pushed back into the domain, harder
TEST(WallLaw, CentreBehindThePlaneIsPushedBack)
{
  const WallParams p = rock_wall();
  for (const Face &w : FACES) {
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0}, u[3] = {0, 0, 0};
    const double v[3] = {0, 0, 0}, om[3] = {0, 0, 0};
    wall_contact(p, w.axis, w.sign, 0.5, -0.1, v, om, u, 1e-4, true, f, t);
    EXPECT_GT(w.sign * f[w.axis], p.kn * 0.5);
  }
}

// one step of sticking: u = v_t dt with v_t the contact point's tangential
// velocity v - R omega x n; F_t = -kt u; torque = (-R n) x F_t
TEST(WallLaw, StickIncrementForceAndTorque)
{
  const WallParams p = rock_wall();
  const double R = 0.7, d = 0.69, dt = 2e-4;
  const double v[3] = {0.01, -0.02, 0.015}, om[3] = {0.03, 0.01, -0.02};
  for (const Face &w : FACES) {
    double n[3] = {0, 0, 0};
    n[w.axis] = w.sign;
    double wxn[3];
    cross(om, n, wxn);
    double vc[3], vn = 0.0;
    for (int k = 0; k < 3; k++) vc[k] = v[k] - R * wxn[k];
    for (int k = 0; k < 3; k++) vn += vc[k] * n[k];
    double ft[3];
    for (int k = 0; k < 3; k++) ft[k] = -p.kt * (vc[k] - vn * n[k]) * dt;
    double arm[3] = {-R * n[0], -R * n[1], -R * n[2]}, tq[3];
    cross(arm, ft, tq);
    // the stick assumption holds: |F_t| well below mu Fn
    ASSERT_LT(norm(ft), 0.5 * p.mu * p.kn * (R - d));

    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0}, u[3] = {0, 0, 0};
    const double fn = wall_contact(p, w.axis, w.sign, R, d, v, om, u, dt, true, f, t);
    const double fscale = p.kt * 0.1 * dt;
    for (int k = 0; k < 3; k++) {
      const double fexp = ft[k] + (k == w.axis ? w.sign * fn : 0.0);
      EXPECT_NEAR(f[k], fexp, 8 * EPS * (std::fabs(fexp) + fscale)) << "face " << w.axis;
      EXPECT_NEAR(t[k], tq[k], 8 * EPS * R * fscale) << "face " << w.axis;
      EXPECT_NEAR(u[k], -ft[k] / p.kt, 8 * EPS * 0.1 * dt);
    }
    EXPECT_EQ(u[w.axis], 0.0);
  }
}

// rolling without slip (contact point at rest) adds no displacement
TEST(WallLaw, RollingWithoutSlipKeepsTheDisplacement)
{
  const WallParams p = rock_wall();
  const double R = 0.9, d = 0.899, dt = 3e-4;
  const double om[3] = {0.7, -1.1, 0.4};
  for (const Face &w : FACES) {
    double n[3] = {0, 0, 0};
    n[w.axis] = w.sign;
    double v[3];
    cross(om, n, v);
    for (int k = 0; k < 3; k++) v[k] = R * v[k] + 0.2 * n[k];    // plus a normal part
    double u[3] = {0, 0, 0};
    u[(w.axis + 1) % 3] = 1e-6;
    u[(w.axis + 2) % 3] = -2e-6;
    const double u0[3] = {u[0], u[1], u[2]};
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    wall_contact(p, w.axis, w.sign, R, d, v, om, u, dt, true, f, t);
    for (int k = 0; k < 3; k++) EXPECT_NEAR(u[k], u0[k], 4 * EPS * R * 1.2 * dt);
    for (int k = 0; k < 3; k++) {
      if (k == w.axis) continue;
      EXPECT_NEAR(f[k], -p.kt * u0[k], 4 * EPS * p.kt * (2e-6 + dt));
    }
  }
}

// sliding: |F_t| = mu Fn exactly, opposite to the displacement, and the
// displacement is scaled back to |kt u| = mu Fn
TEST(WallLaw, CoulombLimitWhileSliding)
{
  const WallParams p = rock_wall();
  const double R = 0.6, d = 0.59, dt = 1e-4;
  for (const Face &w : FACES) {
    const int b = (w.axis + 1) % 3, c = (w.axis + 2) % 3;
    double u[3] = {0, 0, 0};
    u[b] = 3e-2;
    u[c] = 4e-2;    // kt |u| = 6.25e7 > mu Fn = 0.325 * 3.75e7
    const double v[3] = {0, 0, 0}, om[3] = {0, 0, 0};
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    const double fn = wall_contact(p, w.axis, w.sign, R, d, v, om, u, dt, true, f, t);
    const double fmax = p.mu * fn;
    ASSERT_GT(p.kt * 5e-2, fmax);
    EXPECT_NEAR(std::hypot(f[b], f[c]), fmax, 4 * EPS * fmax);
    EXPECT_NEAR(f[b] / fmax, -0.6, 8 * EPS);
    EXPECT_NEAR(f[c] / fmax, -0.8, 8 * EPS);
    EXPECT_NEAR(p.kt * std::hypot(u[b], u[c]), fmax, 8 * EPS * fmax);
    EXPECT_NEAR(u[b] / u[c], 0.75, 8 * EPS);
  }
}

// setup (update = false): the force of the stored displacement, no increment
TEST(WallLaw, SetupEvaluatesWithoutIncrement)
{
  const WallParams p = rock_wall();
  const double v[3] = {1.0, 2.0, 3.0}, om[3] = {4.0, 5.0, 6.0};
  double u[3] = {1e-6, 2e-6, 5.0};    // normal part (5.0) is not a tangential displacement
  double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
  wall_contact(p, 2, 1.0, 0.5, 0.49, v, om, u, 1e-3, false, f, t);
  EXPECT_EQ(u[0], 1e-6);
  EXPECT_EQ(u[1], 2e-6);
  EXPECT_EQ(f[0], -p.kt * 1e-6);
  EXPECT_EQ(f[1], -p.kt * 2e-6);
  EXPECT_NEAR(f[2], p.kn * 0.01, 16 * EPS * p.kn * 0.5);
}

// zero friction or zero kt: frictional() is false (the fix stores no history)
TEST(WallLaw, FrictionalNeedsBothKtAndMu)
{
  WallParams p = rock_wall();
  EXPECT_TRUE(p.frictional());
  p.mu = 0.0;
  EXPECT_FALSE(p.frictional());
  p = rock_wall();
  p.kt = 0.0;
  EXPECT_FALSE(p.frictional());
}

// many sliding steps in one direction: the force stays at -mu Fn (energy is
// dissipated at the rate mu Fn v)
TEST(WallLaw, SteadySlidingHoldsTheLimit)
{
  const WallParams p = rock_wall();
  const double R = 1.0, d = 0.999, dt = 2e-4, vx = 0.5;
  double u[3] = {0, 0, 0};
  const double v[3] = {vx, 0, 0}, om[3] = {0, 0, 0};
  const double fmax = p.mu * p.kn * (R - d);
  // steps until the spring reaches the limit: kt vx dt n >= mu Fn
  const int nstick = static_cast<int>(std::ceil(fmax / (p.kt * vx * dt)));
  for (int s = 0; s < nstick + 50; s++) {
    double f[3] = {0, 0, 0}, t[3] = {0, 0, 0};
    wall_contact(p, 2, 1.0, R, d, v, om, u, dt, true, f, t);
    if (s >= nstick) {
      EXPECT_NEAR(f[0], -fmax, 8 * EPS * fmax);
      EXPECT_NEAR(t[1], R * fmax, 8 * EPS * R * fmax);
    } else if (s < nstick - 1) {
      EXPECT_NEAR(f[0], -p.kt * vx * dt * (s + 1), 1e-12 * fmax);
    }
  }
}
