#!/usr/bin/python3
# BONDGRAN - numerical stability (issue 6), the short versions of
# bench/stability/run_stability.py: energy conservation of an undamped elastic
# bonded block against the velocity-Verlet error bound, conservation of the
# velocity-Verlet shadow energy H~ (its residual linear in the amplitude, i.e.
# the bond law's nonlinearity), stability below the
# guaranteed-stable time step, a clear ERROR (never silent NaNs) above the
# guaranteed-unstable one and on injected non-finite values, and breakage of
# every bond under extreme parameters with consistent fracture counters.
# SPDX-License-Identifier: GPL-2.0-only
import math
import unittest

from bondgran import stability as sd
from bondgran.run import cleanup, run_text

N = 6                    # 6^3 spheres, periodic
RATIO = 0.333333333      # ks / kn of the decks
Z_MAX = 6                # simple-cubic block bonded with gamma 1.1: 6 bonds per sphere


def omega_h_bound(frac):
    """Upper bound of omega_max * dt for dt = frac * est, est = the style's estimate
    min(sqrt(m_eff/kn), sqrt(m_t/ks)) over the bonded pairs.

    K = sum of the bonds' PSD stiffness blocks, each acting on 2 spheres, so in
    mass-weighted coordinates lambda_max(M^-1 K) <= Z_MAX * max_b lambda_b, with
    lambda_b the top eigenvalue of one isolated bond with rotations: normal
    kn (1/ma + 1/mb), shear (rank one per tangential direction)
    ks (1/ma + 1/mb + ra^2/Ia + rb^2/Ib) (I = 0.4 m R^2, lever arms ra, rb): the
    larger of the two is 1/est^2 for the critical pair, which is what the style
    prints (with ks/kn 1/3 the shear one, 3.5 ks/kn = 1.17 x the normal one).
    5 % margin."""
    lam = Z_MAX * 1.05
    return frac * math.sqrt(lam)


def verlet_bound(frac):
    """Velocity Verlet on a harmonic mode conserves H~ = p^2/2 + (1 - (wh)^2/4) w^2 q^2/2
    exactly, so H(t) lies in [H~, H~ (1 + eps)], eps = (wh)^2/4 / (1 - (wh)^2/4); summed
    over the modes of the linear (small-amplitude) block, with E0 = H(0) = H~ as the
    block starts with zero elastic energy: 0 <= (E(t) - E0)/E0 <= eps(omega_max h)."""
    x = omega_h_bound(frac) ** 2 / 4.0
    return x / (1.0 - x)


ROUNDOFF = 1e-9          # relative: energy sums of ~1e3 terms, positions ~1e1 m, displacements ~1e-5 m


class Energy(unittest.TestCase):
    """Same physical time (2000 estimates) at dt = 0.1 and 0.05 of the estimate."""

    @classmethod
    def setUpClass(cls):
        cls.est = sd.estimate(name="stab-est")
        # thermo snapshots and block means over every step (blocks of the same length)
        cls.res = {f: sd.run_case(f, int(round(200 / f)) * 10, est=cls.est, name=f"stab-e{f}",
                                  nthermo=int(round(1 / f)) * 10, fracture=1,
                                  shadow=int(round(1 / f)) * 10)
                   for f in (0.1, 0.05)}

    @classmethod
    def tearDownClass(cls):
        for r in cls.res.values():
            cleanup(r.run.cwd)

    def test_block(self):
        # every lattice neighbour bonded (spacing 2.06 +- jitter < 1.1 x 1.96), no
        # face diagonal (2.91 > 1.1 x 2.04)
        self.assertEqual(self.est[1], 3 * N ** 3)
        for f, r in self.res.items():
            self.assertEqual(r.run.rc, 0, r.out[-3000:])
            self.assertAlmostEqual(r.printed_fracs[-1], f, delta=0.01 * f)
            self.assertEqual(r.col("f_fr[1]")[-1], 0.0, "no bond may break (elastic block)")
            self.assertEqual(r.nonfinite_rows, 0)

    def test_energy_within_verlet_bound(self):
        for f, r in self.res.items():
            e = r.etot
            e0 = e[0]
            lo = min(e) / e0 - 1.0
            hi = max(e) / e0 - 1.0
            self.assertGreater(lo, -ROUNDOFF, f"dt {f}: E below E0 (the Verlet error is one-sided)")
            self.assertLess(hi, verlet_bound(f), f"dt {f}: fluctuation beyond the Verlet bound")
            self.assertGreater(hi, 0.0)

    def test_error_scales_as_dt_squared(self):
        # the time average of E - E0 is sum_k (w_k h)^2/4 <PE_k>: proportional to h^2
        # up to O((w h)^2) corrections (< verlet_bound(0.1) ~ 2 %) and the sampling
        # of a time average over ~2000 estimates (a few % for ~650 modes)
        m = {}
        for f, r in self.res.items():
            e = r.etot
            m[f] = sum(x / e[0] - 1.0 for x in e) / len(e)
        ratio = m[0.1] / m[0.05]
        self.assertGreater(ratio, 4.0 * 0.85)
        self.assertLess(ratio, 4.0 / 0.85)

    def test_no_secular_drift(self):
        # H~ is conserved: the mean of E over the first and the last tenth both
        # estimate the same stationary average; a drift would show as a difference
        # comparable to that average itself
        for f, r in self.res.items():
            st = sd.energy_stats(r)
            e = r.etot
            mean = sum(x / e[0] - 1.0 for x in e) / len(e)
            self.assertLess(abs(st["drift"]), 0.25 * mean, f"dt {f}: {st}")

    def test_no_secular_drift_block_means(self):
        # Averaged over every step, a tenth (200 estimates) of the stationary E
        # differs from the time average only by the modes' incomplete oscillation:
        # mode k adds (w_k h)^2/4 PE_k(t) to E, and its mean over a time T is off by
        # at most that term's amplitude / (2 w_k T), coherently for all modes here
        # (they all start with zero elastic energy). With w_k T >= 0.5 x 200 (the
        # slowest modes carry little of the offset, which goes as w_k^2), the
        # tenth means agree to 1 % of the offset; a drift would not average out.
        for f, r in self.res.items():
            e0 = r.etot[0]
            st = sd.series_stats(r.avg["Step"], r.avg["E"], e0)
            self.assertEqual(st["samples"], 200)
            self.assertGreater(st["mean"], 0.0)
            self.assertLess(abs(st["drift"]), 0.01 * st["mean"], f"dt {f}: {st}")


