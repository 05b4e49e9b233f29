// SPDX-License-Identifier: GPL-2.0-only
// End-to-end tests of `bondgran-analyze fractures` and `faults` on synthetic
// strain dumps and fracture files with known answers, and their exit codes.
#include "test_faults_synth.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using synth::Band;

namespace {

// per process: ctest runs the cases of this binary as parallel processes
const std::string kWork = std::string(BGA_TESTWORK) + "/faults_cli-" + std::to_string(::getpid());

// Three strain increments; in each one fault carries the strain (a new one
// takes over): A (x_floor 150, dip 30) until step 200000, B (260, 32) until
// 400000, C (380, 40) until 600000. Fractures: 40 on the active fault's
// plane (|d| <= 1, t in [20, 60]) and 10 far from every fault per interval.
struct Scenario {
  std::string strain_dir, frac_file;
  std::vector<Band> bands{{150, 30, 6, 0.02, -1}, {260, 32, 6, 0.02, -1}, {380, 40, 6, 0.02, -1}};
  std::vector<int64_t> steps{200000, 400000, 600000};
  int on = 40, shear_on = 10, bg = 10;
  double zmin = 0;
};

const Scenario &scenario()
{
  static Scenario s;
  static bool done = false;
  if (done) return s;
  done = true;
  s.strain_dir = kWork + "/strain";
  s.frac_file = kWork + "/fractures.txt";
  fs::create_directories(s.strain_dir);
  std::mt19937 rng(2024);
  synth::Packing p = synth::packing(rng);
  s.zmin = p.zmin;
  for (size_t k = 0; k < 3; ++k) {
    bga::ParticleStrainXZ f = synth::field_with_bands(p, {s.bands[k]}, rng);
    synth::write_strain_dump(s.strain_dir + "/particles." + std::to_string(s.steps[k]) + ".dump",
                             s.steps[k], p, f);
  }
  std::ofstream o(s.frac_file);
  o << synth::kFractureHeader;
  int64_t id = 1;
  std::uniform_real_distribution<double> u01(0, 1);
  for (size_t k = 0; k < 3; ++k) {
    const Band &b = s.bands[k];
    double a = b.dip * synth::kPi / 180, ux = std::cos(a), uz = std::sin(a);
    for (int j = 0; j < s.on + s.bg; ++j) {
      int64_t step = s.steps[k] - 200000 + 1 + static_cast<int64_t>(u01(rng) * 199999);
      double x, z;
      if (j < s.on) {
        double t = 20 + 40 * u01(rng), d = -1 + 2 * u01(rng);
        x = b.x_floor + t * ux - d * uz;
        z = p.zmin + t * uz + d * ux;
      } else {
        x = 500 + 90 * u01(rng);
        z = p.zmin + 40 * u01(rng);
      }
      int mode = j < s.shear_on ? 2 : 1;
      o << synth::event_line(step, id, id + 1, mode, x, 2.0, z);
      id += 2;
    }
  }
  return s;
}

}    // namespace

