// BONDGRAN - unit tests of the bond/contact law against analytic answers
// SPDX-License-Identifier: GPL-2.0-only
#include "bondgran_law.h"
#include "law_oracles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace BondGran;

namespace {

constexpr double EPS = std::numeric_limits<double>::epsilon();

Material rock(double zeta = 0.0)
{
  Material m;
  m.E = 5e9;
  m.ratio = 1.0 / 3.0;
  m.tensile = 4.5e6;
  m.cohesion = 5e6;
  m.tan_phib = std::tan(18.0 * PI / 180.0);
  m.tan_phir = std::tan(10.0 * PI / 180.0);
  m.zeta = zeta;
  return m;
}

struct Bond {
  PairParams p;
  double h[H_SIZE] = {0};
  double n[3] = {0, 0, 1};
  double radsum;
  Bond(const Material &m, double Ra, double Rb, double d0)
  {
    p = make_params(m, Ra, m, Rb);
    radsum = Ra + Rb;
    h[H_FLAG] = FLAG_BONDED;
    h[H_D0] = d0;
  }
  Result at(double D, const double *dus = nullptr, bool update = true)
  {
    static const double zero[3] = {0, 0, 0};
    return evaluate(p, h, D, radsum, n, dus ? dus : zero, update);
  }
};

}    // namespace

TEST(Params, StiffnessAndArea)
{
  const Material m = rock();
  const double Ra = 0.5, Rb = 1.0;
  const PairParams p = make_params(m, Ra, m, Rb);
  EXPECT_NEAR(p.kn, 2.0 * m.E * Ra * Rb / (Ra + Rb), 1e-12 * p.kn);
  EXPECT_NEAR(p.ks, p.kn / 3.0, 1e-12 * p.kn);
  EXPECT_NEAR(p.A, PI * Ra * Ra, 1e-15);
  EXPECT_NEAR(p.ft, m.tensile * PI * Ra * Ra, 1e-9);
  EXPECT_NEAR(p.d_el, p.ft / p.kn, 1e-20);
  EXPECT_TRUE(p.can_bond);
}

TEST(Params, MixingOfTwoMaterials)
{
  Material a = rock(), b = rock();
  b.E = 20e9;
  b.ratio = 0.5;
  b.tensile = 1e6;
  b.cohesion = 2e6;
  b.tan_phib = std::tan(30.0 * PI / 180.0);
  const double Ra = 0.7, Rb = 1.1;
  const PairParams p = make_params(a, Ra, b, Rb);
  const double kna = a.E * Ra, knb = b.E * Rb;
  EXPECT_NEAR(p.kn, 2 * kna * knb / (kna + knb), 1e-12 * p.kn);
  const double ksa = a.ratio * a.E * Ra, ksb = b.ratio * b.E * Rb;
  EXPECT_NEAR(p.ks, 2 * ksa * ksb / (ksa + ksb), 1e-12 * p.ks);
  EXPECT_DOUBLE_EQ(p.ft, 1e6 * p.A);
  EXPECT_DOUBLE_EQ(p.fc, 2e6 * p.A);
  EXPECT_DOUBLE_EQ(p.tan_phib, a.tan_phib);
  Material none = rock();
  none.tensile = none.cohesion = 0.0;
  EXPECT_FALSE(make_params(none, 1.0, none, 1.0).can_bond);
  EXPECT_FALSE(make_params(a, 1.0, none, 1.0).can_bond);
}

TEST(Bonded, ElasticNormalCompressionAndTension)
{
  Bond b(rock(), 1.0, 1.0, 2.0);
  for (double un : {1e-5, 3e-4, -1e-5, -0.5 * b.p.d_el}) {
    const Result r = b.at(2.0 - un);
    EXPECT_EQ(r.broke, Break::NONE);
    EXPECT_NEAR(r.fn, b.p.kn * un, 1e-9 * std::fabs(b.p.kn * un));
  }
}

TEST(Bonded, NoForceAtCreationEvenAtAGap)
{
  // bonded at a gap of 1% of the radius sum: un = d0 - D = 0 at creation
  Bond b(rock(), 0.6, 0.9, 1.01 * 1.5);
  const Result r = b.at(1.01 * 1.5);
  EXPECT_EQ(r.fn, 0.0);
  EXPECT_EQ(r.fs[0], 0.0);
  EXPECT_EQ(r.broke, Break::NONE);
}

TEST(Bonded, TensilePeakExactlyTA)
{
  Bond b(rock(), 1.0, 1.0, 2.0);
  const double del = b.p.d_el;
  // just below the elastic limit: force is kn*u, which tends to t*A
  Result r = b.at(2.0 + del * (1 - 1e-9));
  EXPECT_EQ(r.broke, Break::NONE);
  EXPECT_NEAR(-r.fn, b.p.ft, 1e-8 * b.p.ft);
  // beyond it (zeta = 0): tensile break, trial force reported, zero force applied
  r = b.at(2.0 + del * (1 + 1e-9));
  EXPECT_EQ(r.broke, Break::TENSILE);
  EXPECT_NEAR(r.fn_pre, b.p.ft, 1e-8 * b.p.ft);
  EXPECT_EQ(r.fn, 0.0);
  EXPECT_EQ(b.h[H_FLAG], FLAG_BROKEN);
}

TEST(Bonded, ZeroForceAfterTensileBreak)
{
  Bond b(rock(), 1.0, 1.0, 2.0);
  b.at(2.0 + 2 * b.p.d_el);
  ASSERT_EQ(b.h[H_FLAG], FLAG_BROKEN);
  // reloaded in tension: no force; still apart from contact (D > radsum)
  Result r = b.at(2.0 + 0.5 * b.p.d_el);
  EXPECT_EQ(r.fn, 0.0);
  // pushed into contact: unbonded contact law from radsum
  r = b.at(2.0 - 1e-4);
  EXPECT_NEAR(r.fn, b.p.kn * 1e-4, 1e-9 * b.p.kn * 1e-4);
  EXPECT_EQ(r.broke, Break::NONE);
}

