// SPDX-License-Identifier: GPL-2.0-only
// Tests of bondgran-analyze events: the magnitude statistics (events/events.h) against
// hand-derived values and Gutenberg-Richter samples of known b, the readers
// (io/event_catalogue.h) and the command end to end.
#include "core/errors.h"
#include "events/events.h"
#include "io/event_catalogue.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

using namespace bga;
using namespace bga_test;

namespace {

const std::string kExe = BGA_EXE;

// n magnitudes of a Gutenberg-Richter law of slope b above mmin (continuous):
// M - mmin exponential with rate b ln 10
std::vector<double> gutenberg_richter(size_t n, double b, double mmin, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> ex(b * std::log(10.0));
  std::vector<double> m(n);
  for (double &v : m) v = mmin + ex(rng);
  return m;
}

const char *kHeader =
    "# bondgran/fracture acoustic-emission events, fix f group all, units si\n"
    "# columns: step time x y z Mw M0 Mxx Myy Mzz Mxy Mxz Myz nbreaks tensile shear iso dc "
    "clvd duration closed\n"
    "# step, time of the first rupture; ...\n";

std::string event_line(int64_t step, double x, double z, double mw, int nb = 1)
{
  const double m0 = std::pow(10.0, 1.5 * (mw + 6.07));
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%lld %g %g 0 %g %.6f %.8g %.8g 0 0 0 0 0 %d 1 0 0.333333 0 0.666667 0 %lld\n",
                (long long) step, step * 1e-3, x, z, mw, m0, m0 * std::sqrt(2.0), nb,
                (long long) step + 30);
  return buf;
}

}    // namespace

TEST(EventsStats, BValueByHand)
{
  // binned magnitudes 1.0 1.0 1.2 1.4, Mc 1.0, dM 0.1: mean 1.15, denominator
  // 1.15 - 0.95 = 0.2, b = log10(e)/0.2; Shi & Bolt: sum of squares 0.11,
  // 2.30 b^2 sqrt(0.11 / 12)
  const BValue r = b_value({1.0, 1.01, 1.2, 1.38, 0.9}, 1.0, 0.1);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.n, 4);
  EXPECT_NEAR(r.mean, 1.15, 1e-12);
  const double b = std::log10(std::exp(1.0)) / 0.2;
  EXPECT_NEAR(r.b, b, 1e-9);
  EXPECT_NEAR(r.err_aki, b / 2.0, 1e-9);
  EXPECT_NEAR(r.err_shi_bolt, 2.30 * b * b * std::sqrt(0.11 / 12.0), 1e-9);
  EXPECT_NEAR(r.a, std::log10(4.0) + b * 1.0, 1e-9);
  // too few events
  EXPECT_FALSE(b_value({1.0}, 1.0, 0.1).ok);
}

TEST(EventsStats, BValueRecoversGutenbergRichterSlope)
{
  // continuous magnitudes from Mc - dM/2: the binned catalogue above Mc is complete
  for (double b : {0.8, 1.0, 1.6}) {
    const std::vector<double> m = gutenberg_richter(200000, b, -0.05 - 1.0, 7u);
    const BValue r = b_value(m, -1.0, 0.1);
    ASSERT_TRUE(r.ok);
    // Utsu's binned estimator has a bias of order (b ln10 dM)^2 / 12 relative
    EXPECT_NEAR(r.b, b, 4 * r.err_aki + 0.02 * b) << b;
    EXPECT_NEAR(r.err_aki, b / std::sqrt(200000.0), 0.05 * b / std::sqrt(200000.0));
  }
}

TEST(EventsStats, MagnitudeFrequencyAndMaxCurvature)
{
  const std::vector<double> m = {0.0, 0.04, 0.1, 0.12, 0.08, 0.3, 0.26};
  // bins 0.0 (0.0, 0.04), 0.1 (0.1, 0.12, 0.08), 0.2 (none), 0.3 (0.3, 0.26)
  const auto bins = magnitude_frequency(m, 0.1);
  ASSERT_EQ(bins.size(), 4u);
  EXPECT_NEAR(bins[1].m, 0.1, 1e-12);
  EXPECT_EQ(bins[0].count, 2);
  EXPECT_EQ(bins[1].count, 3);
  EXPECT_EQ(bins[2].count, 0);
  EXPECT_EQ(bins[3].count, 2);
  EXPECT_EQ(bins[0].cumulative, 7);
  EXPECT_EQ(bins[2].cumulative, 2);
  EXPECT_NEAR(completeness_max_curvature(m, 0.1), 0.1, 1e-12);
  EXPECT_TRUE(std::isnan(completeness_max_curvature({}, 0.1)));
}

TEST(EventsStats, WindowsFollowAChangeOfB)
{
  // 4000 events of b = 1 then 4000 of b = 2: windows of 4000 moved by 4000
  std::vector<double> m = gutenberg_richter(4000, 1.0, -0.05, 11u);
  const std::vector<double> m2 = gutenberg_richter(4000, 2.0, -0.05, 12u);
  m.insert(m.end(), m2.begin(), m2.end());
  std::vector<int64_t> steps(m.size());
  for (size_t k = 0; k < steps.size(); k++) steps[k] = 10 * (int64_t) k;
  const auto w = b_value_windows(steps, m, 0.0, 0.1, 4000, 4000);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(w[0].b.b, 1.0, 4 * w[0].b.err_aki + 0.02);
  EXPECT_NEAR(w[1].b.b, 2.0, 4 * w[1].b.err_aki + 0.06);
  EXPECT_EQ(w[1].step_first, 40000);
  EXPECT_EQ(w[0].median, 2000);
}

