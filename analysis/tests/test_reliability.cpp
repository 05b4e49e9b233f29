// SPDX-License-Identifier: GPL-2.0-only
// Reliability of bondgran-analyze (issue 15): every case runs the real binary on a
// small hand-made input whose expected outcome follows from the dump / fracture-log
// format: a clean error (exit 1, naming file, frame, line and column, or the option
// that raises a cap), or exit 0 with finite, time-ordered results.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

using namespace bga_test;
namespace fs = std::filesystem;

namespace {

const std::string kExe = BGA_EXE;

const std::string &dir()
{
  static const std::string d = workdir("reliability");
  return d;
}

RunResult cli(const std::string &args, const std::string &tag)
{
  return run(kExe + " " + args + " --no-plots", dir() + "/" + tag + ".err");
}

// Runs `cmd` (through /bin/sh -c exec) and returns its exit status (-1 if it was
// killed by a signal) and its peak resident memory (getrusage of the child).
struct Measured {
  int status = -1;
  long maxrss_kb = 0;
  std::string err;
};
Measured run_measured(const std::string &cmd, const std::string &errfile)
{
  Measured m;
  pid_t pid = fork();
  if (pid == 0) {
    std::string c = "exec " + cmd + " 2>" + errfile;
    execl("/bin/sh", "sh", "-c", c.c_str(), static_cast<char *>(nullptr));
    _exit(127);
  }
  int st = 0;
  struct rusage ru {};
  wait4(pid, &st, 0, &ru);
  m.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  m.maxrss_kb = ru.ru_maxrss;
  m.err = read_file(errfile);
  return m;
}

bool contains(const std::string &s, const std::string &what)
{
  return s.find(what) != std::string::npos;
}

// A 3x3x3 lattice (spacing 1, ids 1..27), one dump frame with the given columns.
// `row(i, id, x, y, z)` returns the text of the ATOMS row of atom i (0-based).
template <class Row>
std::string lattice_frame(long step, const std::string &columns, const Row &row, double box = 4.0)
{
  std::ostringstream s;
  s.precision(17);
  s << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n27\nITEM: BOX BOUNDS pp pp pp\n";
  for (int k = 0; k < 3; ++k) s << "0 " << box << "\n";
  s << "ITEM: ATOMS " << columns << "\n";
  for (int i = 0; i < 27; ++i)
    s << row(i, i + 1, i % 3 + 0.5, (i / 3) % 3 + 0.5, i / 9 + 0.5) << "\n";
  return s.str();
}

// Uniform dilation x = X (1 + a t) of the lattice, columns id type x y z.
std::string dilated_frame(long step, double a)
{
  return lattice_frame(step, "id type x y z", [&](int, int id, double x, double y, double z) {
    std::ostringstream r;
    r.precision(17);
    double f = 1 + a * static_cast<double>(step);
    r << id << " 1 " << x * f << " " << y * f << " " << z * f;
    return r.str();
  });
}

// Frame lines: 9 header lines (TIMESTEP..ATOMS), then the rows: row i of frame k
// (frames of 27 atoms) is on line 36 k + 10 + i.
size_t row_line(int frame, int row)
{
  return static_cast<size_t>(36 * frame + 10 + row);
}

// Lattice frame with columns id type xs ys zs ix iy iz, image flags 0 except `bad`
// (text) in column `col` of row `brow`.
std::string scaled_frame(long step, int brow, const std::string &col, const std::string &bad)
{
  return lattice_frame(step, "id type xs ys zs ix iy iz",
                       [&](int i, int id, double x, double y, double z) {
                         std::ostringstream r;
                         r.precision(17);
                         std::string v[8] = {std::to_string(id), "1", "", "", "", "0", "0", "0"};
                         std::ostringstream a, b, c;
                         a.precision(17);
                         b.precision(17);
                         c.precision(17);
                         a << x / 4.0;
                         b << y / 4.0;
                         c << z / 4.0;
                         v[2] = a.str();
                         v[3] = b.str();
                         v[4] = c.str();
                         const char *names[8] = {"id", "type", "xs", "ys", "zs", "ix", "iy", "iz"};
                         if (i == brow)
                           for (int k = 0; k < 8; ++k)
                             if (col == names[k]) v[k] = bad;
                         for (int k = 0; k < 8; ++k) r << (k ? " " : "") << v[k];
                         return r.str();
                       });
}

const char *kFracHeader = "# bondgran/fracture events, fix frac group all, units si\n"
                          "# columns: step time id1 id2 mode x y z nx ny nz fn fs d0 energy\n";

std::string frac_line(long long step, int id, int mode = 1)
{
  return std::to_string(step) + " 0.5 " + std::to_string(id) + " " + std::to_string(id + 1) + " " +
      std::to_string(mode) + " 1 0 1 1 0 0 1 1 1 0.25\n";
}

// CSV rows (header dropped) split on commas.
std::vector<std::vector<std::string>> csv_rows(const std::string &path)
{
  std::vector<std::vector<std::string>> out;
  std::istringstream in(read_file(path));
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> f;
    std::string t;
    std::istringstream ls(line);
    while (std::getline(ls, t, ',')) f.push_back(t);
    out.push_back(f);
  }
  return out;
}