TEST(Bonded, SofteningEnvelopeSecantAndRupture)
{
  const double zeta = 2.0;
  Bond b(rock(zeta), 1.0, 1.0, 2.0);
  const double del = b.p.d_el, dr = del * (1 + zeta), ft = b.p.ft;
  EXPECT_NEAR(b.p.d_r, dr, 1e-15);
  // load along the envelope
  for (double u : {0.5 * del, del, 1.5 * del, 2.0 * del}) {
    const Result r = b.at(2.0 + u);
    const double env = (u <= del) ? b.p.kn * u : ft * (dr - u) / (dr - del);
    EXPECT_NEAR(-r.fn, env, 1e-9 * ft) << "u/d_el=" << u / del;
    EXPECT_EQ(r.broke, Break::NONE);
  }
  // damage w = 1 - F_env(umax)/(tA) at umax = 2 d_el
  const double umax = 2.0 * del;
  const double fenv = ft * (dr - umax) / (dr - del);
  EXPECT_NEAR(damage(b.p, b.h[H_UMAX]), 1.0 - fenv / ft, 1e-12);
  // unload: secant through the envelope point at umax
  for (double u : {1.5 * del, 0.5 * del, 0.1 * del}) {
    const Result r = b.at(2.0 + u);
    EXPECT_NEAR(-r.fn, fenv * u / umax, 1e-9 * ft);
  }
  // compression after damage: full stiffness
  Result r = b.at(2.0 - 1e-6);
  EXPECT_NEAR(r.fn, b.p.kn * 1e-6, 1e-9 * b.p.kn * 1e-6);
  // reload past umax continues on the envelope
  r = b.at(2.0 + 2.5 * del);
  EXPECT_NEAR(-r.fn, ft * (dr - 2.5 * del) / (dr - del), 1e-9 * ft);
  // rupture beyond d_r
  r = b.at(2.0 + dr * (1 - 1e-9));
  EXPECT_EQ(r.broke, Break::NONE);
  r = b.at(2.0 + dr * (1 + 1e-9));
  EXPECT_EQ(r.broke, Break::TENSILE);
  EXPECT_EQ(r.fn, 0.0);
}

TEST(Bonded, ElasticShearIncrementAndRotation)
{
  Bond b(rock(), 1.0, 1.0, 2.0);
  const double dus[3] = {1e-7, 0.0, 0.0};
  Result r = b.at(2.0, dus);
  EXPECT_NEAR(r.fs[0], -b.p.ks * 1e-7, 1e-12 * b.p.ks * 1e-7);
  r = b.at(2.0, dus);
  EXPECT_NEAR(r.fs[0], -2 * b.p.ks * 1e-7, 1e-12 * b.p.ks * 1e-7);
  // rotate the normal by 90 degrees about y: stored force must be rotated
  // onto the new plane with its magnitude kept
  b.n[0] = 1;
  b.n[2] = 0;
  const double zero[3] = {0, 0, 0};
  b.h[H_FS + 2] = 1e-3 * std::fabs(b.h[H_FS]);    // give it a component in the new plane
  const double mag = std::sqrt(dot3(&b.h[H_FS], &b.h[H_FS]));
  r = b.at(2.0, zero);
  EXPECT_NEAR(r.fs[0], 0.0, 1e-12 * mag);
  EXPECT_NEAR(std::sqrt(dot3(r.fs, r.fs)), mag, 1e-12 * mag);
}

TEST(Bonded, ShearBreakOnMohrCoulombLine)
{
  const Material m = rock();
  for (double un : {0.0, 1e-4, 5e-4, -0.5e-4}) {
    Bond b(m, 1.0, 1.0, 2.0);
    const double D = 2.0 - un;
    const double fn = b.p.kn * un;
    const double fsmax = b.p.fc + fn * b.p.tan_phib;
    ASSERT_GT(fsmax, 0.0);
    // shear displacement giving |Fs| slightly below, then slightly above the line
    const double us = fsmax / b.p.ks;
    const double below[3] = {us * (1 - 1e-7), 0, 0};
    Result r = b.at(D, below);
    EXPECT_EQ(r.broke, Break::NONE) << "un=" << un;
    EXPECT_NEAR(std::fabs(r.fs[0]), fsmax, 1e-6 * fsmax);
    const double more[3] = {us * 2e-7, 0, 0};
    r = b.at(D, more);
    EXPECT_EQ(r.broke, Break::SHEAR) << "un=" << un;
    EXPECT_NEAR(r.fs_pre, fsmax, 1e-6 * fsmax);
    EXPECT_NEAR(r.fn_pre, std::fabs(fn), 1e-9 * (std::fabs(fn) + 1));
    EXPECT_EQ(b.h[H_FLAG], FLAG_BROKEN);
    if (un > 0.0) {
      // closer than the bond's reference: the bond's normal force, unchanged
      // (no jump), and sliding with Fs capped at Fn tan(phi_r); the reference kept
      EXPECT_EQ(r.fn, b.p.kn * (2.0 - D));
      EXPECT_EQ(r.fn, r.fn_pre);
      EXPECT_NEAR(std::sqrt(dot3(r.fs, r.fs)), fn * b.p.tan_phir, 1e-9 * fn);
      EXPECT_EQ(b.h[H_D0], 2.0);
    } else {
      EXPECT_EQ(r.fn, 0.0);
      EXPECT_EQ(std::sqrt(dot3(r.fs, r.fs)), 0.0);
      EXPECT_EQ(b.h[H_D0], std::min(D, b.radsum));
    }
  }
}

