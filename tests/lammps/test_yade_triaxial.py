# BONDGRAN - same-state triaxial comparison with YADE JCFpm at test scale (400
# spheres, 5 MPa): bench/yade/triaxial run on one sample, then the agreement of the
# macro quantities of the two codes. Exit code 77 (skipped) without yade.
# Run by ctest as lammps_yade_triaxial (well under a minute).
# SPDX-License-Identifier: GPL-2.0-only
import os
import shutil
import sys
import unittest

from bondgran import paths, yade

PCONF = 5.0
SEED = 4928
EMAX = 0.03     # the peak is near 1% at 5 MPa
# Tolerances of LAMMPS against YADE. Both codes integrate the same law from the same
# state with the same loading, so the elastic part (E, Poisson ratio) carries no sample
# noise, only the differences of the kinematics (bench/yade/README.md): 5%, the issue's
# tolerance, as for the peak q. The peak strain of a 400-sphere sample lies on a flat
# top: each code's peak strain must lie on the other's plateau, where q is within 5%
# of that code's peak (the tolerance of the peak q itself). Its break counts at the peak are tens to a hundred and
# follow the bursts of ruptures near the peak: counting noise, so two counts a, b
# agree when |a - b| <= 3 sqrt(a + b) (three standard deviations of the difference
# of two independent Poisson counts).
TOL = {"E": 0.05, "nu": 0.05, "qpk": 0.05}
PLATEAU = 0.95


class YadeTriaxial(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        work = paths.build("work", "yade-triax")
        shutil.rmtree(work, ignore_errors=True)
        cls.info = yade.run_one(work, "test", SEED, PCONF, EMAX)
        d = os.path.join(work, f"test-p{PCONF:g}-s{SEED}")
        cls.dir = d
        cls.rows = {"lammps": yade.lammps_series(d), "yade": yade.yade_series(d)}
        cls.m = {c: yade.macro(cls.rows[c]) for c in cls.rows}
        for c in ("lammps", "yade"):
            print(c, {k: round(v, 4) if isinstance(v, float) else v for k, v in cls.m[c].items()})

    def test_state_file(self):
        """The deck wrote positions, radii, densities and velocities right after
        bondgran/create; bonding them again gives the deck's bonds."""
        text = open(os.path.join(self.dir, "state.data")).read()
        self.assertIn("Velocities", text)
        deck = open(os.path.join(self.dir, "deck.log")).read()
        n = int(deck.split("bondgran/create: ")[1].split()[0])
        self.assertEqual(n, self.info["bonds_lammps"])

    def test_same_bonds(self):
        self.assertEqual(self.info["bonds_lammps"], self.info["bonds_yade"])
        counted, formula = self.info["yade_intact_check"]
        self.assertEqual(counted, formula)   # YADE: every lost bond is a counted crack

    def test_servo(self):
        """Both servos hold sigma_3 within 1% (the deck's tolerance) up to the peak,
        within 2% in the collapse after it, and both runs went past the peak."""
        for c, rows in (("lammps", self.rows["lammps"]), ("yade", self.rows["yade"])):
            k = max(range(len(rows)), key=lambda j: rows[j]["q"])
            s30 = rows[0]["s3"]
            pre = max(abs(r["s3"] - s30) for r in rows[1:k + 1]) / s30
            self.assertLess(pre, 0.01, c)
            self.assertLess(self.m[c]["s3_err"], 0.02, c)
            self.assertTrue(self.m[c]["past_peak"], c)

    def check(self, key):
        a, b = self.m["lammps"][key], self.m["yade"][key]
        d = yade.rel(a, b)
        self.assertLessEqual(abs(d), TOL[key],
                             f"{key}: LAMMPS {a:.4g} YADE {b:.4g} ({100 * d:+.1f}%, "
                             f"tolerance {100 * TOL[key]:.0f}%)")

    def test_E(self):
        self.check("E")

    def test_poisson(self):
        self.check("nu")

    def test_peak_q(self):
        self.check("qpk")

    def q_at(self, code, e1):
        """q of a code's record at axial strain e1 (%), linear between records."""
        rows = self.rows[code]
        x = [100.0 * r["e1"] for r in rows]
        for i in range(1, len(rows)):
            if x[i - 1] <= e1 <= x[i]:
                t = (e1 - x[i - 1]) / (x[i] - x[i - 1]) if x[i] > x[i - 1] else 0.0
                return rows[i - 1]["q"] + t * (rows[i]["q"] - rows[i - 1]["q"])
        return float("nan")

    def test_peak_strain(self):
        for code, other in (("lammps", "yade"), ("yade", "lammps")):
            q = self.q_at(code, self.m[other]["epk"])
            self.assertGreaterEqual(q, PLATEAU * self.m[code]["qpk"],
                                    f"{code} at {other}'s peak strain {self.m[other]['epk']:.3f}%: "
                                    f"q {q:.3f} against its peak {self.m[code]['qpk']:.3f} MPa")

    def check_count(self, key):
        a, b = self.m["lammps"][key], self.m["yade"][key]
        self.assertLessEqual(abs(a - b), 3.0 * (a + b) ** 0.5,
                             f"{key}: LAMMPS {a} YADE {b} (|a - b| > 3 sqrt(a + b))")

    def test_tensile_breaks(self):
        self.check_count("bt")

    def test_shear_breaks(self):
        self.check_count("bs")


if __name__ == "__main__":
    if not yade.have_yade():
        print("yade not installed: skipped")
        sys.exit(77)
    unittest.main()
