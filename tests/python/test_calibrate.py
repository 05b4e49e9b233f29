# BONDGRAN - bondgran.calibrate: the scheme's pieces on known answers, and a
# round trip through LAMMPS at the test scale
# SPDX-License-Identifier: GPL-2.0-only
"""Unit tests of bondgran.calibrate without LAMMPS (configuration, the search
coordinates, the scaling step, the Levenberg-Marquardt step, residuals, the
cache key, the TOML reader) and one round trip with LAMMPS: a known micro set
is run on three seed sets, its mean macro values (E, nu, UCS of the unconfined
test) become the targets, the calibrator starts from the study's micro set and
must recover the targets within their seed-to-seed spread (or the tolerance,
whichever is larger). Run with /usr/bin/python3 (ctest does)."""
import math
import os
import tempfile
import unittest

import numpy as np

from bondgran import calibrate as cal
from bondgran.run import cleanup, workdir


class ConfigTest(unittest.TestCase):
    def test_free_parameters_follow_targets(self):
        c = cal.Config({"E_GPa": 10}, out=tempfile.mkdtemp())
        self.assertEqual(c.free, ["Emod"])
        c = cal.Config({"E_GPa": 10, "nu": 0.2, "ucs_MPa": 50, "tensile_MPa": 5,
                        "friction_deg": 30}, out=tempfile.mkdtemp())
        self.assertEqual(c.free, ["Emod", "ratio", "strength", "ct", "fric"])
        c = cal.Config({"cohesion_MPa": 1, "friction_deg": 30}, out=tempfile.mkdtemp())
        self.assertEqual(c.free, ["strength", "fric"])
        c = cal.Config({"ucs_MPa": 50, "tensile_MPa": 5}, fixed={"tens": 3e6},
                       out=tempfile.mkdtemp())
        self.assertEqual(c.free, ["coh"])
        self.assertEqual(c.start["tens"], 3e6)

    def test_tests_needed(self):
        c = cal.Config({"E_GPa": 10}, out=tempfile.mkdtemp())
        self.assertEqual(c.tests(), (True, False, []))
        c = cal.Config({"E_GPa": 10}, modulus_test="triaxial", pressures=[5, 10],
                       out=tempfile.mkdtemp())
        self.assertEqual(c.tests(), (False, False, [5.0, 10.0]))
        c = cal.Config({"tensile_MPa": 1}, out=tempfile.mkdtemp())
        self.assertEqual(c.tests()[:2], (True, True))

    def test_bad_input(self):
        with self.assertRaisesRegex(ValueError, "unknown target 'E'"):
            cal.Config({"E": 10})
        with self.assertRaisesRegex(ValueError, "must be positive"):
            cal.Config({"E_GPa": -1})
        with self.assertRaisesRegex(ValueError, "weight"):
            cal.Config({"E_GPa": {"value": 1, "weight": 0}})
        with self.assertRaisesRegex(ValueError, "outside"):
            cal.Config({"E_GPa": 1}, start={"ratio": 2.0})
        with self.assertRaisesRegex(ValueError, "scale"):
            cal.Config({"E_GPa": 1}, scale="huge")
        with self.assertRaisesRegex(ValueError, "two confining pressures"):
            cal.Config({"friction_deg": 30}, pressures=[5])


