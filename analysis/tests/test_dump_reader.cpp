// SPDX-License-Identifier: GPL-2.0-only
// Dump reader: every format written by Debian's LAMMPS reads back identically;
// malformed inputs give the documented errors (file, frame, line named).
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "core/errors.h"
#include "io/dump_reader.h"
#include "test_util.h"

using namespace bga;
using bga_test::workdir;
using bga_test::write_file;

namespace {

std::vector<Frame> read_all(const std::vector<std::string> &paths)
{
  DumpReader r(paths);
  std::vector<Frame> out;
  Frame f;
  while (r.next(f)) out.push_back(f);
  return out;
}

void expect_same(const Frame &a, const Frame &b, const std::string &what)
{
  EXPECT_EQ(a.step, b.step) << what;
  EXPECT_EQ(a.columns, b.columns) << what;
  EXPECT_EQ(a.id, b.id) << what;
  EXPECT_EQ(a.box.triclinic, b.box.triclinic) << what;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.box.lo[k], b.box.lo[k]) << what;
    EXPECT_EQ(a.box.hi[k], b.box.hi[k]) << what;
    EXPECT_EQ(a.box.bflags[k], b.box.bflags[k]) << what;
  }
  EXPECT_EQ(a.box.xy, b.box.xy) << what;
  EXPECT_EQ(a.box.xz, b.box.xz) << what;
  EXPECT_EQ(a.box.yz, b.box.yz) << what;
  ASSERT_EQ(a.data.size(), b.data.size()) << what;
  size_t diff = 0;
  for (size_t i = 0; i < a.data.size(); ++i) diff += a.data[i] != b.data[i];
  EXPECT_EQ(diff, 0u) << what;
}

// Frame restricted to some columns (to exercise each coordinate form of positions()).
Frame subset(const Frame &f, const std::vector<std::string> &cols)
{
  Frame g = f;
  g.columns = cols;
  g.data.clear();
  for (size_t r = 0; r < f.natoms(); ++r)
    for (const auto &c : cols) g.data.push_back(f.get(r, f.col(c)));
  return g;
}

const char *kDeck = R"(units lj
atom_style sphere
boundary p p s
lattice fcc 0.8
region box prism 0 4 0 3 0 3 0.5 0.3 0.2
create_box 2 box
create_atoms 1 box
set type 1 type/fraction 2 0.3 12345
velocity all create 3.0 4928459 loop geom
pair_style lj/cut 2.5
pair_coeff * * 1.0 1.0
fix 1 all nve
dump d1 all custom 20 c.txt id type x y z xs ys zs xu yu zu xsu ysu zsu ix iy iz radius
dump_modify d1 format float %.17g
dump d2 all custom 20 c.txt.gz id type x y z xs ys zs xu yu zu xsu ysu zsu ix iy iz radius
dump_modify d2 format float %.17g
dump d3 all custom 20 c.bin id type x y z xs ys zs xu yu zu xsu ysu zsu ix iy iz radius
dump d4 all atom 20 a.txt
dump_modify d4 image yes format line "%d %d %.17g %.17g %.17g %d %d %d"
dump d5 all atom 20 a.bin
dump_modify d5 image yes
dump d6 all custom 20 s.*.txt id type x y z ix iy iz radius
dump_modify d6 format float %.17g
run 60
)";

std::string lammps_dir()
{
  static std::string dir;
  static bool done = false;
  if (done) return dir;
  done = true;
  std::string lmp = BGA_LMP;
  if (lmp.empty() || !std::filesystem::exists(lmp)) return dir;
  std::string d = workdir("lammps");
  write_file(d + "/in.deck", kDeck);
  int rc = std::system(
      ("cd " + d + " && " + lmp + " -in in.deck -log none -screen none > lmp.out 2>&1").c_str());
  if (rc == 0) dir = d;
  return dir;
}

// ---- minimal binary dump writer (independent of LAMMPS) for malformed variants
struct Bin {
  std::string s;
  template <class T> void put(T v) { s.append(reinterpret_cast<const char *>(&v), sizeof v); }
  void str(const std::string &t) { s += t; }
};

