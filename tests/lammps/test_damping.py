# BONDGRAN: tests of fix damping/cundall (run with Debian's /usr/bin/python3)
# SPDX-License-Identifier: GPL-2.0-only
"""fix damping/cundall: analytic single-particle responses (force, torque,
per-type and variable scale), a damped bonded oscillator, a bonded packing
released from compression, gamma = 0 bit-for-bit, 1 vs 2 MPI ranks (newton on
and off), minimisation, the fix-order warning and the input errors.

Conventions used below. LAMMPS' velocity Verlet applies post_force with the
half-step velocity v_{n+1/2} and the force at x_{n+1}; the damping factor is
1 - g sign(F_k v_k) with sign(0) = 0, so a particle starting from rest feels
the undamped force in the setup pass (v = 0) and F (1 - g) afterwards while
it accelerates along F."""
import math
import os
import unittest

import numpy as np

from bondgran import readers
from bondgran.run import cleanup, run_text, workdir
from bondgran.testing import TestCase

HEAD = """units lj
atom_style {style}
atom_modify map array
boundary {boundary}
comm_modify vel yes
newton {newton}
region box block 0 20 0 20 0 20 units box
create_box {ntypes} box
"""

FMT = "dump_modify {id} format float %.17g sort id\n"


def single_deck(style="sphere", ntypes=1, newton="on", boundary="p p p"):
    return HEAD.format(style=style, ntypes=ntypes, newton=newton, boundary=boundary)


def last_frame(run, name):
    return readers.read_dump(os.path.join(run.cwd, name))[-1]


def col(frame, atom_id, name):
    return frame.value(atom_id, name)


def verlet_const_force(F, m, n, dt, gamma_of_step, v0=0.0):
    """Velocity Verlet for a particle (initial velocity v0, default at rest) under the constant force F
    with Cundall damping g(step) applied as LAMMPS does (post_force with the
    half-step velocity). Returns (x, v) after n steps."""
    def damp(f, v, g):
        p = f * v
        return f * (1.0 - g if p > 0 else (1.0 + g if p < 0 else 1.0))
    x, v = 0.0, v0
    f = damp(F, v, gamma_of_step(0))
    for step in range(1, n + 1):
        v += 0.5 * dt * f / m
        x += dt * v
        f = damp(F, v, gamma_of_step(step))
        v += 0.5 * dt * f / m
    return x, v


Base = TestCase