TEST(Bonded, DamageScalesCohesion)
{
  const double zeta = 1.0;
  Bond b(rock(zeta), 1.0, 1.0, 2.0);
  const double del = b.p.d_el;
  b.at(2.0 + 1.5 * del);    // into softening: w = 0.5
  const double w = damage(b.p, b.h[H_UMAX]);
  EXPECT_NEAR(w, 0.5, 1e-12);
  b.at(2.0);    // back to zero opening (on the secant), Fn = 0
  const double fsmax = b.p.fc * (1 - w);
  const double below[3] = {fsmax / b.p.ks * (1 - 1e-7), 0, 0};
  EXPECT_EQ(b.at(2.0, below).broke, Break::NONE);
  const double more[3] = {fsmax / b.p.ks * 2e-7, 0, 0};
  EXPECT_EQ(b.at(2.0, more).broke, Break::SHEAR);
}

TEST(Unbonded, ContactSlidingAtResidualFriction)
{
  const Material m = rock();
  const PairParams p = make_params(m, 1.0, m, 1.0);
  double h[H_SIZE] = {0};
  const double n[3] = {0, 0, 1};
  const double ov = 1e-4;
  const double fn = p.kn * ov;
  // small tangential step: elastic
  const double small[3] = {0, 1e-9, 0};
  Result r = evaluate(p, h, 2.0 - ov, 2.0, n, small, true);
  EXPECT_NEAR(r.fn, fn, 1e-9 * fn);
  EXPECT_NEAR(r.fs[1], -p.ks * 1e-9, 1e-9 * p.ks * 1e-9);
  // large step: slides with |Fs| = Fn tan(phi_r), opposite the motion
  const double big[3] = {0, 1.0, 0};
  r = evaluate(p, h, 2.0 - ov, 2.0, n, big, true);
  EXPECT_NEAR(std::sqrt(dot3(r.fs, r.fs)), fn * p.tan_phir, 1e-9 * fn);
  EXPECT_LT(r.fs[1], 0.0);
  // no tension for unbonded pairs, history cleared on separation
  r = evaluate(p, h, 2.0 + 1e-6, 2.0, n, small, true);
  EXPECT_EQ(r.fn, 0.0);
  EXPECT_EQ(h[H_FS + 1], 0.0);
  EXPECT_EQ(h[H_FLAG], FLAG_NONE);
}

TEST(Unbonded, SetupPassDoesNotAdvanceHistory)
{
  Bond b(rock(), 1.0, 1.0, 2.0);
  const double dus[3] = {1e-7, 0, 0};
  b.at(2.0, dus, false);
  EXPECT_EQ(b.h[H_FS], 0.0);
  b.at(2.0, dus, true);
  EXPECT_NEAR(b.h[H_FS], -b.p.ks * 1e-7, 1e-12 * b.p.ks * 1e-7);
}

TEST(Energy, ElasticEnergyFormula)
{
  Bond b(rock(), 1.0, 1.0, 2.0);
  const double fs[3] = {3.0, 4.0, 0.0};
  EXPECT_NEAR(elastic_energy(b.p, 10.0, fs), 50.0 / b.p.kn + 12.5 / b.p.ks, 100 * EPS);
}

// Critical-step estimates: the normal mode of two masses m on a spring kn is
// m_eff/kn with m_eff = m/2; the shear-rotation mode of two equal spheres
// (mass m, radius R, lever arms R) has 1/m_t = 2/m + 2 R^2/(2/5 m R^2) = 7/m.
TEST(TimeStep, NormalAndShearRotationModes)
{
  EXPECT_NEAR(normal_mode_dt2(4.0, 2.0, 2.0), 0.25, 4 * EPS);
  EXPECT_NEAR(normal_mode_dt2(3.0, 1.0, 2.0), 2.0 / 9.0, 4 * EPS);
  const double m = 3.0, R = 0.5, ks = 2.0;
  EXPECT_NEAR(shear_mode_dt2(ks, m, R, R, m, R, R), m / (7.0 * ks), 8 * EPS);
  // lever arms of zero: the centres only, m_t = m_eff
  EXPECT_NEAR(shear_mode_dt2(ks, m, R, 0.0, m, R, 0.0), 0.5 * m / ks, 8 * EPS);
}