void write_gz(const std::string &path, const std::vector<std::string> &members,
              const std::string &trailer = "")
{
  std::string all;
  for (const auto &m : members) {
    uLongf cap = compressBound(m.size()) + 64;
    std::vector<unsigned char> buf(cap);
    z_stream z{};
    ASSERT_EQ(deflateInit2(&z, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);
    z.next_in = reinterpret_cast<Bytef *>(const_cast<char *>(m.data()));
    z.avail_in = static_cast<uInt>(m.size());
    z.next_out = buf.data();
    z.avail_out = static_cast<uInt>(cap);
    ASSERT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
    all.append(reinterpret_cast<char *>(buf.data()), z.total_out);
    deflateEnd(&z);
  }
  write_file(path, all + trailer);
}

// ------------------------------------------------------------- 1: strain column

TEST(Reliability, MissingStrainColumnIsAnErrorNotACrash)
{
  const std::string d = dir();
  // a raw LAMMPS dump (no strain columns) given as --strain
  write_file(d + "/raw.dump", dilated_frame(0, 0.0) + dilated_frame(100, 1e-3));
  write_file(d + "/f1.txt", std::string(kFracHeader) + frac_line(50, 1));
  for (const std::string &cmd :
       {"faults --strain " + d + "/raw.dump --out " + d + "/c1",
        "fractures --strain " + d + "/raw.dump --out " + d + "/c2 " + d + "/f1.txt"}) {
    auto r = cli(cmd, "col");
    EXPECT_EQ(r.status, 1) << cmd << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "no column 'shear'")) << r.err;
    EXPECT_TRUE(contains(r.err, "raw.dump, frame 0")) << r.err;
  }
  // a real strain dump, misnamed column
  auto s = cli("strain --quiet --out " + d + "/c3 " + d + "/raw.dump", "col3");
  ASSERT_EQ(s.status, 0) << s.err;
  auto r = cli("faults --strain " + d + "/c3 --strain-column nosuch --out " + d + "/c4", "col4");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "no column 'nosuch'")) << r.err;
  r = cli("fractures --strain " + d + "/c3 --strain-column nosuch --out " + d + "/c5 " + d +
              "/f1.txt",
          "col5");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "no column 'nosuch'")) << r.err;
}

// ------------------------------------------------------------- 2: finite values

// Frame 0 is clean; frame 1 (step 100) has `bad` in column `col` of row 13.
void expect_bad_value(const std::string &tag, const std::string &col, const std::string &bad,
                      const std::string &what, int bad_frame = 1)
{
  const std::string d = dir();
  std::string f0 = scaled_frame(0, bad_frame == 0 ? 13 : -1, col, bad);
  std::string f1 = scaled_frame(100, bad_frame == 1 ? 13 : -1, col, bad);
  std::string path = d + "/" + tag + ".dump";
  write_file(path, f0 + f1);
  auto r = cli("strain --quiet --out " + d + "/o_" + tag + " " + path, tag);
  EXPECT_EQ(r.status, 1) << tag << ": " << r.err;
  std::string where = tag + ".dump, frame " + std::to_string(bad_frame) + " (step " +
      std::to_string(bad_frame * 100) + "), line " + std::to_string(row_line(bad_frame, 13));
  EXPECT_TRUE(contains(r.err, where)) << "expected '" << where << "' in: " << r.err;
  EXPECT_TRUE(contains(r.err, "column " + col)) << r.err;
  EXPECT_TRUE(contains(r.err, what)) << r.err;
}