# ---------------------------------------------------------------------------
class TestSingleParticle(Base):
    DT = 1.0e-3
    N = 2000

    def test_constant_force(self):
        """x(t) = a' t^2/2 + d dt t/2, v(t) = a' t + d dt/2 with a' = F(1-g)/m,
        d = g F/m: exact for velocity Verlet under piecewise-constant force
        (the first half step is undamped because v = 0 there). Checked to
        1e-9 relative, i.e. round-off; the continuum formula F(1-g)t^2/(2m)
        without the first-step term differs by g/(1-g) dt/t ~ 2e-4 and would
        fail."""
        g = 0.3
        F = (2.0, -3.0, 0.5)
        deck = single_deck() + f"""
create_atoms 1 single 10 10 10 units box
set atom 1 diameter 1.0 density 2.0
pair_style zero 1.0
pair_coeff * *
timestep {self.DT}
fix n all nve/sphere
fix a all addforce {F[0]} {F[1]} {F[2]}
fix d all damping/cundall {g} 0.0
dump o all custom {self.N} out.dump id mass x y z vx vy vz fx fy fz
{FMT.format(id='o')}
run {self.N}
"""
        r = self.run_ok(deck)
        self.assertNotIn("damping/cundall d: fix(es)", r.out)
        fr = last_frame(r, "out.dump")
        self.assertEqual(fr.step, self.N)
        m = col(fr, 1, "mass")
        self.assertAlmostEqual(m, 2.0 * math.pi / 6.0, places=12)
        t = self.N * self.DT
        for k, (xc, vc, fc) in enumerate((("x", "vx", "fx"), ("y", "vy", "fy"),
                                          ("z", "vz", "fz"))):
            a1 = F[k] * (1.0 - g) / m
            d = g * F[k] / m
            x_exact = 10.0 + 0.5 * a1 * t * t + 0.5 * d * self.DT * t
            v_exact = a1 * t + 0.5 * d * self.DT
            disp = col(fr, 1, xc) - 10.0
            self.assertLess(abs(disp - (x_exact - 10.0)), 1e-9 * abs(x_exact - 10.0),
                            f"{xc}: {disp} vs {x_exact - 10.0}")
            self.assertLess(abs(col(fr, 1, vc) - v_exact), 1e-9 * abs(v_exact), vc)
            # the force seen by the integrator is the damped one
            self.assertLess(abs(col(fr, 1, fc) - F[k] * (1.0 - g)), 1e-12 * abs(F[k]), fc)
            # and the discrete reference agrees with the closed form
            xr, vr = verlet_const_force(F[k], m, self.N, self.DT, lambda s: g)
            self.assertLess(abs(xr - (x_exact - 10.0)), 1e-9 * abs(xr))

    def test_initial_velocity_against_force(self):
        """Start moving against the force (v0 = -0.5, F = +1): the setup pass
        already damps (factor 1+g, F.v < 0), the particle stops after
        t* = m|v0|/(F(1+g)) and then accelerates with F(1-g). Checked against
        the discrete reference to 1e-9, and against the continuum solution
        x(T) = -m v0^2/(2F(1+g)) + F(1-g)(T-t*)^2/(2m) to O(dt) (1e-2)."""
        g, F, v0 = 0.3, 1.0, -0.5
        deck = single_deck() + f"""
create_atoms 1 single 10 10 10 units box
set atom 1 diameter 1.0 density 1.0
pair_style zero 1.0
pair_coeff * *
timestep {self.DT}
velocity all set {v0} 0 0
fix n all nve/sphere
fix a all addforce {F} 0 0
fix d all damping/cundall {g} 0
dump o all custom {self.N} out.dump id mass x vx
{FMT.format(id='o')}
run {self.N}
"""
        r = self.run_ok(deck)
        fr = last_frame(r, "out.dump")
        m = col(fr, 1, "mass")
        xr, vr = verlet_const_force(F, m, self.N, self.DT, lambda s: g, v0=v0)
        x, v = col(fr, 1, "x") - 10.0, col(fr, 1, "vx")
        self.assertLess(abs(x - xr), 1e-9 * abs(xr))
        self.assertLess(abs(v - vr), 1e-9 * abs(vr))
        T = self.N * self.DT
        tstar = m * abs(v0) / (F * (1 + g))
        self.assertLess(tstar, T)
        xc = -m * v0 * v0 / (2 * F * (1 + g)) + F * (1 - g) * (T - tstar) ** 2 / (2 * m)
        vc = F * (1 - g) * (T - tstar) / m
        self.assertLess(abs(x - xc), 1e-2 * abs(xc))
        self.assertLess(abs(v - vc), 1e-2 * abs(vc))
        # without the setup-pass damping the first half step differs by g F dt/(2m)
        xs, vs = verlet_const_force(F, m, self.N, self.DT,
                                    lambda s: g if s > 0 else 0.0, v0=v0)
        self.assertGreater(abs(vs - vr), 1e3 * 1e-9 * abs(vr))

    def test_constant_torque(self):
        """Constant torque T = mu x E from a fixed dipole in a uniform field
        (fix efield, q = 0; nve/sphere without 'update dipole' keeps mu fixed).
        omega(t) = T(1-g_a) t / I + g_a T dt/(2I), I = 2/5 m r^2, to 1e-9;
        gamma_l does not touch the torque and gamma_a not the force."""
        ga = 0.4
        gl = 0.2
        mu = (0.3, -0.2, 1.0)
        E = (1.0, 0.5, 0.0)
        T = (E[2] * mu[1] - E[1] * mu[2], E[0] * mu[2] - E[2] * mu[0],
             E[1] * mu[0] - E[0] * mu[1])
        deck = single_deck("hybrid sphere dipole") + f"""
create_atoms 1 single 10 10 10 units box
set atom 1 diameter 1.0 density 1.0
set atom 1 charge 0.0
set atom 1 dipole {mu[0]} {mu[1]} {mu[2]}
pair_style zero 1.0
pair_coeff * *
timestep {self.DT}
fix n all nve/sphere
fix e all efield {E[0]} {E[1]} {E[2]}
fix d all damping/cundall {gl} {ga}
dump o all custom {self.N} out.dump id mass radius x y z vx vy vz omegax omegay omegaz tqx tqy tqz
{FMT.format(id='o')}
run {self.N}
"""
        r = self.run_ok(deck)
        fr = last_frame(r, "out.dump")
        m, rad = col(fr, 1, "mass"), col(fr, 1, "radius")
        inertia = 0.4 * m * rad * rad
        t = self.N * self.DT
        for k, (wc, tc) in enumerate((("omegax", "tqx"), ("omegay", "tqy"), ("omegaz", "tqz"))):
            w_exact = T[k] * (1.0 - ga) * t / inertia + 0.5 * ga * T[k] * self.DT / inertia
            self.assertLess(abs(col(fr, 1, wc) - w_exact), 1e-9 * abs(w_exact),
                            f"{wc}: {col(fr, 1, wc)} vs {w_exact}")
            self.assertLess(abs(col(fr, 1, tc) - T[k] * (1.0 - ga)), 1e-12, tc)
        for xc, vc in (("x", "vx"), ("y", "vy"), ("z", "vz")):
            self.assertEqual(col(fr, 1, xc), 10.0)
            self.assertEqual(col(fr, 1, vc), 0.0)

    def test_type_scale(self):
        """scale 1 0.5 scale 2 2.0: effective gamma_l 0.15 and 0.6 per type,
        0.3 for type 3 (no scale); atom 4 (type 1) is outside the fix group
        and moves undamped."""
        g = 0.3
        F = 1.5
        deck = single_deck(ntypes=3) + f"""
create_atoms 1 single 5 5 5 units box
create_atoms 2 single 15 15 15 units box
create_atoms 3 single 5 15 5 units box
create_atoms 1 single 15 5 15 units box
set group all diameter 1.0 density 1.0
group damped id 1 2 3
pair_style zero 1.0
pair_coeff * *
timestep {self.DT}
fix n all nve/sphere
fix a all addforce {F} 0 0
fix d damped damping/cundall {g} {g} scale 1 0.5 scale 2 2.0
dump o all custom {self.N} out.dump id type mass x vx
{FMT.format(id='o')}
run {self.N}
"""
        r = self.run_ok(deck)
        fr = last_frame(r, "out.dump")
        t = self.N * self.DT
        for aid, geff in ((1, 0.15), (2, 0.6), (3, 0.3), (4, 0.0)):
            m = col(fr, aid, "mass")
            v_exact = F * (1.0 - geff) * t / m + 0.5 * geff * F * self.DT / m
            self.assertLess(abs(col(fr, aid, "vx") - v_exact), 1e-9 * v_exact, f"atom {aid}")

    def test_variable_scale_each_step(self):
        """scale v_s with s depending on the step and the type: the factor
        changes at step 500, so the result matches the discrete reference only
        if the variable is re-evaluated every step (1e-9)."""
        g = 0.4
        F = 1.0
        n = 1000
        deck = single_deck(ntypes=2) + f"""
create_atoms 1 single 5 5 5 units box
create_atoms 2 single 15 15 15 units box
set group all diameter 1.0 density 1.0
pair_style zero 1.0
pair_coeff * *
timestep {self.DT}
variable s atom "(0.5 + 1.5*(step >= 500)) * 0.5 * type"
fix n all nve/sphere
fix a all addforce {F} 0 0
fix d all damping/cundall {g} 0 scale v_s
dump o all custom {n} out.dump id type mass x vx
{FMT.format(id='o')}
run {n}
"""
        r = self.run_ok(deck)
        fr = last_frame(r, "out.dump")
        for aid in (1, 2):
            m = col(fr, aid, "mass")
            gs = lambda s, a=aid: g * (0.5 + 1.5 * (s >= 500)) * 0.5 * a  # noqa: E731
            xr, vr = verlet_const_force(F, m, n, self.DT, gs)
            self.assertLess(abs(col(fr, aid, "x") - 5.0 - 10.0 * (aid - 1) - xr), 1e-9 * xr)
            self.assertLess(abs(col(fr, aid, "vx") - vr), 1e-9 * vr)
            # distinguishable from a scale frozen at its step-0 value
            xf, vf = verlet_const_force(F, m, n, self.DT, lambda s, a=aid: g * 0.25 * a)
            self.assertGreater(abs(vf - vr), 1e-3 * vr)

    def test_order_warning(self):
        """A fix with post_force defined after the damping: warned (rank 0)."""
        deck = single_deck() + f"""
create_atoms 1 single 10 10 10 units box
set atom 1 diameter 1.0 density 1.0
pair_style zero 1.0
pair_coeff * *
fix n all nve/sphere
fix d all damping/cundall 0.3 0.3
fix late all addforce 1 0 0
run 10
run 10
"""
        r = self.run_ok(deck, np=2)
        warn = [l for l in r.out.splitlines() if l.startswith("WARNING: Fix damping/cundall d")]
        self.assertEqual(len(warn), 1, r.out)
        self.assertIn("late (addforce)", warn[0])