class Shadow(unittest.TestCase):
    """The shadow energy H~ = E - dt^2/8 sum_i (|F_i|^2/m_i + |T_i|^2/I_i) (see
    bondgran.stability) every step at the triaxial deck's fraction 0.3, at the
    benchmark's velocity spread v0 = 0.01 and at 10 x that."""

    FRAC = 0.3
    STEPS = 5000

    @classmethod
    def setUpClass(cls):
        est = sd.estimate(name="stab-h-est")
        cls.dev = {}
        for v0 in (0.01, 0.1):
            r = sd.run_case(cls.FRAC, cls.STEPS, est=est, name=f"stab-h{v0}", nthermo=cls.STEPS,
                            fracture=1, shadow=1, v0=v0)
            ok = r.run.rc == 0 and len(r.avg.get("Step", [])) == cls.STEPS + 1
            e0 = r.etot[0] if r.etot else float("nan")
            cls.dev[v0] = dict(
                ok=ok, out=r.out[-3000:], broken=(r.col("f_fr[1]") or [-1])[-1],
                E=max(abs(x - e0) for x in r.avg["E"]) / e0 if ok else float("nan"),
                H=max(abs(x - e0) for x in r.avg["H"]) / e0 if ok else float("nan"))
            cleanup(r.run.cwd)

    def test_runs(self):
        for v0, d in self.dev.items():
            self.assertTrue(d["ok"], f"v0 {v0}:\n{d['out']}")
            self.assertEqual(d["broken"], 0.0, f"v0 {v0}: the block must stay elastic")

    def test_shadow_energy_conserved(self):
        # For the linearised block velocity Verlet conserves H~ exactly, while E
        # oscillates by dt^2/8 sum F^2/m (here a few %, inside the Verlet bound).
        # What H~ does not conserve comes from the bond law's nonlinear part (bond
        # geometry, rotated shear force), whose size relative to the linear part is
        # the strain amplitude: openings ~1e-5 m over 2 m, times kn/ks = 3 for the
        # geometric stiffness Fn/D against ks, ~1e-5. So max |H~ - E0| stays below
        # 1e-3 of max |E - E0|, a factor >= 10 of margin. A wrong H~ leaves a fixed
        # fraction of E's oscillation (tried once: torque term left out 0.25,
        # I = 0.5 m R^2 0.05, dt^2/6 instead of dt^2/8 0.33; the right one 7e-6).
        d = self.dev[0.01]
        self.assertGreater(d["E"], 0.1 * verlet_bound(self.FRAC))
        self.assertLess(d["E"], verlet_bound(self.FRAC))
        self.assertLess(d["H"], 1e-3 * d["E"], d)

    def test_residual_is_the_nonlinearity(self):
        # Linear block: (E - E0)/E0 does not depend on the amplitude, and neither
        # would a residual of a wrong formula or of the integrator's linear error
        # (a fixed fraction of E's oscillation); round-off would grow relative to a
        # smaller amplitude. The cubic terms of the energy relative to the quadratic
        # ones grow as the amplitude: 10 x v0 gives 10 x the relative residual of
        # H~ (5 ... 20: a maximum over a finite run of a sum over modes).
        lo, hi = self.dev[0.01], self.dev[0.1]
        self.assertAlmostEqual(hi["E"] / lo["E"], 1.0, delta=1e-3)
        self.assertGreater(hi["H"] / lo["H"], 5.0)
        self.assertLess(hi["H"] / lo["H"], 20.0)


class Sweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.est = sd.estimate(name="stab-sweep-est")

    def _run(self, f, steps, np=1):
        r = sd.run_case(f, steps, np=np, est=self.est, name=f"stab-s{f}", nthermo=100,
                        fracture=1)
        cleanup(r.run.cwd)
        return r

    def test_stable_below_the_guaranteed_limit(self):
        # omega_max h < 2 (linear stability of Verlet) for every f < 2 / omega_h_bound(1)
        fmax = 2.0 / omega_h_bound(1.0)
        self.assertGreater(fmax, 0.7)
        for f in (0.2, 0.7):
            r = self._run(f, 20000)
            self.assertEqual(r.run.rc, 0, r.out[-3000:])
            self.assertEqual(r.nonfinite_rows, 0)
            self.assertLess(max(r.etot) / r.etot[0] - 1.0, verlet_bound(f), f"dt {f}")
            self.assertEqual(r.col("f_fr[1]")[-1], 0.0)

    def test_unstable_step_ends_in_a_clear_error(self):
        # f = 3 > 2: the Rayleigh quotient of the critical pair's relative normal
        # displacement is >= kn/m_eff = 1/est^2, so omega_max h >= 3 > 2: unstable
        for np in (1, 2):
            r = self._run(3.0, 20000, np=np)
            self.assertNotEqual(r.run.rc, 0, f"np {np}: run did not stop:\n{r.out[-2000:]}")
            self.assertRegex(r.error, r"ERROR.*(Lost atoms|Out of range atoms|Non-numeric atom "
                                      r"coords|non-finite|exceeds the critical time step)")
            self.assertEqual(r.nonfinite_rows, 0, "NaN/inf printed before the error")
            self.assertFalse(r.nan_text)


class Detection(unittest.TestCase):
    """Non-finite velocity or spin injected into one sphere: an ERROR at the
    next step, never NaN thermo output (LAMMPS itself only catches infinite
    coordinates at re-neighbouring, and lost atoms at thermo output)."""

    def test_injections(self):
        for name, inj in sd.DETECT.items():
            for np in (1, 2):
                r = run_text(sd.detect_deck(inj), np=np, name=f"stab-d-{name}")
                msg = r.error_message()
                self.assertNotEqual(r.rc, 0, f"{name} np {np}:\n{r.out[-2000:]}")
                self.assertRegex(msg, r"(Pair bondgran: (atoms \d+ and \d+ coincide or have "
                                      r"non-finite positions|non-finite force between atoms "
                                      r"\d+ and \d+) at step 21|Non-numeric atom coords)",
                                 f"{name} np {np}")
                th = sd.Result(r, 0.1, 0, 0)
                bad = [s for k, s in enumerate(th.col("Step")) if s > 20 and not all(
                    math.isfinite(th.cols[c][k]) for c in th.cols)]
                self.assertEqual(bad, [], f"{name} np {np}: non-finite thermo rows")
                cleanup(r.cwd)


class Extreme(unittest.TestCase):
    """Isotropic expansion to +50 % then compression to 0.95 (1e4 steps) for the
    extreme-parameter matrix of bench/stability: every bond breaks, counters stay
    consistent, no NaN, no lost atom."""

    @classmethod
    def setUpClass(cls):
        cls.rows = {}
        for name, p in sd.CASES:
            cls.rows[name] = sd.extreme_case(name, p, 5000, 5000, 50)[0]

    def test_cases(self):
        for name, row in self.rows.items():
            self.assertTrue(row["passed"], f"{name}: {row['failures']}")
            self.assertEqual(row["broken"], row["bonds"], name)

    def test_two_ranks(self):
        for name in ("zeta10", "worst_mix"):
            row = sd.extreme_case(name, dict(sd.CASES)[name], 5000, 5000, 50, np=2)[0]
            self.assertTrue(row["passed"], f"{name} np 2: {row['failures']}")

    def test_scale_invariance_in_E(self):
        # strengths ~ E, velocities ~ sqrt(E), dt and rates ~ the estimate: the same
        # dimensionless problem, so the same ruptures and the same energy history
        # ratio up to round-off (amplified by the chaotic collisions of the broken
        # pieces; 1e-3 leaves room for that, a unit/scale error gives O(1))
        ref = self.rows["E1e9"]
        for name in ("E1e6", "E1e12"):
            row = self.rows[name]
            self.assertEqual((row["tensile"], row["shear"]), (ref["tensile"], ref["shear"]), name)
            self.assertAlmostEqual(row["emax_over_e0"] / ref["emax_over_e0"], 1.0, delta=1e-3)

    def test_modes(self):
        # no cohesion: a bond in tension has fs_max = Fn tan(phi_b) < 0 and fails in
        # shear at its first tangential increment; no tensile strength: the first
        # tension breaks it in tension
        self.assertEqual(self.rows["cohesion0"]["shear"], self.rows["cohesion0"]["bonds"])
        self.assertEqual(self.rows["tensile0"]["tensile"], self.rows["tensile0"]["bonds"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
