#!/usr/bin/python3
# BONDGRAN - bondgran.readers on small files written here from the formats'
# specifications (LAMMPS' log, thermo, timing breakdown, dump and write_data
# formats; fix print and fix ave/time files; doc/fix_bondgran_fracture.rst).
# SPDX-License-Identifier: GPL-2.0-only
import gzip
import math
import os
import shutil
import tempfile
import unittest

import numpy as np

from bondgran import readers

# A log of two runs as LAMMPS 29Sep2021 writes it: thermo header, rows (one
# warning between them), the loop line, the CPU line and the timing breakdown
# (the second run with `timer full`: a %CPU column), then a third run that ends
# in an ERROR before its loop line.
LOG = """LAMMPS (29 Sep 2021 - Update 2)
bondgran/create: 81 bonds created in group all (gamma 1.1), 6 new bonds per group atom; 81 intact bonds in all, 6 per atom
bondgran/create: 0 bonds created in group all (gamma 1.1), 0 new bonds per group atom; 81 intact bonds in all, 6 per atom
Per MPI rank memory allocation (min/avg/max) = 22.26 | 22.26 | 22.26 Mbytes
Step PotEng KinEng f_fr[1] 
       0 0 5.25e-25 0 
      10 7.5e-28 -nan 0 
WARNING: Pair bondgran: something to say (src/BONDGRAN/pair_bondgran.cpp:1)
      20 3.0e-27 inf 2 
Loop time of 0.0025 on 2 procs for 20 steps with 27 atoms

32.5% CPU use with 2 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 0.0004     | 0.0005     | 0.0006     |   0.0 | 20.00
Neigh   | 0          | 0          | 0          |   0.0 |  0.00
Other   |            | 0.0003     |            |       | 12.00

Nlocal:        27.0000 ave          27 max          27 min
Step Temp 
      20 1.5 
      30 2.5 
Loop time of 0.0007 on 1 procs for 10 steps with 27 atoms

99.0% CPU use with 1 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg|  %CPU | %total
-----------------------------------------------------------------------
Pair    | 0.00014    | 0.00015    | 0.00016    |   0.0 |  31.7 | 20.48
Modify  | 0.00011    | 0.00011    | 0.00011    |   0.0 |  32.7 | 15.53
Other   |            | 0.00018    |            |       |       | 26.03

Total wall time: 0:00:00
Step Temp 
      30 2.5 
      40 3.5 
ERROR: Lost atoms: original 27 current 26 (src/thermo.cpp:481)
"""

# Two frames of a text dump (dump custom): an orthogonal box, then a triclinic one
# (BOX BOUNDS xy xz yz with a third column of tilt factors); the rows of frame 2
# are not in id order.
DUMP = """ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
3
ITEM: BOX BOUNDS pp pp ff
0.0 6.18
-1.0 5.0
0.0 2.5e+00
ITEM: ATOMS id type x y z radius
1 1 0 0 0 0.5
2 1 2.06 0 0 0.5
3 2 4.12 1.5 -0.25 1.0
ITEM: TIMESTEP
100
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS xy xz yz pp pp pp
0.0 6.0 0.5
0.0 5.0 0.0
0.0 4.0 -0.25
ITEM: ATOMS id type x y z radius
3 2 4.0 1.0 0.5 1.0
1 1 0.125 0.25 0.375 0.5
"""

# doc/fix_bondgran_fracture.rst: three comment lines, then step time id1 id2 mode
# x y z nx ny nz fn fs d0 energy; a continued run writes the header again; a
# killed run may leave a partial last line (no newline)
HEADER = ("# bondgran/fracture events, fix fr group all, units si\n"
          "# columns: step time id1 id2 mode x y z nx ny nz fn fs d0 energy\n"
          "# mode 1 = tensile, 2 = shear; ...\n")
EV1 = "120 0.012 3 7 1 1.5 2.5 -3.5 1 0 0 14137.1 0.5 2.01 0.125\n"
EV2 = "130 0.013 4 9 2 -1 0 0 0 0.6 0.8 100 2000.5 1.99 1e-3\n"
EV3 = "200 0.02 1 2 1 0 0 0 0 0 1 1 2 3 4\n"


class Work(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="bondgran-readers-")
        self.addCleanup(shutil.rmtree, self.dir, True)

    def write(self, name, text, gz=False):
        path = os.path.join(self.dir, name)
        with (gzip.open(path, "wt") if gz else open(path, "w")) as f:
            f.write(text)
        return path