# ---------------------------------------------------------------------------
class TestOscillator(Base):
    """Particle 2 bonded to particle 1, which is not integrated (fixed).
    Linear spring kn = E R (equal radii), omega0 = sqrt(kn/m). Local damping
    makes the stiffness k(1-g) while the particle moves toward equilibrium
    (F.v > 0) and k(1+g) while it moves away: energy conservation on each
    quarter gives k(1-g) A_n^2 = m v_max^2 = k(1+g) A_{n+1}^2, so successive
    extrema (half a period apart, opposite sides) satisfy
        A_{n+1}/A_n = sqrt((1-g)/(1+g)),  and (1-g)/(1+g) per full period,
    and the half period is pi/(2 w0 sqrt(1-g)) + pi/(2 w0 sqrt(1+g)).
    Discretisation: velocity Verlet is second order and the sign switches
    where F or v change sign, i.e. where the switched term is itself small,
    so the amplitude ratios carry an O((w0 dt)^2) error: tolerance
    10 (w0 dt)^2 ~ 1e-4 (w0 dt ~ 3e-3). Extrema are located on the step
    grid, so the half period is checked to 2 dt (~2e-3 of it). For contrast,
    (1-g)/(1+g) per half cycle would be off by 18 %."""

    def test_amplitude_decay(self):
        g = 0.2
        E = 1000.0
        dt = 1.0e-4
        v0 = 0.01
        n = 8000
        deck = single_deck(boundary="f f f") + f"""
create_atoms 1 single 10 10 10 units box
create_atoms 1 single 11 10 10 units box
set group all diameter 1.0 density 1.0
group mobile id 2
pair_style bondgran
pair_coeff * * {E} 0.33 1e6 1e6 30 30
bondgran/create all gamma 1.01
timestep {dt}
velocity mobile set {v0} 0 0
fix n mobile nve/sphere
fix d all damping/cundall {g} {g}
variable xr equal x[2]-x[1]-1.0
variable m2 equal mass[2]
thermo_style custom step v_xr v_m2
thermo_modify format float %.17g
thermo 1
run {n}
"""
        r = self.run_ok(deck)
        th = r.thermo()
        m = th["v_m2"][0]
        kn = E * 0.5
        w0 = math.sqrt(kn / m)
        xs = th["v_xr"]
        steps = th["Step"]
        ext = []  # (step, value) of local extrema of |x|
        for i in range(1, len(xs) - 1):
            if abs(xs[i]) >= abs(xs[i - 1]) and abs(xs[i]) > abs(xs[i + 1]):
                ext.append((steps[i], xs[i]))
        self.assertGreaterEqual(len(ext), 6, ext)
        tol = 10.0 * (w0 * dt) ** 2
        self.assertLess(tol, 2e-4)
        # first extremum: decelerating from v0 with stiffness k(1+g)
        a1 = v0 / (w0 * math.sqrt(1.0 + g))
        self.assertLess(abs(ext[0][1] - a1), tol * a1)
        r_half = math.sqrt((1.0 - g) / (1.0 + g))
        thalf = math.pi / (2 * w0 * math.sqrt(1 - g)) + math.pi / (2 * w0 * math.sqrt(1 + g))
        for (s0, a0), (s1, b1) in zip(ext, ext[1:]):
            self.assertLess(a0 * b1, 0.0, "extrema alternate sides")
            ratio = abs(b1 / a0)
            self.assertLess(abs(ratio - r_half), tol * r_half, f"half-cycle ratio {ratio}")
            self.assertLess(abs((s1 - s0) * dt - thalf), 2.0 * dt)
        for (s0, a0), (s2, b2) in zip(ext, ext[2:]):
            ratio = b2 / a0
            self.assertLess(abs(ratio - (1 - g) / (1 + g)), 2 * tol * (1 - g) / (1 + g))


