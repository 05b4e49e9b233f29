// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze end to end: exit codes 0/1/2, output files present and parseable,
// and the per-particle values of affine deformations.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "io/dump_reader.h"
#include "test_util.h"

using namespace bga_test;
namespace fs = std::filesystem;

namespace {

const std::string kExe = BGA_EXE;

struct Data {
  std::string dir, dump, dump2d;
  Eigen::Matrix3d A, B;    // frame1 = A frame0, frame2 = B frame1
};

std::vector<double> deform(const Eigen::Matrix3d &F, const std::vector<double> &X)
{
  std::vector<double> x(X.size());
  for (size_t i = 0; i < X.size() / 3; ++i) {
    Eigen::Vector3d v = F * Eigen::Vector3d(X[3 * i], X[3 * i + 1], X[3 * i + 2]);
    for (int k = 0; k < 3; ++k) x[3 * i + k] = v[k];
  }
  return x;
}

const Data &data()
{
  static Data d = [] {
    Data r;
    r.dir = workdir("cli");
    const double lo[3] = {0, 0, 0}, hi[3] = {8, 8, 8};
    std::vector<double> X = random_packing(3000, lo, hi, 0.9, 5);
    const size_t n = X.size() / 3;
    std::vector<long> ids(n);
    std::vector<int> types(n);
    std::vector<double> rad(n, 0.45);
    for (size_t i = 0; i < n; ++i) {
      ids[i] = static_cast<long>(3 * i + 7);    // non-contiguous, rows in reverse order below
      types[i] = X[3 * i + 2] < 1.0 ? 2 : 1;
    }
    r.A = Eigen::Matrix3d::Identity();
    r.A(0, 0) = 0.99;
    r.A(0, 2) = 0.01;
    r.B = Eigen::Matrix3d::Identity();
    r.B(2, 2) = 1.02;
    r.B(1, 0) = -0.005;
    std::vector<double> x1 = deform(r.A, X), x2 = deform(r.B, x1);
    const double bhi[3] = {9, 9, 9};
    r.dump = r.dir + "/affine.dump";
    write_file(r.dump,
               text_frame(0, X, ids, types, rad, lo, bhi) +
                   text_frame(100, x1, ids, types, rad, lo, bhi) +
                   text_frame(200, x2, ids, types, rad, lo, bhi));
    // quasi-2D slab
    const double lo2[3] = {0, 0, 0}, hi2[3] = {16, 1.0, 8};
    std::vector<double> Y = random_packing(3000, lo2, hi2, 0.5, 6);
    const size_t m = Y.size() / 3;
    std::vector<long> id2(m);
    std::vector<int> t2(m, 1);
    std::vector<double> r2(m, 0.25);
    for (size_t i = 0; i < m; ++i) id2[i] = static_cast<long>(i + 1);
    Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
    C(0, 0) = 0.98;
    C(0, 2) = 0.02;
    r.dump2d = r.dir + "/slab.dump";
    write_file(r.dump2d,
               text_frame(0, Y, id2, t2, r2, lo2, hi2) +
                   text_frame(50, deform(C, Y), id2, t2, r2, lo2, hi2));
    return r;
  }();
  return d;
}

RunResult cli(const std::string &args, const std::string &tag)
{
  return run(kExe + " " + args, data().dir + "/" + tag + ".err");
}

bool has_matplotlib()
{
  return std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") == 0;
}

// Walks the appended blocks of a .vtu: declared arrays and block sizes must match the file.
void check_vtu(const std::string &path, size_t npoints, int nodes)
{
  std::string s = read_file(path);
  ASSERT_FALSE(s.empty()) << path;
  EXPECT_NE(s.find("tr(E)/3"), std::string::npos) << "OVITO note missing in " << path;
  auto attr = [&](size_t pos, const std::string &name) -> std::string {
    size_t a = s.find(" " + name + "=\"", pos);
    if (a == std::string::npos || a > s.find('>', pos)) return "";
    ++a;
    size_t b = s.find('"', a + name.size() + 2);
    return s.substr(a + name.size() + 2, b - a - name.size() - 2);
  };
  size_t piece = s.find("<Piece");
  ASSERT_NE(piece, std::string::npos);
  EXPECT_EQ(std::stoul(attr(piece, "NumberOfPoints")), npoints);
  size_t ncells = std::stoul(attr(piece, "NumberOfCells"));
  EXPECT_GT(ncells, 0u);
  size_t app = s.find("<AppendedData encoding=\"raw\">");
  ASSERT_NE(app, std::string::npos);
  size_t base = s.find('_', app) + 1;
  size_t pos = 0, count = 0;
  uint64_t off = 0;
  while ((pos = s.find("<DataArray", pos + 1)) != std::string::npos && pos < app) {
    uint64_t o = std::stoull(attr(pos, "offset"));
    EXPECT_EQ(o, off);
    uint64_t nb;
    std::memcpy(&nb, s.data() + base + o, 8);
    size_t ncomp =
        std::stoul(attr(pos, "NumberOfComponents").empty() ? "1" : attr(pos, "NumberOfComponents"));
    std::string type = attr(pos, "type");
    size_t es = type == "Float64" || type == "Int64" ? 8 : type == "UInt8" ? 1 : 4;
    std::string name = attr(pos, "Name").empty() ? "Points" : attr(pos, "Name");
    size_t tuples = name == "connectivity"       ? ncells * nodes
        : (name == "offsets" || name == "types") ? ncells
                                                 : 0;
    if (name == "Points") {
      tuples = npoints;
      ncomp = 3;
    }
    if (tuples == 0) {
      size_t cd = s.find("<CellData>");
      tuples = pos > cd ? ncells : npoints;
    }
    EXPECT_EQ(nb, tuples * ncomp * es) << name << " in " << path;
    off += 8 + nb;
    ++count;
  }
  EXPECT_GT(count, 10u);
  EXPECT_EQ(s.compare(base + off, 18, "\n  </AppendedData>"), 0)
      << "appended data size mismatch in " << path;
}

// Checks the particle dump: required columns and the imposed small-strain tensor.
void check_particles(const std::string &path, const Eigen::Matrix3d &F, bool two_d,
                     size_t *nvalid = nullptr)
{
  bga::DumpReader r({path});
  bga::Frame f;
  ASSERT_TRUE(r.next(f)) << path;
  for (const char *c : {"id", "x", "y", "z", "exx", "eyy", "ezz", "exy", "exz", "eyz", "evol", "j2",
                        "shear", "valid", "radius", "type"})
    ASSERT_GE(f.col(c), 0) << "column " << c << " missing in " << path;
  Eigen::Matrix3d H = F - Eigen::Matrix3d::Identity();
  Eigen::Matrix3d E = 0.5 * (H + H.transpose());
  double e6[6] = {E(0, 0), E(1, 1), E(2, 2), E(0, 1), E(0, 2), E(1, 2)};
  const char *names[6] = {"exx", "eyy", "ezz", "exy", "exz", "eyz"};
  // 10 significant digits in the text dump: absolute error < 1e-11 for |e| < 0.05
  const double tol = 1e-9;
  size_t valid = 0;
  for (size_t i = 0; i < f.natoms(); ++i) {
    if (f.get(i, f.col("valid")) == 0) continue;
    ++valid;
    double tr = 0;
    for (int k = 0; k < 6; ++k) {
      double v = f.get(i, f.col(names[k]));
      ASSERT_NEAR(v, e6[k], tol) << names[k] << " row " << i << " of " << path;
      if (two_d && (k == 1 || k == 3 || k == 5)) { ASSERT_EQ(v, 0.0); }
      if (k < 3) tr += v;
    }
    ASSERT_NEAR(f.get(i, f.col("evol")), tr, tol);
    ASSERT_NEAR(f.get(i, f.col("shear")), std::sqrt(f.get(i, f.col("j2"))), tol);
  }
  EXPECT_GT(valid, f.natoms() / 2);
  if (nvalid) *nvalid = valid;
}

}    // namespace

