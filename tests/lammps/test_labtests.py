# BONDGRAN - the calibration's laboratory tests: unconfined compression
# (inputs/triaxial/in.triaxial -var pconf 0) and the Brazilian test
# (inputs/brazilian/in.brazilian), at the test scale (400 spheres)
# SPDX-License-Identifier: GPL-2.0-only
"""Physics checks of the two decks and of the scalings the calibrator relies on
(doc/calibration.md):
  - unconfined: the servo holds both lateral stresses at zero up to the peak
    (within 1% of the preparation pressure), the peak is passed, the modulus lies below the
    affine (uniform-strain) bound of the sample's bonds and above 0.7 of it, no
    bond breaks in the elastic part, Poisson's ratio in (0, 0.5);
  - Brazilian: the disc holds the cell's share of spheres for its cross-section,
    its length is the cell's period, sigma_t is 2F/(pi D t) of the recorded
    forces, the two platens carry the same force (quasi-static), the peak is
    passed and the tensile strength lies below half the UCS (Griffith: 1/8);
  - scalings: on the same prepared packing (Eprep fixed) doubling Eeq doubles E
    (within 2%) and leaves the UCS within 10%; doubling t and c doubles the UCS
    (within 10%) and leaves E within 2%.
Run with /usr/bin/python3 (ctest does)."""
import math
import os
import unittest

import numpy as np

from bondgran import brazilian, paths, readers, triaxial
from bondgran.run import cleanup, run, workdir

TRIAX = paths.source("inputs", "triaxial", "in.triaxial")
BRAZ = paths.source("inputs", "brazilian", "in.brazilian")
BASE = {"scale": "test", "seed": 4928, "pconf": 0, "pprep": 5, "Eprep": 5e9, "ratiop": 0.25,
        "ratio": 0.25, "out": "triax"}


def unconfined(d, **over):
    v = dict(BASE)
    v.update(over)
    r = run(TRIAX, cwd=d, variables=v, screen=True)
    if not r.ok:
        raise AssertionError(f"in.triaxial (pconf 0) failed: {r.error_message()} {r.err[-1500:]}")
    return r, triaxial.summary(os.path.join(d, "triax.txt"))


class UnconfinedTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.d = workdir("ucs")
        cls.res, cls.s = unconfined(cls.d, state="prep")
        cls.meta, cls.r = triaxial.read_run(os.path.join(cls.d, "triax.txt"))
        cls.bd = os.path.join(cls.d, "braz")
        os.makedirs(cls.bd)
        cls.bres = run(BRAZ, cwd=cls.bd, screen=True,
                       variables={"state": "../prep", "ratio": 0.25, "out": "braz"})
        if not cls.bres.ok:
            raise AssertionError("in.brazilian failed: " + cls.bres.error_message()
                                 + cls.bres.err[-1500:])
        cls.bmeta, cls.br = brazilian.read_run(os.path.join(cls.bd, "braz.txt"))
        cls.bs = brazilian.summary(os.path.join(cls.bd, "braz.txt"))

    @classmethod
    def tearDownClass(cls):
        cleanup(cls.d)

    def test_lateral_stress_held_at_zero(self):
        # up to the peak (the breaks after it are bursts the servo follows late)
        k = int(np.argmax(self.r["q"]))
        lat = np.maximum(np.abs(self.r["sxx"][:k + 1]), np.abs(self.r["syy"][:k + 1]))
        self.assertLess(float(lat.max()), 0.01 * BASE["pprep"])
        self.assertEqual(self.meta["pconf"], 0.0)
        self.assertEqual(self.meta["pprep"], 5.0)

    def test_peak_passed(self):
        self.assertLess(self.s["pastpeak"], 0.9)
        self.assertGreater(self.s["qpk"], 0.0)

    def test_modulus_below_affine_bound(self):
        # uniform strain is an upper bound; a disordered packing relaxes below it
        # (0.89-0.97 of it in the full-scale triaxial report)
        log = readers.read_log(self.res.log_path)
        mb = readers.RE_BONDS.search(log)
        self.assertIsNotNone(mb)
        EV = triaxial.affine_modulus(int(mb.group(1)), triaxial.cell_volume_after(log, mb.end()),
                                     eeq=5e9, ratio=0.25)
        self.assertLess(self.s["E"] / EV, 1.0)
        self.assertGreater(self.s["E"] / EV, 0.7)

    def test_no_breaks_in_elastic_part(self):
        q = self.r["q"]
        el = q < 0.2 * q.max()
        el[int(np.argmax(q)):] = False
        self.assertEqual(int((self.r["nt"][el] + self.r["ns"][el]).max()), 0)

    def test_poisson_ratio_physical(self):
        self.assertGreater(self.s["nu"], 0.0)
        self.assertLess(self.s["nu"], 0.5)

    # ---------------------------------------------------------- Brazilian
    def test_disc_geometry(self):
        data = readers.read_data(os.path.join(self.d, "prep.data"))
        (xlo, xhi), (ylo, yhi), (zlo, zhi) = data.box["x"], data.box["y"], data.box["z"]
        lx, ly, lz = xhi - xlo, yhi - ylo, zhi - zlo
        # the deck's default dfrac 0.9 of the smaller width: the disc's share of
        # the spheres is the share of its cross-section in the cell's
        share = math.pi * (0.45 * min(lx, ly)) ** 2 / (lx * ly)
        n_cell = len(data.atoms)
        self.assertAlmostEqual(self.bmeta["N"] / n_cell, share, delta=0.12 * share)
        self.assertAlmostEqual(self.bmeta["t"], lz, delta=1e-6 * lz)
        # D: centres within 0.45 w of the axis, plus at most two radii (Rmax = 1 m)
        self.assertGreater(self.bmeta["D"], 0.9 * min(lx, ly))
        self.assertLess(self.bmeta["D"], 0.9 * min(lx, ly) + 2.0)

    def test_sigma_t_formula(self):
        f = 0.5 * (self.br["flo"] + self.br["fhi"])
        st = brazilian.sigma_t(f, self.bmeta["D"], self.bmeta["t"]) / 1e6
        np.testing.assert_allclose(self.br["st"], st, atol=2e-6, rtol=1e-5)

    def test_platens_balance(self):
        # quasi-static: both platens carry the same force (median over the loading
        # to the peak), bar transients at the breaks
        self.assertLess(self.bs["imbalance"], 0.02)
        self.assertLess(self.bs["imbalance_max"], 0.15)

    def test_peak_passed_and_below_ucs(self):
        self.assertLess(self.bs["post"], 0.5 + 1e-9)
        self.assertGreater(self.bs["st"], 0.0)
        self.assertLess(self.bs["st"], 0.5 * self.s["s1pk"])


class ScalingTest(unittest.TestCase):
    """The calibrator's scalings on one prepared packing (Eprep, ratiop fixed)."""

    @classmethod
    def setUpClass(cls):
        cls.dirs = [workdir("ucs-scal") for _ in range(3)]
        cls.base = unconfined(cls.dirs[0])[1]
        cls.stiff = unconfined(cls.dirs[1], Emod=1e10)[1]
        cls.strong = unconfined(cls.dirs[2], tens=9e6, coh=1e7)[1]

    @classmethod
    def tearDownClass(cls):
        for d in cls.dirs:
            cleanup(d)

    def test_modulus_proportional_to_eeq(self):
        self.assertAlmostEqual(self.stiff["E"] / self.base["E"], 2.0, delta=0.04)
        self.assertAlmostEqual(self.stiff["s1pk"] / self.base["s1pk"], 1.0, delta=0.1)

    def test_strength_proportional_to_bond_strengths(self):
        self.assertAlmostEqual(self.strong["s1pk"] / self.base["s1pk"], 2.0, delta=0.2)
        self.assertAlmostEqual(self.strong["E"] / self.base["E"], 1.0, delta=0.02)


if __name__ == "__main__":
    unittest.main(verbosity=2)
