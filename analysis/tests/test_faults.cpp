// SPDX-License-Identifier: GPL-2.0-only
// Tests of the fault methods on synthetic inputs with known answers: trace
// geometry and strip areas (faults/fault_geometry), the band scan with its throw
// and activity (faults/fault_scan), tracking, and fracture density against
// distance with its Poisson intervals (faults/fault_fractures). The end-to-end
// check on a kinematic sandbox is tests/analysis/test_fault_sandbox.py.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "faults/fault_fractures.h"
#include "faults/fault_geometry.h"
#include "faults/fault_scan.h"
#include "test_faults_synth.h"

using namespace bga;

using synth::kPi;

namespace {

FaultLine make_line(double x_floor, double z_floor, double dip, int dir, double tmin, double tmax)
{
  FaultLine L;
  L.x_floor = x_floor;
  L.z_floor = z_floor;
  double a = dip * kPi / 180;
  L.ux = (dir < 0 ? 1.0 : -1.0) * std::cos(a);
  L.uz = std::sin(a);
  L.tmin = tmin;
  L.tmax = tmax;
  return L;
}

// x of a band's trace at height z
double x_at(const bga::Band &b, double z)
{
  return b.x_floor + b.ux / b.uz * (z - b.z_floor);
}

const bga::Band *nearest(const BandFrame &r, double x, double z)
{
  const bga::Band *best = nullptr;
  for (const auto &b : r.bands)
    if (!best || std::abs(x_at(b, z) - x) < std::abs(x_at(*best, z) - x)) best = &b;
  return best;
}

bga::Band make_band(double x_floor, double dip, int polarity, double length)
{
  bga::Band b;
  double a = dip * kPi / 180;
  b.polarity = polarity;
  b.dip = dip;
  b.x_floor = x_floor;
  b.ux = (polarity > 0 ? 1.0 : -1.0) * std::cos(a);
  b.uz = std::sin(a);
  b.length = length;
  return b;
}

}    // namespace

TEST(FaultLine, GeometryConventions)
{
  // dips 30 deg toward -x: rises toward +x
  FaultLine L = make_line(100, 0, 30, -1, 0, 50);
  EXPECT_NEAR(L.dip_deg(), 30, 1e-12);
  EXPECT_EQ(L.dip_dir(), -1);
  // a point above the line (hanging wall) has d > 0
  EXPECT_GT(L.distance(100, 10), 0);
  EXPECT_LT(L.distance(100, -10), 0);
  EXPECT_NEAR(L.distance(100, 10), 10 * std::cos(30 * kPi / 180), 1e-12);
  EXPECT_NEAR(L.along(100 + 20 * std::cos(30 * kPi / 180), 20 * std::sin(30 * kPi / 180)), 20,
              1e-12);
  FaultLine B = make_line(100, 0, 40, +1, 0, 50);
  EXPECT_EQ(B.dip_dir(), +1);
  EXPECT_NEAR(B.dip_deg(), 40, 1e-12);
  EXPECT_GT(B.distance(100, 10), 0);
}