TEST(Cli, UsageErrorsExit2)
{
  EXPECT_EQ(cli("", "u0").status, 2);
  EXPECT_EQ(cli("frobnicate", "u1").status, 2);
  auto r = cli("strain " + data().dump, "u2");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_EQ(cli("strain --bogus --out x " + data().dump, "u3").status, 2);
  EXPECT_EQ(cli("strain --increment --cumulative --out x " + data().dump, "u4").status, 2);
  EXPECT_EQ(cli("strain --alpha abc --out x " + data().dump, "u5").status, 2);
  EXPECT_EQ(cli("strain --exclude-types 1,x --out x " + data().dump, "u6").status, 2);
  EXPECT_EQ(cli("strain --out x", "u7").status, 2);
  EXPECT_EQ(cli("strain --out", "u8").status, 2);
  EXPECT_EQ(cli("--help >/dev/null", "h0").status, 0);
  EXPECT_EQ(cli("strain --help >/dev/null", "h1").status, 0);
  EXPECT_EQ(cli("--version >/dev/null", "h2").status, 0);
}

TEST(Cli, BadInputExit1)
{
  const std::string d = data().dir;
  auto r = cli("strain --no-plots --out " + d + "/o1 " + d + "/nonexistent.dump", "i1");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("nonexistent.dump"), std::string::npos) << r.err;
  std::string good = read_file(data().dump);
  write_file(d + "/trunc.dump", good.substr(0, good.size() * 5 / 6));
  r = cli("strain --no-plots --quiet --out " + d + "/o2 " + d + "/trunc.dump", "i2");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("trunc.dump, frame 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line"), std::string::npos) << r.err;
  size_t second = good.find("ITEM: TIMESTEP", 10);
  write_file(d + "/one.dump", good.substr(0, second));
  r = cli("strain --no-plots --out " + d + "/o3 " + d + "/one.dump", "i3");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("at least two frames"), std::string::npos) << r.err;
  // missing id in the second frame
  std::string f0 = good.substr(0, second);
  std::string f1 = good.substr(second, good.find("ITEM: TIMESTEP", second + 10) - second);
  size_t atoms = f1.find("ITEM: ATOMS");
  size_t row = f1.find('\n', atoms) + 1;
  f1.erase(row, f1.find('\n', row) + 1 - row);
  size_t na = f1.find("NUMBER OF ATOMS\n") + 16;
  long n = std::stol(f1.substr(na));
  f1.replace(na, f1.find('\n', na) - na, std::to_string(n - 1));
  write_file(d + "/missing.dump", f0 + f1);
  r = cli("strain --no-plots --out " + d + "/o4 " + d + "/missing.dump", "i4");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  // --exclude-types without a type column
  write_file(
      d + "/notype.dump",
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n4\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
      "ITEM: ATOMS id x y z\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
      "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n4\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
      "ITEM: ATOMS id x y z\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");
  r = cli("strain --no-plots --exclude-types 2 --out " + d + "/o5 " + d + "/notype.dump", "i5");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("type"), std::string::npos) << r.err;
  // the same file without the option works (a single tetrahedron)
  EXPECT_EQ(cli("strain --no-plots --quiet --out " + d + "/o6 " + d + "/notype.dump", "i6").status,
            0);
}

