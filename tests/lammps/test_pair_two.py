#!/usr/bin/python3
# BONDGRAN - two- and three-particle decks against analytic values,
# through the launcher and through the Python hook.
# SPDX-License-Identifier: GPL-2.0-only
import math
import os
import unittest

from bondgran import paths
from bondgran.run import cleanup, run_text, workdir

E = 5.0e9
RATIO = 1.0 / 3.0
T = 4.5e6
C = 5.0e6
PHIB = 18.0
PHIR = 10.0
DT = 1.0e-6

HEAD = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -10 10 -10 10 -10 10
create_box {ntypes} box
"""

PAIR = """
pair_style bondgran
pair_coeff * * {E} {ratio} {t} {c} {phib} {phir}
"""


def kn_of(E1, R1, E2, R2):
    return 2 * E1 * R1 * E2 * R2 / (E1 * R1 + E2 * R2)


def two_particle_deck(d0, R, motion, nsteps, thermo=100, gamma=1.01, skin=0.05):
    return (HEAD.format(ntypes=1) + f"""
create_atoms 1 single 0 0 0
create_atoms 1 single {d0} 0 0
set atom * diameter {2 * R}
set atom * density 2650
""" + PAIR.format(E=E, ratio=RATIO, t=T, c=C, phib=PHIB, phir=PHIR) + f"""
neighbor {skin} bin
neigh_modify every 1 delay 0 check yes
bondgran/create all gamma {gamma}
group a id 1
group b id 2
# a integrates (held by freeze); b is driven by fix move only (its spin is not
# integrated, so the imposed kinematics are exact)
fix 1 a nve/sphere
fix fa a freeze
fix mb b move {motion}
compute tq b property/atom tqx tqy tqz
compute tqb b reduce sum c_tq[1] c_tq[2] c_tq[3]
compute xb b reduce sum x y z
compute pvir all pressure NULL virial
compute pl all pair/local p3 p4 p1
# local inputs need "inputs local" since LAMMPS 21Nov2023
if "$(version) >= 20231121" then "compute plr all reduce sum c_pl[1] c_pl[2] c_pl[3] inputs local" &
  else "compute plr all reduce sum c_pl[1] c_pl[2] c_pl[3]"