TEST(Reliability, NonFiniteOrBadIntegerInputsAreNamed)
{
  expect_bad_value("nan_image", "ix", "nan", "integer");
  expect_bad_value("nan_image_ref", "iy", "nan", "integer", 0);
  expect_bad_value("huge_image_ref", "iz", "1e300", "integer", 0);
  expect_bad_value("frac_image", "ix", "0.5", "integer");
  expect_bad_value("nan_type", "type", "nan", "integer");
  expect_bad_value("big_type", "type", "4294967296", "integer");
  // finite scaled coordinate, non-finite Cartesian one: xs * Lx overflows
  expect_bad_value("huge_xs", "xs", "1e308", "non-finite coordinate");
  expect_bad_value("huge_xs_ref", "zs", "-1e308", "non-finite coordinate", 0);
}

TEST(Reliability, HugeFiniteCoordinatesGiveAnErrorNotNaN)
{
  // coordinates ~1e200: finite doubles, but a cell volume (~ length^3) is not; the run
  // must fail, naming the atom's line and column, instead of writing inf/NaN.
  const std::string d = dir();
  auto frame = [&](long step, double s) {
    return lattice_frame(step, "id type x y z", [&](int, int id, double x, double y, double z) {
      std::ostringstream r;
      r.precision(17);
      r << id << " 1 " << x * s << " " << y * s << " " << z * (1 + step * 1e-4) * s;
      return r.str();
    });
  };
  write_file(d + "/huge.dump", frame(0, 1e200) + frame(100, 1e200));
  auto r = cli("strain --quiet --out " + d + "/o_huge " + d + "/huge.dump", "huge");
  EXPECT_EQ(r.status, 1) << r.err;
  // atom 1 (first row, line 10) has x = 0.5e200, the first |coordinate| above 1e100
  EXPECT_TRUE(contains(r.err, "huge.dump, frame 0 (step 0), line 10")) << r.err;
  EXPECT_TRUE(contains(r.err, "of atom 1 (column x")) << r.err;
  EXPECT_TRUE(contains(r.err, "too large")) << r.err;
  // coordinates ~1e10 (accepted, cell volumes ~1e30 within the float range of the
  // .vtu), translation by 1e39: the displacement is beyond the float range: an error
  auto moved = [&](long step, double dx) {
    return lattice_frame(step, "id type x y z", [&](int, int id, double x, double y, double z) {
      std::ostringstream r;
      r.precision(17);
      r << id << " 1 " << x * 1e10 + dx << " " << y * 1e10 << " " << z * 1e10;
      return r.str();
    });
  };
  write_file(d + "/far.dump", moved(0, 0) + moved(100, 1e39));
  r = cli("strain --quiet --out " + d + "/o_far " + d + "/far.dump", "far");
  EXPECT_EQ(r.status, 1) << r.err;
  // atom 1 is row 0 of frame 1: line 36 + 10
  EXPECT_TRUE(contains(r.err, "far.dump, frame 1 (step 100), line 46")) << r.err;
  EXPECT_TRUE(contains(r.err, "(column displacement x)")) << r.err;
  // the reference numbers: the same lattice at unit scale gives finite output
  write_file(d + "/unit.dump", frame(0, 1) + frame(100, 1));
  r = cli("strain --quiet --out " + d + "/o_unit " + d + "/unit.dump", "unit");
  ASSERT_EQ(r.status, 0) << r.err;
  auto rows = csv_rows(d + "/o_unit/strain_summary.csv");
  ASSERT_EQ(rows.size(), 1u);
  // ezz = 1e-2 on every valid cell (uniform stretch of z by 1 + 100 * 1e-4)
  EXPECT_NEAR(std::stod(rows[0][9]), 1e-2, 1e-12);
}