TEST(EventsStats, SegmentDistance)
{
  EXPECT_DOUBLE_EQ(segment_distance(1, 1, 0, 0, 2, 0), 1.0);               // above the middle
  EXPECT_DOUBLE_EQ(segment_distance(5, 4, 0, 0, 2, 0), 5.0);               // beyond the end (3, 4)
  EXPECT_DOUBLE_EQ(segment_distance(0, 3, 1, 1, 1, 1), std::sqrt(5.0));    // a point
}

TEST(EventsReaders, CatalogueAndErrors)
{
  const std::string dir = workdir("events-read");
  const std::string p = dir + "/cat.txt";
  write_file(p, std::string(kHeader) + event_line(20, 1, 2, -1.0, 3) + event_line(10, 4, 5, -0.5));
  CatalogueInfo info;
  const auto ev = read_event_catalogue(p, &info);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(info.blocks, 1u);
  EXPECT_EQ(info.units, "si");
  EXPECT_EQ(ev[0].step, 10);    // time order
  EXPECT_EQ(ev[1].nbreaks, 3);
  EXPECT_NEAR(ev[1].mw, -1.0, 1e-9);
  EXPECT_EQ(ev[1].closed, 50);
  // a missing column, a bad number
  write_file(p, "# columns: step time x\n1 2 3\n");
  EXPECT_THROW(read_event_catalogue(p, nullptr), InputError);
  write_file(p, std::string(kHeader) + "1 0.1 x 0 0 -1 1 1 0 0 0 0 0 1 1 0 0 0 1 0 3\n");
  try {
    read_event_catalogue(p, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("cat.txt:4: bad x 'x'"), std::string::npos) << e.what();
  }
  // a record with a second header naming the columns, a restart overlap
  write_file(dir + "/rec.txt",
             "# triaxial run\n# step eps1 q\n0 0 0\n100 0.01 5\n200 0.02 8\n150 0.015 7\n"
             "300 0.03 6\n");
  const StepSeries s = read_step_series(dir + "/rec.txt", "eps1");
  ASSERT_EQ(s.step.size(), 4u);    // 200 replaced by the restarted 150
  EXPECT_NEAR(s.at(125), 0.0125, 1e-12);
  EXPECT_NEAR(s.at(1000), 0.03, 1e-12);
  EXPECT_THROW(read_step_series(dir + "/rec.txt", "nope"), InputError);
}

TEST(EventsCli, EndToEnd)
{
  const std::string dir = workdir("events-cli");
  // 3000 events, b = 1 above -1.05, steps 0..2999; a record of eps1 = step / 1e5
  std::string text = kHeader;
  const std::vector<double> m = gutenberg_richter(3000, 1.0, -1.05, 5u);
  for (size_t k = 0; k < m.size(); k++)
    text += event_line((int64_t) k, (double) (k % 50), (double) (k % 7), m[k]);
  write_file(dir + "/cat.txt", text);
  std::string rec = "# step eps1 q_MPa\n";
  for (int s = 0; s <= 3000; s += 100)
    rec += std::to_string(s) + " " + std::to_string(s * 1e-5) + " " +
        std::to_string(s < 2000 ? s : 4000 - s) + "\n";
  write_file(dir + "/rec.txt", rec);
  write_file(dir + "/faults.csv",
             "step,shortening,fault,x_floor,z_floor,x_tip,z_tip\n1000,0.1,F1,0,0,0,10\n");
  const RunResult r =
      run(kExe + " events --no-plots --record " + dir +
              "/rec.txt --column eps1 --stress-column "
              "q_MPa --faults " +
              dir + "/faults.csv --near 2.5 --mc -1.0 --out " + dir + "/out " + dir + "/cat.txt",
          dir + "/err.txt");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char *f : {"events.csv", "events_mfd.csv", "events_bvalue.csv", "events_rate.csv",
                        "events_faults.csv", "summary.txt"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  const std::string sum = read_file(dir + "/out/summary.txt");
  EXPECT_NE(sum.find("events 3000"), std::string::npos) << sum;
  EXPECT_NE(sum.find("peak 2000 at strain 0.02"), std::string::npos) << sum;
  // x = k mod 50 within 2.5 of the fault x = 0: x in {0, 1, 2}, 3 of 50
  EXPECT_NE(sum.find("180 of 3000 events"), std::string::npos) << sum;
  // the b-value line: b within 4 sigma of 1
  const size_t at = sum.find(", b ");
  ASSERT_NE(at, std::string::npos);
  const double b = std::stod(sum.substr(at + 4));
  EXPECT_NEAR(b, 1.0, 4.0 / std::sqrt(2000.0) + 0.02);
  // usage and input errors
  EXPECT_EQ(run(kExe + " events --out " + dir + "/o2", dir + "/e2.txt").status, 2);
  EXPECT_EQ(
      run(kExe + " events --dm 0 --out " + dir + "/o2 " + dir + "/cat.txt", dir + "/e2.txt").status,
      2);
  write_file(dir + "/bad.txt", "1 2 3\n");
  EXPECT_EQ(
      run(kExe + " events --no-plots --out " + dir + "/o3 " + dir + "/bad.txt", dir + "/e3.txt")
          .status,
      1);
}