timestep {DT}
thermo_style custom step epair f_fa[1] f_fa[2] f_fa[3] c_tqb[1] c_tqb[2] c_tqb[3] c_xb[1] c_xb[2] c_pvir c_plr[1] c_plr[2] c_plr[3]
thermo_modify format float %.17g
thermo {thermo}
run {nsteps}
""")


class TwoParticles(unittest.TestCase):
    def test_tension_force_energy_and_break_step(self):
        R = 1.0
        d0 = 2.01 * R
        v = 0.5
        kn = kn_of(E, R, E, R)
        A = math.pi * R * R
        d_el = T * A / kn
        nbreak = math.floor(d_el / (v * DT)) + 1   # first step with opening > d_el
        nsteps = nbreak + 200
        run = run_text(two_particle_deck(d0, R, f"linear {v} 0 0", nsteps), name="tension")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        self.assertIn("1 bonds created", run.out)
        th = run.thermo()
        for k, step in enumerate(th["Step"]):
            u = th["c_xb[1]"][k] - 0.0 - d0      # opening from positions
            fx = th["f_fa[1]"][k]                   # force on a (pulled toward b: +x)
            if step < nbreak:
                # virial pressure: (1/3V) r_ab . F_ab with r_ab = -D x, F_ab = kn u x
                D = d0 + u
                self.assertLess(abs(th["c_pvir"][k] - (-D * kn * u) / (3 * 20.0 ** 3)),
                                1e-9 * D * kn * u / (3 * 20.0 ** 3) + 1e-300)
                # single() (compute pair/local): signed normal force -kn u, intact flag 1
                self.assertLess(abs(th["c_plr[1]"][k] + kn * u), 1e-9 * max(kn * u, 1.0))
                self.assertEqual(th["c_plr[3]"][k], 1.0)
                self.assertAlmostEqual(u, v * step * DT, delta=1e-12)
                self.assertLess(abs(fx - kn * u), 1e-9 * max(kn * u, 1.0), f"step {step}")
                self.assertLess(abs(th["E_pair"][k] - (kn * u) ** 2 / (2 * kn)),
                                1e-8 * max((kn * u) ** 2 / (2 * kn), 1e-6))
                self.assertEqual(th["f_fa[2]"][k], 0.0)
            else:
                self.assertEqual(fx, 0.0, f"force after break at step {step}")
                self.assertEqual(th["E_pair"][k], 0.0)
        # the break happens at exactly the analytic step: run to nbreak-1 and nbreak
        for n, bonded in ((nbreak - 1, True), (nbreak, False)):
            r = run_text(two_particle_deck(d0, R, f"linear {v} 0 0", n, thermo=n),
                               name="tension-step")
            f = r.thermo()["f_fa[1]"][-1]
            if bonded:
                self.assertGreater(f, 0.999 * T * A)
                self.assertLessEqual(f, T * A * (1 + 1e-12))
            else:
                self.assertEqual(f, 0.0)
        cleanup(run.cwd)

    def test_compression(self):
        R = 0.8
        d0 = 2 * R
        v = -0.3
        kn = kn_of(E, R, E, R)
        run = run_text(two_particle_deck(d0, R, f"linear {v} 0 0", 1000), name="compress")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        th = run.thermo()
        for k, step in enumerate(th["Step"]):
            un = d0 - th["c_xb[1]"][k]
            self.assertLess(abs(-th["f_fa[1]"][k] - kn * un), 1e-9 * max(kn * un, 1.0))
        cleanup(run.cwd)

    def test_shear_force_and_torque(self):
        # b slides along +y at speed v past the fixed a: Fs on a = ks*v*t along +y,
        # torque on b = rb * Fs along +z (contact point at -rb x from b)
        R = 1.0
        d0 = 2.0
        v = 0.02
        n = 2000
        kn = kn_of(E, R, E, R)
        ks = RATIO * kn
        run = run_text(two_particle_deck(d0, R, f"linear 0 {v} 0", n), name="shear")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        th = run.thermo()
        for k, step in enumerate(th["Step"]):
            if step == 0:
                continue
            s = v * step * DT
            D = math.hypot(d0, s)
            # small rotation of the normal: relative corrections O((s/d0)^2)
            tol = 1e-6 * ks * s + 2 * (s / d0) ** 2 * ks * s
            self.assertLess(abs(th["f_fa[2]"][k] - ks * s), tol, f"step {step}")
            rb = D * R / (2 * R)
            self.assertLess(abs(th["c_tqb[3]"][k] - rb * ks * s), rb * tol + 1e-9)
            # normal force from the tension D - d0 (tiny)
            self.assertLess(abs(th["f_fa[1]"][k] - kn * (D - d0)), 1e-3 * ks * s + 1e-6)
        cleanup(run.cwd)

    def test_spin_slip(self):
        # b spins in place about z at angular velocity w: its contact point moves
        # at -rb w y, so Fs on a = -ks rb w t along y
        R = 1.0
        d0 = 2.0
        period = 1000.0
        w = 2 * math.pi / period
        n = 1000
        kn = kn_of(E, R, E, R)
        ks = RATIO * kn
        deck = two_particle_deck(d0, R, f"rotate {d0} 0 0 0 0 1 {period}", n)
        run = run_text(deck, name="spin")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        th = run.thermo()
        rb = d0 * R / (2 * R)
        for k, step in enumerate(th["Step"]):
            expect = -ks * rb * w * step * DT
            self.assertLess(abs(th["f_fa[2]"][k] - expect), 1e-9 * abs(expect) + 1e-9, f"step {step}")
        cleanup(run.cwd)

    def test_gamma_15_bond_is_kept_and_evaluated(self):
        # bonded at 1.49 (Ra+Rb): far beyond contact; with a tiny skin the list is
        # rebuilt often, and the bond must keep acting until its analytic break
        R = 0.5
        d0 = 1.49 * 2 * R
        v = 0.2
        kn = kn_of(E, R, E, R)
        d_el = T * math.pi * R * R / kn
        nbreak = math.floor(d_el / (v * DT)) + 1
        run = run_text(two_particle_deck(d0, R, f"linear {v} 0 0", nbreak + 100,
                                               gamma=1.5, skin=1e-4), name="gamma15")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        self.assertIn("1 bonds created", run.out)
        th = run.thermo()
        nchecked = 0
        for k, step in enumerate(th["Step"]):
            u = th["c_xb[1]"][k] - d0
            if 0 < step < nbreak:
                self.assertLess(abs(th["f_fa[1]"][k] - kn * u), 1e-9 * kn * u)
                nchecked += 1
            elif step >= nbreak:
                self.assertEqual(th["f_fa[1]"][k], 0.0)
        self.assertGreater(nchecked, 5)
        # neighbour lists were rebuilt many times meanwhile
        m = [int(x) for x in __import__("re").findall(r"Neighbor list builds = (\d+)", run.out)]
        self.assertGreater(m[-1], 10)
        cleanup(run.cwd)


class CreateAgain(unittest.TestCase):
    def test_second_create_bonds_only_new_pairs(self):
        deck = HEAD.format(ntypes=1) + f"""