// Regressing x on z is exact for a band bounded by horizontal surfaces:
// points fill a parallelogram x = x_f + z cot(dip) + b, b independent of z.
// (An orthogonal fit would tilt toward the horizontal by ~(W/L)^2 rad.)
// Three planted bands (two forethrusts, one backthrust) with noise and isolated
// noisy particles: exactly three faults, dips within 2 deg, traces within one
// particle diameter at the floor, polarity right, the traces reach the top.
TEST(BandScan, PlantedBandsRecovered)
{
  std::mt19937 rng(12345);
  synth::Packing p = synth::packing(rng);
  std::vector<synth::Band> bands{
      {150, 30, 6, 0.02, -1}, {380, 40, 6, 0.02, -1}, {540, 35, 6, 0.02, +1}};
  ParticleStrainXZ f = synth::field_with_bands(p, bands, rng);
  const double diam = median_diameter(f);
  BandFrame r = detect_bands(f, BandParams{});
  ASSERT_EQ(r.bands.size(), 3u) << "candidates " << r.candidates;
  EXPECT_NEAR(r.cell, 1.25 * diam, 1e-12);
  double zmax = *std::max_element(p.z.begin(), p.z.end());
  for (const auto &b : bands) {
    const bga::Band *s = nearest(r, b.x_floor, p.zmin);
    ASSERT_NE(s, nullptr);
    EXPECT_NEAR(s->dip, b.dip, 2.0) << "band at " << b.x_floor;
    EXPECT_NEAR(x_at(*s, p.zmin), b.x_floor, diam) << "band at " << b.x_floor;
    EXPECT_EQ(s->polarity, -b.dir) << "band at " << b.x_floor;
    // the trace ends where the upper flank leaves the material
    EXPECT_GT(s->z_tip, zmax - (BandParams{}.flank + 1) * r.cell) << "band at " << b.x_floor;
    // no layers in this input: no throw
    EXPECT_EQ(s->interfaces, 0);
  }
}

// A ramp rooted in a flat basal shear zone: the flat part is the detachment
// (below the scanned dips), the ramp is the one fault.
TEST(BandScan, RampOnDetachment)
{
  std::mt19937 rng(99);
  synth::Packing p = synth::packing(rng);
  std::vector<synth::Band> bands{{300, 30, 6, 0.02, -1}};
  ParticleStrainXZ f = synth::field_with_bands(p, bands, rng);
  for (size_t i = 0; i < f.x.size(); ++i)
    if (f.z[i] < p.zmin + 3 && f.x[i] < 300) f.value[i] = 0.02;
  const double diam = median_diameter(f);
  BandFrame r = detect_bands(f, BandParams{});
  ASSERT_EQ(r.bands.size(), 1u);
  EXPECT_NEAR(r.bands[0].dip, 30, 2.0);
  EXPECT_NEAR(x_at(r.bands[0], p.zmin), 300, diam);
}

// Homogeneous noise, and a uniformly deformed block: no fault.
TEST(BandScan, NoBandNoFault)
{
  std::mt19937 rng(5);
  synth::Packing p = synth::packing(rng);
  EXPECT_TRUE(detect_bands(synth::field_with_bands(p, {}, rng), BandParams{}).bands.empty());
  ParticleStrainXZ f = synth::field_with_bands(p, {}, rng, 0.05, 0.0);
  EXPECT_TRUE(detect_bands(f, BandParams{}).bands.empty());
}

// A broad zone of high strain (a wedge deforming as a whole) is not a band:
// a line through it has no contrast with its flanks.
TEST(BandScan, BroadZoneIsNotABand)
{
  std::mt19937 rng(7);
  synth::Packing p = synth::packing(rng);
  ParticleStrainXZ f = synth::field_with_bands(p, {}, rng);
  for (size_t i = 0; i < f.x.size(); ++i)
    if (f.x[i] < 120) f.value[i] = 0.02 * (1.0 + 0.1 * std::sin(f.x[i] * 7.1 + f.z[i] * 3.3));
  EXPECT_TRUE(detect_bands(f, BandParams{}).bands.empty());
}