// evaluate_pair() (the pair style's entry point, with its fast paths) gives
// the same forces, rupture and history, bit for bit, as the law without
// fast paths over a sequence of steps that unloads a pair through contact into
// tension and shears it: a never-bonded contact, a broken bond, and an intact
// bond that breaks in shear; with setup passes (no update) in between.
TEST(Split, EvaluatePairMatchesFullLawOverASequence)
{
  const Material m = rock(2.0);
  const double Ra = 0.7, Rb = 0.9;
  const PairConstants c = pair_constants(m, m);
  const double wa[3] = {0.3, -0.1, 0.2}, wb[3] = {-0.2, 0.4, 0.1};
  const double dt = 1e-4;
  for (const double flag : {FLAG_NONE, FLAG_BROKEN, FLAG_BONDED}) {
    double h1[H_SIZE] = {flag, 1.6005, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    double h2[H_SIZE] = {flag, 1.6005, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (int step = 0; step < 40; step++) {
      const double D = 1.6 - 1e-4 + 4e-6 * step;    // unloading through contact into tension
      const double th = 0.9273 + 2e-4 * step;       // the line of centres turns (shear)
      PairInput in;
      in.d[0] = D * std::sin(th);
      in.d[2] = D * std::cos(th);
      in.d[1] = 1e-3 * step * step * 1e-3;
      in.rsq = dot3(in.d, in.d);
      in.Ra = Ra;
      in.Rb = Rb;
      in.wa = wa;
      in.wb = wb;
      const bool update = (step % 5 != 4);
      const ContactGeometry g1 = contact_geometry(in, dt, h1, update);
      const PairResult r1 = evaluate_pair(c, g1, h1, update);
      const ContactGeometry g = contact_geometry(in, dt, h2, update);
      const Result r2 = evaluate(make_params(c, Ra, Rb, g.inv_radsum), h2, g.dist, g.radsum, g.n,
                                 g.dus, update, g.twist);
      EXPECT_EQ(r1.broke, r2.broke) << "step " << step;
      EXPECT_EQ(r1.fn, r2.fn) << "step " << step;
      for (int k = 0; k < 3; k++) EXPECT_EQ(r1.fs[k], r2.fs[k]);
      EXPECT_EQ(r1.fn_pre, r2.fn_pre);
      EXPECT_EQ(r1.fs_pre, r2.fs_pre);
      EXPECT_EQ(r1.energy_released, r2.energy_released);
      EXPECT_EQ(r1.d0_pre, r2.d0_pre);
      for (int k = 0; k < H_SIZE; k++) EXPECT_EQ(h1[k], h2[k]) << "step " << step << " slot " << k;
    }
    if (flag == FLAG_BONDED) { EXPECT_EQ(h1[H_FLAG], FLAG_BROKEN); }
  }
}

// The same over random states (every flag, compression to beyond rupture,
// damaged bonds, shear forces up to beyond the strength, spins, new pairs and
// setup passes): evaluate_pair() equals the law without fast paths bit for bit,
// and its geometry is that of the branch vector.
TEST(Split, EvaluatePairMatchesFullLawOnRandomStates)
{
  Material a = rock(1.0), b = rock();
  b.E = 7e9;
  b.tensile = 3e6;
  unsigned long long seed = 271828;
  auto uni = [&seed]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double) (seed >> 11) * (1.0 / 9007199254740992.0);
  };
  int broken = 0, intact = 0;
  for (int k = 0; k < 20000; k++) {
    const PairConstants c = pair_constants(a, (k % 3 == 0) ? b : a);
    const double Ra = 0.5 + 0.5 * uni(), Rb = 0.5 + 0.5 * uni(), radsum = Ra + Rb;
    const PairParams p = make_params(c, Ra, Rb, 1.0 / radsum);
    const double flag = (double) (int) (3.0 * uni());
    const double d0 = radsum * (0.995 + 0.015 * uni());
    const double dist = d0 + (2.0 * uni() - 1.0) * 2.0 * p.d_r;
    const double umax = (uni() < 0.2) ? uni() * p.d_r : 0.0;
    const double fsmag = uni() * 1.2 * (p.fc + std::fabs(p.kn * (d0 - dist)) * p.tan_phib);
    const double th = 0.5 + uni(), ph = 6.0 * uni();
    PairInput in;
    in.d[0] = dist * std::sin(th) * std::cos(ph);
    in.d[1] = dist * std::sin(th) * std::sin(ph);
    in.d[2] = dist * std::cos(th);
    in.rsq = dot3(in.d, in.d);
    in.Ra = Ra;
    in.Rb = Rb;
    const double wa[3] = {uni() - 0.5, uni() - 0.5, uni() - 0.5};
    const double wb[3] = {uni() - 0.5, uni() - 0.5, uni() - 0.5};
    in.wa = wa;
    in.wb = wb;
    // the previous branch vector a small step back (none: a new pair)
    const bool fresh = uni() < 0.1;
    double h[H_SIZE] = {flag,
                        d0,
                        fsmag * std::cos(th) * std::cos(ph),
                        fsmag * std::cos(th) * std::sin(ph),
                        -fsmag * std::sin(th),
                        umax};
    for (int q = 0; q < 3; q++) h[H_DPREV + q] = fresh ? 0.0 : in.d[q] + 1e-6 * (uni() - 0.5);
    const bool update = uni() < 0.8;
    double h1[H_SIZE], h2[H_SIZE];
    for (int q = 0; q < H_SIZE; q++) h1[q] = h2[q] = h[q];
    const ContactGeometry g1 = contact_geometry(in, 1e-4, h1, update);
    const PairResult r1 = evaluate_pair(c, g1, h1, update);
    const ContactGeometry g = contact_geometry(in, 1e-4, h2, update);
    // the pair's parameters with the loop's 1/(Ra + Rb) (from 1/(r^2 (Ra + Rb)))
    const PairParams pg = make_params(c, Ra, Rb, g.inv_radsum);
    const Result r2 = evaluate(pg, h2, g.dist, g.radsum, g.n, g.dus, update, g.twist);
    ASSERT_EQ(r1.broke, r2.broke) << "state " << k;
    ASSERT_EQ(r1.fn, r2.fn) << "state " << k;
    for (int q = 0; q < 3; q++) ASSERT_EQ(r1.fs[q], r2.fs[q]) << "state " << k;
    ASSERT_EQ(r1.fn_pre, r2.fn_pre);
    ASSERT_EQ(r1.fs_pre, r2.fs_pre);
    ASSERT_EQ(r1.energy_released, r2.energy_released);
    ASSERT_EQ(r1.d0_pre, r2.d0_pre);
    for (int q = 0; q < H_SIZE; q++) ASSERT_EQ(h1[q], h2[q]) << "state " << k << " slot " << q;
    ASSERT_EQ(r1.kn, pg.kn);
    ASSERT_EQ(r1.ks, pg.ks);
    EXPECT_NEAR(g1.dist, dist, 1e-14 * dist);
    EXPECT_NEAR(g1.ra + g1.rb, g1.dist, 1e-14 * dist);
    EXPECT_NEAR(g1.ra / g1.rb, Ra / Rb, 1e-14 * Ra / Rb);
    for (int q = 0; q < 3; q++) EXPECT_NEAR(g1.n[q] * dist, in.d[q], 1e-14 * dist);
    if (r1.broke != Break::NONE) broken++;
    if (flag == FLAG_BONDED && r1.broke == Break::NONE) intact++;
  }
  // bonds that stay intact (fast path or full law) and ruptures were sampled
  EXPECT_GT(broken, 500);
  EXPECT_GT(intact, 2000);
}

