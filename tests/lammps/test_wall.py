# BONDGRAN: tests of fix wall/bondgran (run with Debian's /usr/bin/python3)
# SPDX-License-Identifier: GPL-2.0-only
"""fix wall/bondgran: analytic single-sphere answers (static overlap m g / kn
and the face's global vector, stick displacement F / kt, sliding at the
Coulomb limit, rolling with the angular momentum about the contact line
conserved and the rolling speed 5/7 v0), agreement with LAMMPS's own
wall/gran hooke/history, wall/gran hooke and wall/gran/region (moving plane)
for independent spheres, 1 vs 2 MPI ranks with newton on and off (bit for
bit), write_restart/read_restart (bit for bit) and the input errors.

The scenes have no pair style: every sphere is an independent sphere-wall
system. The per-atom arithmetic then does not depend on the rank layout, and
two implementations of the same law differ only by round-off that grows
linearly in time (the Hookean contact is linear; there is no chaotic
amplification without sphere-sphere contacts)."""
import math
import os
import unittest

from bondgran import readers
from bondgran.run import cleanup, run_text
from bondgran.testing import TestCase

HEAD = """units si
atom_style sphere
atom_modify map array
boundary f f f
newton {newton}
comm_modify vel yes
region box block 0 20 0 4 0 10 units box
create_box 1 box
"""
FMT = "dump_modify {id} format float %.17g sort id\n"

RHO = 2000.0
G = 9.81
KN = 1.0e7
KT = KN / 3.0
MU = 0.3


def mass(R):
    return 4.0 / 3.0 * math.pi * R ** 3 * RHO


def frames(run, name):
    return readers.read_dump(os.path.join(run.cwd, name))


def col(frame, atom_id, name):
    return frame.value(atom_id, name)


Base = TestCase

DT = 1.0e-4
R1 = 0.5    # the single sphere's radius
FLOOR = f"fix w all wall/bondgran zlo 0.0 {KN} {KT} {MU}"
FLOOR_STOCK = f"fix w all wall/gran hooke/history {KN} {KT} 1e-300 0.0 {MU} 1 zplane 0.0 NULL"


def resting_sphere(extra):
    """One sphere of radius R1 at x = 10 resting on the floor at its static
    overlap m g / kn, under gravity; `extra` follows."""
    return HEAD.format(newton="on") + f"""
create_atoms 1 single 10 2 {R1 - mass(R1) * G / KN!r} units box
set atom 1 diameter {2 * R1} density {RHO}
timestep {DT}
fix g all gravity {G} vector 0 0 -1
""" + extra


def pushed_sphere(floor, F, nsteps, every, damped):
    """The resting sphere pushed along x by F, without rotation (fix nve)."""
    damp = "fix d all damping/cundall 0.5 0.5\n" if damped else ""
    return resting_sphere(f"""fix n all nve
{floor}
fix a all addforce {F!r} 0 0
{damp}dump o all custom {every} out.dump id x z vx
{FMT.format(id='o')}
run {nsteps}
""")