std::string bin_frame(int64_t step, const std::vector<std::vector<double>> &rows,
                      const std::string &cols, int revision = 2,
                      const std::string &magic = "DUMPCUSTOM")
{
  Bin b;
  int ncol = rows.empty() ? 1 : static_cast<int>(rows[0].size());
  if (revision > 0) {
    b.put<int64_t>(-static_cast<int64_t>(magic.size()));
    b.str(magic);
    b.put<int>(1);
    b.put<int>(revision);
  }
  b.put<int64_t>(step);
  b.put<int64_t>(static_cast<int64_t>(rows.size()));
  b.put<int>(0);
  for (int k = 0; k < 6; ++k) b.put<int>(0);
  for (double v : {0.0, 10.0, 0.0, 10.0, 0.0, 10.0}) b.put<double>(v);
  b.put<int>(ncol);
  if (revision >= 2) {
    b.put<int>(2);
    b.str("lj");
    b.put<char>(1);
    b.put<double>(0.5);
    b.put<int>(static_cast<int>(cols.size()));
    b.str(cols);
  }
  b.put<int>(1);
  b.put<int>(static_cast<int>(rows.size()) * ncol);
  for (const auto &r : rows)
    for (double v : r) b.put<double>(v);
  return b.s;
}

std::string text_frame(int64_t step, const std::vector<std::string> &rows,
                       const char *cols = "id type x y z", long natoms = -1)
{
  std::string s = "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" +
      std::to_string(natoms >= 0 ? natoms : static_cast<long>(rows.size())) +
      "\nITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\nITEM: ATOMS " + cols + "\n";
  for (const auto &r : rows) s += r + "\n";
  return s;
}

const std::vector<std::string> kRows = {"1 1 1.0 2.0 3.0", "2 1 1.5 2.5 3.5", "3 2 4.0 5.0 6.0",
                                        "4 2 7.0 8.0 9.0"};

