# BONDGRAN: fix bondgran/fracture, events against the analytic packing of
# fracture_decks.py, decomposition/newton independence, restart, kill safety
# SPDX-License-Identifier: GPL-2.0-only
import math
import os
import signal
import subprocess
import time
import unittest

import fracture_decks as fd
from bondgran import paths, readers
from bondgran.run import MPI_ENV, cleanup, deck_text, run_text, workdir

FIX = "fix fr all bondgran/fracture {n} events.txt {kw}"
DUMP_LINKS = ("group links id {ids}\n"
              "dump dl links custom 1 links.txt id x y z\n"
              "dump_modify dl format float %.17g\n")


def link_ids(expect):
    ids = []
    for e in expect:
        ids += [e["id1"], e["id2"]]
    return " ".join(str(i) for i in ids)


def run_ok(tc, deck, np=1, name="fracture", **kw):
    r = run_text(deck, np=np, name=name, **kw)
    tc.assertEqual(r.rc, 0, f"lmp failed:\n{r.out[-3000:]}\n{r.err[-3000:]}")
    return r


def events_of(cwd, fname="events.txt"):
    return fd.read_events(os.path.join(cwd, fname))


def assert_same_events(tc, rows_a, rows_b, what):
    tc.assertEqual([r[0:1] + r[2:5] for r in rows_a], [r[0:1] + r[2:5] for r in rows_b],
                   f"{what}: step/ids/mode differ")
    for a, b in zip(rows_a, rows_b):
        for k in (1,) + tuple(range(5, 15)):
            tc.assertTrue(math.isclose(a[k], b[k], rel_tol=1e-8, abs_tol=1e-14),
                          f"{what}: column {k} differs: {a} vs {b}")


class FractureDeckDesign(unittest.TestCase):
    """The properties of the scripted packing (fracture_decks.py) that the
    expectations below rest on."""

    def test_only_neighbours_bond(self):
        atoms, _ = fd.chain_layout()
        for a in atoms:
            for b in atoms:
                if a[0] >= b[0]:
                    continue
                d = math.hypot(a[3] - b[3], a[4] - b[4])
                bonded = d < 1.01 * (a[2] + b[2])
                neighbours = abs(a[0] - b[0]) == 1 and a[4] == b[4]
                self.assertEqual(bonded, neighbours, (a, b))

    def test_ruptures_inside_run_and_both_halves(self):
        _, expect = fd.chain_layout()
        steps = [e["step"] for e in expect if e["kind"] == "chain"]
        self.assertTrue(all(0 < s < 0.9 * fd.STEPS for s in steps))
        self.assertTrue(any(s < fd.STEPS / 2 for s in steps))
        self.assertTrue(any(s > fd.STEPS / 2 for s in steps))
        tanphi = math.tan(math.radians(fd.PHI))
        for e in (x for x in expect if x["kind"] == "shear"):
            t = fd.C * e["A"] / (e["ks"] * fd.VS + e["sign"] * e["kn"] * fd.VN * tanphi)
            self.assertLess(t / fd.DT, fd.STEPS)
            # the opening pair stays below the tensile limit until it shears
            self.assertLess(e["kn"] * fd.VN * t, fd.T * e["A"])