# ---------------------------------------------------------------------------
class TestSingleSphere(Base):

    def test_static_overlap_and_vector(self):
        """Three spheres settle on the floor (damped): the overlap is m g / kn
        and the face's vector gives position 0, normal force sum m g,
        3 contacts and the deepest overlap (the heaviest sphere's). Verlet's
        static equilibrium is exact; the damping leaves a residual far below
        the 1e-8 tolerance after 60 periods of sqrt(m/kn)."""
        radii = (0.5, 0.4, 0.3)
        deck = HEAD.format(newton="on") + f"timestep {DT}\n"
        for k, R in enumerate(radii):
            deck += f"create_atoms 1 single {4 + 4 * k} 2 {R} units box\n"
            deck += f"set atom {k + 1} diameter {2 * R} density {RHO}\n"
        deck += f"""
fix g all gravity {G} vector 0 0 -1
fix n all nve/sphere
fix w all wall/bondgran zlo 0.0 {KN} {KT} {MU} xlo 0.0 {KN} {KT} {MU}
fix d all damping/cundall 0.5 0.5
thermo_style custom step f_w[1] f_w[2] f_w[3] f_w[4] f_w[5] f_w[6] f_w[7] f_w[8]
thermo_modify format float %.17g
dump o all custom 40000 out.dump id mass z
{FMT.format(id='o')}
run 40000
"""
        r = self.run_ok(deck)
        fr = frames(r, "out.dump")[-1]
        th = r.thermo()
        total = 0.0
        deepest = 0.0
        for k, R in enumerate(radii):
            m = col(fr, k + 1, "mass")
            self.assertAlmostEqual(m / mass(R), 1.0, places=12)
            delta = m * G / KN
            self.assertLess(abs((R - col(fr, k + 1, "z")) / delta - 1.0), 1e-8)
            total += m * G
            deepest = max(deepest, delta)
        self.assertEqual(th["f_w[1]"][-1], 0.0)
        self.assertLess(abs(th["f_w[2]"][-1] / total - 1.0), 1e-8)
        self.assertEqual(th["f_w[3]"][-1], 3.0)
        self.assertLess(abs(th["f_w[4]"][-1] / deepest - 1.0), 1e-8)
        # the xlo face touches nobody
        self.assertEqual(th["f_w[6]"][-1], 0.0)
        self.assertEqual(th["f_w[7]"][-1], 0.0)

    def test_stick_displacement(self):
        """Without rotation (fix nve) a horizontal force F = mu m g / 2 below
        the Coulomb limit is held by the tangential spring: x - x0 = F / kt
        once damped."""
        m = mass(R1)
        F = 0.5 * MU * m * G
        r = self.run_ok(pushed_sphere(FLOOR, F, 30000, 30000, damped=True))
        fr = frames(r, "out.dump")[-1]
        self.assertLess(abs((col(fr, 1, "x") - 10.0) / (F / KT) - 1.0), 1e-8)
        self.assertLess(abs((R1 - col(fr, 1, "z")) / (m * G / KN) - 1.0), 1e-8)

    def test_sliding_at_the_limit(self):
        """F = 2 mu m g exceeds the limit: once the spring saturates, the net
        force is F - mu m g, so between two later frames the velocity gains
        exactly mu g dt per step (velocity Verlet under a constant force)."""
        F = 2.0 * MU * mass(R1) * G
        r = self.run_ok(pushed_sphere(FLOOR, F, 5000, 1000, damped=False))
        fr = frames(r, "out.dump")
        a = MU * G
        dv = col(fr[-1], 1, "vx") - col(fr[1], 1, "vx")
        nsteps = fr[-1].step - fr[1].step
        self.assertLess(abs(dv / (a * nsteps * DT) - 1.0), 1e-9)

    def test_rolling(self):
        """A sphere launched along the floor at v0 without spin slides, then
        rolls. Friction acts at the contact line and gravity and the normal
        force cancel there, so m R vx + I wy (I = 2/5 m R^2) stays m R v0 at
        every step (to round-off: Verlet kicks force and torque together).
        After sliding stops vx oscillates about 5/7 v0 with an amplitude at
        most mu g / w_t, w_t^2 = kt (1/m + R^2/I) (the stuck spring released
        from at most mu m g)."""
        R, v0 = R1, 1.0
        m = mass(R)
        r = self.run_ok(resting_sphere(f"""velocity all set {v0} 0 0
fix n all nve/sphere
{FLOOR}
dump o all custom 100 out.dump id x vx omegay
{FMT.format(id='o')}
run 6000
"""))
        inertia = 0.4 * m * R * R
        wt = math.sqrt(KT * (1.0 / m + R * R / inertia))
        amp = MU * G / wt
        self.assertLess(amp, 0.05 * v0)
        t_slide = (v0 - 5.0 / 7.0 * v0) / (MU * G)
        late = 0
        for fr in frames(r, "out.dump"):
            vx, wy = col(fr, 1, "vx"), col(fr, 1, "omegay")
            L = m * R * vx + inertia * wy
            self.assertLess(abs(L / (m * R * v0) - 1.0), 1e-11, f"step {fr.step}")
            if fr.step * DT > 1.5 * t_slide:
                late += 1
                self.assertLess(abs(vx - 5.0 / 7.0 * v0), 1.1 * amp, f"step {fr.step}")
        self.assertGreater(late, 20)


# ---------------------------------------------------------------------------
def zfloor(R):
    """centre height of a sphere resting on the floor (overlap m g / kn)"""
    return R - mass(R) * G / KN