// Throw from the layering: a layered section whose hanging wall (above a 30 deg
// forethrust) moved rigidly up-dip by s. Throw = s sin(30), dip slip = s, the
// band's share of the shear = its particles' share.
TEST(BandScan, ThrowFromLayers)
{
  const double s = 4.0, dip = 30.0, a = dip * kPi / 180, x0 = 150.0;
  std::mt19937 rng(3);
  synth::Packing p = synth::packing(rng, 300, 45, 1.5);
  ParticleStrainXZ f;
  f.r = p.r;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (size_t i = 0; i < p.x.size(); ++i) {
    double x = p.x[i], z = p.z[i];
    int layer = std::min(6, 1 + static_cast<int>(6.0 * (z - p.zmin) / 44.0));
    bool hanging = z - p.zmin > (x - x0) * std::tan(a);
    if (hanging) {
      x += s * std::cos(a);
      z += s * std::sin(a);
    }
    f.x.push_back(x);
    f.z.push_back(z);
    f.type.push_back(layer);
  }
  f.valid.assign(f.x.size(), 1);
  double inband = 0, total = 0;
  for (size_t i = 0; i < f.x.size(); ++i) {
    double d = (f.z[i] - p.zmin) * std::cos(a) - (f.x[i] - x0) * std::sin(a);
    bool on = std::abs(d) < 2.0;
    f.value.push_back(on ? 0.5 * (1 + 0.1 * u(rng)) : 0.002 * (1 + 0.5 * u(rng)));
  }
  BandFrame r = detect_bands(f, BandParams{});
  ASSERT_EQ(r.bands.size(), 1u);
  const bga::Band &b = r.bands[0];
  EXPECT_EQ(b.polarity, +1);
  EXPECT_NEAR(b.dip, dip, 2.0);
  ASSERT_GE(b.interfaces, 3);
  const double diam = median_diameter(f);
  EXPECT_NEAR(b.throw_v, s * std::sin(a), 0.5 * diam);
  EXPECT_NEAR(b.dip_slip, s, diam);
  // activity: the strip's share of the volume-weighted shear
  const double hw = BandParams{}.halfwidth * r.cell;
  for (size_t i = 0; i < f.x.size(); ++i) {
    double w = f.r[i] * f.r[i] * f.r[i] * f.value[i];
    total += w;
    double t = b.along(f.x[i], f.z[i]);
    if (std::abs(b.distance(f.x[i], f.z[i])) <= hw && t >= 0 && t <= b.length) inband += w;
  }
  EXPECT_NEAR(b.activity, inband / total, 1e-12);
  EXPECT_GT(b.activity, 0.5);
}

// Tracking: a forethrust whose floor point stays in the lab, a backthrust whose
// floor point rides with the wall (constant distance from it), a fault that
// skips one frame (max_gap 1) and one that returns after two (a new track).
TEST(FaultTrack, BirthDeathAndGaps)
{
  std::vector<FaultTrack> tracks;
  TrackParams tp;
  tp.dx = 10.0;
  auto frame = [](int64_t step, std::vector<bga::Band> b) {
    BandFrame f;
    f.step = step;
    f.cell = 1.5;
    f.bands = std::move(b);
    return f;
  };
  auto band = [](double xf, double dip, int pol, double wall) {
    bga::Band b = make_band(xf, dip, pol, 50);
    b.dist_wall = xf - wall;
    return b;
  };
  std::vector<BandFrame> fr;
  fr.push_back(frame(100, {band(60, 30, +1, 0), band(70, 40, -1, 0)}));
  fr.push_back(
      frame(200, {band(61, 31, +1, 12), band(82, 41, -1, 12)}));    // B moved 12 with the wall
  fr.push_back(frame(300, {band(94, 40, -1, 24)}));                 // F skips a frame
  fr.push_back(frame(400, {band(60, 30, +1, 36), band(106, 40, -1, 36)}));    // F back: same track
  fr.push_back(frame(500, {band(118, 40, -1, 48)}));
  fr.push_back(frame(600, {band(119, 39, -1, 60)}));
  fr.push_back(frame(700, {band(60, 30, +1, 72)}));    // F after two empty frames: new track
  for (size_t k = 0; k < fr.size(); ++k) track_bands(tracks, fr[k], static_cast<int>(k), tp);
  ASSERT_EQ(tracks.size(), 3u);
  EXPECT_EQ(fr[0].bands[0].track, 0);
  EXPECT_EQ(fr[0].bands[1].track, 1);
  EXPECT_EQ(fr[1].bands[1].track, 1);
  EXPECT_EQ(fr[3].bands[0].track, 0);
  EXPECT_EQ(fr[5].bands[0].track, 1);
  EXPECT_EQ(fr[6].bands[0].track, 2);
  EXPECT_EQ(tracks[0].birth_step, 100);
  EXPECT_EQ(tracks[0].death_step, 400);
  EXPECT_EQ(tracks[0].frames, 3);
  EXPECT_EQ(tracks[1].birth_step, 100);
  EXPECT_EQ(tracks[1].death_step, 600);
  EXPECT_EQ(tracks[1].frames, 6);
  EXPECT_EQ(tracks[2].birth_step, 700);
}