class FractureEvents(unittest.TestCase):
    """One run of the scripted packing: every expected event, nothing else."""

    @classmethod
    def setUpClass(cls):
        cls.atoms, cls.expect = fd.chain_layout()
        fixes = (FIX.format(n=10, kw="") + "\n"
                 + "fix frc2 chain2 bondgran/fracture 100 events_chain2.txt\n"
                 + "fix frsb sb1 bondgran/fracture 7 events_sb1.txt header no\n"
                 + DUMP_LINKS.format(ids=link_ids(cls.expect))
                 + f"dump pa all custom {fd.STEPS} peratom.txt id f_fr[1] f_fr[2] f_fr[3] f_fr[4]")
        deck = fd.deck(fixes=fixes, extra="thermo 10")
        cls.r = run_text(deck, np=1, name="fracture-events")
        cls.cwd = cls.r.cwd

    @classmethod
    def tearDownClass(cls):
        cleanup(cls.cwd)

    def setUp(self):
        self.assertEqual(self.r.rc, 0, self.r.out[-3000:] + self.r.err[-3000:])
        self.head, self.rows, self.text = events_of(self.cwd)
        self.links = {}
        for fr in readers.read_dump(os.path.join(self.cwd, "links.txt")):
            self.links[fr.step] = {i: v[1:4] for i, v in fr.rows().items()}

    def test_header(self):
        self.assertEqual(self.head[0], "# bondgran/fracture events, fix fr group all, units si")
        self.assertEqual(self.head[1],
                         "# columns: step time id1 id2 mode x y z nx ny nz fn fs d0 energy")
        self.assertTrue(self.head[2].startswith("# mode 1 = tensile, 2 = shear;"))
        self.assertEqual(len(self.head), 3)
        self.assertTrue(self.text.endswith("\n"))

    def test_exactly_the_expected_bonds(self):
        got = sorted((r[2], r[3], r[4]) for r in self.rows)
        want = sorted((e["id1"], e["id2"], e["mode"]) for e in self.expect)
        self.assertEqual(got, want)
        # sorted by step then ids
        keys = [(r[0], r[2], r[3]) for r in self.rows]
        self.assertEqual(keys, sorted(keys))

    def _row(self, e):
        rows = [r for r in self.rows if r[2] == e["id1"] and r[3] == e["id2"]]
        self.assertEqual(len(rows), 1)
        return rows[0]

    def test_tensile_chain_events(self):
        for e in (x for x in self.expect if x["kind"] == "chain"):
            r = self._row(e)
            step, t = r[0], r[1]
            x, n, fn, fs, d0, energy = r[5:8], r[8:11], r[11], r[12], r[13], r[14]
            self.assertAlmostEqual(t, step * fd.DT, delta=1e-6 * fd.DT)
            # quasi-static rupture time; dynamic overshoot of the end impact is
            # bounded by the impedance sqrt(kn m) times the chain compliance
            radii = fd.chain_radii(e["ids"].index(e["id1"]) + 1)
            mmax = 4.0 / 3.0 * math.pi * max(radii) ** 3 * fd.RHO
            knmax = max(fd.kn(a, b) for a, b in zip(radii, radii[1:]))
            compliance = sum(1.0 / fd.kn(a, b) for a, b in zip(radii, radii[1:]))
            slack = math.sqrt(knmax * mmax) * compliance / fd.DT
            self.assertLess(abs(step - e["step"]), slack, f"chain {e['chain']}: step {step}")
            # just past the elastic limit: fn in (tA, tA + kn * 2v * dt]
            self.assertGreater(fn, e["ft"])
            self.assertLessEqual(fn - e["ft"], e["kn"] * 2 * e["v"] * fd.DT)
            self.assertLess(fs, 1e-9 * fn)
            self.assertAlmostEqual(d0, e["d0"], delta=1e-15)
            self.assertTrue(math.isclose(energy, fn * fn / (2 * e["kn"]), rel_tol=1e-9))
            # geometry at the rupture step from the per-step dump of the link atoms
            xa, xb = self.links[step][e["id1"]], self.links[step][e["id2"]]
            dvec = [xb[k] - xa[k] for k in range(3)]
            dist = math.sqrt(sum(c * c for c in dvec))
            for k in range(3):
                self.assertAlmostEqual(x[k], xa[k] + dvec[k] * e["ra"] / (e["ra"] + e["rb"]),
                                       delta=1e-12)
                self.assertAlmostEqual(n[k], -dvec[k] / dist, delta=1e-12)
            self.assertTrue(math.isclose(fn, e["kn"] * (dist - e["d0"]), rel_tol=1e-6))
            # the step before, the bond was still within the elastic limit
            xa0, xb0 = self.links[step - 1][e["id1"]], self.links[step - 1][e["id2"]]
            dist0 = math.sqrt(sum((xb0[k] - xa0[k]) ** 2 for k in range(3)))
            self.assertLessEqual(e["kn"] * (dist0 - e["d0"]), e["ft"] * (1 + 1e-9))

    def test_shear_events_on_mohr_coulomb_line(self):
        tanphi = math.tan(math.radians(fd.PHI))
        for e in (x for x in self.expect if x["kind"] == "shear"):
            r = self._row(e)
            step = r[0]
            x, n, fn, fs, d0, energy = r[5:8], r[8:11], r[11], r[12], r[13], r[14]
            # both atoms are kinematic: positions are exact
            t = step * fd.DT
            b = (e["d0"] + e["sign"] * fd.VN * t, e["y"] + fd.VS * t)
            a = (0.0, e["y"])
            dvec = (b[0] - a[0], b[1] - a[1])
            dist = math.hypot(*dvec)
            self.assertAlmostEqual(d0, e["d0"], delta=1e-15)
            self.assertAlmostEqual(x[0], 0.5 * dvec[0], delta=1e-12)
            self.assertAlmostEqual(x[1], e["y"] + 0.5 * dvec[1], delta=1e-12)
            self.assertAlmostEqual(x[2], 0.0, delta=1e-15)
            self.assertAlmostEqual(n[0], -dvec[0] / dist, delta=1e-9)
            self.assertAlmostEqual(n[1], -dvec[1] / dist, delta=1e-9)
            fn_signed = e["kn"] * (e["d0"] - dist)      # compression positive
            self.assertTrue(math.isclose(fn, abs(fn_signed), rel_tol=1e-6), (fn, fn_signed))
            self.assertEqual(fn_signed > 0, e["sign"] < 0)
            # past the Mohr-Coulomb line by at most one step's growth of fs
            # (ks VS dt) plus the loss of strength (kn VN dt tan phi) in tension
            fsmax = fd.C * e["A"] + fn_signed * tanphi
            over = fs - fsmax
            self.assertGreater(over, 0.0)
            self.assertLessEqual(over, e["ks"] * fd.VS * fd.DT + e["kn"] * fd.VN * fd.DT * tanphi)
            # fs ~ ks VS t and fn ~ -sign kn VN t: t* = cA / (ks VS + sign kn VN tan phi)
            tstar = fd.C * e["A"] / (e["ks"] * fd.VS + e["sign"] * e["kn"] * fd.VN * tanphi)
            self.assertLess(abs(step - tstar / fd.DT), 0.01 * tstar / fd.DT)
            # energy released: all of it when the pair opens (tension); in
            # compression the pair keeps the bond's normal force (its reference
            # distance d0) and slides at the residual friction (10 deg), so only
            # the shear energy above Fn tan(phi_r) is released
            if fn_signed <= 0:
                released = fn * fn / (2 * e["kn"]) + fs * fs / (2 * e["ks"])
            else:
                fres = min(fs, fn * math.tan(math.radians(10.0)))
                released = (fs * fs - fres * fres) / (2 * e["ks"])
            self.assertTrue(math.isclose(energy, released, rel_tol=1e-9), (energy, released))

    def test_global_counters(self):
        th = self.r.thermo()
        ntot = len(self.rows)
        nshear = sum(1 for r in self.rows if r[4] == 2)
        self.assertEqual(th["f_fr[1]"][-1], ntot)
        self.assertEqual(th["f_fr[2]"][-1], ntot - nshear)
        self.assertEqual(th["f_fr[3]"][-1], nshear)
        nbonds0 = th["f_fr[4]"][0]
        # 4 chains of 9 bonds, 2 pairs
        self.assertEqual(nbonds0, len(fd.CHAINS) * (fd.NCHAIN - 1) + len(fd.SHEAR))
        self.assertEqual(th["f_fr[4]"][-1], nbonds0 - ntot)
        # thermo every 10 = N: [1] counts every event up to the step, [5]/[6]
        # the events of (step-10, step]
        for k, s in enumerate(th["Step"]):
            s = int(s)
            self.assertEqual(th["f_fr[1]"][k], sum(1 for r in self.rows if r[0] <= s))
            self.assertEqual(th["f_fr[4]"][k], nbonds0 - th["f_fr[1]"][k])
            inter = [r for r in self.rows if s - 10 < r[0] <= s]
            self.assertEqual(th["f_fr[5]"][k], len(inter), f"step {s}")
            self.assertEqual(th["f_fr[6]"][k], sum(1 for r in inter if r[4] == 2))
        self.assertEqual(sum(th["f_fr[5]"]), ntot)

    def test_peratom(self):
        frames = readers.read_dump(os.path.join(self.cwd, "peratom.txt"))
        self.assertEqual([f.step for f in frames], [0, fd.STEPS])
        rows0, rows = frames[0].rows(), frames[-1].rows()
        self.assertEqual(frames[-1].columns, ["id", "f_fr[1]", "f_fr[2]", "f_fr[3]", "f_fr[4]"])
        broken_t = {}
        broken_s = {}
        for r in self.rows:
            d = broken_t if r[4] == 1 else broken_s
            for i in (r[2], r[3]):
                d[i] = d.get(i, 0) + 1
        total = 0.0
        for i, v in rows.items():
            intact0 = rows0[i][1]
            nt, ns = broken_t.get(i, 0), broken_s.get(i, 0)
            self.assertEqual(v[2], nt, f"atom {i}")
            self.assertEqual(v[3], ns, f"atom {i}")
            self.assertEqual(v[1], intact0 - nt - ns, f"atom {i}")
            self.assertAlmostEqual(v[4], (nt + ns) / intact0 if intact0 else 0.0, delta=1e-15)
            self.assertEqual(rows0[i][2] + rows0[i][3] + rows0[i][4], 0.0)
            total += v[2] + v[3]
        self.assertEqual(total, 2 * len(self.rows))
        # chain ends 1 bond, interior 2, shear atoms 1
        for e in self.expect:
            for i in e["ids"]:
                want = 1 if (e["kind"] == "shear" or i in (e["ids"][0], e["ids"][-1])) else 2
                self.assertEqual(rows0[i][1], want, f"atom {i}")
        self.assertEqual(rows[5][4], 0.5)   # chain 0 link atom: 1 broken of 2

    def test_group_filter(self):
        head, rows, _ = events_of(self.cwd, "events_chain2.txt")
        self.assertEqual(head[0], "# bondgran/fracture events, fix frc2 group chain2, units si")
        e = [x for x in self.expect if x["kind"] == "chain" and x["chain"] == 2][0]
        self.assertEqual([(r[2], r[3]) for r in rows], [(e["id1"], e["id2"])])
        mine = [r for r in self.rows if r[2] == e["id1"]]
        assert_same_events(self, rows, mine, "group chain2")
        # one atom of the pair in the group suffices; header no: no comment lines
        head, rows, _ = events_of(self.cwd, "events_sb1.txt")
        self.assertEqual(head, [])
        self.assertEqual([(r[2], r[3], r[4]) for r in rows], [(43, 44, 2)])


