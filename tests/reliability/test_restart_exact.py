#!/usr/bin/python3
# BONDGRAN reliability: restarts reproduce the uninterrupted run exactly, with
# damping on, for 1 and 2 ranks and newton on and off; across rank counts the
# damped run is chaotic and only its statistics agree.
# SPDX-License-Identifier: GPL-2.0-only
import math
import os
import unittest

import reldecks as rd
from bondgran import readers
from bondgran.run import cleanup, run_text

SPLIT = 400            # inside the first rupture cascade (ruptures before and after)
assert SPLIT % rd.NEIGH_EVERY == 0
CONFIGS = ((1, "on"), (1, "off"), (2, "on"), (2, "off"))


def run_ok(tc, deck, np, name, cwd=None):
    r = run_text(deck, np=np, name=name, cwd=cwd)
    tc.assertEqual(r.rc, 0, f"LAMMPS failed:\n{r.out[-3000:]}\n{r.err[-2000:]}")
    return r


class RestartExact(unittest.TestCase):
    """`run N; run M` and write_restart / read_restart against `run N+M`: the
    dumped positions, velocities and spins (%.17g) and the fracture log are
    identical to the bit, on the same rank count and newton setting, with the
    settings of reldecks.EXACT (no atom sorting, neighbour lists every 10 steps,
    N a multiple of 10)."""

    @classmethod
    def setUpClass(cls):
        cls.ref = {}
        for np, newton in CONFIGS:
            cls.ref[np, newton] = run_text(rd.deck(newton=newton), np=np,
                                                 name=f"rx-ref{np}{newton}")

    @classmethod
    def tearDownClass(cls):
        for r in cls.ref.values():
            cleanup(r.cwd)

    def reference(self, np, newton):
        r = self.ref[np, newton]
        self.assertEqual(r.rc, 0, r.out[-3000:] + r.err[-2000:])
        frames = rd.dump_text(os.path.join(r.cwd, "pos.dump"))
        events = rd.event_lines(os.path.join(r.cwd, "events.txt"))
        before = [e for e in events if int(e.split()[0]) <= SPLIT]
        after = [e for e in events if int(e.split()[0]) > SPLIT]
        # the split must matter: ruptures on both sides of it
        self.assertGreater(len(before), 0)
        self.assertGreater(len(after), 0)
        return frames, events

    def assert_same(self, what, ref_frames, ref_events, frames, events):
        steps = sorted(s for s in ref_frames if s >= SPLIT)
        self.assertEqual(steps[-1], rd.STEPS)
        for s in steps:
            self.assertIn(s, frames, f"{what}: no frame at step {s}")
            if frames[s] != ref_frames[s]:
                diff = next(k for k in range(len(frames[s])) if frames[s][k] != ref_frames[s][k])
                self.fail(f"{what}: step {s} differs from the uninterrupted run, first at\n"
                          f"  {ref_frames[s][diff]}\n  {frames[s][diff]}")
        self.assertEqual(events, ref_events, f"{what}: fracture log differs")

    def test_run_twice(self):
        for np, newton in CONFIGS:
            with self.subTest(np=np, newton=newton):
                frames0, events0 = self.reference(np, newton)
                r = run_ok(self, rd.deck(newton=newton, runs=(SPLIT, rd.STEPS - SPLIT)), np,
                           f"rx-two{np}{newton}")
                self.assert_same(f"run {SPLIT}; run {rd.STEPS - SPLIT} (np {np}, newton {newton})",
                                 frames0, events0, rd.dump_text(os.path.join(r.cwd, "pos.dump")),
                                 rd.event_lines(os.path.join(r.cwd, "events.txt")))
                cleanup(r.cwd)

    def restarted(self, np, newton, columns=None):
        """run SPLIT, write_restart; read_restart in a new process, run the rest."""
        fixes = rd.FIXES
        if columns:
            rd.FIXES = fixes.replace("vx vy vz omegax omegay omegaz", columns)
        try:
            r1 = run_ok(self, rd.deck(newton=newton, runs=(SPLIT, "wrst.bin")), np,
                        f"rx-rst{np}{newton}")
            r2 = run_ok(self, rd.deck(newton=newton, restart="rst.bin", append=True,
                                      runs=(rd.STEPS - SPLIT,), dumpfile="pos2.dump"),
                        np, None, cwd=r1.cwd)
        finally:
            rd.FIXES = fixes
        self.assertIn("fix style: damping/cundall, fix ID: damp", r2.out)
        return r1, r2

    def test_restart_setup_forces(self):
        """After read_restart the setup pass gives the forces and torques the
        uninterrupted run integrated with at that step, to the bit (the old
        code damped them with the full-step velocities of the restart file)."""
        cols = "fx fy fz tqx tqy tqz omegax omegay omegaz"
        for np, newton in CONFIGS:
            with self.subTest(np=np, newton=newton):
                ref = run_ok(self, rd.deck(newton=newton, runs=(SPLIT,)).replace(
                    "vx vy vz omegax omegay omegaz", cols), np, f"rx-rf{np}{newton}")
                r1, r2 = self.restarted(np, newton, cols)
                # the damped (integrated) atoms; the held and moved layers' forces are
                # not used and keep the pair's setup round-off
                mid = lambda lines: [ln for ln in lines if rd.MID_IDS[0] <= int(ln.split()[0])
                                     <= rd.MID_IDS[1]]
                want = mid(rd.dump_text(os.path.join(ref.cwd, "pos.dump"))[SPLIT])
                got = mid(rd.dump_text(os.path.join(r1.cwd, "pos2.dump"))[SPLIT])
                self.assertEqual(len(got), rd.MID_IDS[1] - rd.MID_IDS[0] + 1)
                self.assertEqual(got, want, f"setup forces after read_restart (np {np}, newton "
                                 f"{newton})")
                cleanup(ref.cwd)
                cleanup(r1.cwd)

    def test_write_read_restart(self):
        """write_restart at SPLIT, read_restart in a new process and the rest of
        the run: the uninterrupted run's dumps and fracture log, to the bit."""
        for np, newton in CONFIGS:
            with self.subTest(np=np, newton=newton):
                frames0, events0 = self.reference(np, newton)
                r1, r2 = self.restarted(np, newton)
                frames = rd.dump_text(os.path.join(r1.cwd, "pos.dump"))
                frames.update(rd.dump_text(os.path.join(r1.cwd, "pos2.dump")))
                self.assert_same(f"write_restart/read_restart at {SPLIT} (np {np}, newton "
                                 f"{newton})", frames0, events0, frames,
                                 rd.event_lines(os.path.join(r1.cwd, "events.txt")))
                cleanup(r1.cwd)

    def test_restart_file_during_run(self):
        """A restart file written during the uninterrupted run (`restart N`), read
        in a new process, and the rest of the run: the uninterrupted run's dumps
        and fracture log, to the bit (the damping records the seen velocities only
        on the steps after which a run can resume: this is one of them)."""
        for np, newton in CONFIGS[::3]:
            with self.subTest(np=np, newton=newton):
                frames0, events0 = self.reference(np, newton)
                r1 = run_ok(self, rd.deck(newton=newton, extra=f"restart {SPLIT} prst.*.bin\n"),
                            np, f"rx-prst{np}{newton}")
                self.assertTrue(os.path.exists(os.path.join(r1.cwd, f"prst.{SPLIT}.bin")))
                run_ok(self, rd.deck(newton=newton, restart=f"prst.{SPLIT}.bin", append=True,
                                     runs=(rd.STEPS - SPLIT,), dumpfile="pos2.dump",
                                     fracfile="events2.txt"), np, None, cwd=r1.cwd)
                frames = rd.dump_text(os.path.join(r1.cwd, "pos.dump"))
                frames = {s: a for s, a in frames.items() if s <= SPLIT}
                frames.update(rd.dump_text(os.path.join(r1.cwd, "pos2.dump")))
                events = [e for e in rd.event_lines(os.path.join(r1.cwd, "events.txt"))
                          if int(e.split()[0]) <= SPLIT]
                events += rd.event_lines(os.path.join(r1.cwd, "events2.txt"))
                self.assert_same(f"restart file at step {SPLIT} of the run (np {np}, newton "
                                 f"{newton})", frames0, events0, frames, events)
                cleanup(r1.cwd)

    def test_rank_and_newton_statistics(self):
        """Across rank counts the runs are the same up to round-off (a different
        summation order of the forces) until the sign of F.v in the damping law
        flips for some component; from then on the trajectories part (chaos).
        newton on/off on one rank count changes the order too. What must hold:
        - the events before the first rupture are the same (the first event:
          same step, pair and mode; values to 1e-6 relative);
        - the counters are consistent (intact + broken = bonds created);
        - the number of ruptures agrees within the spread of a counting
          statistic: treating the runs as two draws of a count with Poisson
          variance N, |N1 - N2| <= 3 sqrt(N1 + N2) (3 standard deviations)."""
        runs = {}
        for key in CONFIGS:
            frames, events = self.reference(*key)
            t = readers.read_fracture_log(os.path.join(self.ref[key].cwd, "events.txt"))
            runs[key] = list(zip(*(t[c].tolist() for c in readers.FRACTURE_COLUMNS)))
            self.assertEqual(len(runs[key]), len(events))
            th = self.ref[key].thermo()
            self.assertEqual(th["f_fr[1]"][-1], len(events))
            self.assertEqual(th["f_fr[1]"][-1] + th["f_fr[4]"][-1], th["f_fr[4]"][0])
        base = runs[1, "on"]
        for key, ev in runs.items():
            a, b = base[0], ev[0]
            self.assertEqual(a[0] // rd.NFRAC, b[0] // rd.NFRAC, key)
            self.assertEqual(a[2:5], b[2:5], key)
            for k in range(5, 15):
                self.assertTrue(math.isclose(a[k], b[k], rel_tol=1e-6, abs_tol=1e-9),
                                f"{key}: first event column {k}: {a} vs {b}")
            n1, n2 = len(base), len(ev)
            self.assertLessEqual(abs(n1 - n2), 3 * math.sqrt(n1 + n2), key)


class RestartDefaultSettings(unittest.TestCase):
    """With LAMMPS' default atom sorting and distance-checked list builds the
    restarted run sums the forces in another order: the restart step agrees to
    round-off (the damped forces are the run's where the recomputed ones agree
    to 1e-8 with the recorded ones), the steps after it to a few ulps of the
    values, which then grow as across rank counts."""

    def test_round_off_after_restart(self):
        n = SPLIT + 5
        for np, newton in ((1, "on"), (2, "off")):
            with self.subTest(np=np, newton=newton):
                a = run_ok(self, rd.deck(newton=newton, runs=(n,), settings=rd.DEFAULT, ndump=1),
                           np, f"rd-ref{np}{newton}")
                b = run_ok(self, rd.deck(newton=newton, runs=(SPLIT, n - SPLIT),
                                         settings=rd.DEFAULT, ndump=1), np, f"rd-two{np}{newton}")
                fa = rd.dump_text(os.path.join(a.cwd, "pos.dump"))
                fb = rd.dump_text(os.path.join(b.cwd, "pos.dump"))
                # positions ~10 m, velocities ~0.1 m/s, spins ~0.1 /s: round-off of
                # one step's force sum (~1e-16 relative) over 5 steps of 2e-4 s
                for s in range(SPLIT, n + 1):
                    for la, lb in zip(fa[s], fb[s]):
                        va = [float(x) for x in la.split()]
                        vb = [float(x) for x in lb.split()]
                        for x, y in zip(va[1:], vb[1:]):
                            self.assertLessEqual(abs(x - y), 1e-12 * max(1.0, abs(x)),
                                                 f"step {s}: {la} vs {lb}")
                cleanup(a.cwd)
                cleanup(b.cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
