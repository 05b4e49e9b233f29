# BONDGRAN: acoustic-emission events of fix bondgran/fracture (keyword events)
# against a chain whose answer is derived by hand; decomposition (1, 2, 4 ranks),
# newton on/off, restart, the default window, bad input.
# SPDX-License-Identifier: GPL-2.0-only
"""A chain of four equal spheres 1-2-3-4 along x (radius R, centres D = 2R
apart, bonded at contact), ends 1 and 4 held (not integrated), is stretched
uniformly: the ends move out by delta, the middle spheres by delta/3, so each
bond carries the tension T = kn u with u = 2 delta/3. The middle bond 2-3 is
weaker than T and breaks at the first step; the undamped spheres 2 and 3 then
swing harmonically about their unstretched positions (omega^2 = kn/m), the
forces of bonds 1-2 and 3-4 going from +T to -T.

The event's particles are 2 and 3, its contacts 2-1 and 3-4. At the largest
swing the force on the outside spheres 1 and 4 has changed by 2T (towards the
crack, i.e. each outside sphere pulled less and then pushed), sphere 2 has moved
2u towards 1, so the contact point 1-2 is D + 2u from the centroid of the break
(the midpoint 1.5 D, rupture point of the first step). Hence
    M_xx = 2 (2 T) (D + 2u),  every other component 0,
    M0 = M_xx / sqrt(2),  Mw = (2/3) log10(M0) - 6.07,
    iso 1/3, clvd 2/3, dc 0 (a uniaxial dipole, Vavrycuk 2015).
The motion starts at the setup pass (the broken bond carries no force there)
and the baseline is taken at the end of step 1, which shortens the swing by the
factor (1 + cos(omega dt))/2 (4e-4 here with 200 steps per period)."""
import math
import os
import unittest

from bondgran.run import cleanup, run_text

R = 0.01
D = 2 * R
E = 1.0e8
RATIO = 0.5
RHO = 2500.0
DELTA = 3.0e-5
KN = E * R                      # 2 E Ra Rb / (Ra + Rb) for equal radii
U = 2.0 * DELTA / 3.0
T = KN * U
MASS = RHO * 4.0 / 3.0 * math.pi * R ** 3
OMEGA = math.sqrt(KN / MASS)
PERIOD = 2 * math.pi / OMEGA
DT = PERIOD / 200.0
AREA = math.pi * R ** 2
T_WEAK = 0.5 * T / AREA        # strength of bond 2-3: half its load
WINDOW_STEPS = 150              # beyond the half period (100 steps) of the swing


def deck(newton="on", procs="* 1 1", fix_extra="", run=400, head_only=False, window=True):
    w = f"window {WINDOW_STEPS * DT!r}" if window else ""
    lines = [
        "units si", "atom_style sphere", "dimension 3", "boundary f f f",
        f"newton {newton}", "comm_modify vel yes", f"processors {procs}",
        f"region box block {-2 * R!r} {3 * D + 2 * R!r} {-2 * R!r} {2 * R!r} {-2 * R!r} {2 * R!r}",
        "create_box 2 box",
    ]
    for k, t in enumerate((1, 2, 2, 1)):
        lines.append(f"create_atoms {t} single {k * D!r} 0 0 units box")
    lines += [f"set group all diameter {2 * R!r} density {RHO!r}",
              "neighbor 0.002 bin", "neigh_modify every 1 delay 0 check yes",
              "pair_style bondgran",
              f"pair_coeff 1 1 {E!r} {RATIO} 1e12 1e12 30 20",
              f"pair_coeff 1 2 {E!r} {RATIO} 1e12 1e12 30 20",
              f"pair_coeff 2 2 {E!r} {RATIO} {T_WEAK!r} 1e12 30 20",
              "bondgran/create all gamma 1.01"]
    # the uniform stretch
    xs = (-DELTA, D - DELTA / 3, 2 * D + DELTA / 3, 3 * D + DELTA)
    for k, x in enumerate(xs):
        lines.append(f"set atom {k + 1} x {x!r}")
    lines += ["group mid id 2 3", "fix nve mid nve/sphere",
              f"timestep {DT!r}",
              f"fix fr all bondgran/fracture 50 fr.txt events yes {w} catalogue ae.txt {fix_extra}",
              "thermo_style custom step f_fr[1] f_fr[7]", "thermo 100"]
    if head_only:
        return lines
    lines.append(f"run {run}")
    return "\n".join(lines) + "\n"