# ---------------------------------------------------------------------------
PACK_BUILD = """lattice fcc 1.4142135623730951
region box block -3 10 -3 10 -3 10 units box
create_box 1 box
region blob block 0 6 0 6 0 6 units box
create_atoms 1 region blob units box
variable d atom 1.0+0.04*(id*0.6180339887-floor(id*0.6180339887))
set group all diameter v_d
set group all density 1.0
displace_atoms all random 0.005 0.005 0.005 2903 units box
"""

PACK = """units lj
atom_style sphere
boundary f f f
comm_modify vel yes
newton {newton}
{build}
pair_style bondgran
pair_coeff * * 1e4 0.33 1e6 1e6 30 30
bondgran/create all gamma 1.01
change_box all x scale 0.98 y scale 0.98 z scale 0.98 remap
timestep 1e-3
fix n all nve/sphere
{damping}
compute er all erotate/sphere
compute kt all ke
variable ek equal c_kt+c_er
variable et equal c_kt+c_er+pe
thermo_style custom step v_ek v_et pe
thermo_modify norm no format float %.17g
thermo {every}
{dump}
run {nsteps}
"""


def pack_deck(damping="fix d all damping/cundall 0.3 0.3", newton="on", every=10,
              nsteps=3000, dump="", build=PACK_BUILD):
    """Bonded fcc packing: nearest-neighbour distance 1, 365 spheres of
    diameters 1.00-1.04 (a fixed function of the atom ID), jittered by up to
    0.005; every nearest-neighbour pair is bonded (gamma 1.01), then the
    packing is compressed isotropically by 2 % about the box centre."""
    return PACK.format(damping=damping, newton=newton, every=every, nsteps=nsteps, dump=dump,
                       build=build)


