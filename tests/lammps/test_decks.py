# BONDGRAN - physics checks of the input decks (inputs/triaxial, inputs/sandbox)
# SPDX-License-Identifier: GPL-2.0-only
"""Small, fast versions of the two experiments (scale test: a few hundred
spheres, a few thousand steps) asserting physics:
  - triaxial: the lateral servo holds sigma_3 within 1% during loading; no bond
    breaks before the axial loading starts (bar the isotropic re-loading after
    bonding, at most 1% of the bonds) and none in the early elastic part; the
    elastic slope of a 400-sphere sample agrees with the 10,000-sphere value
    within a tolerance derived from the seed-to-seed spread of small samples;
  - sandbox: the left wall moves at the commanded speed and pushes the layer
    (leftmost sphere stays in contact), no sphere leaves the box or sinks into
    a wall, bonds break only after shortening starts;
  - bad -var values stop the decks with a clear message.
Run with /usr/bin/python3 (ctest does)."""
import os
import re
import unittest

import numpy as np

from bondgran import paths, readers, triaxial
from bondgran.run import cleanup, run_text

SRC = paths.source()
TRIAX = os.path.join(SRC, "inputs", "triaxial", "in.triaxial")
SANDBOX = os.path.join(SRC, "inputs", "sandbox", "in.sandbox")

# Elastic slope dq/deps1 over eps1 in [0, 0.002] at sigma_3 = 15 MPa.
# Large-sample value: fitted, with the same window, to the committed curve of
# the 10,000-sphere calibration sample at 15 MPa (inputs/triaxial/results/curves.csv).
CURVES = os.path.join(SRC, "inputs", "triaxial", "results", "curves.csv")


def large_sample_slope(pconf=15.0, emax=0.002):
    d = np.genfromtxt(CURVES, delimiter=",", names=True)
    sel = (d["pconf_MPa"] == pconf) & (d["eps1"] <= emax)
    return float(np.polyfit(d["eps1"][sel], d["q_MPa"][sel], 1)[0])



# Seed-to-seed spread of 400-sphere samples (six seeds 11..66, same fit), in
# MPa: standard deviation measured with the law whose shear springs see the
# cell's affine motion (mean 2142, values 2080-2201; it was 48 around a mean of
# 1513 before). A single small sample should lie within 3 sigma of the
# large-sample value (3 sigma: a 0.3% false-failure rate for a normal spread);
# the large sample's own scatter (sigma/sqrt(25) for the 25x more spheres of the
# committed full-scale calibration) is added in quadrature.
E_SMALL_SD = 51.0
E_TOL = 3.0 * float(np.hypot(E_SMALL_SD, E_SMALL_SD / np.sqrt(25.0)))


def deck_text(path):
    with open(path) as f:
        return f.read()


def elastic_slope(r, emax=0.002):
    sel = r["eps1"] <= emax
    return float(np.polyfit(r["eps1"][sel], r["q"][sel], 1)[0])


def check_step_fraction(test, out):
    """The deck's time step (dtfrac x the normal-mode step of two Rmin spheres)
    against the pair style's estimate with the shear-rotation mode: below the
    warning fraction 0.6 at every run (doc/pair_bondgran.rst, committed decks)."""
    fracs = [float(x) for x in re.findall(r"critical time step estimate [^;]*; timestep = "
                                          r"[0-9.eE+-]+ \(([0-9.eE+-]+) of it\)", out)]
    test.assertTrue(fracs, "no critical time step estimate printed")
    test.assertNotIn("WARNING: Pair bondgran: timestep", out)
    test.assertLess(max(fracs), 0.6)


class TriaxialTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pconf = 15.0
        cls.res = run_text(deck_text(TRIAX), np=1, name="triax",
                                 variables={"scale": "test", "pconf": cls.pconf, "seed": 4928,
                                            "strain": 0.04, "out": "triax"})
        if cls.res.rc != 0:
            raise AssertionError("in.triaxial failed: " + cls.res.error_message() + cls.res.err[-2000:])
        cls.r = triaxial.read_run(os.path.join(cls.res.cwd, "triax.txt"))[1]

    @classmethod
    def tearDownClass(cls):
        cleanup(cls.res.cwd)

    def test_time_step_within_safe_fraction(self):
        check_step_fraction(self, self.res.out)

    def test_servo_holds_confining_stress(self):
        r = self.r
        err = np.maximum(np.abs(r["sxx"] - self.pconf), np.abs(r["syy"] - self.pconf)) / self.pconf
        self.assertGreater(len(err), 50)
        self.assertLess(float(err.max()), 0.01, "lateral stress left the 1% band")
        # and the axial stress really went up (the servo is not holding a dead sample)
        self.assertGreater(float(r["q"].max()), 0.5 * self.pconf)

    def test_bonds_break_only_after_loading_starts(self):
        m = re.search(r"bondgran/create: (\d+) bonds created", self.res.out)
        self.assertIsNotNone(m)
        created = int(m.group(1))
        r = self.r
        # the isotropic re-loading to sigma_3 after bonding (bonds are made at zero force)
        # may break a few bonds; at most 1% of them
        self.assertGreaterEqual(r["ni"][0], 0.99 * created)
        # fracture counters start at zero with the loading ...
        self.assertEqual(r["nt"][0] + r["ns"][0], 0)
        # ... stay zero in the early elastic part (q below 10% of the peak: the bond forces,
        # zero at bonding, scale with q and the weakest bonds fail near 25-30% of the peak)
        ipk = int(np.argmax(r["q"]))
        early = (np.arange(len(r["q"])) < ipk) & (r["q"] < 0.10 * r["q"][ipk])
        self.assertTrue(early.any())
        self.assertEqual(float((r["nt"] + r["ns"])[early].max()), 0.0)
        # ... and become many by the peak (the peak is a failure, not a limit of the run)
        self.assertGreater(r["nt"][ipk] + r["ns"][ipk], 0.01 * created)
        # intact + broken = the bonds present at the start of loading
        self.assertTrue(np.all(r["ni"] + r["nt"] + r["ns"] == r["ni"][0]))

    def test_elastic_slope_matches_large_sample(self):
        E = elastic_slope(self.r)
        E_large = large_sample_slope(self.pconf)
        self.assertLess(abs(E - E_large), E_TOL,
                        f"elastic slope {E:.0f} MPa vs large sample {E_large:.0f} +- {E_TOL:.0f}")


class SandboxTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.vwall = 5.0
        cls.L, cls.W = 60.0, 2.0     # the test scale's box
        cls.res = run_text(deck_text(SANDBOX), np=2, name="sandbox",
                                 variables={"scale": "test", "vwall": cls.vwall, "out": "sb"})
        if cls.res.rc != 0:
            raise AssertionError("in.sandbox failed: " + cls.res.error_message() + cls.res.err[-2000:])
        cls.out = os.path.join(cls.res.cwd, "sb")
        cls.d = np.loadtxt(os.path.join(cls.out, "sandbox.txt"), comments="#", ndmin=2)

    @classmethod
    def tearDownClass(cls):
        cleanup(cls.res.cwd)

    def test_time_step_within_safe_fraction(self):
        check_step_fraction(self, self.res.out)

    def test_wall_moves_at_commanded_speed(self):
        t, xw, xmin = self.d[:, 1], self.d[:, 2], self.d[:, 5]
        v = np.polyfit(t, xw, 1)[0]
        self.assertAlmostEqual(v, self.vwall, delta=1e-6 * self.vwall)
        self.assertLess(float(np.abs(xw - self.vwall * (t - t[0])).max()), 1e-6 * self.L)
        # the wall pushes the layer: the leftmost centre follows it, one radius (0.5..1 m)
        # ahead, after the first metre of travel (the layer's left edge is not flat)
        moving = xw > 1.0
        self.assertTrue(moving.any())
        gap = xmin[moving] - xw[moving]
        self.assertGreater(float(gap.min()), 0.0)
        self.assertLess(float(gap.max()), 1.0 + 0.05)
        # columns 15, 16: normal force of the moving wall and its deepest overlap
        # (fix wall/bondgran's vector). The force sums kw delta over the wall's
        # contacts, so it is at least kw times the deepest one (kw = E (Rmin+Rmax)/2
        # = 3.75e9 N/m; both printed to 6 digits); the wall touches the layer while
        # it pushes
        fw, ov = self.d[:, 15], self.d[:, 16]
        self.assertTrue(np.all(np.isfinite(fw)) and np.all(np.isfinite(ov)))
        self.assertGreater(float(fw[moving].min()), 0.0)
        self.assertGreater(float(ov[moving].min()), 0.0)
        self.assertTrue(np.all(fw >= 3.75e9 * ov * (1.0 - 2e-6)))

    def test_no_sphere_leaves_the_box(self):
        d = self.d
        self.assertEqual(len(set(d[:, 4])), 1, "atom count changed")
        # final dump: every sphere inside, overlapping a wall by less than 10% of its radius
        # (expected overlap ~ weight of the column / wall stiffness ~ 1e-3 m, << 0.05 m)
        dumps = sorted((int(f.split(".")[-1]), f) for f in os.listdir(self.out) if f.startswith("dump."))
        self.assertGreaterEqual(len(dumps), 2)
        frames = readers.read_dump(os.path.join(self.out, dumps[-1][1]))
        step = frames[-1].step
        x, y, z, rad = (frames[-1][c] for c in ("x", "y", "z", "radius"))
        xw = d[d[:, 0] == step, 2][0] if (d[:, 0] == step).any() else d[-1, 2]
        self.assertEqual(frames[-1].natoms, int(d[0, 4]))
        for lo, name in (((x - rad) - xw, "left wall"), (self.L - (x + rad), "right wall"),
                         (y - rad, "front wall"), (self.W - (y + rad), "back wall"),
                         (z - rad, "floor")):
            self.assertGreater(float((lo / rad).min()), -0.10, f"sphere through the {name}")

    def test_bonds_break_only_after_shortening_starts(self):
        m = re.search(r"bondgran/create: (\d+) bonds created", self.res.out)
        created = int(m.group(1))
        d = self.d
        # intact + broken is the bond count at the start of shortening; at most 1% broke
        # while the bonded layer settled (gravity only)
        self.assertTrue(np.all(d[:, 14] + d[:, 11] == d[0, 14] + d[0, 11]))
        self.assertEqual(d[0, 11], 0)
        self.assertGreaterEqual(d[0, 14], 0.99 * created)
        # fracture events all carry steps after the start of shortening (step 0)
        ev = np.loadtxt(os.path.join(self.out, "fractures.txt"), comments="#", ndmin=2)
        self.assertGreater(len(ev), 0, "no bond broke during 5% shortening")
        self.assertGreater(float(ev[:, 0].min()), 0.0)
        # the record (fix print every nthermo steps) may end before the last step:
        # events up to its last row match its count, all events the final count
        self.assertEqual(int(np.sum(ev[:, 0] <= d[-1, 0])), int(d[-1, 11]))
        m = re.search(r"BONDGRAN-SANDBOX: done, shortening \S+, broken (\d+)", self.res.out)
        self.assertIsNotNone(m, "no final line")
        self.assertEqual(len(ev), int(m.group(1)))