PUSH = 2.0e4    # force pressing sphere 4 onto the xhi wall
SPHERES = [
    # x, y, z, R, vx, vy, vz, wx, wy, wz. Resting on the floor and rolling
    # across y = 2 (1) and x = 10 (3); pressed on the xhi wall by PUSH and
    # rolling down it across z = 5 (4); in corners (5, 6); bouncing (2, 7, 8)
    (3.0, 1.95, zfloor(0.5), 0.5, 0.8, 0.5, 0.0, 0.0, 0.0, 0.0),
    (6.0, 0.35, 0.38, 0.4, -0.5, 0.3, 0.0, 1.0, -2.0, 0.5),
    (9.95, 3.6, zfloor(0.3), 0.3, 0.5, -0.1, 0.0, 0.0, 3.0, -1.0),
    (20.0 - 0.51 + PUSH / KN, 2.5, 5.1, 0.51, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (19.55, 0.45, 0.44, 0.45, 0.3, 0.2, 0.0, -1.5, 0.5, 0.0),
    (0.6, 2.0, zfloor(0.6), 0.6, -0.4, 0.1, 0.0, 0.0, -1.0, 0.0),
    (0.45, 3.5, 2.0, 0.5, -0.2, 0.3, -0.2, 2.0, 0.0, 1.0),
    (12.0, 2.0, 4.0, 0.5, 0.0, 0.0, -3.0, 0.0, 0.0, 0.0),
]


def scene(newton="on", nsteps=3000, walls="bondgran", np_grid=None, tail=""):
    deck = HEAD.format(newton=newton)
    if np_grid:
        deck = deck.replace("create_box", f"processors {np_grid}\ncreate_box")
    for k, s in enumerate(SPHERES):
        x, y, z, R = s[:4]
        deck += f"create_atoms 1 single {x!r} {y!r} {z!r} units box\n"
        deck += f"set atom {k + 1} diameter {2 * R} density {RHO}\n"
    for k, s in enumerate(SPHERES):
        deck += f"group a{k} id {k + 1}\n"
        deck += f"velocity a{k} set {s[4]} {s[5]} {s[6]} units box\n"
        deck += f"set atom {k + 1} omega {s[7]} {s[8]} {s[9]}\n"
    deck += f"""timestep 1.0e-4
variable xw equal 0.2*time
fix g all gravity {G} vector 0 0 -1
fix n all nve/sphere
fix p a3 addforce {PUSH} 0 0
"""
    if walls == "bondgran":
        deck += (f"fix w all wall/bondgran xlo v_xw {KN} {KT} {MU} xhi 20.0 {KN} {KT} {MU} "
                 f"ylo 0.0 {KN} {KT} 0.0 yhi 4.0 {KN} {KT} 0.0 zlo 0.0 {KN} {KT} {MU}\n")
    else:
        # the same walls from LAMMPS's GRANULAR package (no damping: 1e-300, see in.sandbox)
        deck += f"""fix floor all wall/gran hooke/history {KN} {KT} 1e-300 0.0 {MU} 1 zplane 0.0 NULL
fix right all wall/gran hooke/history {KN} {KT} 1e-300 0.0 {MU} 1 xplane NULL 20.0
fix fb all wall/gran hooke {KN} {KT} 1e-300 0.0 0.0 1 yplane 0.0 4.0
region lw plane 0.0 0 0 1 0 0 side in units box move v_xw NULL NULL
fix left all wall/gran/region hooke/history {KN} {KT} 1e-300 0.0 {MU} 1 region lw
"""
    deck += f"""dump o all custom 500 out.dump id x y z vx vy vz omegax omegay omegaz
{FMT.format(id='o')}
""" + tail + f"run {nsteps}\n"
    return deck


def max_diff(fa, fb, names):
    worst = 0.0
    for a, b in zip(fa, fb):
        ra, rb = a.rows(), b.rows()
        assert a.step == b.step and set(ra) == set(rb)
        for i in ra:
            for nm in names:
                worst = max(worst, abs(ra[i][a.columns.index(nm)] - rb[i][b.columns.index(nm)]))
    return worst


class TestAgainstWallGran(Base):
    def stock_holds_stick_force(self):
        """The reference is only a reference where it gives the analytic stick
        displacement F / kt for F = mu m g / 2 (test_stick_displacement with
        wall/gran hooke/history instead). LAMMPS 29Sep2021 does; 4Feb2025's
        rewritten classic model lets the sphere slide (doc/modern_lammps.md)."""
        F = 0.5 * MU * mass(R1) * G
        r = self.run_ok(pushed_sphere(FLOOR_STOCK, F, 30000, 30000, damped=True))
        x = col(frames(r, "out.dump")[-1], 1, "x") - 10.0
        return abs(x / (F / KT) - 1.0) < 1e-6, x, F / KT

    def test_same_trajectories(self):
        """Independent spheres bouncing, sliding and rolling on the floor, the
        fixed and the moving x walls and the frictionless y walls for 3000
        steps: wall/bondgran and the stock fixes give the same positions,
        velocities and spins to 1e-9 (round-off, growing linearly)."""
        ok, x, expect = self.stock_holds_stick_force()
        if not ok:
            self.skipTest(f"this LAMMPS's wall/gran hooke/history is no reference: under "
                          f"F = mu m g / 2 the sphere moved {x:.3g} m, not F/kt = {expect:.3g} m")
        a = self.run_ok(scene(walls="bondgran"))
        b = self.run_ok(scene(walls="stock"))
        fa, fb = frames(a, "out.dump"), frames(b, "out.dump")
        self.assertEqual(len(fa), 7)
        self.assertLess(max_diff(fa, fb, ("x", "y", "z")), 1e-9)
        self.assertLess(max_diff(fa, fb, ("vx", "vy", "vz")), 1e-8)
        self.assertLess(max_diff(fa, fb, ("omegax", "omegay", "omegaz")), 1e-8)
        # the scene does exercise the walls: 4 rolls down the xhi wall (spin
        # from its friction), 6 and 7 are pushed by the moving wall (they
        # started towards it), 1 rolls on the floor
        last = fa[-1]
        self.assertLess(col(last, 4, "omegay"), -1.0)
        self.assertLess(col(last, 4, "z"), 5.0)
        self.assertGreater(col(last, 6, "vx"), 0.0)
        self.assertGreater(col(last, 7, "vx"), 0.0)
        self.assertGreater(col(last, 1, "omegay"), 0.1)


class TestParallelAndRestart(Base):
    def test_ranks_and_newton_bitwise(self):
        """np 1 against np 2 with newton on and off, the box cut in x, y or z:
        the same dumps to the bit. The cuts in y (y = 2) and z (z = 5) are
        crossed by sliding and falling spheres, so their tangential
        displacements migrate between the ranks while they touch a wall."""
        ref = self.run_ok(scene(newton="on"))
        fref = frames(ref, "out.dump")
        for newton in ("on", "off"):
            for grid in ("2 1 1", "1 2 1", "1 1 2"):
                r = self.run_ok(scene(newton=newton, np_grid=grid), np=2)
                fr = frames(r, "out.dump")
                self.assertEqual(max_diff(fref, fr, ("x", "y", "z", "vx", "vy", "vz", "omegax",
                                                     "omegay", "omegaz")), 0.0,
                                 f"newton {newton}, grid {grid}")

    def test_reach_lists_bitwise(self):
        """With `neigh_modify every 1 delay 0 check yes` the walls visit only the
        spheres that were within R + skin of a face at the last neighbour build
        (the list of a face is rebuilt when it has moved skin/2); with `check no`
        they visit every sphere. A skin of 2 mm, crossed many times by the
        spheres and by the moving wall: the same dumps to the bit, on 1 and 2
        ranks."""
        listed = "neighbor 0.002 bin\nneigh_modify every 1 delay 0 check yes\n"
        every = "neighbor 0.002 bin\nneigh_modify every 1 delay 0 check no\n"
        for np, grid in ((1, None), (2, "1 2 1")):
            a = self.run_ok(scene(tail=listed, np_grid=grid), np=np)
            b = self.run_ok(scene(tail=every, np_grid=grid), np=np)
            self.assertEqual(max_diff(frames(a, "out.dump"), frames(b, "out.dump"),
                                      ("x", "y", "z", "vx", "vy", "vz", "omegax", "omegay",
                                       "omegaz")), 0.0, f"np {np}")

    def test_restart_bitwise(self):
        """run 1500 / write_restart / run 1500 against read_restart, the same
        fix again and run 1500: the tangential displacements come back, so
        the dumps agree to the bit (a lost history would change the sticking
        and rolling spheres)."""
        for np in (1, 2):
            a = self.run_ok(scene(nsteps=1500, tail="run 1500\nwrite_restart mid.restart\n"),
                            np=np)
            b_deck = f"""read_restart {os.path.join(a.cwd, 'mid.restart')}
comm_modify vel yes
timestep 1.0e-4
variable xw equal 0.2*time
fix g all gravity {G} vector 0 0 -1
fix n all nve/sphere
fix p a3 addforce {PUSH} 0 0
fix w all wall/bondgran xlo v_xw {KN} {KT} {MU} xhi 20.0 {KN} {KT} {MU} ylo 0.0 {KN} {KT} 0.0 yhi 4.0 {KN} {KT} 0.0 zlo 0.0 {KN} {KT} {MU}
dump o all custom 500 out.dump id x y z vx vy vz omegax omegay omegaz
{FMT.format(id='o')}
run 1500
"""
            b = self.run_ok(b_deck, np=np)
            fa = [f for f in frames(a, "out.dump") if f.step >= 3000]
            fa = fa[-1:]
            fb = [f for f in frames(b, "out.dump") if f.step == 3000]
            self.assertEqual(len(fa), 1)
            self.assertEqual(len(fb), 1)
            self.assertEqual(max_diff(fa, fb, ("x", "y", "z", "vx", "vy", "vz", "omegax",
                                               "omegay", "omegaz")), 0.0, f"np {np}")

            # the same restart with other frictional faces is refused: fewer,
            # or as many but others (the per-atom values would be mapped wrongly)
            fewer = b_deck.replace(f"zlo 0.0 {KN} {KT} {MU}", f"zlo 0.0 {KN} {KT} 0.0")
            other = fewer.replace(f"ylo 0.0 {KN} {KT} 0.0", f"ylo 0.0 {KN} {KT} {MU}")
            for bad, have in ((fewer, "xlo xhi"), (other, "xlo xhi ylo")):
                r = run_text(bad, np=np)
                self.addCleanup(cleanup, r.cwd)
                self.assertNotEqual(r.rc, 0)
                self.assertIn(f"the restart file's frictional faces are 'xlo xhi zlo', this fix "
                              f"has '{have}'", r.out + r.err)


# ---------------------------------------------------------------------------
class TestErrors(Base):
    def check_error(self, fixline, message, pre="", style="sphere", boundary="f f f", np=1):
        deck = HEAD.format(newton="on").replace("boundary f f f", f"boundary {boundary}")
        deck = deck.replace("atom_style sphere", f"atom_style {style}")
        deck += "create_atoms 1 single 10 2 5 units box\n" + pre + "\n" + fixline + "\nrun 1\n"
        r = run_text(deck, np=np)
        self.addCleanup(cleanup, r.cwd)
        self.assertNotEqual(r.rc, 0, r.out[-2000:])
        self.assertIn(message, r.out + r.err)
        self.assertIn("ERROR", r.out + r.err)

    def test_no_face(self):
        self.check_error("fix w all wall/bondgran", "expected at least one face")

    def test_unknown_face(self):
        self.check_error("fix w all wall/bondgran zbottom 0 1e7 0 0",
                         "argument 4 is 'zbottom', expected a face")

    def test_missing_values(self):
        self.check_error("fix w all wall/bondgran zlo 0 1e7 0 0 xlo 0 1e7",
                         "face xlo needs coord kn kt mu")

    def test_duplicate_face(self):
        self.check_error("fix w all wall/bondgran zlo 0 1e7 0 0 zlo 1 1e7 0 0",
                         "face zlo is given twice")

    def test_zero_kn(self):
        self.check_error("fix w all wall/bondgran zlo 0 0 0 0", "face zlo: kn = 0 must be")

    def test_negative_mu(self):
        self.check_error("fix w all wall/bondgran zlo 0 1e7 1e6 -0.1",
                         "face zlo: mu = -0.1 must be finite and >= 0")

    def test_not_a_number(self):
        self.check_error("fix w all wall/bondgran zlo 0 1e7 abc 0.3", "abc")

    def test_periodic(self):
        self.check_error("fix w all wall/bondgran xlo 0 1e7 0 0", "face xlo on a periodic",
                         boundary="p f f")

    def test_walls_crossed(self):
        self.check_error("fix w all wall/bondgran ylo 3 1e7 0 0 yhi 1 1e7 0 0",
                         "the ylo wall (3) is not below the yhi wall (1)")

    def test_missing_variable(self):
        self.check_error("fix w all wall/bondgran xlo v_nope 1e7 0 0",
                         "variable nope (face xlo) does not exist")

    def test_atom_variable(self):
        self.check_error("fix w all wall/bondgran xlo v_a 1e7 0 0",
                         "variable a (face xlo) is not equal-style", pre="variable a atom x")

    def test_non_finite_position(self):
        self.check_error("fix w all wall/bondgran xlo v_a 1e7 0 0",
                         "variable a gives face xlo the position", pre="variable a equal 1.0e308*1.0e308",
                         np=2)

    def test_radius_needed(self):
        self.check_error("fix w all wall/bondgran zlo 0 1e7 0 0",
                         "requires atom attribute radius", style="atomic")

    def test_respa(self):
        self.check_error("fix w all wall/bondgran zlo 0 1e7 0 0",
                         "does not support run_style respa", pre="run_style respa 2 2")


if __name__ == "__main__":
    unittest.main(verbosity=2)