class SpaceTest(unittest.TestCase):
    def cfg(self, targets, **kw):
        return cal.Config(targets, out=tempfile.mkdtemp(), **kw)

    def test_round_trip_of_coordinates(self):
        c = self.cfg({"E_GPa": 10, "nu": 0.2, "ucs_MPa": 50, "tensile_MPa": 5,
                      "friction_deg": 30})
        sp = cal.Space(c)
        m = dict(c.start, Emod=2e10, ratio=0.2, tens=7e6, coh=2e7, fric=25.0)
        back = sp.to_micro(sp.to_x(m))
        for k in ("Emod", "ratio", "tens", "coh", "fric"):
            self.assertAlmostEqual(back[k] / m[k], 1.0, places=12)
        # strength multiplies t and c alike, ct their ratio only
        x = sp.to_x(c.start)
        x[sp.names.index("strength")] += math.log(2.0)
        m2 = sp.to_micro(x)
        self.assertAlmostEqual(m2["tens"] / c.start["tens"], 2.0, places=12)
        self.assertAlmostEqual(m2["coh"] / c.start["coh"], 2.0, places=12)
        x = sp.to_x(c.start)
        x[sp.names.index("ct")] += math.log(4.0)
        m3 = sp.to_micro(x)
        self.assertAlmostEqual(m3["coh"] / m3["tens"], 4.0 * c.start["coh"] / c.start["tens"],
                               places=10)
        self.assertAlmostEqual(m3["coh"] * m3["tens"], c.start["coh"] * c.start["tens"],
                               delta=1e-9 * c.start["coh"] * c.start["tens"])

    def test_scaling_step(self):
        c = self.cfg({"E_GPa": 10, "nu": 0.2, "ucs_MPa": 40})
        sp = cal.Space(c)
        x = sp.to_x(c.start)
        dx = sp.scaling_step(x, {"E_GPa": 2.5, "nu": 0.25, "ucs_MPa": 20})
        m = sp.to_micro(x + dx)
        self.assertAlmostEqual(m["tens"] / c.start["tens"], 2.0, places=9)   # UCS ~ t, c
        # nu: the uniform-strain estimate (1 - a)/(4 + a) scaled by 0.2/0.25
        a0, a1 = c.start["ratio"], m["ratio"]
        self.assertAlmostEqual((1 - a1) / (4 + a1), (1 - a0) / (4 + a0) * 0.8, places=9)
        # E ~ Eeq, and Eeq makes up for the change of the uniform-strain E with ks/kn
        # (E = 9KG/(3K+G), K ~ 1/9, G ~ (2 + 3a)/30)
        def eaff(a):
            K, G = 1 / 9, (2 + 3 * a) / 30
            return 9 * K * G / (3 * K + G)
        self.assertAlmostEqual(m["Emod"] * eaff(a1) / (c.start["Emod"] * eaff(a0)), 4.0, places=9)

    def test_scaling_step_stays_in_trust_region(self):
        c = self.cfg({"E_GPa": 1000})
        sp = cal.Space(c)
        x = sp.to_x(c.start)
        dx = sp.scaling_step(x, {"E_GPa": 1.0})
        self.assertAlmostEqual(dx[0], math.log(10.0), places=12)

    def test_lm_step(self):
        J = np.eye(2)
        r = np.array([0.5, -3.0])
        dx = cal.lm_step(J, r, 1e-9, np.array([-10, -10]), np.array([10, 10]), np.zeros(2),
                         np.array([1.0, 1.0]))
        np.testing.assert_allclose(dx, [-0.5, 1.0], atol=1e-6)       # clipped per coordinate
        dx = cal.lm_step(J, r, 1e-9, np.array([-0.2, -10]), np.array([10, 10]), np.zeros(2),
                         np.array([1.0, 5.0]))
        np.testing.assert_allclose(dx, [-0.2, 3.0], atol=1e-6)       # bound, full step

    def test_residuals_and_errors(self):
        c = self.cfg({"E_GPa": 10, "cohesion_MPa": 2.0})
        r = cal.residuals(c, {"E_GPa": 20, "cohesion_MPa": 1.0})
        np.testing.assert_allclose(r, [math.log(2.0), -0.5])
        self.assertIsNone(cal.residuals(c, {"E_GPa": 20}))
        e = cal.errors(c, {"E_GPa": 10.1, "cohesion_MPa": 2.5})
        self.assertTrue(e["E_GPa"][3])
        self.assertFalse(e["cohesion_MPa"][3])


class KeyTest(unittest.TestCase):
    def test_key_depends_on_what_the_run_depends_on(self):
        m = dict(cal.STUDY_MICRO)
        k = cal.Job("triaxial", m, "test", 1, pconf=5).key("h")
        self.assertEqual(k, cal.Job("triaxial", dict(m), "test", 1, pconf=5).key("h"))
        self.assertNotEqual(k, cal.Job("triaxial", m, "test", 2, pconf=5).key("h"))
        self.assertNotEqual(k, cal.Job("triaxial", m, "small", 1, pconf=5).key("h"))
        self.assertNotEqual(k, cal.Job("triaxial", m, "test", 1, pconf=15).key("h"))
        self.assertNotEqual(k, cal.Job("triaxial", dict(m, coh=6e6), "test", 1, pconf=5).key("h"))
        self.assertNotEqual(k, cal.Job("triaxial", m, "test", 1, pconf=5).key("other decks"))


