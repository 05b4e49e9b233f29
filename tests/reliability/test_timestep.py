#!/usr/bin/python3
# BONDGRAN reliability: the critical time-step estimate includes the shear
# spring acting on translation and rotation of both spheres, and ks/kn has a
# validated range.
# SPDX-License-Identifier: GPL-2.0-only
import math
import re
import unittest

from bondgran import paths
from bondgran import stability as sd
from bondgran.run import cleanup, run_text

SAFE = 0.6      # DT_SAFE_FRACTION of pair_bondgran.cpp
RE_MODES = re.compile(r"critical time step estimate min\(sqrt\(m_eff/kn\), sqrt\(m_t/ks\)\) = "
                      r"([0-9.eE+-]+); timestep = [0-9.eE+-]+ \(([0-9.eE+-]+) of it\); normal mode "
                      r"([0-9.eE+-]+), shear-rotation mode ([0-9.eE+-]+)")


def block_modes(ratio):
    """(estimate, normal, shear) the style prints for the stability block."""
    r = run_text(sd.deck(1e-6, 0, ratio=ratio), name="ts-est")
    m = RE_MODES.findall(r.out)
    if r.rc != 0 or not m:
        raise AssertionError(f"setup pass (ratio {ratio}) rc {r.rc}:\n{r.out[-1500:]}\n{r.err[-1500:]}")
    cleanup(r.cwd)
    return tuple(float(x) for x in (m[-1][0], m[-1][2], m[-1][3]))


class Estimate(unittest.TestCase):
    def test_shear_rotation_mode(self):
        """For the block (radii 0.98-1.02 m, bonds at about 2.06 m), the
        shear-rotation estimate over the normal one is sqrt(m_eff kn /(m_t ks)):
        for two equal spheres at distance D = 2R, 1/m_t = (2/m)(1 + 2.5 (D/2R)^2)
        and m_eff = m/2, so normal/shear = sqrt(ratio (1 + 2.5 (D/2R)^2)):
        sqrt(3.5 ratio) at contact, within the radius and gap spread (+-6 %)."""
        for ratio in (0.1, 1.0 / 3.0, 1.0):
            est, normal, shear = block_modes(ratio)
            self.assertEqual(est, min(normal, shear))
            want = math.sqrt(3.5 * ratio)
            self.assertLess(abs(normal / shear / want - 1.0), 0.06, (ratio, normal, shear))
        # 1/3: the shear-rotation mode is the stiffer one (3.5/3 > 1)
        est, normal, shear = block_modes(1.0 / 3.0)
        self.assertLess(shear, normal)

    def test_ratio_range(self):
        base = sd.deck(1e-6, 0)
        for bad in ("30", "1.5", "-0.1"):
            r = run_text(base.replace("pair_coeff * * 5000000000.0 0.333333333",
                                            f"pair_coeff * * 5000000000.0 {bad}"), name="ts-ratio")
            self.assertNotEqual(r.rc, 0, bad)
            msg = r.error_message()
            self.assertIn("ratio (ks/kn) must be >= 0 and <= 1", msg)
            self.assertIn(f"got {bad}", msg)
            cleanup(r.cwd)

    def test_stiff_shear_refused(self):
        """ratio 1 at 0.75 of the old (normal-mode) estimate: the old style
        accepted it with a warning and the block blew up within 1000 steps
        (measured: 1.46 x the shear-rotation estimate, energy x 6e4); now it
        is refused, naming the shear-rotation mode."""
        est, normal, shear = block_modes(1.0)
        r = run_text(sd.deck(0.75 * normal, 1000, ratio=1.0), name="ts-stiff")
        self.assertNotEqual(r.rc, 0, "accepted:\n" + r.out[-2000:])
        msg = r.error_message()
        self.assertIn("exceeds the critical time step estimate", msg)
        self.assertIn("shear-rotation mode", msg)
        cleanup(r.cwd)

    def test_safe_fraction_stable(self):
        """At the safe fraction of the new estimate the undamped elastic block
        is stable for ks/kn 0.1 ... 1: velocity Verlet keeps the energy of a
        linear system within (wh)^2/4 / (1 - (wh)^2/4) of its start, and with
        up to 6 bonds per sphere wh <= sqrt(6) SAFE (test_stability.py's bound)."""
        x = 6 * 1.05 * SAFE * SAFE / 4.0    # 5 % margin as in test_stability.py
        bound = x / (1 - x)
        for ratio in (0.1, 1.0):
            # just below SAFE (the deck's dt is SAFE x the estimate printed to 6 digits)
            res = sd.run_case(SAFE * (1 - 1e-4), 4000, ratio=ratio, name="ts-safe", nthermo=10)
            self.assertEqual(res.run.rc, 0, res.out[-2000:])
            self.assertNotIn("WARNING: Pair bondgran: timestep", res.out)
            e = res.etot
            self.assertTrue(all(math.isfinite(v) for v in e))
            self.assertLessEqual(max(abs(v - e[0]) for v in e) / e[0], bound, ratio)
            cleanup(res.run.cwd)

    def test_warning_above_safe_fraction(self):
        est, normal, shear = block_modes(1.0 / 3.0)
        r = run_text(sd.deck(0.8 * est, 10), name="ts-warn")
        self.assertEqual(r.rc, 0, r.out[-2000:])
        self.assertIn(f"WARNING: Pair bondgran: timestep", r.out)
        self.assertIn(f"exceeds {SAFE} x the critical estimate", r.out)
        cleanup(r.cwd)

    def test_committed_decks_fraction(self):
        """The decks set dt = dtfrac sqrt(2/3 pi rho Rmin^2 / E) (two touching
        Rmin spheres, normal mode): 0.5 (sandbox), 0.3 (triaxial). With ks/kn 1/3
        the shear-rotation estimate of that pair is sqrt(3/3.5) of it, so the decks
        run at 0.5 sqrt(3.5/3) = 0.54 and 0.32 of the new estimate: below SAFE
        (no new warning)."""
        for deck, frac in (("inputs/sandbox/in.sandbox", 0.5), ("inputs/triaxial/in.triaxial", 0.3)):
            with open(paths.source(deck)) as f:
                text = f.read()
            self.assertRegex(text, r"variable dtfrac\s+index %s\b" % frac)
            self.assertRegex(text, r"variable ratio\s+(equal 1.0/3.0|index 0.333333333333333\b)")
            self.assertLess(frac * math.sqrt(3.5 / 3.0), SAFE)


if __name__ == "__main__":
    unittest.main(verbosity=2)