// ------------------------------------------------------------- 3: integer overflow

TEST(Reliability, IntervalArithmeticDoesNotOverflow)
{
  const std::string d = dir();
  write_file(d + "/f3.txt", std::string(kFracHeader) + frac_line(10, 1) + frac_line(20, 3, 2));
  auto r =
      cli("fractures --interval 9223372036854775807 --out " + d + "/i1 " + d + "/f3.txt", "i1");
  ASSERT_EQ(r.status, 0) << r.err;
  // origin floor(10 / I) I = 0: a single interval (0, INT64_MAX] holding both events
  auto rows = csv_rows(d + "/i1/fractures_per_interval.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0][0], "0");
  EXPECT_EQ(rows[0][1], "9223372036854775807");
  EXPECT_EQ(rows[0][2], "2");

  // steps -9e18 and 9e18: range 1.8e19 (> INT64_MAX) / 50 = 3.6e17, rounded to 5e17;
  // origin floor(-9e18 / 5e17) 5e17 = -9e18; 36 intervals up to 9e18
  write_file(d + "/f4.txt",
             std::string(kFracHeader) + frac_line(-9000000000000000000LL, 1) +
                 frac_line(9000000000000000000LL, 3));
  r = cli("fractures --out " + d + "/i2 " + d + "/f4.txt", "i2");
  ASSERT_EQ(r.status, 0) << r.err;
  rows = csv_rows(d + "/i2/fractures_per_interval.csv");
  ASSERT_EQ(rows.size(), 36u);
  EXPECT_EQ(rows.front()[0], "-9000000000000000000");
  EXPECT_EQ(rows.back()[1], "9000000000000000000");
  long total = 0;
  for (const auto &row : rows) {
    EXPECT_EQ(std::stoll(row[1]) - std::stoll(row[0]), 500000000000000000LL);
    total += std::stol(row[2]);
  }
  EXPECT_EQ(total, 2);

  // an interval grid that would end beyond INT64_MAX: a clear error, not negative counts
  write_file(d + "/f5.txt",
             std::string(kFracHeader) + frac_line(9223372036854775000LL, 1) +
                 frac_line(9223372036854775800LL, 3));
  r = cli("fractures --interval 1000 --out " + d + "/i3 " + d + "/f5.txt", "i3");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "9223372036854775807")) << r.err;
}

TEST(Reliability, ReferenceStepIsAnExactInt64)
{
  const std::string d = dir();
  // 2^53 + 1 is not a double: parsed as one it became 2^53 and matched no frame
  const long long big = 9007199254740993LL;
  write_file(d + "/ref.dump",
             dilated_frame(0, 0.0) + dilated_frame(big, 0.0) + dilated_frame(big + 2, 0.0));
  auto r = cli("strain --cumulative --reference 9007199254740993 --quiet --out " + d + "/o_ref " +
                   d + "/ref.dump",
               "ref1");
  ASSERT_EQ(r.status, 0) << r.err;
  auto rows = csv_rows(d + "/o_ref/strain_summary.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0][1], "9007199254740993");
  EXPECT_EQ(rows[0][0], "9007199254740995");
  // not an int64: a usage error (the cast of 1e300 was undefined behaviour)
  r = cli("strain --cumulative --reference 1e300 --out " + d + "/o_ref2 " + d + "/ref.dump",
          "ref2");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--reference needs an integer step")) << r.err;
}

// ------------------------------------------------------------- 4: memory bounds

TEST(Reliability, LongLineInGzipIsRefusedWithBoundedMemory)
{
  const std::string d = dir();
  // a valid frame header, then one 64 MiB "line" of digits (compresses to ~64 KB)
  {
    std::string f = dilated_frame(0, 0);
    std::string head = f.substr(0, f.find("1 1 "));
    std::string line(size_t(64) << 20, '7');
    write_gz(d + "/longline.dump.gz", {head + line + "\n"});
  }    // (freed: the measured child is forked from this process, and maxrss counts it)
  ASSERT_LT(fs::file_size(d + "/longline.dump.gz"), size_t(1) << 20);
  auto m = run_measured(kExe + " strain --quiet --no-plots --out " + d + "/o_long " + d +
                            "/longline.dump.gz",
                        d + "/long.err");
  EXPECT_EQ(m.status, 1) << m.err;
  EXPECT_TRUE(contains(m.err, "--max-line-bytes")) << m.err;
  EXPECT_TRUE(contains(m.err, "longline.dump.gz, frame 0 (step 0), line 10")) << m.err;
  // the line is never held whole: well below its 64 MiB
  EXPECT_LT(m.maxrss_kb, 48 * 1024) << "peak resident " << m.maxrss_kb << " kB";
  // the same line in a fracture log
  write_file(d + "/flong.txt",
             std::string(kFracHeader) + frac_line(10, 1) + std::string(size_t(8) << 20, '7') +
                 "\n");
  auto r = cli("fractures --out " + d + "/o_flong " + d + "/flong.txt", "flong");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "flong.txt:4")) << r.err;
  EXPECT_TRUE(contains(r.err, "--max-line-bytes")) << r.err;
  r = cli("fractures --max-line-bytes 16777216 --out " + d + "/o_flong2 " + d + "/flong.txt",
          "flong2");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "flong.txt:4: expected 15 fields")) << r.err;
}