// Expects an InputError whose message contains every fragment.
void expect_error(const std::vector<std::string> &paths, const std::vector<std::string> &fragments)
{
  try {
    read_all(paths);
    ADD_FAILURE() << "no error for " << paths[0];
  } catch (const InputError &e) {
    std::string m = e.what();
    for (const auto &f : fragments)
      EXPECT_NE(m.find(f), std::string::npos) << "'" << f << "' not in: " << m;
  } catch (const std::exception &e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

}    // namespace

TEST(DumpLammps, TextGzBinaryIdentical)
{
  std::string d = lammps_dir();
  if (d.empty()) GTEST_SKIP() << "Debian LAMMPS (lmp) not available";
  auto txt = read_all({d + "/c.txt"});
  auto gz = read_all({d + "/c.txt.gz"});
  auto bin = read_all({d + "/c.bin"});
  ASSERT_EQ(txt.size(), 4u);
  ASSERT_EQ(gz.size(), 4u);
  ASSERT_EQ(bin.size(), 4u);
  for (size_t i = 0; i < txt.size(); ++i) {
    EXPECT_EQ(txt[i].step, static_cast<int64_t>(20 * i));
    expect_same(txt[i], gz[i], "gz frame " + std::to_string(i));
    expect_same(txt[i], bin[i], "bin frame " + std::to_string(i));
    EXPECT_EQ(txt[i].natoms(), 168u);
    EXPECT_TRUE(txt[i].box.triclinic);
    EXPECT_EQ(txt[i].box.bflags[2], "ss");
    EXPECT_TRUE(std::is_sorted(txt[i].id.begin(), txt[i].id.end()));
  }
  auto at = read_all({d + "/a.txt"});
  auto ab = read_all({d + "/a.bin"});
  ASSERT_EQ(at.size(), 4u);
  ASSERT_EQ(ab.size(), 4u);
  for (size_t i = 0; i < at.size(); ++i)
    expect_same(at[i], ab[i], "dump atom frame " + std::to_string(i));
  // multi-file series, ordered by step, several patterns/files concatenated
  auto ser = read_all({d + "/s.*.txt"});
  ASSERT_EQ(ser.size(), 4u);
  for (size_t i = 0; i < ser.size(); ++i) EXPECT_EQ(ser[i].step, static_cast<int64_t>(20 * i));
  auto two = read_all({d + "/c.txt", d + "/s.*.txt"});
  EXPECT_EQ(two.size(), 8u);
}

TEST(DumpLammps, PositionsAgreeAcrossCoordinateForms)
{
  std::string d = lammps_dir();
  if (d.empty()) GTEST_SKIP() << "Debian LAMMPS (lmp) not available";
  auto txt = read_all({d + "/c.txt"});
  auto at = read_all({d + "/a.txt"});
  auto ser = read_all({d + "/s.*.txt"});
  const Frame &f = txt.back();
  // the run must have moved atoms across the periodic x/y boundaries
  int moved = 0;
  for (size_t r = 0; r < f.natoms(); ++r)
    moved += f.get(r, f.col("ix")) != 0 || f.get(r, f.col("iy")) != 0;
  ASSERT_GT(moved, 0);
  std::vector<double> ref = f.positions();    // from xu yu zu
  const double L = f.box.hi[0] - f.box.lo[0];
  const double tol = 1e-12 * L * 8;    // a few ulps of the box size through the tilt products
  std::vector<std::vector<std::string>> forms = {{"id", "x", "y", "z", "ix", "iy", "iz"},
                                                 {"id", "xs", "ys", "zs", "ix", "iy", "iz"},
                                                 {"id", "xsu", "ysu", "zsu"}};
  for (const auto &cols : forms) {
    std::vector<double> p = subset(f, cols).positions();
    double err = 0;
    for (size_t i = 0; i < p.size(); ++i) err = std::max(err, std::fabs(p[i] - ref[i]));
    EXPECT_LT(err, tol) << cols[1];
  }
  // dump atom (scaled + image) and the series (x + image) give the same positions
  for (const Frame *g : {&at.back(), &ser.back()}) {
    std::vector<double> p = g->positions();
    ASSERT_EQ(p.size(), ref.size());
    double err = 0;
    for (size_t i = 0; i < p.size(); ++i) err = std::max(err, std::fabs(p[i] - ref[i]));
    EXPECT_LT(err, tol);
  }
  // without image flags the wrapped positions differ for the moved atoms
  std::vector<double> w = subset(f, {"id", "x", "y", "z"}).positions();
  double maxd = 0;
  for (size_t i = 0; i < w.size(); ++i) maxd = std::max(maxd, std::fabs(w[i] - ref[i]));
  EXPECT_GT(maxd, 0.5 * (f.box.hi[1] - f.box.lo[1]));
}

TEST(DumpText, ShuffledRowsAndColumnOrderReadIdentically)
{
  std::string d = workdir("shuffled");
  write_file(d + "/a.txt", text_frame(5, kRows));
  write_file(d + "/b.txt", text_frame(5, {kRows[2], kRows[0], kRows[3], kRows[1]}));
  write_file(
      d + "/c.txt",
      text_frame(5, {"2.0 1.0 3.0 1 1", "8.0 7.0 9.0 4 2", "2.5 1.5 3.5 2 1", "5.0 4.0 6.0 3 2"},
                 "y x z id type"));
  auto a = read_all({d + "/a.txt"})[0], b = read_all({d + "/b.txt"})[0],
       c = read_all({d + "/c.txt"})[0];
  expect_same(a, b, "shuffled rows");
  EXPECT_EQ(c.id, a.id);
  EXPECT_EQ(c.positions(), a.positions());
  EXPECT_EQ(a.positions(), (std::vector<double>{1, 2, 3, 1.5, 2.5, 3.5, 4, 5, 6, 7, 8, 9}));
  // sparse ids (sort path) with extra sections (UNITS/TIME) and CRLF line ends
  std::string s = "ITEM: UNITS\nlj\nITEM: TIME\n0.5\r\n" +
      text_frame(7, {"1000000 1 1 1 1", "5 1 2 2 2", "99999999999 1 3 3 3"});
  write_file(d + "/sparse.txt", s);
  auto e = read_all({d + "/sparse.txt"})[0];
  EXPECT_EQ(e.id, (std::vector<int64_t>{5, 1000000, 99999999999}));
  EXPECT_EQ(e.positions()[0], 2.0);
}

TEST(DumpErrors, TruncatedFrame)
{
  std::string d = workdir("trunc");
  write_file(d + "/t.txt",
             text_frame(0, kRows) + text_frame(10, {kRows[0], kRows[1]}, "id type x y z", 4));
  expect_error(
      {d + "/t.txt"},
      {"t.txt", "frame 1", "step 10", "line", "truncated frame", "expected 4 atoms, got 2"});
  // a frame cut inside the header
  write_file(d + "/h.txt", text_frame(0, kRows) + "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n");
  expect_error({d + "/h.txt"}, {"h.txt", "frame 1", "line"});
  // a row cut in the middle
  std::string s = text_frame(0, kRows);
  write_file(d + "/r.txt", s.substr(0, s.size() - 6));
  expect_error({d + "/r.txt"}, {"r.txt", "frame 0", "line 13", "truncated atom row"});
  // a truncated gzip stream
  std::string gzpath = d + "/g.txt.gz";
  {
    gzFile g = gzopen(gzpath.c_str(), "wb");
    std::string big;
    for (int i = 0; i < 20; ++i) big += text_frame(i, kRows);
    gzwrite(g, big.data(), static_cast<unsigned>(big.size()));
    gzclose(g);
  }
  std::string gzb = bga_test::read_file(gzpath);
  write_file(gzpath, gzb.substr(0, gzb.size() / 2));
  expect_error({gzpath}, {"g.txt.gz"});
}

TEST(DumpErrors, MissingColumns)
{
  std::string d = workdir("cols");
  write_file(d + "/noid.txt", text_frame(0, {"1 1.0 2.0 3.0"}, "type x y z"));
  expect_error({d + "/noid.txt"}, {"noid.txt", "frame 0", "missing column 'id'"});
  write_file(d + "/nox.txt", text_frame(3, {"1 1 2.0 3.0"}, "id type y z"));
  auto f = read_all({d + "/nox.txt"});
  try {
    f[0].positions();
    ADD_FAILURE() << "no error";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("missing coordinate columns"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("nox.txt, frame 0 (step 3)"), std::string::npos);
  }
}

TEST(DumpErrors, DuplicateIds)
{
  std::string d = workdir("dup");
  write_file(d + "/d.txt",
             text_frame(0, kRows) + text_frame(1, {kRows[0], kRows[1], kRows[2], kRows[1]}));
  expect_error({d + "/d.txt"}, {"d.txt", "frame 1", "duplicate atom id 2", "lines 24 and 26"});
  // sparse ids take the sort path
  write_file(d + "/s.txt",
             text_frame(0, {"7000000000 1 1 1 1", "3 1 2 2 2", "7000000000 1 3 3 3"}));
  expect_error({d + "/s.txt"}, {"s.txt", "frame 0", "duplicate atom id 7000000000"});
}

TEST(DumpErrors, MissingIdsBetweenFrames)
{
  std::string d = workdir("ids");
  write_file(d + "/m.txt", text_frame(0, kRows) + text_frame(10, {kRows[0], kRows[1], kRows[3]}));
  auto fr = read_all({d + "/m.txt"});
  ASSERT_EQ(fr.size(), 2u);
  try {
    check_same_ids(fr[0], fr[1]);
    ADD_FAILURE() << "no error";
  } catch (const InputError &e) {
    std::string m = e.what();
    EXPECT_NE(m.find("atom id 3"), std::string::npos) << m;
    EXPECT_NE(m.find("missing"), std::string::npos) << m;
    EXPECT_NE(m.find("frame 1 (step 10)"), std::string::npos) << m;
  }
  try {
    check_same_ids(fr[1], fr[0]);
    ADD_FAILURE() << "no error";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("atom id 3 is not in the reference frame"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(check_same_ids(fr[0], fr[0]));
}

TEST(DumpErrors, NonFiniteAndBadNumbers)
{
  std::string d = workdir("nan");
  write_file(d + "/n.txt", text_frame(0, {kRows[0], "2 1 nan 2.5 3.5"}));
  expect_error({d + "/n.txt"},
               {"n.txt", "frame 0", "line 11", "non-finite coordinate 'nan' in column x"});
  write_file(d + "/i.txt", text_frame(0, {kRows[0], "2 1 1.0 -inf 3.5"}));
  expect_error({d + "/i.txt"}, {"non-finite coordinate", "column y"});
  write_file(d + "/b.txt", text_frame(0, {kRows[0], "2 1 1.0 2.x 3.5"}));
  expect_error({d + "/b.txt"}, {"b.txt", "line 11", "bad number '2.x' in column y"});
  write_file(d + "/e.txt", "");
  expect_error({d + "/e.txt"}, {"e.txt", "no frame"});
  write_file(d + "/g.txt", "hello world\n");
  expect_error({d + "/g.txt"}, {"g.txt", "line 1", "expected an 'ITEM:' line"});
  expect_error({d + "/does-not-exist.txt"}, {"does-not-exist.txt", "cannot open"});
  expect_error({d + "/nomatch.*.txt"}, {"nomatch.*.txt", "matches no file"});
  // binary: NaN coordinate
  write_file(d + "/n.bin", bin_frame(0, {{1, 1, 0.5, std::nan(""), 0.5}}, "id type x y z"));
  expect_error({d + "/n.bin"}, {"n.bin", "frame 0", "non-finite coordinate in column y"});
}

TEST(DumpBinary, RevisionsMagicAndTruncation)
{
  std::string d = workdir("bin");
  const std::vector<std::vector<double>> rows = {{2, 1, 0.1, 0.2, 0.3}, {1, 2, 0.4, 0.5, 0.6}};
  write_file(d + "/ok.bin",
             bin_frame(4, rows, "id type xs ys zs") + bin_frame(8, rows, "id type xs ys zs"));
  auto f = read_all({d + "/ok.bin"});
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[1].step, 8);
  EXPECT_EQ(f[0].id, (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(f[0].positions()[0], 4.0);    // xs 0.4 in a box of length 10
  EXPECT_EQ(f[0].box.bflags[0], "pp");
  // old format (no magic, no column names): dump atom layout of 5 columns
  write_file(d + "/old.bin", bin_frame(3, rows, "", 0));
  auto o = read_all({d + "/old.bin"});
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(o[0].columns, (std::vector<std::string>{"id", "type", "xs", "ys", "zs"}));
  EXPECT_EQ(o[0].data, f[0].data);
  // revision 1: magic but no strings
  write_file(d + "/r1.bin", bin_frame(3, rows, "", 1));
  EXPECT_EQ(read_all({d + "/r1.bin"})[0].data, f[0].data);
  // wrong magic, unknown revision, truncation, old format with unknown layout
  write_file(d + "/magic.bin", bin_frame(0, rows, "id type xs ys zs", 2, "DUMPCUSTOX"));
  expect_error({d + "/magic.bin"}, {"magic.bin", "frame 0", "wrong magic string 'DUMPCUSTOX'"});
  write_file(d + "/rev.bin", bin_frame(0, rows, "id type xs ys zs", 7));
  expect_error({d + "/rev.bin"}, {"rev.bin", "frame 0", "unknown binary dump revision 7"});
  std::string two = bin_frame(0, rows, "id type xs ys zs") + bin_frame(1, rows, "id type xs ys zs");
  write_file(d + "/cut.bin", two.substr(0, two.size() - 12));
  expect_error({d + "/cut.bin"}, {"cut.bin", "frame 1", "truncated"});
  write_file(d + "/odd.bin", bin_frame(0, {{1, 1, 0.1, 0.2, 0.3, 0.0}}, "", 0));
  expect_error({d + "/odd.bin"}, {"odd.bin", "column names must be given"});
  write_file(d + "/dup.bin",
             bin_frame(0, {{1, 1, 0.1, 0.2, 0.3}, {1, 1, 0.1, 0.2, 0.3}}, "id type xs ys zs"));
  expect_error({d + "/dup.bin"}, {"dup.bin", "duplicate atom id 1"});
  // binary gzip'ed: .bin.gz
  std::string gzpath = d + "/ok.bin.gz";
  gzFile g = gzopen(gzpath.c_str(), "wb");
  std::string okb = bga_test::read_file(d + "/ok.bin");
  gzwrite(g, okb.data(), static_cast<unsigned>(okb.size()));
  gzclose(g);
  auto z = read_all({gzpath});
  ASSERT_EQ(z.size(), 2u);
  EXPECT_EQ(z[1].data, f[1].data);
}

TEST(DumpStreaming, ManyFramesOneAtATime)
{
  std::string d = workdir("stream");
  std::string s;
  for (int i = 0; i < 500; ++i) s += text_frame(i * 10, kRows);
  write_file(d + "/m.txt", s);
  DumpReader r({d + "/m.txt"});
  Frame f;
  int n = 0;
  while (r.next(f)) {
    EXPECT_EQ(f.step, 10 * n);
    EXPECT_EQ(f.index, static_cast<size_t>(n));
    ++n;
  }
  EXPECT_EQ(n, 500);
  EXPECT_FALSE(r.next(f));
}

// Large text frames are parsed by several threads (set_parse_threads): the frames must
// be the same as with one thread, and a bad row must give the same error (the parallel
// parse gives up and the serial one names the line).
TEST(DumpText, ParallelParseSameFramesAndErrors)
{
  std::string d = workdir("parallel_parse");
  // 70,000 rows per frame (above the parallel threshold): shuffled ids, CRLF line ends
  // in the second frame, '12.0'-style ids, exponents, '+' signs, tabs, leading blanks;
  // a small frame between
  const size_t n = 70000;
  auto big_frame = [&](int fr, size_t rows, size_t bad_row) {
    std::string s = "ITEM: TIMESTEP\n" + std::to_string(100 * fr) + "\nITEM: NUMBER OF ATOMS\n" +
        std::to_string(n) + "\nITEM: BOX BOUNDS pp pp ff\n0 10\n0 10\n0 10\n" +
        "ITEM: ATOMS id type x y z\n";
    for (size_t i = 0; i < rows; ++i) {
      size_t id = (i * 7919) % n + 1;    // a permutation of 1..n (7919 prime, n not a multiple)
      char row[160];
      std::snprintf(row, sizeof row, "%s%zu%s %d\t%.17g +%.6e %s%s\n", fr == 2 ? "  " : "", id,
                    i % 1000 == 0 ? ".0" : "", static_cast<int>(id % 3 + 1),
                    0.1 * static_cast<double>(i) + fr, 1e-3 * static_cast<double>(id),
                    i == bad_row ? "1.5x"
                                 : std::to_string(-static_cast<double>(i % 97) / 7).c_str(),
                    fr == 1 ? "\r" : "");
      s += row;
    }
    return s;
  };
  auto read_with = [&](const std::string &path, int threads, std::string &err) {
    std::vector<Frame> out;
    try {
      DumpReader r({path});
      r.set_parse_threads(threads);
      Frame f;
      while (r.next(f)) out.push_back(f);
    } catch (const InputError &e) {
      err = e.what();
    }
    return out;
  };
  write_file(d + "/big.txt",
             big_frame(0, n, n) + text_frame(50, kRows) + big_frame(1, n, n) + big_frame(2, n, n));
  std::string e1, e2, e3;
  std::vector<Frame> one = read_with(d + "/big.txt", 1, e1), two = read_with(d + "/big.txt", 2, e2),
                     three = read_with(d + "/big.txt", 3, e3);
  EXPECT_EQ(e1, "");
  EXPECT_EQ(e2, "");
  EXPECT_EQ(e3, "");
  ASSERT_EQ(one.size(), 4u);
  ASSERT_EQ(two.size(), 4u);
  ASSERT_EQ(three.size(), 4u);
  for (size_t k = 0; k < one.size(); ++k) {
    expect_same(one[k], two[k], "2 threads, frame " + std::to_string(k));
    expect_same(one[k], three[k], "3 threads, frame " + std::to_string(k));
    EXPECT_EQ(one[k].row_index, two[k].row_index);
    EXPECT_EQ(one[k].first_row_line, two[k].first_row_line);
  }
  EXPECT_EQ(one[0].id.back(), static_cast<int64_t>(n));
  EXPECT_EQ(one[2].get(0, 2), 1.0 + 0.1 * static_cast<double>(one[2].row_index[0]));
  // errors: a bad number late in the frame (line 9 + 60001 + 1 of the file), a frame with
  // fewer rows than announced followed by another frame, and one cut at the end of the file
  struct Bad {
    std::string name, text, fragment;
  } bad[] = {
      {"number", big_frame(0, n, 60000), "line 60010"},
      {"short", big_frame(0, n - 10, n) + text_frame(50, kRows), "line 70000"},
      {"cut", big_frame(0, n - 10, n), "truncated frame"},
  };
  for (const Bad &b : bad) {
    write_file(d + "/" + b.name + ".txt", b.text);
    std::string a1, a2;
    read_with(d + "/" + b.name + ".txt", 1, a1);
    read_with(d + "/" + b.name + ".txt", 2, a2);
    EXPECT_NE(a1.find(b.fragment), std::string::npos) << b.name << ": " << a1;
    EXPECT_EQ(a1, a2) << b.name;
  }
}