// The pair style's per-type-pair table (pair_constants + make_params(PairConstants))
// gives the parameters of make_params(Material): kn within the rounding of the
// two formulas (2 E Ra Rb/(Ra+Rb) against 2 (E Ra)(E Rb)/(E Ra + E Rb), a few
// ulp), every other field exactly (the same products in the same order, or
// pi*c*r^2 against c*(pi*r^2): one rounding)
TEST(Mix, TablePathMatchesMaterials)
{
  Material a = rock(1.5), b = rock();
  b.E = 7e9;
  b.ratio = 0.25;
  b.tensile = 3e6;
  b.cohesion = 6e6;
  b.tan_phib = std::tan(22.0 * PI / 180.0);
  b.tan_phir = std::tan(14.0 * PI / 180.0);
  Material c = a;
  c.ratio = 0.5;    // same E, other ratio
  for (const Material *mb : {&a, &b, &c}) {
    for (const double Rb : {0.3, 0.9, 2.7}) {
      const double Ra = 0.6;
      const PairParams ref = make_params(a, Ra, *mb, Rb);
      const PairConstants pc = pair_constants(a, *mb);
      const PairParams p = make_params(pc, Ra, Rb, 1.0 / (Ra + Rb));
      EXPECT_NEAR(p.kn, ref.kn, 8 * EPS * ref.kn);
      EXPECT_NEAR(p.ks, ref.ks, 8 * EPS * ref.ks);
      EXPECT_NEAR(p.A, ref.A, 2 * EPS * ref.A);
      EXPECT_NEAR(p.ft, ref.ft, 4 * EPS * ref.ft);
      EXPECT_NEAR(p.fc, ref.fc, 4 * EPS * ref.fc);
      EXPECT_NEAR(p.d_el, ref.d_el, 16 * EPS * ref.d_el);
      EXPECT_NEAR(p.d_r, ref.d_r, 16 * EPS * ref.d_r);
      EXPECT_EQ(p.tan_phib, ref.tan_phib);
      EXPECT_EQ(p.tan_phir, ref.tan_phir);
      EXPECT_EQ(p.zeta, ref.zeta);
      EXPECT_EQ(p.can_bond, ref.can_bond);
      double kn, ks;
      stiffness(pc, Ra, Rb, 1.0 / (Ra + Rb), kn, ks);
      EXPECT_EQ(kn, p.kn);
      EXPECT_EQ(ks, p.ks);
    }
  }
  Material none = rock();
  none.tensile = none.cohesion = 0.0;
  EXPECT_FALSE(pair_constants(a, none).can_bond);
  EXPECT_TRUE(pair_constants(a, a).can_bond);
}

// Rotation of the stored shear force onto a new contact plane keeps its
// magnitude, for the small rotations of one step (series branch, angles
// 1e-8 .. 5e-3 rad) and large ones (sqrt branch): to a few ulp, since the
// series' truncation error (5y^4/128, y = tan^2 of the angle) is below 4e-18
TEST(Rotation, MagnitudeKeptForSmallAndLargeAngles)
{
  for (const double ang : {1e-8, 1e-6, 1e-4, 1e-3, 5e-3, 1e-2, 0.1, 1.0}) {
    // fs in the x-z plane normal to n0 = (0,0,1); new normal tilted by ang about y
    double fs[3] = {3.0, -1.5, 0.0};
    const double mag = std::sqrt(dot3(fs, fs));
    const double n[3] = {std::sin(ang), 0.0, std::cos(ang)};
    rotate_shear(fs, n);
    EXPECT_NEAR(std::sqrt(dot3(fs, fs)), mag, 8 * EPS * mag) << "angle " << ang;
    EXPECT_NEAR(dot3(fs, n), 0.0, 8 * EPS * mag) << "angle " << ang;
  }
}