TEST(Reliability, IntervalCountIsCapped)
{
  const std::string d = dir();
  // --interval 1 over steps 0..3e6 would be 3e6 intervals (default cap 1e6)
  write_file(d + "/f6.txt", std::string(kFracHeader) + frac_line(0, 1) + frac_line(3000000, 3));
  auto m =
      run_measured(kExe + " fractures --no-plots --interval 1 --out " + d + "/m1 " + d + "/f6.txt",
                   d + "/m1.err");
  EXPECT_EQ(m.status, 1) << m.err;
  EXPECT_TRUE(contains(m.err, "--max-intervals")) << m.err;
  EXPECT_LT(m.maxrss_kb, 64 * 1024);
  // steps 0..1000 with --interval 1: exactly 1000 intervals (0, 1], ..., (999, 1000]
  write_file(d + "/f7.txt", std::string(kFracHeader) + frac_line(0, 1) + frac_line(1000, 3));
  auto r =
      cli("fractures --interval 1 --max-intervals 999 --out " + d + "/m2 " + d + "/f7.txt", "m2");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "1000 intervals")) << r.err;
  r = cli("fractures --interval 1 --max-intervals 1000 --out " + d + "/m3 " + d + "/f7.txt", "m3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(csv_rows(d + "/m3/fractures_per_interval.csv").size(), 1000u);
}

TEST(Reliability, FaultGridIsCapped)
{
  const std::string d = dir();
  write_file(d + "/g.dump", dilated_frame(0, 0.0) + dilated_frame(100, 1e-3));
  auto s = cli("strain --quiet --out " + d + "/g_strain " + d + "/g.dump", "g0");
  ASSERT_EQ(s.status, 0) << s.err;
  // x and z extents 2.002: cell 1e-4 gives 20021^2 = 4.0e8 cells, above the 4e6 default
  auto r = cli("faults --strain " + d + "/g_strain --cell 1e-4 --out " + d + "/g1", "g1");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "--max-cells")) << r.err;
  r = cli("fractures --strain " + d + "/g_strain --cell 1e-300 --out " + d + "/g2 " + d + "/g.dump",
          "g2");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.status, -1) << r.err;
}

// ------------------------------------------------------------- 5: frame order

