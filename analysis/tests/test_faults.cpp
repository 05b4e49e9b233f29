// SPDX-License-Identifier: GPL-2.0-only
// Tests of fault detection, fitting, tracking and fracture density
// (analysis/src/faults/faults.{h,cpp}) on synthetic inputs with known answers.
#include "core/errors.h"
#include "faults/faults.h"
#include "test_faults_synth.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace bga;
using synth::Band;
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

const FaultSegment *nearest(const FrameFaults &r, double x_floor)
{
  const FaultSegment *best = nullptr;
  for (const auto &s : r.segments)
    if (!best || std::abs(s.line.x_floor - x_floor) < std::abs(best->line.x_floor - x_floor))
      best = &s;
  return best;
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
TEST(FaultFit, ParallelogramBandIsUnbiased)
{
  for (double dip : {25.0, 30.0, 40.0}) {
    std::vector<double> x, z, w;
    double cot = 1 / std::tan(dip * kPi / 180);
    for (int iz = 0; iz <= 45; ++iz)
      for (int ib = -10; ib <= 10; ++ib) {
        x.push_back(200 + iz * cot + ib * 1.0);
        z.push_back(iz);
        w.push_back(1.0 + std::abs(ib) * 0.1);
      }
    FaultLine L;
    ASSERT_TRUE(fit_line(x, z, w, true, 0.0, L));
    EXPECT_NEAR(L.dip_deg(), dip, 1e-9);
    EXPECT_EQ(L.dip_dir(), -1);
    EXPECT_NEAR(L.x_floor, 200, 1e-9);
  }
}

// Planted dipping shear bands on a random packing with noise: dip within
// 2 deg, x at the floor within one particle diameter, length within the
// resolution of the grid (one cell row at each end: h / sin(dip) each).
TEST(FaultDetect, PlantedBandsRecovered)
{
  std::mt19937 rng(12345);
  synth::Packing p = synth::packing(rng);
  std::vector<Band> bands{{150, 30, 6, 0.02, -1}, {380, 40, 6, 0.02, -1}, {540, 35, 6, 0.02, +1}};
  ParticleStrainXZ f = synth::field_with_bands(p, bands, rng);
  const double diam = median_diameter(f);
  ASSERT_GT(diam, 1.2);
  ASSERT_LT(diam, 1.5);
  const double h = 2 * diam;
  FaultParams prm = resolve_params(FaultParams{}, h);
  StrainGrid g = rasterise(f, h);
  FrameFaults r = detect_faults(g, p.zmin, prm);
  ASSERT_EQ(r.segments.size(), 3u) << "hot cells " << r.hot_cells << " components " << r.components;
  double zmax = *std::max_element(p.z.begin(), p.z.end());
  for (const auto &b : bands) {
    const FaultSegment *s = nearest(r, b.x_floor);
    ASSERT_NE(s, nullptr);
    EXPECT_NEAR(s->line.dip_deg(), b.dip, 2.0) << "band at " << b.x_floor;
    EXPECT_NEAR(s->line.x_floor, b.x_floor, diam) << "band at " << b.x_floor;
    EXPECT_EQ(s->line.dip_dir(), b.dir) << "band at " << b.x_floor;
    double sn = std::sin(b.dip * kPi / 180);
    double Ltrue = (zmax - p.zmin) / sn;
    EXPECT_NEAR(s->line.length(), Ltrue, 2 * h / sn) << "band at " << b.x_floor;
  }
  // isolated noisy particles (1 %) do not make faults: only 3 segments above
  EXPECT_GT(r.components, 3);
}

// A ramp rooted in a flat basal detachment (one connected component, an
// L shape): the detachment is not a fault (dip < min_dip) and the ramp is
// still fitted within the tolerances.
TEST(FaultDetect, RampOnDetachment)
{
  std::mt19937 rng(99);
  synth::Packing p = synth::packing(rng);
  std::vector<Band> bands{{300, 30, 6, 0.02, -1}};
  ParticleStrainXZ f = synth::field_with_bands(p, bands, rng);
  for (size_t i = 0; i < f.x.size(); ++i)
    if (f.z[i] < p.zmin + 3 && f.x[i] < 300) f.value[i] = 0.02;
  const double diam = median_diameter(f);
  const double h = 2 * diam;
  FaultParams prm = resolve_params(FaultParams{}, h);
  FrameFaults r = detect_faults(rasterise(f, h), p.zmin, prm);
  ASSERT_EQ(r.segments.size(), 1u);
  EXPECT_GE(r.rejected_flat, 1);
  EXPECT_NEAR(r.segments[0].line.dip_deg(), 30, 2.0);
  EXPECT_NEAR(r.segments[0].line.x_floor, 300, diam);
}

// Homogeneous noise: no fault.
TEST(FaultDetect, NoBandNoFault)
{
  std::mt19937 rng(5);
  synth::Packing p = synth::packing(rng);
  ParticleStrainXZ f = synth::field_with_bands(p, {}, rng);
  const double h = 2 * median_diameter(f);
  FrameFaults r = detect_faults(rasterise(f, h), p.zmin, resolve_params(FaultParams{}, h));
  EXPECT_TRUE(r.segments.empty());
}

TEST(FaultTrack, MatchesByPositionAndDip)
{
  FaultParams prm = resolve_params(FaultParams{}, 3.0);    // track_dx 15
  std::vector<TrackState> tracks;
  auto seg = [](double xf, double dip, int dir) {
    FaultSegment s;
    s.line = make_line(xf, 0, dip, dir, 0, 50);
    return s;
  };
  auto id1 = match_tracks(tracks, {seg(150, 30, -1)}, 100, prm);
  EXPECT_EQ(id1, (std::vector<int>{1}));
  // same fault moved a bit + a new one farther on + a conjugate at the same place
  auto id2 = match_tracks(tracks, {seg(156, 32, -1), seg(260, 30, -1), seg(152, 30, +1)}, 200, prm);
  EXPECT_EQ(id2, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(tracks[0].last_step, 200);
  EXPECT_EQ(tracks[1].first_step, 200);
  // beyond track_dx (15) or track_dip (10): new tracks
  auto id3 = match_tracks(tracks, {seg(172, 32, -1), seg(260, 41, -1)}, 300, prm);
  EXPECT_EQ(id3, (std::vector<int>{4, 5}));
}

TEST(FaultActivity, StripShare)
{
  // 1 x 1 lattice on [0,100] x [0,20]; strain 1 (+ background b) in the
  // strip |d| <= 2, t in [tmin, tmax] of a 45 deg line, b elsewhere.
  FaultLine L = make_line(30, 0, 45, -1, 0, 20 * std::sqrt(2.0));
  for (double b : {0.0, 0.1}) {
    ParticleStrainXZ f;
    int nin = 0;
    for (int ix = 0; ix < 100; ++ix)
      for (int iz = 0; iz < 20; ++iz) {
        double x = ix + 0.5, z = iz + 0.5, t = L.along(x, z);
        bool in = std::abs(L.distance(x, z)) <= 2 && t >= L.tmin && t <= L.tmax;
        nin += in;
        f.x.push_back(x);
        f.z.push_back(z);
        f.value.push_back(b + (in ? 1.0 : 0.0));
      }
    ASSERT_GT(nin, 50);
    auto s = strip_share(f, L, 2.0, 0.0);
    EXPECT_NEAR(s.share, nin * (1 + b) / (nin * (1 + b) + (2000 - nin) * b), 1e-12);
    EXPECT_NEAR(s.vol_share, nin / 2000.0, 1e-12);
  }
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
// densities = count / strip area; fractures beyond the fault's extent or
// beyond dmax are not counted.
TEST(FaultDensity, PlantedProfileRecovered)
{
  ParticleStrainXZ box;
  for (int ix = 0; ix <= 1200; ++ix)
    for (int iz = 0; iz <= 90; ++iz) {
      box.x.push_back(ix * 0.5);
      box.z.push_back(iz * 0.5);
    }
  MaterialColumns m = material_columns(box, 3.0);
  FaultLine L = make_line(200, 0, 30, -1, 20, 50);
  const double bin = 1.5;
  std::vector<FractureEvent> ev;
  std::vector<int64_t> nhw(6), nfw(6);
  double nx = -L.uz, nz = L.ux;    // hanging-wall normal (ux > 0)
  auto put = [&](double t, double d) {
    FractureEvent e;
    e.x = L.x_floor + t * L.ux + d * nx;
    e.z = L.z_floor + t * L.uz + d * nz;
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
  // distractors: outside the extent, beyond dmax
  for (int j = 0; j < 50; ++j) {
    put(10 + 0.1 * j, 1.0);
    put(55 + 0.1 * j, -1.0);
    put(30, 9.5 + 0.01 * j);
  }
  auto bins = density_profile(L, ev, bin, 9.0, m);
  ASSERT_EQ(bins.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(bins[k].d_lo, k * bin);
    EXPECT_EQ(bins[k].count_hw, nhw[k]) << k;
    EXPECT_EQ(bins[k].count_fw, nfw[k]) << k;
    EXPECT_EQ(bins[k].count, nhw[k] + nfw[k]) << k;
    EXPECT_NEAR(bins[k].area, 90.0, 1e-9);
    EXPECT_NEAR(bins[k].density_hw(), nhw[k] / 45.0, 1e-12);
    EXPECT_NEAR(bins[k].density(), (nhw[k] + nfw[k]) / 90.0, 1e-12);
    if (k > 0) { EXPECT_LT(bins[k].density(), bins[k - 1].density()); }
  }
}