class TestPacking(Base):
    def test_energy_decay(self):
        """Bonded fcc packing (jittered positions, radii 0.5-0.52, all nearest
        neighbours bonded), compressed isotropically by 2 % and released.
        Sampled every 10 steps (thermo): the total mechanical energy
        (translational + rotational kinetic + elastic) must never increase by
        more than round-off (1e-9 of the initial energy), since the damping
        power -g sum|F_k v_k| is <= 0 at every step; the undamped control shows
        the Verlet energy error (~1e-3 here) is far below what the damping
        removes per sample. Kinetic energy alone is not monotone (elastic
        energy flows back into it), so its envelope is tested: the max over
        consecutive windows of 300 steps (longer than the ~220-step KE
        oscillation period of the undamped control) decreases strictly while
        KE is above round-off, and KE after 3000 steps is < 1e-3 of its peak.
        Undamped control: KE keeps > 10 % of its peak and the energy stays
        within 1 % of the initial value, so the decay is the fix's doing."""
        r = self.run_ok(pack_deck())
        th = r.thermo()
        ek, et = th["v_ek"], th["v_et"]
        e0 = et[0]
        self.assertGreater(e0, 0.0)
        self.assertEqual(ek[0], 0.0)
        for i in range(1, len(et)):
            self.assertLessEqual(et[i], et[i - 1] + 1e-9 * e0, f"energy rose at sample {i}")
        peak = max(ek)
        ipeak = int(np.argmax(ek))
        win = 30  # samples of 10 steps
        env = [max(ek[i:i + win]) for i in range(ipeak, len(ek) - win + 1, win)]
        env = [e for e in env if e > 1e-9 * peak]
        self.assertGreaterEqual(len(env), 3, env)
        for a, b in zip(env, env[1:]):
            self.assertLess(b, a, f"KE envelope not decreasing: {env}")
        self.assertLess(ek[-1], 1e-3 * peak)
        self.assertLess(et[-1], 1e-2 * e0)
        rc = self.run_ok(pack_deck(damping=""))
        thc = rc.thermo()
        self.assertEqual(thc["v_et"][0], e0)
        wobble = max(abs(e - e0) for e in thc["v_et"])
        self.assertLess(wobble, 1e-2 * e0, "undamped control should conserve energy")
        mean_tail = sum(thc["v_ek"][-win:]) / win
        self.assertGreater(mean_tail, 0.25 * max(thc["v_ek"]))

    def test_gamma_zero_bitwise(self):
        """gamma 0 0 leaves every bit of the trajectory unchanged; gamma_l =
        1e-9 does not (so the comparison is sensitive)."""
        dump = ("dump o all custom 100 out.dump id x y z vx vy vz omegax omegay omegaz\n"
                + FMT.format(id="o"))
        texts = {}
        for key, damp in (("none", ""), ("zero", "fix d all damping/cundall 0 0"),
                          ("zero_scaled", "fix d all damping/cundall 0 0 scale 1 0.5"),
                          ("tiny", "fix d all damping/cundall 1e-9 0")):
            r = self.run_ok(pack_deck(damping=damp, nsteps=500, every=100, dump=dump))
            with open(os.path.join(r.cwd, "out.dump")) as f:
                texts[key] = f.read()
        self.assertGreater(len(texts["none"]), 1000)
        self.assertEqual(texts["none"], texts["zero"])
        self.assertEqual(texts["none"], texts["zero_scaled"])
        self.assertNotEqual(texts["none"], texts["tiny"])

    def test_mpi_ranks_newton(self):
        """Same trajectory on 1 and 2 ranks, newton on and off.
        While the packing still moves (step 500: KE ~1e-6 of its peak, speeds
        ~1e-3 of the peak speed, far above round-off) states agree to
        round-off: positions within 1e-11 (box-scale lengths ~10, so ~1e-12
        relative), velocities and angular velocities within 1e-9 of the peak
        rms speed sqrt(2 KE_peak / M). Once the packing
        is at rest, F_k v_k is itself round-off, so sign(F_k v_k), which is
        discontinuous, can differ between decompositions; each flip moves an
        atom by ~2 g |F_k| dt^2/m with a residual |F_k| that is tiny, so at
        step 1000 the positions are only required to agree within 1e-6 of the
        2 % compression displacement (~0.12)."""
        dump = ("dump o all custom 500 out.dump id mass x y z vx vy vz omegax omegay omegaz\n"
                + FMT.format(id="o"))
        # create_atoms numbers atoms per rank: build the packing once, serially,
        # so that IDs (and the ID-based diameters) are the same in every run
        d0 = workdir("damping-data")
        self.addCleanup(cleanup, d0)
        data = os.path.join(d0, "pack.data")
        self.run_ok("units lj\natom_style sphere\nboundary f f f\n" + PACK_BUILD
                    + f"write_data {data}\n")
        runs = {}
        for np_ in (1, 2):
            for newton in ("on", "off"):
                r = self.run_ok(pack_deck(newton=newton, nsteps=1000, every=10, dump=dump,
                                          build=f"read_data {data}"), np=np_)
                if (np_, newton) == (1, "on"):
                    ke_peak = max(r.thermo()["v_ek"])
                if np_ == 2:
                    self.assertIn("1 by 1 by 2", r.out)
                runs[(np_, newton)] = {fr.step: fr for fr in
                                       readers.read_dump(os.path.join(r.cwd, "out.dump"))}
        ref = runs[(1, "on")]
        self.assertEqual(sorted(ref), [0, 500, 1000])
        cols = ref[500].columns
        ix = [cols.index(c) for c in ("x", "y", "z")]
        iv = [cols.index(c) for c in ("vx", "vy", "vz", "omegax", "omegay", "omegaz")]
        mtot = sum(row[cols.index("mass")] for row in ref[0].rows().values())
        vmax = math.sqrt(2.0 * ke_peak / mtot)
        self.assertGreater(vmax, 0.1)
        rows0, rows1000 = ref[0].rows(), ref[1000].rows()
        disp = max(abs(rows1000[a][k] - rows0[a][k]) for a in rows0 for k in ix)
        self.assertGreater(disp, 0.05)
        for key, fr in runs.items():
            for step, xtol, vtol in ((500, 1e-11, 1e-9), (1000, 1e-6 * disp, None)):
                a_rows, b_rows = ref[step].rows(), fr[step].rows()
                self.assertEqual(set(a_rows), set(b_rows), key)
                for aid, row in a_rows.items():
                    for k in ix:
                        dx = abs(row[k] - b_rows[aid][k])
                        self.assertLess(dx, xtol, (key, step, aid, cols[k]))
                    if vtol is not None:
                        for k in iv:
                            self.assertLess(abs(row[k] - b_rows[aid][k]), vtol * vmax,
                                            (key, step, aid, cols[k]))