class FractureDecomposition(unittest.TestCase):
    """Same events for 1 and 2 ranks, newton on and off."""

    def test_ranks_and_newton(self):
        base = None
        for np, newton in ((1, "on"), (2, "on"), (2, "off"), (1, "off")):
            r = run_ok(self, fd.deck(fixes=FIX.format(n=50, kw=""), newton=newton), np=np,
                       name=f"fracture-np{np}-{newton}")
            _, rows, _ = events_of(r.cwd)
            self.assertEqual(len(rows), len(fd.CHAINS) + len(fd.SHEAR))
            self.assertEqual(r.thermo()["f_fr[1]"][-1], len(rows))
            if base is None:
                base = rows
            else:
                assert_same_events(self, base, rows, f"np {np} newton {newton}")
            cleanup(r.cwd)

    def test_peratom_migrates(self):
        # after the run the whole packing is shifted across the processor
        # boundary (x = 0.0125); the per-atom counts follow the atoms
        deck = fd.deck(fixes=FIX.format(n=10, kw="")
                       + f"\ndump pa all custom {fd.STEPS} pa1.txt id x f_fr[1] f_fr[2] f_fr[3] f_fr[4]",
                       tail="undump pa\n"
                       + "\n".join(f"unfix {f}" for f in fix_ids()) + "\n"
                       "displace_atoms all move 0.004 0 0 units box\n"
                       "dump pb all custom 10 pa2.txt id x f_fr[1] f_fr[2] f_fr[3] f_fr[4]\n"
                       "run 10\n")
        r = run_ok(self, deck, np=2, name="fracture-migrate")
        before = readers.read_dump(os.path.join(r.cwd, "pa1.txt"))[-1].rows()
        after = readers.read_dump(os.path.join(r.cwd, "pa2.txt"))[-1].rows()
        crossed = [i for i in before if before[i][1] < 0.0125 <= after[i][1]]
        self.assertTrue(any(before[i][3] + before[i][4] > 0 for i in crossed), crossed)
        self.assertEqual(sorted(before), sorted(after))
        for i in before:
            self.assertEqual(before[i][2:], after[i][2:], f"atom {i}")
        cleanup(r.cwd)


