#!/usr/bin/python3
# BONDGRAN - bondgran.triaxial on records built here with known answers: a
# linear-elastic loading (modulus E, Poisson's ratio nu) up to a peak, then
# softening, written in in.triaxial's record format; peak stresses on a
# Mohr-Coulomb line of known friction angle and cohesion; the affine modulus in
# the limit ks = kn, where the affine packing has nu = 0 and E = 3 K.
# SPDX-License-Identifier: GPL-2.0-only
import math
import os
import shutil
import tempfile
import unittest

import numpy as np

from bondgran import triaxial

E_MPA, NU, PCONF = 2400.0, 0.2, 15.0
EPK = 0.01          # strain at the peak
N = 400
# 67 records from 0 to 2 EPK (a record every EPK/33): the limits of the modulus fit
# (q at 5% and 40% of the peak, eps1 = 1.65 and 13.2 records) fall between records
NREC = 67


def record(path, with_log=True):
    """in.triaxial's triax.txt: sigma1 = pconf + E eps1 up to EPK, then falling;
    lateral strains -nu eps1 (compression positive), so epsv = 1 - (1 - eps1)(1 - lat)^2."""
    e1 = np.linspace(0.0, 2 * EPK, NREC)
    q = np.where(e1 <= EPK, E_MPA * e1, E_MPA * EPK - 0.5 * E_MPA * (e1 - EPK))
    lat = -NU * e1
    ev = 1.0 - (1.0 - e1) * (1.0 - lat) ** 2
    nt = np.floor(q / 2.0)          # breaks grow with q
    with open(path, "w") as f:
        f.write(f"# triaxial pconf {PCONF:g} MPa scale test N {N} seed 77 erate 0.02 1/s dt 1e-4"
                " s damp 0.2 skin 0.4\n# step eps1 epsv sigma1_MPa sigmaxx_MPa sigmayy_MPa q_MPa"
                " ke_J broken_tensile broken_shear intact\n")
        for k in range(len(e1)):
            f.write(f"{25 * k} {e1[k]:.6e} {ev[k]:.6e} {PCONF + q[k]:.6f} {PCONF:.6f} "
                    f"{PCONF:.6f} {q[k]:.6f} 1e-3 {int(nt[k])} {k // 10} {1000 - int(nt[k]) - k // 10}\n")
    if with_log:
        with open(os.path.join(os.path.dirname(path), "log.lammps"), "w") as f:
            f.write("bondgran/create: 1000 bonds created in group all (gamma 1.01), ...\n"
                    "Step Lx Ly Lz\n       0 10 10 20\n")
    return e1, q