class Thermo(Work):
    def test_tables(self):
        t = readers.thermo_tables(LOG)
        self.assertEqual(len(t), 3)
        self.assertEqual(list(t[0]), ["Step", "PotEng", "KinEng", "f_fr[1]"])
        self.assertEqual(t[0].nrows, 3)            # the warning is not a row
        self.assertEqual(t[0]["Step"].tolist(), [0.0, 10.0, 20.0])
        self.assertEqual(t[0]["PotEng"][1], 7.5e-28)
        self.assertTrue(math.isnan(t[0]["KinEng"][1]))
        self.assertEqual(t[0]["KinEng"][2], math.inf)
        self.assertEqual(t[1]["Temp"].tolist(), [1.5, 2.5])
        # the run that stopped in an ERROR: its rows up to the error
        self.assertEqual(t[2]["Step"].tolist(), [30.0, 40.0])
        self.assertIsInstance(t[0]["Step"], np.ndarray)

    def test_one_table(self):
        self.assertEqual(readers.thermo(LOG)["Temp"].tolist(), [2.5, 3.5])
        self.assertEqual(readers.thermo(LOG, 0)["f_fr[1]"].tolist(), [0.0, 0.0, 2.0])
        with self.assertRaises(IndexError):
            readers.thermo(LOG, 3)
        with self.assertRaises(ValueError):
            readers.thermo("LAMMPS (29 Sep 2021)\nTotal wall time: 0:00:00\n")

    def test_loops(self):
        lp = readers.loops(LOG)
        self.assertEqual(len(lp), 2)              # the third run never finished
        a, b = lp
        self.assertEqual((a["time"], a["procs"], a["steps"], a["atoms"]), (0.0025, 2, 20, 27))
        self.assertEqual(a["cpu_use"], 0.325)
        self.assertEqual(a["sections"]["Pair"],
                         {"min": 0.0004, "avg": 0.0005, "max": 0.0006, "varavg": 0.0,
                          "total": 20.0})
        self.assertEqual(a["sections"]["Other"], {"avg": 0.0003, "total": 12.0})
        self.assertEqual(sorted(a["sections"]), ["Neigh", "Other", "Pair"])
        self.assertEqual(b["sections"]["Pair"]["cpu"], 31.7)
        self.assertEqual(b["sections"]["Modify"]["avg"], 0.00011)
        self.assertEqual(b["sections"]["Other"]["total"], 26.03)
        self.assertEqual(b["cpu_use"], 0.99)

    def test_bonds_created(self):
        self.assertEqual(readers.bonds_created(LOG), 81)       # the first bondgran/create
        self.assertIsNone(readers.bonds_created("Step Temp\n"))

    def test_log_file(self):
        self.assertEqual(readers.read_log(self.write("log.lammps", LOG)), LOG)
        self.assertEqual(readers.read_log(os.path.join(self.dir, "none")), "")


class Dump(Work):
    def check(self, frames):
        self.assertEqual([f.step for f in frames], [0, 100])
        a, b = frames
        self.assertEqual(a.natoms, 3)
        self.assertEqual(a.columns, ["id", "type", "x", "y", "z", "radius"])
        self.assertEqual(a.boundary, ["pp", "pp", "ff"])
        self.assertEqual(a.box.tolist(), [[0.0, 6.18], [-1.0, 5.0], [0.0, 2.5]])
        self.assertEqual(a["x"].tolist(), [0.0, 2.06, 4.12])
        self.assertEqual(a.value(3, "z"), -0.25)
        self.assertEqual(a.row(2).tolist(), [2, 1, 2.06, 0, 0, 0.5])
        self.assertTrue("radius" in a and "vx" not in a)
        self.assertEqual(b.boundary, ["xy", "xz", "yz", "pp", "pp", "pp"])
        self.assertEqual(b.box[:, 2].tolist(), [0.5, 0.0, -0.25])
        self.assertEqual(b.value(1, "y"), 0.25)
        self.assertEqual(b.value(3, "x"), 4.0)
        self.assertEqual(b.rows(), {3: [3, 2, 4.0, 1.0, 0.5, 1.0],
                                    1: [1, 1, 0.125, 0.25, 0.375, 0.5]})

    def test_text(self):
        self.check(readers.read_dump(self.write("d.dump", DUMP)))

    def test_gzip(self):
        self.check(readers.read_dump(self.write("d.dump.gz", DUMP, gz=True)))

    def test_frames_as_text(self):
        frames = list(readers.dump_frames_text(self.write("d.dump", DUMP)))
        self.assertEqual([f[0] for f in frames], [0, 100])
        self.assertEqual(frames[1][1], ["id", "type", "x", "y", "z", "radius"])
        self.assertEqual(frames[1][2], ["3 2 4.0 1.0 0.5 1.0", "1 1 0.125 0.25 0.375 0.5"])