// bond_elastic (the pair style's path for an undamaged bond in its elastic range)
// gives bond_law's forces and history bit for bit wherever it accepts a state, and
// leaves the history untouched wherever it declines (compressed, elastic tension,
// softening, tensile and shear ruptures, damaged bonds all sampled)
TEST(Split, ElasticFastPathMatchesBondLaw)
{
  const Material m = rock(1.0);
  const double Ra = 0.7, Rb = 0.9, radsum = Ra + Rb;
  const PairConstants c = pair_constants(m, m);
  const PairParams p = make_params(c, Ra, Rb, 1.0 / radsum);
  const double r2 = Ra * Ra;
  unsigned long long seed = 12345;
  auto uni = [&seed]() {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double) (seed >> 11) * (1.0 / 9007199254740992.0);
  };
  int accepted = 0, declined = 0;
  for (int k = 0; k < 20000; k++) {
    const double d0 = 1.6;
    // openings from 2 d_r in compression to 2 d_r in tension; some with damage
    const double D = d0 + (2.0 * uni() - 1.0) * 2.0 * p.d_r;
    const double umax = (uni() < 0.2) ? uni() * p.d_r : 0.0;
    const double fsmag = uni() * 1.2 * (p.fc + std::fabs(p.kn * (d0 - D)) * p.tan_phib);
    double h[H_SIZE] = {FLAG_BONDED, d0, fsmag, 0.0, 0.0, umax};
    const double th = 1e-3 * (uni() - 0.5);
    const double n[3] = {std::sin(th), 0.0, std::cos(th)};
    const double dus[3] = {1e-6 * (uni() - 0.5), 1e-6 * (uni() - 0.5), 0.0};
    const double twist = 1e-4 * (uni() - 0.5);
    double h1[H_SIZE], h2[H_SIZE];
    for (int q = 0; q < H_SIZE; q++) h1[q] = h2[q] = h[q];
    double fn, fs[3];
    const ContactGeometry g = geometry(D, radsum, n, dus, twist);
    const bool ok =
        bond_elastic(p.kn, p.ks, c.pi_t * r2, c.pi_c * r2, c.tan_phib, h1, g, true, fn, fs);
    const Result r = bond_law(p, h2, g, true);
    if (ok) {
      accepted++;
      EXPECT_EQ(r.broke, Break::NONE);
      EXPECT_EQ(fn, r.fn);
      for (int q = 0; q < 3; q++) EXPECT_EQ(fs[q], r.fs[q]);
      for (int q = 0; q < H_SIZE; q++) EXPECT_EQ(h1[q], h2[q]);
    } else {
      declined++;
      for (int q = 0; q < H_SIZE; q++) EXPECT_EQ(h1[q], h[q]);
      // it declines only outside its range: damaged, beyond the elastic opening, or
      // at or beyond the shear strength
      const bool outside = umax > 0.0 || (D - d0) * p.kn > p.ft || r.broke != Break::NONE;
      EXPECT_TRUE(outside) << "D - d0 " << D - d0 << " umax " << umax;
    }
  }
  EXPECT_GT(accepted, 2000);
  EXPECT_GT(declined, 2000);
}

// ---------------------------------------------------------------- issue 14
// A broken bond keeps its reference distance (JCFpm): a shear rupture of a bond
// made with an overlap (d0 < Ra + Rb) changes neither the normal force nor its
// reference; opening past d0 brings the force to zero and the reference to the
// distance reached; closing again starts from zero force. The force is
// continuous along the whole path (it never jumps to kn (Ra + Rb - D)).
TEST(Broken, OverlapBondKeepsItsReferenceAfterShearRupture)
{
  const double ov0 = 2.3e-3;    // overlap at bonding
  Bond b(rock(), 0.7, 0.9, 1.6 - ov0);
  const double d0 = b.h[H_D0];
  const double D = d0 - 1e-4;    // compressed by 0.1 mm
  const double fn = b.p.kn * (d0 - D);
  const double fsmax = b.p.fc + fn * b.p.tan_phib;
  const double push[3] = {1.01 * fsmax / b.p.ks, 0, 0};
  const Result r = b.at(D, push);
  ASSERT_EQ(r.broke, Break::SHEAR);
  EXPECT_EQ(r.fn, fn);    // the bond's own normal force
  EXPECT_EQ(b.h[H_D0], d0);
  const double fsr = fn * b.p.tan_phir;
  EXPECT_NEAR(std::sqrt(dot3(r.fs, r.fs)), fsr, 1e-12 * fsr);
  // released: the shear energy above what the sliding pair keeps
  EXPECT_NEAR(r.energy_released, 0.5 * (r.fs_pre * r.fs_pre - fsr * fsr) / b.p.ks,
              1e-9 * r.energy_pre);
  // open in steps of 0.02 mm to d0 + 0.1 mm (still overlapping), then close again
  double fprev = fn, dmax = 0.0;
  for (int k = 1; k <= 20; k++) {
    const double Dk = D + 1e-5 * k;
    const Result rk = b.at(Dk);
    const double expect = (Dk < d0) ? b.p.kn * (d0 - Dk) : 0.0;
    EXPECT_NEAR(rk.fn, expect, 1e-9 * fn) << "opening step " << k;
    EXPECT_LE(rk.fn, fprev * (1 + 1e-12));
    fprev = rk.fn;
    dmax = Dk;
  }
  EXPECT_EQ(b.h[H_FLAG], FLAG_BROKEN);
  EXPECT_EQ(b.h[H_D0], dmax);    // the distance reached (below Ra + Rb)
  for (int k = 1; k <= 5; k++) {
    const double Dk = dmax - 1e-5 * k;
    const Result rk = b.at(Dk);
    EXPECT_NEAR(rk.fn, b.p.kn * (dmax - Dk), 1e-9 * fn) << "closing step " << k;
    // far below what a contact referenced at touching would push
    EXPECT_LT(rk.fn, 0.1 * b.p.kn * (b.radsum - Dk));
  }
}

// A bond made at a gap (d0 > Ra + Rb) broken in shear keeps pushing while the
// pair is closer than d0, although the spheres do not touch; once it has
// separated beyond d0, its reference is touching (Ra + Rb).
TEST(Broken, GapBondSlidesOnUntilItSeparates)
{
  Bond b(rock(), 1.0, 1.0, 2.01);
  const double D = 2.0095;    // compressed by 0.5 mm, still 9.5 mm apart
  const double fn = b.p.kn * (2.01 - D);
  const double push[3] = {0, 1.01 * (b.p.fc + fn * b.p.tan_phib) / b.p.ks, 0};
  Result r = b.at(D, push);
  ASSERT_EQ(r.broke, Break::SHEAR);
  EXPECT_EQ(r.fn, fn);
  // slides on at the residual friction
  const double slide[3] = {0, 1e-3, 0};
  r = b.at(D, slide);
  EXPECT_NEAR(r.fn, fn, 1e-12 * fn);
  EXPECT_NEAR(std::sqrt(dot3(r.fs, r.fs)), fn * b.p.tan_phir, 1e-9 * fn);
  // separate beyond d0: no force, reference back to touching
  r = b.at(2.0105);
  EXPECT_EQ(r.fn, 0.0);
  EXPECT_EQ(b.h[H_D0], b.radsum);
  r = b.at(2.005);
  EXPECT_EQ(r.fn, 0.0);
  r = b.at(2.0 - 1e-4);
  EXPECT_NEAR(r.fn, b.p.kn * 1e-4, 1e-9 * b.p.kn * 1e-4);
}