TEST(Reliability, FramesAreOrderedByTimestepWhateverThePath)
{
  // dots in the directory names (the old `sort -t. -k3 -n` of run-main.sh broke on
  // them) and files given in text order 0, 1000, 10000, 500
  const std::string d = dir() + "/out.v1.2/run.3";
  fs::create_directories(d);
  const double a = 1e-6;
  const long steps[4] = {0, 500, 1000, 10000};
  for (long s : steps) write_file(d + "/dump.sandbox." + std::to_string(s), dilated_frame(s, a));
  std::string files;
  for (const char *s : {"0", "1000", "10000", "500"}) files += " " + d + "/dump.sandbox." + s;
  auto r = cli("strain --increment --quiet --out " + d + "/strain" + files, "ord");
  ASSERT_EQ(r.status, 0) << r.err;
  auto rows = csv_rows(d + "/strain/strain_summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(std::stol(rows[k][0]), steps[k + 1]);
    EXPECT_EQ(std::stol(rows[k][1]), steps[k]);
    // x = X (1 + a t): H = (1 + a t1) / (1 + a t0) - 1 on the diagonal, evol = 3 H
    double h = (1 + a * steps[k + 1]) / (1 + a * steps[k]) - 1;
    EXPECT_NEAR(std::stod(rows[k][9]), 3 * h, 1e-9);
  }
  // the same through a '*' pattern in the dotted directory
  r = cli("strain --increment --quiet --out " + d + "/strain2 '" + d + "/dump.sandbox.*'", "ord2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_file(d + "/strain2/strain_summary.csv"),
            read_file(d + "/strain/strain_summary.csv"));
  // frames going back in time inside one file: refused unless --any-order
  write_file(d + "/back.dump",
             dilated_frame(0, a) + dilated_frame(1000, a) + dilated_frame(500, a));
  r = cli("strain --quiet --out " + d + "/strain3 " + d + "/back.dump", "ord3");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "back.dump, frame 2 (step 500)")) << r.err;
  EXPECT_TRUE(contains(r.err, "--any-order")) << r.err;
  r = cli("strain --any-order --quiet --out " + d + "/strain4 " + d + "/back.dump", "ord4");
  EXPECT_EQ(r.status, 0) << r.err;
  rows = csv_rows(d + "/strain4/strain_summary.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1][0], "500");
  EXPECT_EQ(rows[1][1], "1000");
}

TEST(Reliability, RunMainOrdersDumpsIndependentlyOfThePath)
{
  // run-main.sh must not sort the dumps with a field split on '.' of the whole path
  std::string s = read_file(std::string(BGA_TEST_SRC_DIR) + "/../../scripts/run-main.sh");
  ASSERT_FALSE(s.empty());
  EXPECT_FALSE(contains(s, "sort -t.")) << "scripts/run-main.sh sorts paths on '.'";
}

// ------------------------------------------------------------- 6: directories, gzip

TEST(Reliability, DirectoryAsInputSaysSo)
{
  const std::string d = dir();
  fs::create_directories(d + "/adir");
  auto r = cli("strain --quiet --out " + d + "/o_dir " + d + "/adir", "dir1");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(contains(r.err, "adir: is a directory")) << r.err;
  r = cli("fractures --out " + d + "/o_dir2 " + d + "/adir", "dir2");
  EXPECT_EQ(r.status, 1);
  EXPECT_TRUE(contains(r.err, "adir: is a directory")) << r.err;
}

TEST(Reliability, GzipMembersAndTrailingGarbage)
{
  const std::string d = dir();
  std::string f0 = dilated_frame(0, 1e-4), f1 = dilated_frame(100, 1e-4);
  // two concatenated members are one stream (gzip -c a b)
  write_gz(d + "/two.dump.gz", {f0, f1});
  auto r = cli("strain --quiet --out " + d + "/o_two " + d + "/two.dump.gz", "gz1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(csv_rows(d + "/o_two/strain_summary.csv").size(), 1u);
  EXPECT_FALSE(contains(r.err, "warning")) << r.err;
  // garbage after a complete member: warning on stderr, the frames are used
  write_gz(d + "/trail.dump.gz", {f0 + f1}, "this is not gzip\n");
  r = cli("strain --quiet --out " + d + "/o_trail " + d + "/trail.dump.gz", "gz2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "trail.dump.gz")) << r.err;
  EXPECT_TRUE(contains(r.err, "warning: ignoring 17 bytes of trailing garbage")) << r.err;
  EXPECT_EQ(read_file(d + "/o_trail/strain_summary.csv"),
            read_file(d + "/o_two/strain_summary.csv"));
  // a truncated member is still an error
  std::string t = read_file(d + "/two.dump.gz");
  write_file(d + "/cut.dump.gz", t.substr(0, t.size() - 30));
  r = cli("strain --quiet --out " + d + "/o_cut " + d + "/cut.dump.gz", "gz3");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "cut.dump.gz")) << r.err;
}

}    // namespace