class FractureLog(Work):
    def test_events(self):
        t = readers.read_fracture_log(self.write("f.txt", HEADER + EV1 + EV2))
        self.assertEqual(list(t), list(readers.FRACTURE_COLUMNS))
        self.assertEqual(t.nrows, 2)
        self.assertEqual(t.header, HEADER.splitlines())
        self.assertEqual(t["step"].tolist(), [120, 130])
        self.assertEqual(t["id1"].dtype.kind, "i")
        self.assertEqual(t["mode"].tolist(), [1, 2])
        self.assertEqual(t["z"].tolist(), [-3.5, 0.0])
        self.assertEqual(t["ny"].tolist(), [0.0, 0.6])
        self.assertEqual(t["fs"].tolist(), [0.5, 2000.5])
        self.assertEqual(t["energy"].tolist(), [0.125, 1e-3])

    def test_continued_and_killed(self):
        # a continued run (header again), then a last line cut by a kill
        t = readers.read_fracture_log(self.write("f.txt", HEADER + EV1 + HEADER + EV2
                                                 + EV3[:11]))
        self.assertEqual(t["step"].tolist(), [120, 130])
        self.assertEqual(sum(1 for h in t.header if h.startswith("# columns:")), 2)

    def test_empty_and_headerless(self):
        self.assertEqual(readers.read_fracture_log(self.write("f.txt", HEADER)).nrows, 0)
        t = readers.read_fracture_log(self.write("g.txt", EV3))     # header no
        self.assertEqual((t.header, t["id2"].tolist()), ([], [2]))

    def test_bad_line(self):
        with self.assertRaises(ValueError):
            readers.read_fracture_log(self.write("f.txt", HEADER + EV1[:20] + "\n" + EV2))


class Columns(Work):
    # fix print with a title (the decks' records), fix ave/time (two comment lines)
    RECORD = ("# triaxial pconf 15 MPa scale test N 400 seed 1 erate 0.02 1/s\n"
              "# step eps1 q_MPa\n0 0.0 0.0\n25 1.5e-4 0.75\n50 3e-4 1.5\n")
    AVE = ("# Time-averaged data for fix eavg\n# TimeStep c_epe c_eke\n"
           "10 1.0 2.0\n20 3.0 4.0\n")

    def test_named_by_title(self):
        t = readers.read_columns(self.write("triax.txt", self.RECORD))
        self.assertEqual(list(t), ["step", "eps1", "q_MPa"])
        self.assertEqual(t["q_MPa"].tolist(), [0.0, 0.75, 1.5])
        self.assertEqual(len(t.header), 2)
        t = readers.read_columns(self.write("avg.txt", self.AVE))
        self.assertEqual(t["c_eke"].tolist(), [2.0, 4.0])

    def test_given_names(self):
        t = readers.read_columns(self.write("avg.txt", self.AVE), ("Step", "pe", "ke"))
        self.assertEqual(t["Step"].tolist(), [10.0, 20.0])
        with self.assertRaises(ValueError):
            readers.read_columns(self.write("a.txt", self.AVE), ("Step", "pe"))

    def test_no_title(self):
        t = readers.read_columns(self.write("a.txt", "1 2\n3 4\n"))
        self.assertEqual(t["c1"].tolist(), [2.0, 4.0])


class DataFile(Work):
    # write_data of atom_style sphere: id type diameter density x y z (image flags
    # optional), Velocities: id vx vy vz wx wy wz; atoms in any order
    DATA = """LAMMPS data file via write_data, version 29 Sep 2021, timestep = 4200

3 atoms
1 atom types

-1.0 5.0 xlo xhi
0.0 4.0 ylo yhi
0.0 3.0 zlo zhi

Atoms # sphere

3 1 2.0 2650 1.0 2.0 0.5 0 0 0
1 1 1.0 2650 -0.5 0.0 1.5 0 0 1
2 1 1.5 4800 2.0 3.0 2.5

Velocities

2 0.1 0.2 0.3 0.4 0.5 0.6
1 -1 0 0 0 0 1
"""

    def test_read(self):
        d = readers.read_data(self.write("s.data", self.DATA))
        self.assertEqual(d.timestep, 4200)
        self.assertEqual(d.box, {"x": (-1.0, 5.0), "y": (0.0, 4.0), "z": (0.0, 3.0)})
        self.assertEqual(d.atoms[:, 0].tolist(), [1, 2, 3])
        self.assertEqual(d.atoms[1].tolist(), [2, 1, 1.5, 4800, 2.0, 3.0, 2.5])
        self.assertEqual(d.velocities.tolist(), [[1, -1, 0, 0, 0, 0, 1],
                                                 [2, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                                                 [3, 0, 0, 0, 0, 0, 0]])

    def test_vars(self):
        p = self.write("s.vars", "pconf 5 scale test Emod 5e+09 tag a1\n")
        self.assertEqual(readers.read_vars(p), {"pconf": 5.0, "scale": "test", "Emod": 5e9,
                                                "tag": "a1"})
        self.assertEqual(readers.read_vars(p, raw=True)["Emod"], "5e+09")


if __name__ == "__main__":
    unittest.main(verbosity=2)