def read_catalogue(path):
    head, rows = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                head.append(line.rstrip("\n"))
            elif line.strip():
                rows.append([float(v) for v in line.split()])
    cols = None
    for h in head:
        if h.startswith("# columns:"):
            cols = h[len("# columns:"):].split()
    return head, cols, rows


def expected_mxx():
    swing = (1.0 + math.cos(OMEGA * DT)) / 2.0
    return 2.0 * (2.0 * T * swing) * (D + 2.0 * U)


class ChainTensileBreak(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.runs = {}
        for key, kw in {"np1_on": dict(np=1, newton="on"),
                        "np2_on": dict(np=2, newton="on"),
                        "np2_off": dict(np=2, newton="off"),
                        "np4_on": dict(np=4, newton="on")}.items():
            procs = "%d 1 1" % kw["np"]
            r = run_text(deck(newton=kw["newton"], procs=procs), np=kw["np"], name="ae-" + key)
            cls.runs[key] = r

    @classmethod
    def tearDownClass(cls):
        for r in cls.runs.values():
            cleanup(r.cwd)

    def catalogue(self, key):
        r = self.runs[key]
        self.assertEqual(r.rc, 0, r.out[-3000:] + r.err[-3000:])
        return read_catalogue(os.path.join(r.cwd, "ae.txt"))

    def test_header_columns(self):
        head, cols, _ = self.catalogue("np1_on")
        self.assertTrue(head[0].startswith("# bondgran/fracture acoustic-emission events, fix fr"))
        self.assertEqual(cols, "step time x y z Mw M0 Mxx Myy Mzz Mxy Mxz Myz nbreaks tensile "
                               "shear iso dc clvd duration closed".split())

    def test_one_event_with_the_hand_derived_moment(self):
        _, cols, rows = self.catalogue("np1_on")
        self.assertEqual(len(rows), 1, rows)
        ev = dict(zip(cols, rows[0]))
        self.assertEqual(ev["step"], 1)
        self.assertEqual(ev["nbreaks"], 1)
        self.assertEqual(ev["tensile"], 1.0)
        self.assertEqual(ev["shear"], 0.0)
        self.assertAlmostEqual(ev["x"], 1.5 * D, delta=1e-9)
        self.assertAlmostEqual(ev["y"], 0.0, delta=1e-12)
        mxx = expected_mxx()
        self.assertLess(abs(ev["Mxx"] / mxx - 1.0), 2e-3, (ev["Mxx"], mxx))
        for c in ("Myy", "Mzz", "Mxy", "Mxz", "Myz"):
            self.assertLess(abs(ev[c]), 1e-6 * mxx, c)
        self.assertLess(abs(ev["M0"] / (mxx / math.sqrt(2.0)) - 1.0), 2e-3)
        self.assertAlmostEqual(ev["Mw"], 2.0 / 3.0 * math.log10(ev["M0"]) - 6.07, places=5)
        self.assertAlmostEqual(ev["iso"], 1.0 / 3.0, places=4)
        self.assertAlmostEqual(ev["clvd"], 2.0 / 3.0, places=4)
        self.assertAlmostEqual(ev["dc"], 0.0, places=4)
        self.assertEqual(ev["duration"], 0.0)
        # closed once the window has passed since the rupture (step 1)
        self.assertEqual(ev["closed"], 1 + WINDOW_STEPS + 1)
        # the fix's count of closed events (vector element 7) after it
        th = self.runs["np1_on"].thermo()
        self.assertEqual(list(th["f_fr[7]"]), [0, 0, 1, 1, 1])
        self.assertEqual(list(th["f_fr[1]"]), [0, 1, 1, 1, 1])

    def test_decomposition_and_newton_independent(self):
        _, _, ref = self.catalogue("np1_on")
        for key in ("np2_on", "np2_off", "np4_on"):
            _, _, rows = self.catalogue(key)
            self.assertEqual(len(rows), len(ref), key)
            for a, b in zip(ref, rows):
                for va, vb in zip(a, b):
                    self.assertTrue(math.isclose(va, vb, rel_tol=1e-8, abs_tol=1e-9 * abs(ref[0][7])),
                                    (key, a, b))

    def test_ranks_split_the_chain(self):
        # 2 ranks: the split lies between spheres 2 and 3; 4 ranks: one sphere each
        self.assertIn("2 by 1 by 1", self.runs["np2_on"].out)
        self.assertIn("4 by 1 by 1", self.runs["np4_on"].out)


class RestartClosesOpenEvents(unittest.TestCase):
    """write_restart at step 50, inside the event: the event is closed and written
    there, with the moment of its swing so far (the baseline of step 1, the force
    change kn u (cos(omega dt) - cos(50 omega dt)) on each outside contact, the contact
    point 1-2 then D + u + u (1 - cos(50 omega dt))/2 from the centroid); a restarted
    fix with append yes keeps that line and adds none (nothing else breaks)."""

    def test_restart(self):
        lines = deck(head_only=True)
        text = "\n".join(lines) + "\nrun 50\nwrite_restart r.bin\nrun 100\n"
        r = run_text(text, name="ae-restart")
        try:
            self.assertEqual(r.rc, 0, r.out[-3000:])
            _, cols, rows = read_catalogue(os.path.join(r.cwd, "ae.txt"))
            self.assertEqual(len(rows), 1)
            ev = dict(zip(cols, rows[0]))
            self.assertEqual(ev["closed"], 50)
            c1, c50 = math.cos(OMEGA * DT), math.cos(50 * OMEGA * DT)
            want = 2 * KN * U * (c1 - c50) * (D + U + U * (1 - c50) / 2)
            self.assertLess(abs(ev["Mxx"] / want - 1), 2e-3, (ev["Mxx"], want))
            w = f"window {WINDOW_STEPS * DT!r}"
            cont = "\n".join([
                "read_restart r.bin", "comm_modify vel yes", "neighbor 0.002 bin",
                "neigh_modify every 1 delay 0 check yes", "fix nve mid nve/sphere",
                f"fix fr all bondgran/fracture 50 fr.txt events yes {w} catalogue ae.txt "
                "append yes", "run 100"]) + "\n"
            # a line closed after the restart step (as a run that went on past its
            # restart file and was killed leaves) is removed by the restarted fix
            with open(os.path.join(r.cwd, "ae.txt"), "a") as f:
                f.write("60 0.1 0 0 0 -3 1 1 0 0 0 0 0 1 1 0 0.3 0 0.7 0 120\n")
            r2 = run_text(cont, cwd=r.cwd)
            self.assertEqual(r2.rc, 0, r2.out[-3000:])
            head, _, rows2 = read_catalogue(os.path.join(r.cwd, "ae.txt"))
            self.assertEqual(rows2, rows)
            self.assertEqual(sum(h.startswith("# columns:") for h in head), 2)
        finally:
            cleanup(r.cwd)


class DefaultWindowAndErrors(unittest.TestCase):
    def test_default_window_is_radius_over_vs(self):
        # three bonds, kn = E R, ks = ratio kn, length D; four masses
        vs = math.sqrt(3 * (2 * KN + 3 * RATIO * KN) * D ** 2 / (30 * 4 * MASS))
        radius = 3 * D
        r = run_text(deck(window=False, run=10), name="ae-window")
        try:
            self.assertEqual(r.rc, 0, r.out[-3000:])
            line = [ln for ln in r.out.splitlines() if "acoustic-emission events" in ln][0]
            words = line.replace(",", " ").replace("(", " ").split()
            got_radius = float(words[words.index("radius") + 1])
            got_window = float(words[words.index("window") + 1])
            got_vs = float(words[len(words) - 1 - words[::-1].index("Vs") + 2])
            self.assertAlmostEqual(got_radius / radius, 1.0, places=5)
            self.assertAlmostEqual(got_vs / vs, 1.0, places=5)
            self.assertAlmostEqual(got_window / (radius / vs), 1.0, places=5)
        finally:
            cleanup(r.cwd)

    def test_bad_input(self):
        cases = {"radius -1": "radius must be > 0",
                 "window 0": "window must be > 0",
                 "events maybe": "events must be yes or no",
                 "radius": "keyword radius needs a value"}
        for kw, msg in cases.items():
            lines = deck(head_only=True)
            k = [n for n, ln in enumerate(lines) if "bondgran/fracture" in ln][0]
            lines[k] = lines[k] + " " + kw
            r = run_text("\n".join(lines) + "\nrun 1\n", name="ae-bad")
            try:
                self.assertNotEqual(r.rc, 0, kw)
                self.assertIn(msg, r.out + r.err, kw)
            finally:
                cleanup(r.cwd)


if __name__ == "__main__":
    unittest.main()