// 95% Poisson intervals: the exact values (Garwood: chi-square quantiles / 2)
// to 1e-4, the zero-count upper bound -ln(0.025), and the large-count
// approximation continuous with the exact branch at 1000.
TEST(FaultDensity, PoissonInterval)
{
  double lo, hi;
  poisson_interval(0, lo, hi);
  EXPECT_EQ(lo, 0.0);
  EXPECT_NEAR(hi, 3.6889, 1e-4);
  struct Ref {
    double k, lo, hi;
  };
  // chi-square quantiles / 2: lo = chi2(0.025, 2k)/2, hi = chi2(0.975, 2k+2)/2
  for (Ref r : {Ref{1, 0.025318, 5.571643}, Ref{5, 1.623486, 11.668332},
                Ref{10, 4.795389, 18.390356}, Ref{100, 81.363991, 121.626794}}) {
    poisson_interval(r.k, lo, hi);
    EXPECT_NEAR(lo, r.lo, 1e-4 * r.lo + 1e-4) << r.k;
    EXPECT_NEAR(hi, r.hi, 1e-4 * r.hi + 1e-4) << r.k;
  }
  double l1, h1, l2, h2;
  poisson_interval(1000, l1, h1);
  poisson_interval(1001, l2, h2);
  // d/dk of k -/+ z sqrt(k): 1 -/+ z / (2 sqrt(k))
  const double z = 1.959963984540054, dz = z / (2 * std::sqrt(1000.5));
  EXPECT_NEAR(l2 - l1, 1.0 - dz, 2e-3);
  EXPECT_NEAR(h2 - h1, 1.0 + dz, 2e-3);
}

// Strip areas are exact where the strip lies inside the material and where
// it is cut by the floor.
TEST(FaultDensity, StripAreaExact)
{
  ParticleStrainXZ box;    // material [0,600] x [0,45]: lattice points, no radii
  for (int ix = 0; ix <= 1200; ++ix)
    for (int iz = 0; iz <= 90; ++iz) {
      box.x.push_back(ix * 0.5);
      box.z.push_back(iz * 0.5);
    }
  MaterialColumns m = material_columns(box, 3.0);
  FaultLine L = make_line(200, 0, 30, -1, 20, 50);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(strip_area(L, 1.5 * k, 1.5 * (k + 1), m), 45.0, 1e-9);
    EXPECT_NEAR(strip_area(L, -1.5 * (k + 1), -1.5 * k, m), 45.0, 1e-9);
  }
  // 45 deg line from (100, 0), t in [0, 20]: the footwall strip d in [-5, 0]
  // loses the triangle t + d < 0 below the floor (area 12.5)
  FaultLine M = make_line(100, 0, 45, -1, 0, 20);
  EXPECT_NEAR(strip_area(M, 0, 5, m), 100.0, 1e-9);
  EXPECT_NEAR(strip_area(M, -5, 0, m), 87.5, 1e-9);
}