// A tensile rupture of an overlap bond that leaves the spheres overlapping:
// zero force after it, and the distance at rupture as the new reference.
TEST(Broken, TensileRuptureOfOverlapBondStartsFromZero)
{
  Bond b(rock(), 1.0, 1.0, 2.0 - 0.01);    // 10 mm overlap, rupture opening ~2.8 mm
  const double Dr = b.h[H_D0] + 1.0001 * b.p.d_r;
  ASSERT_LT(Dr, b.radsum);
  Result r = b.at(Dr);
  ASSERT_EQ(r.broke, Break::TENSILE);
  EXPECT_EQ(r.fn, 0.0);
  EXPECT_EQ(b.h[H_D0], Dr);
  EXPECT_NEAR(r.energy_released, r.energy_pre, 0.0);
  r = b.at(Dr - 1e-5);
  EXPECT_NEAR(r.fn, b.p.kn * 1e-5, 1e-6 * b.p.kn * 1e-5);
}

// Kinematics: a translation of a relative to b gives its tangential part as the
// increment; a rigid rotation of the pair (both spheres turning with the line of
// centres) gives none to first order and a twist of Omega.n dt; a new pair gives
// a zero increment.
TEST(Kinematics, TranslationRotationAndNewPair)
{
  const double ra = 0.7, rb = 0.9, D = 1.599;
  const double n[3] = {0.6, 0.0, 0.8};
  const double d[3] = {D * n[0], D * n[1], D * n[2]};
  const double zero[3] = {0, 0, 0};
  double dus[3], twist;
  // translation
  const double u[3] = {1e-6, 2e-6, -3e-6};
  const double dprev[3] = {d[0] - u[0], d[1] - u[1], d[2] - u[2]};
  ASSERT_TRUE(
      shear_kinematics(d, dprev, n, ra * D / 1.6, zero, rb * D / 1.6, zero, 1e-3, dus, twist));
  const double un = dot3(u, n);
  for (int k = 0; k < 3; k++) EXPECT_NEAR(dus[k], u[k] - un * n[k], 4 * EPS * D);
  EXPECT_EQ(twist, 0.0);
  // rigid rotation with Omega = (0.3, -0.2, 0.5) rad/s over dt = 1e-4 s
  const double W[3] = {0.3, -0.2, 0.5}, dt = 1e-4;
  const double wxd[3] = {W[1] * d[2] - W[2] * d[1], W[2] * d[0] - W[0] * d[2],
                         W[0] * d[1] - W[1] * d[0]};
  // previous branch vector: d rotated back by -Omega dt (to second order)
  double prev[3];
  for (int k = 0; k < 3; k++) prev[k] = d[k] - dt * wxd[k];
  const double wwd[3] = {W[1] * wxd[2] - W[2] * wxd[1], W[2] * wxd[0] - W[0] * wxd[2],
                         W[0] * wxd[1] - W[1] * wxd[0]};
  for (int k = 0; k < 3; k++) prev[k] += 0.5 * dt * dt * wwd[k];
  const double la = ra * D / 1.6, lb = rb * D / 1.6;
  ASSERT_TRUE(shear_kinematics(d, prev, n, la, W, lb, W, dt, dus, twist));
  const double wmag = std::sqrt(dot3(W, W));
  EXPECT_LT(std::sqrt(dot3(dus, dus)), 2.0 * D * std::pow(wmag * dt, 2));
  EXPECT_NEAR(twist, dt * dot3(W, n), 1e-18);
  // new pair
  ASSERT_FALSE(shear_kinematics(d, zero, n, la, W, lb, W, dt, dus, twist));
  EXPECT_EQ(dus[0], 0.0);
  EXPECT_EQ(dus[1], 0.0);
  EXPECT_EQ(dus[2], 0.0);
  EXPECT_EQ(twist, 0.0);
}

// The twist turns the stored shear force with the contact frame: N steps of a
// spin Omega about the normal turn it by N Omega dt (to the first-order rotation
// atan(twist) per step), magnitude kept.
TEST(Kinematics, TwistTurnsTheShearForce)
{
  const double n[3] = {0, 0, 1};
  double fs[3] = {2.0, 0.0, 0.0};
  const double th = 1e-4;
  const int N = 10000;    // one radian in all
  for (int k = 0; k < N; k++) twist_shear(fs, n, th);
  const double ang = N * std::atan(th);
  EXPECT_NEAR(fs[0], 2.0 * std::cos(ang), 1e-12);
  EXPECT_NEAR(fs[1], 2.0 * std::sin(ang), 1e-12);
  EXPECT_NEAR(std::sqrt(dot3(fs, fs)), 2.0, 2e-12);    // round-off of 1e4 steps
}