# ---------------------------------------------------------------------------
class TestMinimize(Base):
    def test_min_post_force(self):
        """During minimisation velocities are frozen: with v = (1, -1, 0) and
        the added force (2, 2, 2), min_setup/min_post_force give forces
        (2(1-g), 2(1+g), 2) (sign(0) = 0 on z) at every minimiser step."""
        g = 0.25
        base = single_deck() + """
create_atoms 1 single 10 10 10 units box
set atom 1 diameter 1.0 density 1.0
pair_style zero 1.0
pair_coeff * *
velocity all set 1.0 -1.0 0.0
fix a all addforce 2.0 2.0 2.0
fix_modify a energy yes
{damp}
dump o all custom 1 out.dump id fx fy fz
{fmt}
min_modify dmax 0.01
minimize 0.0 0.0 5 50
"""
        for damp, expect in ((f"fix d all damping/cundall {g} 0.1", (2 * (1 - g), 2 * (1 + g), 2.0)),
                             ("", (2.0, 2.0, 2.0))):
            r = self.run_ok(base.format(damp=damp, fmt=FMT.format(id="o")))
            self.assertIn("Minimization stats", r.out)
            frames = readers.read_dump(os.path.join(r.cwd, "out.dump"))
            self.assertGreaterEqual(len(frames), 2)
            for fr in frames:
                got = [col(fr, 1, c) for c in ("fx", "fy", "fz")]
                for a, b in zip(got, expect):
                    self.assertAlmostEqual(a, b, places=12, msg=f"{damp}: step {fr.step}")


# ---------------------------------------------------------------------------
class TestErrors(Base):
    def check_error(self, fixline, pattern, style="sphere", pre="", post="run 0", np=1):
        deck = single_deck(style, ntypes=2) + f"""
create_atoms 1 single 10 10 10 units box
pair_style zero 1.0
pair_coeff * *
{pre}
{fixline}
{post}
"""
        r = run_text(deck, np=np)
        self.addCleanup(cleanup, r.cwd)
        self.assertEqual(r.rc, 1, f"expected a clean LAMMPS error, rc={r.rc}\n{r.out[-2000:]}"
                         f"\n{r.err[-2000:]}")
        msg = r.error_message()
        self.assertIn(pattern, msg, r.out[-2000:])
        self.assertNotIn("Segmentation", r.out + r.err)
        return msg

    # the argument errors of one rank are rows of tests/reliability/bad_inputs.tsv

    def test_error_under_mpi(self):
        self.check_error("fix d all damping/cundall 0.5 0.5 scale v_e",
                         "is not atom-style", pre="variable e equal 0.5", np=2)


if __name__ == "__main__":
    unittest.main(verbosity=2)