class SampleIndependentOfRanks(unittest.TestCase):
    """The generated sample (positions and radii) is the same on 1 and 2 ranks:
    every random choice of the decks is a hash of a lattice site's position."""

    def sample(self, deck, np_, scale):
        run = run_text(deck_text(deck), np=np_, name="gen%d" % np_,
                             variables={"scale": scale, "genonly": 1,
                                        "out": "gen"})
        try:
            self.assertEqual(run.rc, 0, run.out[-2000:] + run.err[-2000:])
            f = "gen/sample.txt" if deck == SANDBOX else "gen.sample.txt"
            d = np.loadtxt(os.path.join(run.cwd, f), skiprows=9)
        finally:
            cleanup(run.cwd)
        # ids are numbered per processor, so compare the sets of spheres
        rows = d[:, 1:5]
        return rows[np.lexsort(rows.T[::-1])]

    def check(self, deck, scale):
        a, b = self.sample(deck, 1, scale), self.sample(deck, 2, scale)
        self.assertEqual(a.shape, b.shape)
        self.assertGreater(len(a), 100)
        # same arithmetic on every rank: equal to the last bit
        np.testing.assert_array_equal(a, b)
        # radii fill [Rmin, 2 Rmin] = [0.5, 1.0] m uniformly: the mean of n
        # uniform draws has standard deviation 0.5/sqrt(12 n)
        r = a[:, 3]
        self.assertGreaterEqual(r.min(), 0.5)
        self.assertLessEqual(r.max(), 1.0)
        self.assertLess(abs(r.mean() - 0.75), 4 * 0.5 / np.sqrt(12 * len(r)))

    def test_triaxial_sample(self):
        self.check(TRIAX, "test")

    def test_sandbox_sample(self):
        self.check(SANDBOX, "test")


class BadVariables(unittest.TestCase):
    def check(self, deck, var, msg):
        run = run_text(deck_text(deck), variables=var, name="badvar")
        try:
            self.assertNotEqual(run.rc, 0)
            self.assertIn(msg, run.out)
        finally:
            cleanup(run.cwd)

    def test_bad_values(self):
        self.check(TRIAX, {"scale": "huge"}, "ERROR: scale must be full, small or test")
        self.check(TRIAX, {"pconf": -5}, "ERROR: pconf must be a positive")
        self.check(SANDBOX, {"scale": "tiny"}, "ERROR: scale must be quick, paper or test")
        self.check(SANDBOX, {"vwall": 0}, "ERROR: vwall must be a positive")
        self.check(SANDBOX, {"maxpen": 0}, "ERROR: maxpen must be a positive")
        self.check(SANDBOX, {"ffb": -1}, "ERROR: ffb must be a friction angle")

    def test_wall_depth_limit_stops_the_run(self):
        # maxpen 1e-3 Rmin = 0.5 mm. The wall starts at vwall = 5 m/s against
        # spheres at rest: the first it meets goes about v sqrt(m/kw) deep
        # (kw = 3.75e9 N/m, m = 2,500-20,000 kg: 4-12 mm), so the halt must fire
        # at the first check, with an error naming the step and the depth
        run = run_text(deck_text(SANDBOX), variables={"scale": "test", "maxpen": 0.001,
                                                            "out": "pen"}, name="maxpen")
        try:
            self.assertNotEqual(run.rc, 0)
            m = re.search(r"Fix halt condition for fix-id wallpen met on step (\d+) with value (\S+)",
                          run.out)
            self.assertIsNotNone(m, run.out[-2000:])
            depth = float(m.group(2))
            self.assertGreater(depth, 0.001 * 0.5)
            # at most twice the impact depth of the heaviest sphere
            mmax = 4.0 / 3.0 * np.pi * 1.0 ** 3 * 4800.0
            self.assertLess(depth, 2.0 * 5.0 * np.sqrt(mmax / 3.75e9))
            # checked every nthermo (= the fracture fix's interval) steps
            every = re.search(r"fix bondgran/fracture frac: .* every (\d+) steps", run.out)
            self.assertIsNotNone(every)
            self.assertEqual(int(m.group(1)) % int(every.group(1)), 0)
            # the bookkeeping written so far is kept
            self.assertTrue(os.path.exists(os.path.join(run.cwd, "pen", "fractures.txt")))
        finally:
            cleanup(run.cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
