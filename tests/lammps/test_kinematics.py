#!/usr/bin/python3
# BONDGRAN - the shear springs see every motion of the atoms (issue 14): two
# bonded spheres in a periodic cell that only the cell moves (fix deform remap x,
# a barostat's dilation, displace_atoms; no time integration), against the law
# integrated step by step from the affine motion the cell imposes.
# SPDX-License-Identifier: GPL-2.0-only
import math
import os
import unittest

from bondgran.testing import TestCase

E = 5.0e9
RATIO = 1.0 / 3.0
RA, RB = 0.5, 0.8
DT = 2.1e-4


def kn_of(Ra, Rb):
    return 2 * E * Ra * Rb / (Ra + Rb)


def cell_matrix(row):
    """Columns a, b, c of LAMMPS' (restricted triclinic) cell."""
    lx, ly, lz = row["Lx"], row["Ly"], row["Lz"]
    xy, xz, yz = row["Xy"], row["Xz"], row["Yz"]
    return [[lx, xy, xz], [0.0, ly, yz], [0.0, 0.0, lz]]


def matvec(h, v):
    return [sum(h[i][k] * v[k] for k in range(3)) for i in range(3)]


def solve_upper(h, v):
    """h^-1 v for the upper-triangular cell matrix."""
    z = v[2] / h[2][2]
    y = (v[1] - h[1][2] * z) / h[1][1]
    x = (v[0] - h[0][1] * y - h[0][2] * z) / h[0][0]
    return [x, y, z]


