// SPDX-License-Identifier: GPL-2.0-only
// Tests of the fracture statistics (analysis/src/fractures/fractures.{h,cpp}).
#include "core/errors.h"
#include "core/format.h"
#include "core/statistics.h"
#include "fractures/fracture_peaks.h"
#include "fractures/fractures.h"
#include "test_faults_synth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace bga;

namespace {

std::vector<FractureEvent> parse(const std::string &text, FractureReadInfo *info = nullptr)
{
  std::istringstream in(text);
  return parse_fractures(in, "frac.txt", info);
}

std::string expect_input_error(const std::string &text)
{
  try {
    parse(text);
  } catch (const InputError &e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return "";
}

}    // namespace

TEST(FractureFile, ParsesHeaderCommentsAndFields)
{
  std::string t = synth::kFractureHeader;
  t += "100 0.01 3 7 1 1.5 2.5 3.5 0.6 0 0.8 1000 200 1.4 0.25\n";
  t += "   # a comment in the middle\n\n";
  t += "100 0.01 2 9 2 4 5 6 0 1 0 10 20 1.1 3e-2\n";
  t += "250\t0.025\t1\t2\t2\t-1\t-2\t-3\t1\t0\t0\t1\t2\t3\t4\r\n";
  FractureReadInfo info;
  auto ev = parse(t, &info);
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(info.header_blocks, 1);
  // sorted by step then ids
  EXPECT_EQ(ev[0].id1, 2);
  EXPECT_EQ(ev[0].mode, 2);
  EXPECT_DOUBLE_EQ(ev[0].energy, 0.03);
  EXPECT_EQ(ev[1].id1, 3);
  EXPECT_EQ(ev[1].id2, 7);
  EXPECT_EQ(ev[1].mode, 1);
  EXPECT_DOUBLE_EQ(ev[1].x, 1.5);
  EXPECT_DOUBLE_EQ(ev[1].z, 3.5);
  EXPECT_DOUBLE_EQ(ev[1].nz, 0.8);
  EXPECT_DOUBLE_EQ(ev[1].fn, 1000);
  EXPECT_DOUBLE_EQ(ev[1].d0, 1.4);
  EXPECT_EQ(ev[2].step, 250);
  EXPECT_DOUBLE_EQ(ev[2].energy, 4);
}

TEST(FractureFile, AppendedRestartBlock)
{
  std::string t = synth::kFractureHeader;
  t += synth::event_line(10, 1, 2, 1, 0, 0, 0);
  t += synth::event_line(20, 1, 3, 1, 0, 0, 0);
  t += synth::event_line(30, 1, 4, 2, 0, 0, 0);
  // plain continuation: nothing superseded
  std::string cont = t + synth::kFractureHeader + synth::event_line(40, 5, 6, 1, 0, 0, 0);
  FractureReadInfo info;
  auto ev = parse(cont, &info);
  EXPECT_EQ(ev.size(), 4u);
  EXPECT_EQ(info.header_blocks, 2);
  EXPECT_EQ(info.superseded, 0);
  // restart from step 15: the events at 20 and 30 of the first run are superseded
  std::string rs = t + synth::kFractureHeader + synth::event_line(20, 7, 8, 2, 0, 0, 0) +
      synth::event_line(25, 7, 9, 1, 0, 0, 0);
  ev = parse(rs, &info);
  ASSERT_EQ(ev.size(), 3u);
  EXPECT_EQ(info.superseded, 2);
  EXPECT_EQ(ev[0].step, 10);
  EXPECT_EQ(ev[1].id1, 7);
  EXPECT_EQ(ev[2].step, 25);
}

TEST(FractureFile, MalformedLinesNameFileAndLine)
{
  std::string h = synth::kFractureHeader;    // 3 lines
  std::string good = "100 0.01 3 7 1 1.5 2.5 3.5 0.6 0 0.8 1000 200 1.4 0.25\n";
  // too few fields on line 5
  std::string m = expect_input_error(h + good + "100 0.01 3 7 1 1.5 2.5\n");
  EXPECT_NE(m.find("frac.txt:5:"), std::string::npos) << m;
  EXPECT_NE(m.find("15 fields"), std::string::npos) << m;
  // bad mode on line 4
  m = expect_input_error(h + "100 0.01 3 7 3 1.5 2.5 3.5 0.6 0 0.8 1000 200 1.4 0.25\n");
  EXPECT_NE(m.find("frac.txt:4:"), std::string::npos) << m;
  EXPECT_NE(m.find("mode"), std::string::npos) << m;
  // non-integer step, non-numeric float, nan, trailing garbage
  m = expect_input_error(h + "1.5 0.01 3 7 1 1.5 2.5 3.5 0.6 0 0.8 1000 200 1.4 0.25\n");
  EXPECT_NE(m.find("step"), std::string::npos) << m;
  m = expect_input_error(h + "100 0.01 3 7 1 1.5 abc 3.5 0.6 0 0.8 1000 200 1.4 0.25\n");
  EXPECT_NE(m.find("y is not"), std::string::npos) << m;
  m = expect_input_error(h + "100 0.01 3 7 1 1.5 2 3.5 0.6 0 0.8 nan 200 1.4 0.25\n");
  EXPECT_NE(m.find("fn"), std::string::npos) << m;
  m = expect_input_error(h + "100 0.01 3 7x 1 1.5 2 3.5 0.6 0 0.8 1 200 1.4 0.25\n");
  EXPECT_NE(m.find("id2"), std::string::npos) << m;
  EXPECT_THROW(read_fractures("/nonexistent/frac.txt"), InputError);
}

TEST(Intervals, NiceIntervalAndGrid)
{
  EXPECT_EQ(nice_interval(570000 / 50.0), 10000);    // 11400 -> 10000
  EXPECT_EQ(nice_interval(18000), 20000);
  EXPECT_EQ(nice_interval(2300), 2500);
  EXPECT_EQ(nice_interval(4000), 5000);
  EXPECT_EQ(nice_interval(0.3), 1);
  IntervalGrid g = make_interval_grid(0, 570000, 10000);
  EXPECT_EQ(g.origin, 0);
  EXPECT_EQ(g.count, 57);
  // (b, e] semantics, origin included in the first interval
  EXPECT_EQ(g.index(0), 0);
  EXPECT_EQ(g.index(1), 0);
  EXPECT_EQ(g.index(10000), 0);
  EXPECT_EQ(g.index(10001), 1);
  EXPECT_EQ(g.index(570000), 56);
  EXPECT_EQ(g.index(570001), -1);
  EXPECT_EQ(g.index(-1), -1);
  IntervalGrid h = make_interval_grid(12345, 20000, 1000);
  EXPECT_EQ(h.origin, 12000);
  EXPECT_EQ(h.count, 8);
  IntervalGrid n = make_interval_grid(-1500, 0, 1000);
  EXPECT_EQ(n.origin, -2000);
}

// Planted fracture clusters: a known background count per interval plus
// three clusters; counts, shear shares and peaks are known exactly.
TEST(Intervals, PlantedClustersCountsSharesPeaks)
{
  const int64_t I = 1000;
  const int nint = 40;
  std::vector<FractureEvent> ev;
  std::vector<int64_t> tot(nint), shear(nint);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int64_t> off(1, I);    // (b, e]
  auto add = [&](int k, int n, int nshear) {
    for (int j = 0; j < n; ++j) {
      FractureEvent e;
      e.step = k * I + off(rng);
      e.mode = j < nshear ? 2 : 1;
      e.x = 10.0 * k;
      ev.push_back(e);
    }
    tot[k] += n;
    shear[k] += nshear;
  };
  for (int k = 0; k < nint; ++k) add(k, 5 + (k * 7) % 4, k % 3);    // background 5..8
  add(3, 60, 30);
  add(15, 40, 25);
  add(27, 30, 20);
  // a local maximum that must stay below the threshold
  add(33, 2, 0);    // 8 + 2 = 10 < threshold 7 + 3 x 1.4826
  // an event exactly on step 0 belongs to the first interval
  FractureEvent e0;
  e0.step = 0;
  e0.mode = 1;
  ev.push_back(e0);
  tot[0] += 1;
  std::sort(ev.begin(), ev.end(), [](const FractureEvent &a, const FractureEvent &b) {
    return a.step < b.step;
  });

  IntervalGrid g = make_interval_grid(ev.front().step, ev.back().step, I);
  ASSERT_EQ(g.origin, 0);
  auto c = count_per_interval(ev, g);
  ASSERT_EQ(static_cast<int>(c.size()), nint);
  std::vector<double> series;
  for (int k = 0; k < nint; ++k) {
    EXPECT_EQ(c[k].step_begin, k * I);
    EXPECT_EQ(c[k].step_end, (k + 1) * I);
    EXPECT_EQ(c[k].total, tot[k]) << k;
    EXPECT_EQ(c[k].shear, shear[k]) << k;
    EXPECT_EQ(c[k].tensile, tot[k] - shear[k]) << k;
    EXPECT_EQ(c[k].shear_share, static_cast<double>(shear[k]) / static_cast<double>(tot[k])) << k;
    series.push_back(static_cast<double>(c[k].total));
  }
  // the explicit-interval variant gives the same counts
  std::vector<std::pair<int64_t, int64_t>> iv;
  for (int k = 0; k < nint; ++k) iv.push_back({k * I, (k + 1) * I});
  auto c2 = count_per_interval(ev, iv);
  for (int k = 0; k < nint; ++k) EXPECT_EQ(c2[k].total, tot[k]) << k;

  DetrendedPeaks pk = find_peaks_detrended(series, 9, 2.5, 1);
  ASSERT_EQ(pk.peaks.size(), 3u);
  EXPECT_EQ(pk.peaks[0].index, 3);
  EXPECT_EQ(pk.peaks[1].index, 15);
  EXPECT_EQ(pk.peaks[2].index, 27);
  for (const auto &p : pk.peaks) {
    EXPECT_EQ(p.first, p.index);
    EXPECT_EQ(p.last, p.index);
    // the background is the median of the 9 intervals around the peak
    std::vector<double> w(series.begin() + (p.index - 4), series.begin() + (p.index + 5));
    EXPECT_DOUBLE_EQ(p.baseline, median(w));
    EXPECT_DOUBLE_EQ(p.excess, series[p.index] - p.baseline);
  }
  // background 5..8 (+1 at k=0, +2 at k=33): sigma is the Poisson floor
  // sqrt(baseline), above the residuals' robust scatter
  EXPECT_LT(pk.residual_sigma, 2.0);
  EXPECT_DOUBLE_EQ(pk.sigma[33], std::sqrt(pk.baseline[33]));
  // shear share is highest at the peaks (as planted)
  for (const auto &p : pk.peaks)
    for (int k = 0; k < nint; ++k)
      if (k != 3 && k != 15 && k != 27) { EXPECT_GT(c[p.index].shear_share, c[k].shear_share); }
}

// A decaying background (exponential, time constant 20 intervals) with two
// bursts: exactly the bursts are peaks, with their extents (the second spans
// two intervals around one just below the threshold: --peak-gap 1 joins them),
// and the high start of the decay is not a peak. A constant series has none.
TEST(Peaks, DecayingBackground)
{
  std::vector<double> s;
  for (int k = 0; k < 60; ++k) s.push_back(std::round(300.0 * std::exp(-k / 20.0) + 20.0));
  s[25] += 60;
  s[44] += 40;
  s[45] += 5;
  s[46] += 40;
  auto r = find_peaks_detrended(s, 9, 2.5, 1);
  ASSERT_EQ(r.peaks.size(), 2u);
  EXPECT_EQ(r.peaks[0].first, 25);
  EXPECT_EQ(r.peaks[0].last, 25);
  EXPECT_EQ(r.peaks[1].first, 44);
  EXPECT_EQ(r.peaks[1].last, 46);
  auto r0 = find_peaks_detrended(s, 9, 2.5, 0);
  ASSERT_EQ(r0.peaks.size(), 3u);
  EXPECT_EQ(r0.peaks[1].last, 44);
  EXPECT_EQ(r0.peaks[2].first, 46);
  EXPECT_TRUE(find_peaks_detrended(std::vector<double>(10, 4.0), 9, 2.5, 1).peaks.empty());
  // MAD-based sigma of a simple series
  std::vector<double> v{1, 2, 3, 4, 100};
  EXPECT_DOUBLE_EQ(median(v), 3.0);
  EXPECT_DOUBLE_EQ(mad_sigma(v), 1.4826 * 1.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
}

TEST(Correlation, PearsonSpearmanKnownValues)
{
  std::vector<double> a{1, 2, 3, 4, 5}, b{2, 4, 6, 8, 10.5};
  // hand computation: mean a 3, mean b 6.1, sab = 21.0, saa = 10, sbb = 44.2... see below
  double ma = 3, mb = (2 + 4 + 6 + 8 + 10.5) / 5;
  double sab = 0, saa = 0, sbb = 0;
  for (int i = 0; i < 5; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  EXPECT_NEAR(pearson(a, b), sab / std::sqrt(saa * sbb), 1e-15);
  EXPECT_LT(pearson(a, b), 1.0);
  // monotone but nonlinear: Spearman exactly 1
  std::vector<double> c{1, 8, 27, 64, 1000};
  EXPECT_DOUBLE_EQ(spearman(a, c), 1.0);
  EXPECT_LT(pearson(a, c), 0.95);
  // anti-monotone
  std::vector<double> d{5, 4, 3, 2, 1};
  EXPECT_DOUBLE_EQ(spearman(a, d), -1.0);
  // ties: average ranks
  auto r = ranks({10, 20, 20, 30});
  EXPECT_EQ(r, (std::vector<double>{1, 2.5, 2.5, 4}));
  // zero variance / too few -> NaN
  EXPECT_TRUE(std::isnan(pearson({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(pearson({1, 2}, {1, 2})));
}

// Per-cell fractures planted proportional to the (cell-constant) strain:
// Pearson and Spearman are exactly 1; reversing the relation gives -1.
TEST(Correlation, CellsPlantedProportional)
{
  const double h = 10;
  ParticleStrainXZ f;
  std::vector<FractureEvent> ev, ev_rev;
  int nc = 0;
  for (int cx = 0; cx < 6; ++cx)
    for (int cz = 0; cz < 3; ++cz, ++nc) {
      int n = (cx * 3 + cz) % 7;    // fracture count of the cell, 0..6
      double s = 0.001 * (1 + n);
      for (int j = 0; j < 4; ++j) {    // 4 particles per cell, same value
        f.x.push_back(cx * h + 1 + 2 * j);
        f.z.push_back(cz * h + 5);
        f.value.push_back(s);
      }
      for (int j = 0; j < n; ++j) {
        FractureEvent e;
        e.x = cx * h + 0.5 + j;
        e.z = cz * h + 9.5;
        ev.push_back(e);
      }
      for (int j = 0; j < 6 - n; ++j) {
        FractureEvent e;
        e.x = cx * h + 0.5 + j;
        e.z = cz * h + 0.5;
        ev_rev.push_back(e);
      }
    }
  f.valid.assign(f.x.size(), 1);
  // an invalid particle with a huge value in a cell of its own is ignored
  f.x.push_back(100);
  f.z.push_back(5);
  f.value.push_back(1e9);
  f.valid.push_back(0);
  FractureEvent outside;
  outside.x = 105;
  outside.z = 5;
  ev.push_back(outside);
  auto c = correlate_cells(f, ev, h, 0, 0);
  EXPECT_EQ(c.n_cells, nc);
  EXPECT_EQ(c.n_fractures, static_cast<int64_t>(ev.size()) - 1);
  EXPECT_NEAR(c.pearson, 1.0, 1e-12);
  EXPECT_NEAR(c.spearman, 1.0, 1e-12);
  auto r = correlate_cells(f, ev_rev, h, 0, 0);
  EXPECT_NEAR(r.pearson, -1.0, 1e-12);
  EXPECT_NEAR(r.spearman, -1.0, 1e-12);
}