// A planted fracture-density profile (exponential decay with distance,
// different on the two sides) is recovered exactly: counts per bin and side,
// densities = count / strip area (the footwall strips lose the triangle below
// the floor: cot(dip) (d1^2 - d0^2) / 2); fractures beyond the trace's ends or
// beyond dmax are not counted; min_area merges bins.
TEST(FaultDensity, PlantedProfileRecovered)
{
  ParticleStrainXZ box;
  for (int ix = 0; ix <= 1200; ++ix)
    for (int iz = 0; iz <= 90; ++iz) {
      box.x.push_back(ix * 0.5);
      box.z.push_back(iz * 0.5);
    }
  MaterialColumns m = material_columns(box, 3.0);
  const double dip = 30, a = dip * kPi / 180, len = 50, bin = 1.5;
  bga::Band b = make_band(200, dip, +1, len);
  std::vector<FractureEvent> ev;
  std::vector<int64_t> nhw(6), nfw(6);
  double nx = -b.uz, nz = b.ux;    // hanging-wall normal (ux > 0)
  auto put = [&](double t, double d) {
    FractureEvent e;
    e.x = b.x_floor + t * b.ux + d * nx;
    e.z = b.z_floor + t * b.uz + d * nz;
    ev.push_back(e);
  };
  for (int k = 0; k < 6; ++k) {
    double dm = (k + 0.5) * bin;
    nhw[k] = std::lround(200 * std::exp(-dm / 3));
    nfw[k] = std::lround(100 * std::exp(-dm / 3));
    for (int side = 0; side < 2; ++side) {
      int64_t n = side == 0 ? nhw[k] : nfw[k];
      for (int64_t j = 0; j < n; ++j) {
        double t = 20 + 30 * (j + 0.5) / n;
        double d = k * bin + bin * (0.1 + 0.8 * ((j * 7) % 10) / 9.0);
        put(t, side == 0 ? d : -d);
      }
    }
  }
  for (int j = 0; j < 50; ++j) {    // distractors: beyond the ends, beyond dmax
    put(-5 - 0.1 * j, 1.0);
    put(55 + 0.1 * j, -1.0);
    put(30, 9.5 + 0.01 * j);
  }
  std::vector<const FractureEvent *> ptr;
  for (const auto &e : ev) ptr.push_back(&e);
  DensityProfile prof(bin, 9.0);
  prof.accumulate({b}, m, ptr);
  auto hw = prof.finish(+1, 1e-9), fw = prof.finish(-1, 1e-9);
  ASSERT_EQ(hw.size(), 6u);
  ASSERT_EQ(fw.size(), 6u);
  const double cot = 1.0 / std::tan(a);
  for (int k = 0; k < 6; ++k) {
    double d0 = k * bin, d1 = (k + 1) * bin;
    EXPECT_DOUBLE_EQ(hw[k].d_lo, d0);
    EXPECT_EQ(hw[k].count, nhw[k]) << k;
    EXPECT_EQ(fw[k].count, nfw[k]) << k;
    EXPECT_NEAR(hw[k].area, bin * len, 1e-9) << k;
    EXPECT_NEAR(fw[k].area, bin * len - 0.5 * cot * (d1 * d1 - d0 * d0), 1e-9) << k;
  }
  // min_area: bins merge until each holds 200 m2 (two and a half bins per side)
  auto both = prof.finish(0, 200.0);
  double c = 0;
  for (const auto &x : both) {
    EXPECT_GE(x.area, 200.0 - 1e-9);
    c += x.count;
  }
  double nall = 0;
  for (int k = 0; k < 6; ++k) nall += nhw[k] + nfw[k];
  EXPECT_EQ(c, nall);
  // near/far ratio over [0, 1.5] and [6, 9]: exact counts and areas
  double r, lo, hi, nn, nf;
  prof.ratio(1.5, 6.0, 9.0, r, lo, hi, nn, nf);
  EXPECT_EQ(nn, nhw[0] + nfw[0]);
  EXPECT_EQ(nf, nhw[4] + nfw[4] + nhw[5] + nfw[5]);
  double an = hw[0].area + fw[0].area, af = hw[4].area + fw[4].area + hw[5].area + fw[5].area;
  EXPECT_NEAR(r, (nn / an) / (nf / af), 1e-12);
  EXPECT_LT(lo, r);
  EXPECT_GT(hi, r);
}
