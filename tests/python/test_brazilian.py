# BONDGRAN - bondgran.brazilian on records written from the deck's format
# SPDX-License-Identifier: GPL-2.0-only
"""The Brazilian record reader and summary on a synthetic braz.txt whose answers
are known: a force rising linearly to a peak and falling, two platens that
differ by a known fraction, sigma_t = 2F/(pi D t). Run with /usr/bin/python3."""
import math
import os
import shutil
import tempfile
import unittest

import numpy as np

from bondgran import brazilian

D, T, N = 9.0, 17.0, 254
FPK = 6.0e6          # peak mean platen force [N]
NREC = 101
KPK = 60             # index of the peak


def record(path, imbalance=0.01):
    k = np.arange(NREC)
    f = np.where(k <= KPK, FPK * k / KPK, FPK * (1.0 - 0.02 * (k - KPK)))
    flo, fhi = f * (1.0 + imbalance), f * (1.0 - imbalance)
    st = 2.0 * f / (math.pi * D * T) / 1e6
    clos = 1e-4 * k
    nt = np.where(k > KPK, k - KPK, 0)
    with open(path, "w") as fh:
        fh.write(f"# brazilian D {D} m t {T} m N {N} scale test seed 7 erate 0.01 1/s dt 2e-4 s "
                 "damp 0.2 mup 0.5\n# step closure_m strain force_lo_N force_hi_N sigma_t_MPa "
                 "ke_J broken_tensile broken_shear intact\n")
        for i in range(NREC):
            fh.write(f"{10 * i} {clos[i]:.6e} {clos[i] / D:.6e} {flo[i]:.6e} {fhi[i]:.6e} "
                     f"{st[i]:.6f} 1.0 {nt[i]} 0 {500 - nt[i]}\n")


class Brazilian(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="bondgran-braz-")
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.path = os.path.join(self.dir, "braz.txt")
        record(self.path)

    def test_formula(self):
        self.assertAlmostEqual(brazilian.sigma_t(math.pi, 2.0, 1.0), 1.0, places=15)

    def test_read_run(self):
        meta, r = brazilian.read_run(self.path)
        self.assertEqual(meta, dict(D=D, t=T, N=N, scale="test", seed="7", erate=0.01))
        self.assertEqual(list(r), brazilian.COLUMNS)
        self.assertEqual(len(r["st"]), NREC)

    def test_summary(self):
        s = brazilian.summary(self.path)
        self.assertAlmostEqual(s["st"], 2.0 * FPK / (math.pi * D * T) / 1e6, places=5)
        self.assertAlmostEqual(s["fpk"], FPK, delta=1e-6 * FPK)
        self.assertAlmostEqual(s["epk"], 1e-4 * KPK / D, places=9)
        self.assertAlmostEqual(s["imbalance"], 0.01, places=6)
        self.assertAlmostEqual(s["imbalance_max"], 0.01, places=6)
        self.assertEqual((s["nt"], s["ntf"], s["bonds0"]), (0, NREC - 1 - KPK, 500))
        self.assertAlmostEqual(s["post"], 1.0 - 0.02 * (NREC - 1 - KPK), places=4)

    def test_bad_files(self):
        p = os.path.join(self.dir, "other.txt")
        with open(p, "w") as f:
            f.write("# triaxial pconf 5 MPa\n1 2 3\n")
        with self.assertRaisesRegex(ValueError, "not a Brazilian record"):
            brazilian.read_run(p)
        with open(self.path) as f:
            head = "".join(f.readlines()[:5])
        with open(p, "w") as f:
            f.write(head)
        with self.assertRaisesRegex(ValueError, "incomplete"):
            brazilian.read_run(p)


if __name__ == "__main__":
    unittest.main(verbosity=2)