TEST(Cli, IncrementOutputs)
{
  const Data &D = data();
  const std::string out = D.dir + "/inc";
  auto r = cli("strain --no-plots --out " + out + " " + D.dump, "inc");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char *f : {"strain.pvd", "strain.100.vtu", "strain.200.vtu", "particles.100.dump",
                        "particles.200.dump", "strain_summary.csv"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(out + "/particles.0.dump"));
  std::string pvd = read_file(out + "/strain.pvd");
  EXPECT_NE(pvd.find("file=\"strain.100.vtu\""), std::string::npos);
  EXPECT_NE(pvd.find("file=\"strain.200.vtu\""), std::string::npos);
  bga::DumpReader rd({D.dump});
  bga::Frame f;
  rd.next(f);
  check_vtu(out + "/strain.200.vtu", f.natoms(), 4);
  check_particles(out + "/particles.100.dump", D.A, false);
  check_particles(out + "/particles.200.dump", D.B, false);    // increment: frame 100 -> 200
  // counts of excluded cells are reported
  EXPECT_NE(r.err.find("excluded"), std::string::npos) << r.err;
  std::string csv = read_file(out + "/strain_summary.csv");
  EXPECT_EQ(csv.rfind("step,ref_step,cells,valid,open,degenerate,excluded_type", 0), 0u);
  EXPECT_NE(csv.find("\n200,100,"), std::string::npos) << csv;
}