create_atoms 1 single 0 0 0
create_atoms 1 single 1.99 0 0
create_atoms 1 single 3.98 0 0
set atom * diameter 2.0
set atom * density 2650
""" + PAIR.format(E=E, ratio=RATIO, t=T, c=C, phib=PHIB, phir=PHIR) + f"""
group first id 1 2
bondgran/create first
fix 1 all nve/sphere
timestep {DT}
run 10
bondgran/create all
bondgran/create all gamma 1.2
"""
        run = run_text(deck, name="create2")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        import re
        counts = [int(c) for c in re.findall(r"bondgran/create: (\d+) bonds created", run.out)]
        totals = [int(c) for c in re.findall(r"; (\d+) intact bonds in all", run.out)]
        self.assertEqual(counts, [1, 1, 0])
        self.assertEqual(totals, [1, 2, 2])
        cleanup(run.cwd)


class CriticalStep(unittest.TestCase):
    def test_estimate_and_warning(self):
        import re
        R = 1.0
        m = 2650 * 4.0 / 3.0 * math.pi * R ** 3
        kn = kn_of(E, R, E, R)
        normal = math.sqrt((m / 2) / kn)
        # shear-rotation mode: 1/m_t = 1/ma + ra^2/Ia + 1/mb + rb^2/Ib with the
        # lever arms ra = rb = D/2 = R and I = 0.4 m R^2: 7/m
        shear = math.sqrt(1.0 / (RATIO * kn * 7.0 / m))
        expect = min(normal, shear)
        deck = two_particle_deck(2.0, R, "linear 0 0 0", 10)
        run = run_text(deck, name="dtcrit")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        got = float(re.search(r"min\(sqrt\(m_eff/kn\), sqrt\(m_t/ks\)\) = ([0-9.eE+-]+)",
                              run.out).group(1))
        self.assertLess(abs(got - expect), 1e-5 * expect)   # printed with 6 digits
        got_n = float(re.search(r"normal mode ([0-9.eE+-]+)", run.out).group(1))
        got_s = float(re.search(r"shear-rotation mode ([0-9.eE+-]+)", run.out).group(1))
        self.assertLess(abs(got_n - normal), 1e-5 * normal)
        self.assertLess(abs(got_s - shear), 1e-5 * shear)
        self.assertNotIn("WARNING: Pair bondgran: timestep", run.out)
        # above the warning fraction (0.5) but below the estimate: a warning
        big = deck.replace(f"timestep {DT}", f"timestep {0.7 * expect}")
        run2 = run_text(big, name="dtcrit-warn")
        self.assertEqual(run2.rc, 0, run2.out[-2000:])
        self.assertIn("WARNING: Pair bondgran: timestep", run2.out)
        # at 0.45 of it (the decks' range): no warning
        ok = deck.replace(f"timestep {DT}", f"timestep {0.45 * expect}")
        run4 = run_text(ok, name="dtcrit-ok")
        self.assertEqual(run4.rc, 0, run4.out[-2000:])
        self.assertNotIn("WARNING: Pair bondgran: timestep", run4.out)
        cleanup(run4.cwd)
        # beyond the estimate: refused with a clear error
        over = deck.replace(f"timestep {DT}", f"timestep {1.5 * expect}")
        run3 = run_text(over, name="dtcrit-err")
        self.assertNotEqual(run3.rc, 0)
        self.assertIn("exceeds the critical time step estimate", run3.error_message())
        cleanup(run.cwd)
        cleanup(run2.cwd)
        cleanup(run3.cwd)


class ThreeParticles(unittest.TestCase):
    def test_weak_link_breaks_first_with_mixed_stiffness(self):
        # a(type 1) - b(type 2, frozen) - c(type 3): a and c pulled outward at v.
        # Mixing: kn_ab = 2 E1 R1 E2 R2/(E1 R1 + E2 R2), tensile = min -> the a-b
        # link (type 1 is weak in tension) breaks at t1*A while b-c stays intact.
        R1, R2, R3 = 0.6, 0.8, 0.7
        E1, E2, E3 = 4e9, 8e9, 6e9
        t1, t2, t3 = 1e6, 6e6, 6e6
        v = 0.4
        dab, dbc = 1.005 * (R1 + R2), 1.005 * (R2 + R3)
        kab, kbc = kn_of(E1, R1, E2, R2), kn_of(E2, R2, E3, R3)
        Aab, Abc = math.pi * min(R1, R2) ** 2, math.pi * min(R2, R3) ** 2
        nbreak = math.floor(t1 * Aab / kab / (v * DT)) + 1
        nsteps = nbreak + 300
        deck = HEAD.format(ntypes=3) + f"""
