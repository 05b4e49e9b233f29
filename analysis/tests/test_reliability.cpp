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

const std::string& dir() {
  static const std::string d = workdir("reliability");
  return d;
}

RunResult cli(const std::string& args, const std::string& tag) {
  return run(kExe + " " + args + " --no-plots", dir() + "/" + tag + ".err");
}

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// A 3x3x3 lattice (spacing 1, ids 1..27), one dump frame with the given columns.
// `row(i, id, x, y, z)` returns the text of the ATOMS row of atom i (0-based).
template <class Row>
std::string lattice_frame(long step, const std::string& columns, const Row& row, double box = 4.0) {
  std::ostringstream s;
  s.precision(17);
  s << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n27\nITEM: BOX BOUNDS pp pp pp\n";
  for (int k = 0; k < 3; ++k) s << "0 " << box << "\n";
  s << "ITEM: ATOMS " << columns << "\n";
  for (int i = 0; i < 27; ++i) s << row(i, i + 1, i % 3 + 0.5, (i / 3) % 3 + 0.5, i / 9 + 0.5) << "\n";
  return s.str();
}

// Uniform dilation x = X (1 + a t) of the lattice, columns id type x y z.
std::string dilated_frame(long step, double a) {
  return lattice_frame(step, "id type x y z", [&](int, int id, double x, double y, double z) {
    std::ostringstream r;
    r.precision(17);
    double f = 1 + a * static_cast<double>(step);
    r << id << " 1 " << x * f << " " << y * f << " " << z * f;
    return r.str();
  });
}

const char* kFracHeader =
    "# bondgran/fracture events, fix frac group all, units si\n"
    "# columns: step time id1 id2 mode x y z nx ny nz fn fs d0 energy\n";

std::string frac_line(long long step, int id, int mode = 1) {
  return std::to_string(step) + " 0.5 " + std::to_string(id) + " " + std::to_string(id + 1) + " " +
         std::to_string(mode) + " 1 0 1 1 0 0 1 1 1 0.25\n";
}

// ------------------------------------------------------------- 1: strain column

TEST(Reliability, MissingStrainColumnIsAnErrorNotACrash) {
  const std::string d = dir();
  // a raw LAMMPS dump (no strain columns) given as --strain
  write_file(d + "/raw.dump", dilated_frame(0, 0.0) + dilated_frame(100, 1e-3));
  write_file(d + "/f1.txt", std::string(kFracHeader) + frac_line(50, 1));
  for (const std::string& cmd : {"faults --strain " + d + "/raw.dump --out " + d + "/c1",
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
  r = cli("fractures --strain " + d + "/c3 --strain-column nosuch --out " + d + "/c5 " + d + "/f1.txt", "col5");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "no column 'nosuch'")) << r.err;
}

}  // namespace