class Triaxial(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="bondgran-triax-")
        self.addCleanup(shutil.rmtree, self.dir, True)
        self.path = os.path.join(self.dir, "triax.txt")
        self.e1, self.q = record(self.path)

    def test_unconfined_header(self):
        # the unconfined test (pconf 0) names its preparation pressure; the servo
        # error is relative to it (the lateral stresses of the record are PCONF,
        # i.e. PCONF off the unconfined target 0)
        with open(self.path) as f:
            text = f.read()
        first, rest = text.split("\n", 1)
        first = first.replace(f"pconf {PCONF:g} MPa", "pconf 0 MPa") + " pprep 5 MPa"
        with open(self.path, "w") as f:
            f.write(first + "\n" + rest)
        meta, r = triaxial.read_run(self.path)
        self.assertEqual((meta["pconf"], meta["pprep"]), (0.0, 5.0))
        s = triaxial.summary(self.path)
        self.assertAlmostEqual(s["servo"], float(np.max(np.abs(r["sxx"]))) / 5.0, places=12)

    def test_read_run(self):
        meta, r = triaxial.read_run(self.path)
        # no "pprep" in the header (records before the unconfined test): pconf
        self.assertEqual(meta, dict(pconf=PCONF, scale="test", N=N, seed=77, erate=0.02,
                                    pprep=PCONF))
        self.assertEqual(list(r), triaxial.COLUMNS)
        self.assertEqual(len(r["q"]), NREC)

    def test_bad_files(self):
        bad = os.path.join(self.dir, "bad.txt")
        with open(bad, "w") as f:
            f.write("# something else\n1 2 3\n")
        with self.assertRaises(ValueError):
            triaxial.read_run(bad)
        with open(self.path) as f:
            first = f.readline()
        with open(bad, "w") as f:
            f.write(first + "0 0 0 15 15 15 0 0 0 0 0\n")
        with self.assertRaises(ValueError):        # too few records
            triaxial.read_run(bad)

    def test_modulus_peak_poisson(self):
        meta, r = triaxial.read_run(self.path)
        E, n = triaxial.young(r)
        # the records are written to 6 decimals of MPa: E to 1e-6 relative
        self.assertLess(abs(E / E_MPA - 1.0), 1e-6)
        # q in [5%, 40%] of the peak: records 2 to 13
        self.assertEqual(n, 12)
        k, qpk, epk = triaxial.peak(r)
        self.assertEqual((k, qpk), (33, E_MPA * EPK))
        self.assertAlmostEqual(epk, EPK, places=12)
        self.assertLess(abs(triaxial.poisson(r) / NU - 1.0), 1e-4)

    def test_summary(self):
        s = triaxial.summary(self.path)
        self.assertEqual((s["p"], s["N"], s["seed"]), (PCONF, N, 77))
        self.assertEqual(s["qpk"], E_MPA * EPK)
        self.assertEqual(s["s1pk"], PCONF + E_MPA * EPK)
        self.assertEqual(s["s3pk"], PCONF)
        self.assertEqual(s["servo"], 0.0)
        self.assertEqual(s["pastpeak"], 0.5)         # q at 2 EPK: half the peak
        self.assertEqual(s["Z"], 2.0 * 1000 / N)
        V = 10.0 * 10.0 * 20.0
        self.assertEqual(s["EV"], triaxial.affine_modulus(1000, V))
        # q first reaches 70% of the peak (record 23.1) at record 24: floor(q/2) tensile
        # breaks, 24 // 10 shear
        self.assertEqual(s["b70"], math.floor(E_MPA * 24 * EPK / 33 / 2) + 2)
        self.assertEqual(s["bonds0"], 1000)
        os.remove(os.path.join(self.dir, "log.lammps"))
        self.assertTrue(math.isnan(triaxial.summary(self.path)["Z"]))

    def test_mohr_coulomb(self):
        phi, c = 30.0, 2.0
        sphi = math.sin(math.radians(phi))
        B = (1 + sphi) / (1 - sphi)
        A = 2 * c * math.cos(math.radians(phi)) / (1 - sphi)
        s3 = np.array([5.0, 15.0, 30.0])
        A2, B2, phi2, c2, rms = triaxial.mohr_coulomb(list(s3), list(A + B * s3))
        self.assertAlmostEqual(A2, A, places=9)
        self.assertAlmostEqual(B2, B, places=12)
        self.assertAlmostEqual(phi2, phi, places=9)
        self.assertAlmostEqual(c2, c, places=9)
        self.assertLess(rms, 1e-9)

    def test_affine_modulus(self):
        # ks = kn: G = K (2 + 3)/30 x 9 = 1.5 K, so E = 9 K G / (3 K + G) = 3 K
        n, V = 5000, 2.0e4
        K = n * 14.0 * triaxial.EEQ * triaxial.RMIN ** 3 / (9.0 * V) / 1e6
        self.assertAlmostEqual(triaxial.affine_modulus(n, V, ratio=1.0) / (3 * K), 1.0, places=12)
        self.assertTrue(math.isnan(triaxial.affine_modulus(n, 0.0)))


if __name__ == "__main__":
    unittest.main(verbosity=2)