// Homogeneous deformation: a bond at 45 degrees in x-z under axial shortening
// in z (branch vector d_k = F_k d_0, F = diag(1, 1, exp(-rate t))) loads its
// shear spring with ks times the tangential displacement the strain imposes:
// Fs/Fn -> ks/kn as the strain goes to zero, and the law's stepwise sum equals
// the increments summed independently (here in closed form to first order).
TEST(Kinematics, AffineStrainLoadsTheShearSpring)
{
  Bond b(rock(), 0.5, 0.8, 1.3);
  const double d0 = 1.3;
  const double c = std::sqrt(0.5);
  const double rate = 0.02, dt = 1e-3;
  const double zero[3] = {0, 0, 0};
  double dprev[3] = {d0 * c, 0.0, d0 * c};
  Result r;
  double n[3], fs_sum[3] = {0, 0, 0};
  const int N = 1000;
  for (int k = 1; k <= N; k++) {
    const double d[3] = {d0 * c, 0.0, d0 * c * std::exp(-rate * dt * k)};
    const double D = std::sqrt(dot3(d, d));
    for (int q = 0; q < 3; q++) n[q] = d[q] / D;
    double dus[3], twist;
    ASSERT_TRUE(
        shear_kinematics(d, dprev, n, 0.5 * D / 1.3, zero, 0.8 * D / 1.3, zero, dt, dus, twist));
    for (int q = 0; q < 3; q++) dprev[q] = d[q];
    for (int q = 0; q < 3; q++) b.n[q] = n[q];
    r = b.at(D, dus);
    ASSERT_EQ(r.broke, Break::NONE);
    for (int q = 0; q < 3; q++) fs_sum[q] -= b.p.ks * dus[q];
  }
  const double eps = 1.0 - std::exp(-rate * dt * N);    // 2 % shortening
  // first order: normal shortening and tangential slip are both d0 eps / 2
  const double fn1 = b.p.kn * d0 * eps / 2.0, fs1 = b.p.ks * d0 * eps / 2.0;
  EXPECT_NEAR(r.fn, fn1, 0.02 * fn1);
  const double fsm = std::sqrt(dot3(r.fs, r.fs));
  EXPECT_NEAR(fsm, fs1, 0.02 * fs1);
  EXPECT_NEAR(fsm / r.fn, b.p.ks / b.p.kn, 0.02 * b.p.ks / b.p.kn);
  // the spring is the plain sum of the increments to the rotation of the frame
  // (the line of centres turns by ~eps/2 rad): magnitudes agree to that order
  EXPECT_NEAR(fsm, std::sqrt(dot3(fs_sum, fs_sum)), 0.02 * fs1);
  // the force opposes the motion of a relative to b: +x (a above b moves down in z,
  // so its tangential displacement along t = (1,0,-1)/sqrt2 is positive)
  EXPECT_LT(r.fs[0], 0.0);
  EXPECT_GT(r.fs[2], 0.0);
}

// ------------------------------------------------------------------ bonds
// A new bond: zero force at its creation distance, the branch vector stored,
// and its reach: rupture at d0 + d_el (no softening) or d0 + d_r, listed up to
// that distance but at most an opening of one radius sum.
TEST(Bonds, CreateBondHistoryAndReach)
{
  const PairConstants c = pair_constants(rock(), rock());
  const double Ra = 0.6, Rb = 0.9, radsum = Ra + Rb;
  const PairParams p = make_params(c, Ra, Rb, 1.0 / radsum);
  double h[H_SIZE] = {0};
  EXPECT_TRUE(can_create_bond(h));
  const double d[3] = {0.3, -1.2, 0.9};
  const double dist = std::sqrt(dot3(d, d));
  const BondReach reach = create_bond(p, h, d, dist, radsum);
  EXPECT_EQ(h[H_FLAG], FLAG_BONDED);
  EXPECT_EQ(h[H_D0], dist);
  for (int k = 0; k < 3; k++) {
    EXPECT_EQ(h[H_FS + k], 0.0);
    EXPECT_EQ(h[H_DPREV + k], d[k]);
  }
  EXPECT_EQ(h[H_UMAX], 0.0);
  EXPECT_FALSE(can_create_bond(h));
  EXPECT_DOUBLE_EQ(reach.rupture, dist + p.ft / p.kn);
  EXPECT_EQ(reach.listed, reach.rupture);
  EXPECT_FALSE(reach.capped());
  // the bond at its creation distance carries no force
  const double n[3] = {d[0] / dist, d[1] / dist, d[2] / dist}, zero[3] = {0, 0, 0};
  EXPECT_EQ(evaluate(p, h, dist, radsum, n, zero, true).fn, 0.0);
  // a bond that can open by more than its radius sum (softening zeta = 1e6): listed
  // up to an opening of one radius sum
  const PairParams soft = make_params(pair_constants(rock(1e6), rock(1e6)), Ra, Rb, 1.0 / radsum);
  double hs[H_SIZE] = {0};
  const BondReach far = create_bond(soft, hs, d, dist, radsum);
  EXPECT_DOUBLE_EQ(far.rupture, dist + soft.d_r);
  EXPECT_EQ(far.listed, dist + radsum);
  EXPECT_TRUE(far.capped());
  // a broken bond is not bonded again
  h[H_FLAG] = FLAG_BROKEN;
  EXPECT_FALSE(can_create_bond(h));
}

// A bond lost from the neighbour list breaks in tension with no normal force; it
// releases the elastic energy of the shear force it held, |Fs|^2/(2 ks).
TEST(Bonds, LostBondBreaksInTension)
{
  const PairParams p = make_params(pair_constants(rock(), rock()), 1.0, 1.0, 0.5);
  double h[H_SIZE] = {FLAG_BONDED, 2.001, 3.0, 4.0, 0.0, 0.0, 1.0, 1.0, 1.0};
  const Result r = lose_bond(p, h);
  EXPECT_EQ(r.broke, Break::TENSILE);
  EXPECT_EQ(r.fn_pre, 0.0);
  EXPECT_EQ(r.fs_pre, 5.0);
  EXPECT_NEAR(r.energy_released, 12.5 / p.ks, 4 * EPS * 12.5 / p.ks);
  EXPECT_EQ(r.d0_pre, 2.001);
  EXPECT_EQ(h[H_FLAG], FLAG_BROKEN);
}