def fix_ids():
    ids = []
    for e in fd.chain_layout()[1]:
        if e["kind"] == "chain":
            ids += [f"ml{e['chain']}", f"mr{e['chain']}"]
        else:
            ids += [f"msa{e['pair']}", f"msb{e['pair']}"]
    return ids + ["integ"]


class FractureRestart(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.ref = run_text(fd.deck(fixes=FIX.format(n=10, kw="")), np=2,
                                 name="fracture-ref")
        _, cls.ref_rows, _ = events_of(cls.ref.cwd)
        cls.ref_thermo = cls.ref.thermo()

    @classmethod
    def tearDownClass(cls):
        cleanup(cls.ref.cwd)

    def test_restart_continues_file(self):
        half = fd.STEPS // 2
        self.assertTrue(any(r[0] <= half for r in self.ref_rows))
        self.assertTrue(any(r[0] > half for r in self.ref_rows))
        r1 = run_ok(self, fd.deck(fixes=FIX.format(n=10, kw=""), run=half,
                                  tail="write_restart restart.bin"), np=2,
                    name="fracture-restart")
        cwd = r1.cwd
        head = ["processors * 1 1"] + fd.restart_head()
        deck2 = fd.deck(fixes=FIX.format(n=10, kw="append yes")
                        + f"\ndump pa all custom {half} pa.txt id f_fr[2] f_fr[3]",
                        run=half, head=head)
        r2 = run_ok(self, deck2, np=2, cwd=cwd)
        self.assertIn("Resetting global fix info from restart file", r2.out)
        self.assertIn("Resetting peratom fix info from restart file", r2.out)
        hdr, rows, _ = events_of(cwd)
        assert_same_events(self, self.ref_rows, rows, "restarted")
        # the continuation is marked by a second header block
        self.assertEqual(sum(1 for h in hdr if h.startswith("# columns:")), 2)
        th = r2.thermo()
        for col in ("f_fr[1]", "f_fr[2]", "f_fr[3]", "f_fr[4]"):
            self.assertEqual(th[col][-1], self.ref_thermo[col][-1], col)
        self.assertEqual(th["f_fr[1]"][0], sum(1 for r in self.ref_rows if r[0] <= half))
        # per-atom broken counts came through the restart file
        frames = readers.read_dump(os.path.join(cwd, "pa.txt"))
        rows0 = frames[0].rows()
        before = [r for r in self.ref_rows if r[0] <= half]
        self.assertEqual(sum(v[1] + v[2] for v in rows0.values()), 2 * len(before))
        for r in before:
            self.assertEqual(rows0[r[2]][1 if r[4] == 1 else 2], 1.0)
        cleanup(cwd)

    def test_restart_drops_lines_past_restart_step(self):
        # a run that went on past its last restart file (as if killed later):
        # continuing from the restart file must not log those ruptures twice
        rst = 2000
        r1 = run_ok(self, fd.deck(fixes=FIX.format(n=10, kw=""), extra=f"restart {rst} rst.*"),
                    np=2, name="fracture-truncate")
        cwd = r1.cwd
        _, rows1, _ = events_of(cwd)
        later = [r for r in rows1 if r[0] > rst]
        self.assertGreater(len(later), 0)
        head = ["processors * 1 1", f"read_restart rst.{rst}"] + fd.restart_head()[1:]
        r2 = run_ok(self, fd.deck(fixes=FIX.format(n=10, kw="append yes"), run=fd.STEPS - rst,
                                  head=head), np=2, cwd=cwd)
        self.assertIn(f"removed {len(later)} event lines after restart step {rst}", r2.out)
        _, rows, text = events_of(cwd)
        assert_same_events(self, self.ref_rows, rows, "truncated and continued")
        self.assertFalse(os.path.exists(os.path.join(cwd, "events.txt.tmp")))
        cleanup(cwd)

    def test_killed_run_leaves_complete_lines(self):
        # a long run, SIGKILLed once all ruptures are in the file: the events
        # must already be on disk (flushed) while the process still runs
        cwd = workdir("fracture-kill")
        with open(os.path.join(cwd, "in.deck"), "w") as f:
            f.write(deck_text(fd.deck(fixes=FIX.format(n=10, kw=""), run=2000000)))
        env = dict(os.environ)
        env.update(MPI_ENV)
        p = subprocess.Popen([paths.lmp(), "-in", "in.deck", "-echo", "none", "-log", "none",
                              "-screen", "none"], cwd=cwd, env=env)
        path = os.path.join(cwd, "events.txt")
        want = len(fd.CHAINS) + len(fd.SHEAR)
        seen = 0
        deadline = time.time() + 120
        try:
            while time.time() < deadline and p.poll() is None:
                if os.path.exists(path):
                    with open(path) as f:
                        seen = sum(1 for ln in f if ln.strip() and not ln.startswith("#"))
                    if seen >= want:
                        break
                time.sleep(0.05)
            alive = p.poll() is None
            p.send_signal(signal.SIGKILL)
        finally:
            p.wait()
        self.assertTrue(alive, "run ended before the check (make it longer)")
        self.assertEqual(seen, want)
        _, rows, text = events_of(cwd)
        self.assertTrue(text.endswith("\n"))
        assert_same_events(self, self.ref_rows, rows, "killed run")
        cleanup(cwd)


class FractureMinimize(unittest.TestCase):
    """A bond broken during an energy minimisation is logged (the fix takes the
    events after each force evaluation: minimisation has no end_of_step)."""

    def test_bond_broken_by_minimizer_is_logged(self):
        E, ratio, t, c = 5e9, 0.333333, 4.5e6, 5e6
        R, d0 = 1.0, 2.01
        kn = E * R            # kn = 2 E Ra Rb / (Ra + Rb) for equal radii
        A = math.pi * R * R
        F = 2.0 * t * A       # a pull twice the tensile strength: no equilibrium
        dmax = 1.0e-5         # largest move of an atom per iteration [m]
        deck = f"""
units si
atom_style sphere
boundary f f f
comm_modify vel yes
region box block -10 10 -10 10 -10 10
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single {d0} 0 0
set atom * diameter {2 * R}
set atom * density 2650
pair_style bondgran
pair_coeff * * {E} {ratio} {t} {c} 18 18
neighbor 0.05 bin
neigh_modify every 1 delay 0 check yes
bondgran/create all gamma 1.01
group a id 1
group b id 2
fix fr all bondgran/fracture 1 events.txt
fix hold a setforce 0.0 0.0 0.0
fix pull b addforce {F} 0.0 0.0
# FIRE moves the atoms like damped dynamics with time step <= 10 dt
timestep 1.0e-4
min_style fire
min_modify dmax {dmax}
thermo 100
minimize 0.0 0.0 3000 3000
print "BROKEN $(f_fr[1]) TENSILE $(f_fr[2]) INTACT $(f_fr[4])"
"""
        r = run_ok(self, deck, name="fracture-min")
        try:
            self.assertIn("BROKEN 1 TENSILE 1 INTACT 0", r.out)
            _, ev, _ = events_of(r.cwd)
            self.assertEqual(len(ev), 1, ev)
            e = ev[0]
            self.assertEqual(sorted((int(e[2]), int(e[3]))), [1, 2])
            self.assertEqual(int(e[4]), 1)                 # tensile
            # the normal force just before rupture is the strength t*A, within
            # one iteration's largest stretch (kn * dmax)
            fn = e[11]
            self.assertLess(abs(fn - t * A), kn * dmax + 1e-9 * t * A, e)
        finally:
            cleanup(r.cwd)


# the argument errors of fix bondgran/fracture are rows of
# tests/reliability/bad_inputs.tsv (tests/reliability/test_bad_input.py)

if __name__ == "__main__":
    unittest.main(verbosity=2)