TEST(FaultsCli, DetectsTracksAndMeasures)
{
  const Scenario &s = scenario();
  std::string out = kWork + "/faults_out";
  int rc = synth::run_cli("faults --strain " + s.strain_dir + " --fractures " + s.frac_file +
                              " --dist-max 30 --no-plots --out " + out,
                          kWork + "/faults.err");
  ASSERT_EQ(rc, 0) << synth::slurp(kWork + "/faults.err");
  std::vector<std::string> hd;
  auto rows = synth::read_csv(out + "/faults.csv", &hd);
  for (const char *c : {"step", "fault", "polarity", "x_floor", "dip", "length", "activity",
                        "throw", "fractures_near"})
    ASSERT_GE(synth::col(hd, c), 0) << c;
  // one fault per frame, each its own track (a new one takes over each time)
  ASSERT_EQ(rows.size(), 3u);
  const double diam = 2 * 0.675;    // median diameter of radii U(0.6, 0.75)
  for (size_t k = 0; k < 3; ++k) {
    const auto &r = rows[k];
    const Band &b = s.bands[k];
    EXPECT_EQ(std::stoll(r[synth::col(hd, "step")]), s.steps[k]);
    EXPECT_EQ(r[synth::col(hd, "fault")], "F" + std::to_string(k + 1));
    EXPECT_EQ(r[synth::col(hd, "polarity")], "forethrust");
    double xf = std::stod(r[synth::col(hd, "x_floor")]);
    double zf = std::stod(r[synth::col(hd, "z_floor")]);
    double dip = std::stod(r[synth::col(hd, "dip")]);
    // the trace at the packing's lowest centre
    double x = xf + (s.zmin - zf) / std::tan(dip * synth::kPi / 180);
    EXPECT_NEAR(x, b.x_floor, diam);
    EXPECT_NEAR(dip, b.dip, 2.0);
    // the planted fractures on the active fault (|d| <= 1, t in [20, 60]), nothing else
    EXPECT_EQ(std::stoi(r[synth::col(hd, "fractures_near")]), s.on) << k;
    EXPECT_EQ(r[synth::col(hd, "throw")], "nan");    // type 1 everywhere: no layering
  }
  auto tr = synth::read_csv(out + "/fault_tracks.csv", &hd);
  ASSERT_EQ(tr.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(std::stoll(tr[k][synth::col(hd, "birth_step")]), s.steps[k]);
    EXPECT_EQ(std::stoll(tr[k][synth::col(hd, "death_step")]), s.steps[k]);
    EXPECT_EQ(std::stoll(tr[k][synth::col(hd, "fracture_peak_step")]), s.steps[k]);
    EXPECT_EQ(std::stoi(tr[k][synth::col(hd, "fractures_near")]), s.on);
  }
  // density: the 3 x 40 planted fractures lie within 1 + (1 diameter) sin(dip)
  // of the planes; the 30 far ones are beyond --dist-max
  auto dens = synth::read_csv(out + "/fault_fracture_density.csv", &hd);
  double n = 0;
  for (const auto &r : dens)
    if (r[0] == "both") {
      double c = std::stod(r[synth::col(hd, "count")]);
      n += c;
      if (c > 0) { EXPECT_LE(std::stod(r[synth::col(hd, "d_lo")]), 2.5); }
      double lo = std::stod(r[synth::col(hd, "ci_lo")]), hi = std::stod(r[synth::col(hd, "ci_hi")]);
      double d = std::stod(r[synth::col(hd, "density")]);
      EXPECT_LE(lo, d);
      EXPECT_GE(hi, d);
    }
  EXPECT_EQ(n, 3.0 * s.on);
  EXPECT_TRUE(fs::exists(out + "/frames.csv"));
  EXPECT_TRUE(fs::exists(out + "/fault_fracture_ratio.csv"));
  EXPECT_TRUE(fs::exists(out + "/summary.txt"));
}