class TomlTest(unittest.TestCase):
    def write(self, text):
        d = tempfile.mkdtemp()
        p = os.path.join(d, "t.toml")
        with open(p, "w") as f:
            f.write(text)
        return p

    def test_reads_targets_and_sections(self):
        p = self.write('[targets]\nE_GPa = 12\nnu = { value = 0.22, weight = 2 }\n'
                       '[tests]\npprep_MPa = 3\n[run]\nscale = "small"\njobs = 1\n')
        c = cal.load_config(p)
        self.assertEqual(c.targets, {"E_GPa": (12.0, 1.0), "nu": (0.22, 2.0)})
        self.assertEqual((c.pprep, c.scale, c.jobs), (3.0, "small", 1))
        self.assertEqual(c.out, os.path.join(os.path.dirname(p), "t-calibration"))
        c = cal.load_config(p, jobs=2, out="/tmp/x")
        self.assertEqual((c.jobs, c.out), (2, "/tmp/x"))

    def test_unknown_keys_are_errors(self):
        with self.assertRaisesRegex(ValueError, "unknown section"):
            cal.load_config(self.write("[target]\nE_GPa = 1\n"))
        with self.assertRaisesRegex(ValueError, "unknown key run.cores"):
            cal.load_config(self.write("[targets]\nE_GPa = 1\n[run]\ncores = 2\n"))


class RoundTripTest(unittest.TestCase):
    """Known micro set -> its macro values (three seed sets) -> targets ->
    calibration from the study's set -> the same macro values."""

    def test_round_trip_unconfined(self):
        d = workdir("calib-rt")
        truth = dict(cal.STUDY_MICRO, Emod=9e9, ratio=0.22, tens=7e6, coh=8e6)
        seeds = [101, 202, 303]
        cfg0 = cal.Config({"E_GPa": 1, "nu": 0.2, "ucs_MPa": 1}, out=d, seeds=seeds,
                          search_seeds=3, final_seeds=3, quiet=True)
        runner = cal.Runner(cfg0.cache, 2, "python", 10, log=lambda m: None)
        jobs = [cal.Job("unconfined", truth, "test", s, pprep=5, eprep=cfg0.eprep,
                        ratio_prep=cfg0.ratio_prep, erate=cfg0.erate, postpk=cfg0.postpk)
                for s in seeds]
        res = runner.run(jobs)
        self.assertFalse([r for r in res if "error" in r], res)
        sets = [cal.macro_of(cfg0, r, [])[0] for r in res]
        target = {k: float(np.mean([s[k] for s in sets])) for k in ("E_GPa", "nu", "ucs_MPa")}
        spread = {k: float(np.std([s[k] for s in sets], ddof=1)) for k in target}
        cfg = cal.Config(target, out=d, seeds=seeds, search_seeds=3, final_seeds=3, jobs=2,
                         max_evals=8, quiet=True, title="round trip")
        out = cal.calibrate(cfg)
        self.assertTrue(os.path.exists(os.path.join(d, "calibration.md")))
        for k, t in target.items():
            tol = max(2.0 * spread[k], cfg.tolerance[k] * t)
            self.assertLess(abs(out.final.mean[k] - t), tol,
                            f"{k}: {out.final.mean[k]} against {t} (spread {spread[k]})")
        # the scalings make it quick: start, scaling step, a few steps
        self.assertLessEqual(len(out.history), 6)
        # E and the UCS are set by Eeq and the strengths, found near the truth's
        self.assertAlmostEqual(out.best["ev"].micro["Emod"] / truth["Emod"], 1.0, delta=0.1)
        cleanup(d)


if __name__ == "__main__":
    unittest.main(verbosity=2)