create_atoms 1 single {-dab} 0 0
create_atoms 2 single 0 0 0
create_atoms 3 single {dbc} 0 0
set type 1 diameter {2 * R1}
set type 2 diameter {2 * R2}
set type 3 diameter {2 * R3}
set atom * density 2650
pair_style bondgran
pair_coeff 1 1 {E1} {RATIO} {t1} {C} {PHIB} {PHIR}
pair_coeff 2 2 {E2} {RATIO} {t2} {C} {PHIB} {PHIR}
pair_coeff 3 3 {E3} {RATIO} {t3} {C} {PHIB} {PHIR}
neighbor 0.05 bin
bondgran/create all gamma 1.01
group a type 1
group b type 2
group c type 3
fix 1 all nve/sphere
fix fb b freeze
fix ma a move linear {-v} 0 0
fix mc c move linear {v} 0 0
compute fa a reduce sum fx
compute fc c reduce sum fx
compute xs all reduce sum x
timestep {DT}
thermo_style custom step epair c_fa c_fc f_fb[1]
thermo_modify format float %.17g
thermo 50
run {nsteps}
"""
        run = run_text(deck, name="three")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        self.assertIn("2 bonds created", run.out)
        th = run.thermo()
        for k, step in enumerate(th["Step"]):
            u = v * step * DT
            fbc = kbc * u
            self.assertLess(abs(-th["c_fc"][k] - fbc), 1e-8 * max(fbc, 1.0))
            if step < nbreak:
                fab = kab * u
                self.assertLess(abs(th["c_fa"][k] - fab), 1e-8 * max(fab, 1.0))
                eng = fab ** 2 / (2 * kab) + fbc ** 2 / (2 * kbc)
                self.assertLess(abs(th["E_pair"][k] - eng), 1e-7 * max(eng, 1e-6))
            else:
                self.assertEqual(th["c_fa"][k], 0.0)
        cleanup(run.cwd)


@unittest.skipIf(paths.plugin(), "Python hook: Debian's lammps module, not the plugin host")
class PythonHook(unittest.TestCase):
    def test_register_and_run_same_numbers(self):
        from lammps import lammps
        import bondgran
        R = 1.0
        d0 = 2.01
        v = 0.5
        n = 1500
        deck = two_particle_deck(d0, R, f"linear {v} 0 0", n)
        d = workdir("pyhook")
        path = os.path.join(d, "in.deck")
        with open(path, "w") as f:
            f.write(deck)
        cwd = os.getcwd()
        os.chdir(d)
        try:
            lmp = lammps(cmdargs=["-screen", "none", "-log", "log.lammps"])
            bondgran.register(lmp)
            lmp.file(path)
            fx = lmp.extract_fix("fa", 0, 1, 0)
            nlocal = lmp.get_natoms()
            lmp.close()
        finally:
            os.chdir(cwd)
        self.assertEqual(nlocal, 2)
        kn = kn_of(E, R, E, R)
        self.assertLess(abs(fx - kn * v * n * DT), 1e-9 * kn * v * n * DT)
        # the launcher gives the same number
        run = run_text(deck, name="pyhook-cmp")
        self.assertEqual(run.thermo()["f_fa[1]"][-1], fx)
        cleanup(d)
        cleanup(run.cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