TEST(FracturesCli, IntervalsFromStrainAndCorrelation)
{
  const Scenario &s = scenario();
  std::string out = kWork + "/fractures_out";
  int rc =
      synth::run_cli("fractures --strain " + s.strain_dir + " --out " + out + " " + s.frac_file,
                     kWork + "/fractures.err");
  ASSERT_EQ(rc, 0) << synth::slurp(kWork + "/fractures.err");
  std::vector<std::string> hd;
  auto rows = synth::read_csv(out + "/fractures_per_interval.csv", &hd);
  for (const char *c : {"step_begin", "step_end", "total", "tensile", "shear", "shear_share"})
    ASSERT_GE(synth::col(hd, c), 0) << c;
  // interval inferred from the dump spacing: (0,200000], (200000,400000], ...
  ASSERT_EQ(rows.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(std::stoll(rows[k][0]), static_cast<int64_t>(k) * 200000);
    EXPECT_EQ(std::stoll(rows[k][1]), static_cast<int64_t>(k + 1) * 200000);
    EXPECT_EQ(std::stoi(rows[k][synth::col(hd, "total")]), s.on + s.bg);
    EXPECT_EQ(std::stoi(rows[k][synth::col(hd, "shear")]), s.shear_on);
    EXPECT_EQ(std::stod(rows[k][synth::col(hd, "shear_share")]),
              std::stod(bga::csv_num(double(s.shear_on) / (s.on + s.bg))));
  }
  auto corr = synth::read_csv(out + "/fracture_strain_correlation.csv", &hd);
  ASSERT_EQ(corr.size(), 3u);
  for (const auto &r : corr) {
    // all fractures fall on particle-covered cells
    EXPECT_EQ(std::stoi(r[synth::col(hd, "n_fractures")]), s.on + s.bg);
    // fractures sit on the high-strain band (strain 20x the background)
    EXPECT_GT(std::stod(r[synth::col(hd, "pearson")]), 0.0);
    EXPECT_GT(std::stod(r[synth::col(hd, "spearman")]), 0.0);
  }
  // without --strain: 1/50 of the step range, rounded to 1, 2, 2.5, 5 x 10^k
  out = kWork + "/fractures_out2";
  ASSERT_EQ(synth::run_cli("fractures --out " + out + " " + s.frac_file, kWork + "/f2.err"), 0);
  rows = synth::read_csv(out + "/fractures_per_interval.csv", &hd);
  ASSERT_FALSE(rows.empty());
  int64_t I = std::stoll(rows[0][1]) - std::stoll(rows[0][0]);
  EXPECT_TRUE(I == 10000 || I == 20000) << I;    // range just under 600000 -> ~12000
  int total = 0;
  for (const auto &r : rows) total += std::stoi(r[2]);
  EXPECT_EQ(total, 3 * (s.on + s.bg));
}

TEST(FaultsCli, ExitCodes)
{
  const Scenario &s = scenario();
  std::string err = kWork + "/codes.err";
  EXPECT_EQ(synth::run_cli("faults --out " + kWork + "/x", err), 2);       // no --strain
  EXPECT_EQ(synth::run_cli("faults --strain " + s.strain_dir, err), 2);    // no --out
  EXPECT_EQ(
      synth::run_cli("faults --strain " + s.strain_dir + " --k abc --out " + kWork + "/x", err), 2);
  EXPECT_EQ(
      synth::run_cli("faults --bogus 1 --strain " + s.strain_dir + " --out " + kWork + "/x", err),
      2);
  EXPECT_EQ(synth::run_cli("fractures --out " + kWork + "/x", err), 2);    // no file
  EXPECT_EQ(synth::run_cli("fractures --interval -5 --out " + kWork + "/x " + s.frac_file, err), 2);
  EXPECT_EQ(synth::run_cli("faults --strain " + kWork + "/no_such_dir --out " + kWork + "/x", err),
            1);
  EXPECT_EQ(synth::run_cli("fractures --out " + kWork + "/x " + kWork + "/no_such_file", err), 1);
  // malformed fracture file: exit 1, message names file and line
  std::string bad = kWork + "/bad_fractures.txt";
  {
    std::ofstream o(bad);
    o << synth::kFractureHeader << synth::event_line(10, 1, 2, 1, 0, 0, 0) << "20 0.1 1 2 1 0 0\n";
  }
  EXPECT_EQ(synth::run_cli("fractures --out " + kWork + "/x " + bad, err), 1);
  std::string msg = synth::slurp(err);
  EXPECT_NE(msg.find(bad + ":5:"), std::string::npos) << msg;
  EXPECT_EQ(synth::run_cli("faults --strain " + s.strain_dir + " --fractures " + bad + " --out " +
                               kWork + "/x",
                           err),
            1);
  EXPECT_EQ(synth::run_cli("faults --help", err), 0);
  EXPECT_EQ(synth::run_cli("fractures --help", err), 0);
}