def minimum_image(row, d):
    h = cell_matrix(row)
    s = solve_upper(h, d)
    s = [c - round(c) for c in s]
    return matvec(h, s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def law_replica(branches, d0):
    """Normal and shear force on atom 1 after each evaluation of the branch
    vectors (atom 1 - atom 2), as bondgran_law.h integrates them: Fn = kn (d0 - D),
    Fs <- rot(Fs) - ks dUs with dUs the tangential part of the change of the
    branch vector (no spins here), rot = projection onto the new contact plane
    keeping the magnitude."""
    kn = kn_of(RA, RB)
    ks = RATIO * kn
    fs = [0.0, 0.0, 0.0]
    prev = None
    out = []
    for d in branches:
        D = math.sqrt(dot(d, d))
        n = [c / D for c in d]
        mag2 = dot(fs, fs)
        if mag2 > 0.0:
            fsn = dot(fs, n)
            fs = [fs[k] - fsn * n[k] for k in range(3)]
            s = math.sqrt(mag2 / dot(fs, fs))
            fs = [c * s for c in fs]
        if prev is not None:
            u = [d[k] - prev[k] for k in range(3)]
            un = dot(u, n)
            fs = [fs[k] - ks * (u[k] - un * n[k]) for k in range(3)]
        prev = d
        fn = kn * (d0 - D)
        out.append((fn, n, list(fs)))
    return out


def deck(a_pos, b_pos, box, tilt, motion, nsteps, restart_at=None, newton="on",
         extra_setup="", procs=None):
    """Two touching spheres bonded in a periodic cell; thermo every step with the
    cell, both positions and the forces on atom 1 (at full precision)."""
    lo, hi = box
    tri = "" if tilt is None else f" {tilt[0]} {tilt[1]} {tilt[2]}"
    region = f"region box prism {lo[0]} {hi[0]} {lo[1]} {hi[1]} {lo[2]} {hi[2]}{tri}" \
        if tilt is not None else \
        f"region box block {lo[0]} {hi[0]} {lo[1]} {hi[1]} {lo[2]} {hi[2]}"
    txt = f"""
units si
atom_style sphere
atom_modify map array
boundary p p p
newton {newton}
comm_modify vel yes
{"processors " + procs if procs else ""}
{region}
create_box 1 box
create_atoms 1 single {a_pos[0]!r} {a_pos[1]!r} {a_pos[2]!r}
create_atoms 1 single {b_pos[0]!r} {b_pos[1]!r} {b_pos[2]!r} remap yes
set atom 1 diameter {2 * RA}
set atom 2 diameter {2 * RB}
set atom * density 2650
pair_style bondgran
pair_coeff * * {E} {RATIO} 1e12 1e12 18 18
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
bondgran/create all gamma 1.01
{extra_setup}
timestep {DT}
variable f1x equal fx[1]
variable f1y equal fy[1]
variable f1z equal fz[1]
variable x1 equal x[1]
variable y1 equal y[1]
variable z1 equal z[1]
variable x2 equal x[2]
variable y2 equal y[2]
variable z2 equal z[2]
thermo_style custom step lx ly lz xy xz yz v_x1 v_y1 v_z1 v_x2 v_y2 v_z2 v_f1x v_f1y v_f1z
thermo_modify format float %.17g
thermo 1
{motion}
"""
    if restart_at is None:
        txt += f"run {nsteps}\n"
    else:
        txt += f"run {restart_at}\nwrite_restart state.restart\n"
    return txt


def rows_of(table):
    cols = {k: v.tolist() for k, v in table.items()}
    return [{k: v[i] for k, v in cols.items()} for i in range(table.nrows)]


def branch_of(row):
    d = [row["v_x1"] - row["v_x2"], row["v_y1"] - row["v_y2"], row["v_z1"] - row["v_z2"]]
    return minimum_image(row, d)


class AffineCell(TestCase):
    """Forces on atom 1 at output row n come from the positions of row n-1 (fix
    deform moves the atoms at the end of each step, after the forces)."""

    def check_rows(self, rows, d0, affine=True, tol=1e-9):
        # the law along the branch vectors LAMMPS' positions give ...
        branches = [branch_of(r) for r in rows]
        # ... and along the affine map of the cell, H_k H_0^-1 d_0 (exact kinematics)
        h0 = cell_matrix(rows[0])
        s0 = solve_upper(h0, branches[0])
        affine_br = [matvec(cell_matrix(r), s0) for r in rows]
        for d, da in zip(branches, affine_br):
            if affine:
                self.assertLess(max(abs(d[k] - da[k]) for k in range(3)), 1e-11)
        # evaluation k (k >= 1) sees the positions of row k-1; evaluation 0 is
        # the setup pass (no increment) at row 0
        seq = [branches[0]] + branches[:-1]
        rep = law_replica(seq, d0)
        rep_affine = law_replica([affine_br[0]] + affine_br[:-1], d0) if affine else rep
        kn = kn_of(RA, RB)
        worst = 0.0
        for r, (fn, n, fs), (fna, na, fsa) in zip(rows, rep, rep_affine):
            f = [r["v_f1x"], r["v_f1y"], r["v_f1z"]]
            want = [fn * n[k] + fs[k] for k in range(3)]
            wanta = [fna * na[k] + fsa[k] for k in range(3)]
            # absolute floor: the rounding of d0 - D (D from printed positions
            # against LAMMPS' own), a few D eps, far below 1e-14 m
            scale = math.sqrt(dot(want, want)) + kn * 1e-14 / tol
            err = max(abs(f[k] - want[k]) for k in range(3)) / scale
            erra = max(abs(f[k] - wanta[k]) for k in range(3)) / scale
            worst = max(worst, err, erra)
        self.assertLess(worst, tol, f"worst relative force error {worst:g}")
        # the shear spring is really loaded: |Fs| / Fn = ks / kn to first order
        fn, n, fs = rep[-1]
        return fn, math.sqrt(dot(fs, fs)), kn

    def test_axial_shortening_45_degrees_as_yade(self):
        # the case: R 0.5 and 0.8 touching, centre line at 45 deg in x-z,
        # fix deform z trate -0.02 remap x for 1000 steps, no integration
        c = (RA + RB) / math.sqrt(2.0)
        a = (5.0, 5.0, 5.0)
        b = (5.0 - c, 5.0, 5.0 - c)
        r = self.run_ok(deck(a, b, ((0, 0, 0), (10, 10, 10)), None,
                             "fix d all deform 1 z trate -0.02 remap x", 1000),
                        name="kin-axial")
        rows = rows_of(r.thermo())
        self.assertEqual(len(rows), 1001)
        fn, fs, kn = self.check_rows(rows, RA + RB)
        # YADE JCFpm on the same two spheres: 8.37 MN and 2.80 MN (ratio 0.3345)
        self.assertAlmostEqual(fn / 1e6, 8.37, delta=0.01)
        self.assertAlmostEqual(fs / 1e6, 2.80, delta=0.01)
        self.assertAlmostEqual(fs / fn, 0.3345, delta=0.001)
        # and to first order in the strain, ks / kn
        eps = 1.0 - math.exp(-0.02 * DT * 999)
        self.assertAlmostEqual(fs / fn, RATIO, delta=2 * eps)

    def test_triclinic_shear_across_periodic_boundary_two_ranks(self):
        # arbitrary orientation, the pair straddling the periodic x and z
        # boundaries of a tilted cell under simple shear (xz erate) and axial
        # shortening, on 2 ranks with newton off and on
        u = [0.61, -0.47, 0.64]    # no symmetry with the cell axes
        un = math.sqrt(dot(u, u))
        u = [c / un for c in u]
        a = (0.2, 3.0, 0.3)
        b = tuple(a[k] - (RA + RB) * u[k] for k in range(3))
        self.assertTrue(any(c < 0 for c in b))    # across a boundary
        motion = "fix d all deform 1 xz erate 0.05 z trate -0.02 y trate 0.01 remap x"
        for newton in ("off", "on"):
            r = self.run_ok(deck(a, b, ((0, 0, 0), (8, 8, 8)), (0.5, 0.3, -0.4), motion, 600,
                                 newton=newton, procs="2 1 1"),
                            np=2, name="kin-tri")
            rows = rows_of(r.thermo())
            fn, fs, kn = self.check_rows(rows, RA + RB)
            self.assertGreater(fs, 0.05 * fn)    # the shear spring is loaded

    def test_every_deform_style_with_remap_x(self):
        # each style of fix deform that changes the cell, remap x: affine motion
        a = (0.2, 3.0, 0.3)
        u = [0.61, -0.47, 0.64]
        un = math.sqrt(dot(u, u))
        b = tuple(a[k] - (RA + RB) * u[k] / un for k in range(3))
        styles = ["x final -0.05 8.1", "y scale 0.995", "z vel -0.02", "x delta 0.0 -0.03",
                  "z wiggle 0.02 0.05", "xz delta 0.05", "xy vel 0.03", "yz erate -0.02",
                  "x erate -0.01 y trate 0.005"]
        for style in styles:
            r = self.run_ok(deck(a, b, ((0, 0, 0), (8, 8, 8)), (0.2, -0.1, 0.3),
                                 f"fix d all deform 1 {style} remap x", 200),
                            name="kin-style")
            rows = rows_of(r.thermo())
            fn, fs, kn = self.check_rows(rows, RA + RB)
            self.assertGreater(fs, 1e-3 * abs(fn) + 1.0, style)

    def test_remap_none_moves_only_periodic_images(self):
        # remap none: the atoms stay where they are; a pair bonded across the
        # periodic boundary is still strained through its image, as LAMMPS' own
        # positions say (the law along the positions, not the affine map)
        a = (0.2, 3.0, 0.3)
        u = [0.61, -0.47, 0.64]
        un = math.sqrt(dot(u, u))
        b = tuple(a[k] - (RA + RB) * u[k] / un for k in range(3))
        r = self.run_ok(deck(a, b, ((0, 0, 0), (8, 8, 8)), (0.2, -0.1, 0.3),
                             "fix d all deform 1 xz erate 0.05 z trate -0.02 remap none", 300),
                        name="kin-none")
        rows = rows_of(r.thermo())
        fn, fs, kn = self.check_rows(rows, RA + RB, affine=False)
        self.assertGreater(fs, 1.0)

    def test_barostat_dilation_loads_shear(self):
        # press/berendsen dilate all rescales the cell and the atoms affinely
        a = (3.0, 3.0, 3.0)
        u = (1.0, -0.3, -1.0)
        s = (RA + RB) / math.sqrt(dot(u, u))
        b = tuple(a[k] - s * u[k] for k in range(3))
        motion = ("fix p all press/berendsen x 1e8 1e8 0.01 z -1e7 -1e7 0.02 couple none "
                  "modulus 1e10 dilate all")
        r = self.run_ok(deck(a, b, ((0, 0, 0), (6, 6, 6)), None, motion, 400), name="kin-baro")
        rows = rows_of(r.thermo())
        self.assertNotEqual(rows[-1]["Lx"], rows[0]["Lx"])
        self.assertNotEqual(rows[-1]["Lz"], rows[0]["Lz"])
        fn, fs, kn = self.check_rows(rows, RA + RB)
        self.assertGreater(fs, 1e-3 * abs(fn))

    def test_restart_continues_bit_for_bit(self):
        c = (RA + RB) / math.sqrt(2.0)
        a = (5.0, 5.0, 5.0)
        b = (5.0 - c, 5.0, 5.0 - c)
        box = ((0, 0, 0), (10, 10, 10))
        motion = "fix d all deform 1 z trate -0.02 remap x"
        full = self.run_ok(deck(a, b, box, None, motion, 600), name="kin-full")
        rows_full = rows_of(full.thermo())
        first = self.run_ok(deck(a, b, box, None, motion, None, restart_at=300), name="kin-r1")
        cont = f"""
read_restart {os.path.join(first.cwd, 'state.restart')}
comm_modify vel yes
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
timestep {DT}
variable f1x equal fx[1]
variable f1y equal fy[1]
variable f1z equal fz[1]
thermo_style custom step v_f1x v_f1y v_f1z
thermo_modify format float %.17g
thermo 1
fix d all deform 1 z trate -0.02 remap x
run 300
"""
        second = self.run_ok(cont, name="kin-r2")
        rows2 = rows_of(second.thermo())
        # fix deform's trate restarts from the box it finds: the same rate, and
        # the continued run's later rows agree with the uninterrupted run
        # (the box of row 300 + k is exp(-0.02 (300 + k) dt) L0 in both, up to
        # the rounding of the two products)
        for k in (1, 100, 300):
            f2 = [rows2[k]["v_f1x"], rows2[k]["v_f1y"], rows2[k]["v_f1z"]]
            f1 = [rows_full[300 + k]["v_f1x"], rows_full[300 + k]["v_f1y"],
                  rows_full[300 + k]["v_f1z"]]
            scale = math.sqrt(dot(f1, f1))
            self.assertLess(max(abs(f1[i] - f2[i]) for i in range(3)) / scale, 1e-9, (k, f1, f2))

    def test_displace_atoms_loads_shear(self):
        # a tangential displacement imposed between runs is a shear increment
        c = (RA + RB)
        a = (5.0, 5.0, 5.0)
        b = (5.0 - c, 5.0, 5.0)
        delta = 1e-4
        txt = deck(a, b, ((0, 0, 0), (10, 10, 10)), None, "", 5)
        txt += f"displace_atoms all move 0 0 0\ngroup one id 1\ndisplace_atoms one move 0 {delta} 0\nrun 1\n"
        r = self.run_ok(txt, name="kin-disp")
        row = rows_of(r.thermo())[-1]
        kn = kn_of(RA, RB)
        ks = RATIO * kn
        # a moved by delta along y (tangential): Fs = -ks delta along y, to first order
        # in delta / D (the normal turns by delta / D); the normal force stays
        self.assertAlmostEqual(row["v_f1y"] / (-ks * delta), 1.0, delta=2 * delta / c)
        D = math.hypot(c, delta)
        fn = kn * (c - D)
        self.assertLess(abs(row["v_f1x"] - fn * c / D), 1e-3 * ks * delta)


if __name__ == "__main__":
    unittest.main(verbosity=2)