TEST(Cli, CumulativeAndTypes)
{
  const Data &D = data();
  const std::string out = D.dir + "/cum";
  auto r =
      cli("strain --no-plots --quiet --cumulative --exclude-types 2 --out " + out + " " + D.dump,
          "cum");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.find("strain: step") == std::string::npos) << "--quiet printed: " << r.err;
  Eigen::Matrix3d BA = D.B * D.A;
  check_particles(out + "/particles.200.dump", BA, false);
  check_particles(out + "/particles.100.dump", D.A, false);
  bga::DumpReader rd({out + "/particles.200.dump"});
  bga::Frame f;
  ASSERT_TRUE(rd.next(f));
  size_t walls = 0;
  for (size_t i = 0; i < f.natoms(); ++i)
    if (f.get(i, f.col("type")) == 2) {
      ++walls;
      EXPECT_EQ(f.get(i, f.col("valid")), 0);
    }
  EXPECT_GT(walls, 10u);
  // --reference picks a later frame
  r = cli("strain --no-plots --quiet --cumulative --reference 100 --out " + D.dir + "/ref100 " +
              D.dump,
          "ref");
  ASSERT_EQ(r.status, 0) << r.err;
  check_particles(D.dir + "/ref100/particles.200.dump", D.B, false);
  EXPECT_FALSE(fs::exists(D.dir + "/ref100/particles.100.dump"));
}

TEST(Cli, TwoDimensional)
{
  const Data &D = data();
  const std::string out = D.dir + "/2d";
  auto r = cli("strain --no-plots --2d --alpha 0 --out " + out + " " + D.dump2d, "2d");
  ASSERT_EQ(r.status, 0) << r.err;
  Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
  C(0, 0) = 0.98;
  C(0, 2) = 0.02;
  check_particles(out + "/particles.50.dump", C, true);
  bga::DumpReader rd({D.dump2d});
  bga::Frame f;
  rd.next(f);
  check_vtu(out + "/strain.50.vtu", f.natoms(), 3);
}

TEST(Cli, PngMaps)
{
  if (!has_matplotlib()) GTEST_SKIP() << "matplotlib not available to /usr/bin/python3";
  const Data &D = data();
  const std::string out = D.dir + "/png";
  auto r = cli("strain --quiet --out " + out + " " + D.dump, "png");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char *f : {"strain_map.100.png", "strain_map.200.png"}) {
    std::string png = read_file(out + "/" + f);
    ASSERT_GT(png.size(), 1000u) << f;
    EXPECT_EQ(png.compare(1, 3, "PNG"), 0) << f;
  }
  // --no-plots anywhere on the line skips them
  r = cli("strain --quiet --out " + out + "2 " + D.dump + " --no-plots", "png2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(out + "2/strain_map.200.png"));
}
