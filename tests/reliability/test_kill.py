#!/usr/bin/python3
# BONDGRAN reliability: fracture log of a run killed with SIGKILL, then continued.
# SPDX-License-Identifier: GPL-2.0-only
"""Guarantees tested (doc/reliability.md):

- partial last line: with `append yes`, a partial last line left by a killed
  run is cut before anything is written (no header glued to it);
- kill -9 of a 2-rank run: every event of the steps up to the last multiple of
  N (the fix's write interval) that the run completed is in the file, as
  complete lines, identical to the uninterrupted run's; what is lost are the
  events of at most the last N steps (plus a partial last line);
- restarting from the last restart file with `append yes` gives the
  uninterrupted run's log: events after the restart step are dropped, then
  the continuation is appended."""
import os
import signal
import subprocess
import time
import unittest

import reldecks as rd
from bondgran import paths
from bondgran.run import MPI_ENV, cleanup, deck_text, run_text, workdir

NFRAC = 50             # write interval of the fracture fix in the kill test
NRST = 300             # restart file interval


class PartialLine(unittest.TestCase):
    def test_append_after_partial_line(self):
        """A log whose last line is cut mid-way (no newline) gets the next
        run's header on a line of its own: the partial line is removed."""
        cwd = workdir("kill-partial")
        path = os.path.join(cwd, "events.txt")
        good = "12 0.0024 3 4 1 0 0 0 1 0 0 1.0 0.0 2.0 0.5\n"
        partial = "13 0.0026 5 6 1 0.1"
        with open(path, "w") as f:
            f.write("# old header\n" + good + partial)
        r = run_text(rd.deck(runs=(rd.NFRAC,), append=True), cwd=cwd)
        self.assertEqual(r.rc, 0, r.out[-2000:])
        self.assertIn(f"removed an incomplete last line ({len(partial)} bytes) from events.txt",
                      r.out)
        with open(path) as f:
            lines = f.read().splitlines()
        self.assertEqual(lines[:2], ["# old header", good.rstrip("\n")])
        self.assertTrue(lines[2].startswith("# bondgran/fracture events, fix fr"), lines[2])
        for ln in lines:
            self.assertNotIn(partial, ln)
            if not ln.startswith("#"):
                self.assertEqual(len(ln.split()), 15, ln)
        cleanup(cwd)

    def test_append_to_complete_file_untouched(self):
        cwd = workdir("kill-complete")
        path = os.path.join(cwd, "events.txt")
        text = "# old header\n12 0.0024 3 4 1 0 0 0 1 0 0 1.0 0.0 2.0 0.5\n"
        with open(path, "w") as f:
            f.write(text)
        r = run_text(rd.deck(runs=(rd.NFRAC,), append=True), cwd=cwd)
        self.assertEqual(r.rc, 0, r.out[-2000:])
        self.assertNotIn("incomplete last line", r.out)
        with open(path) as f:
            self.assertTrue(f.read().startswith(text))
        cleanup(cwd)


def parse_lines(path):
    """(complete event lines, trailing partial text) of a log."""
    with open(path) as f:
        text = f.read()
    partial = "" if text.endswith("\n") or not text else text.rsplit("\n", 1)[-1]
    body = text[:len(text) - len(partial)]
    return [ln for ln in body.splitlines() if ln.strip() and not ln.startswith("#")], partial


class Kill(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # the uninterrupted run: the same deck, same 2 ranks
        cls.ref = run_text(rd.deck(nfrac=NFRAC, runs=(rd.STEPS,)), np=2, name="kill-ref")
        cls.ref_events = rd.event_lines(os.path.join(cls.ref.cwd, "events.txt"))

    @classmethod
    def tearDownClass(cls):
        cleanup(cls.ref.cwd)

    def killed_run(self):
        """A 2-rank run far longer than the reference, killed with SIGKILL once
        its screen shows a step past two restart files; returns its work dir
        and the last step the screen showed."""
        cwd = workdir("kill-run")
        # thermo every NFRAC steps (flushed) tells how far the run got; restart
        # files every NRST steps; the run is 20x the reference's length, so on a
        # loaded machine it is still running when the kill comes
        deck = rd.deck(nfrac=NFRAC, nthermo=NFRAC, runs=(20 * rd.STEPS,),
                       extra=f"restart {NRST} rst.*\n")
        with open(os.path.join(cwd, "in.deck"), "w") as f:
            f.write(deck_text(deck))
        env = dict(os.environ)
        env.update(MPI_ENV)
        log = os.path.join(cwd, "screen.txt")
        with open(log, "w") as out:
            p = subprocess.Popen(["mpirun", "-np", "2", "--oversubscribe", "--allow-run-as-root",
                                  paths.lmp(), "-in", "in.deck", "-echo", "none", "-log", "none"],
                                 cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT,
                                 start_new_session=True)
        target = 2 * NRST + NFRAC      # past two restart files and into a cascade
        deadline = time.time() + 120
        try:
            while time.time() < deadline and p.poll() is None:
                with open(log) as f:
                    steps = [int(ln.split()[0]) for ln in f.read().splitlines()
                             if ln.split() and ln.split()[0].isdigit() and len(ln.split()) == 6]
                if steps and steps[-1] >= target:
                    break
                time.sleep(0.002)
            alive = p.poll() is None
            os.killpg(p.pid, signal.SIGKILL)
        finally:
            p.wait()
        self.assertTrue(alive, "the run ended before the kill")
        with open(log) as f:
            steps = [int(ln.split()[0]) for ln in f.read().splitlines()
                     if ln.split() and ln.split()[0].isdigit() and len(ln.split()) == 6]
        return cwd, steps[-1]      # thermo of step s is printed after its sync (end_of_step)

    def test_kill_and_continue(self):
        self.assertEqual(self.ref.rc, 0, self.ref.out[-2000:])
        # the kill must land within the reference's steps for the comparison
        # below; on a busy machine the poll can be late: up to three tries
        for attempt in range(3):
            cwd, reached = self.killed_run()
            if reached < rd.STEPS:
                break
            cleanup(cwd)
        self.assertLess(reached, rd.STEPS)
        lines, partial = parse_lines(os.path.join(cwd, "events.txt"))
        n = len(lines)
        # what is on disk is a prefix of the uninterrupted run's log ...
        self.assertEqual(lines, self.ref_events[:n])
        # ... that holds every event up to the last step the screen showed (its
        # thermo line is printed after that step's sync; the screen lags the run)
        synced = [e for e in self.ref_events if int(e.split()[0]) <= reached]
        self.assertGreaterEqual(n, len(synced))
        # ... and ends at a write boundary: it holds all or none of the events of
        # each N-step interval, so what is lost is the events of the interval
        # being run at the kill (at most N steps) and of one interval in flight
        # to the disk if the kill lands inside the write (then a partial line)
        interval = lambda e: (int(e.split()[0]) - 1) // NFRAC
        if n and n < len(self.ref_events) and not partial:
            self.assertNotEqual(interval(self.ref_events[n - 1]), interval(self.ref_events[n]),
                                "the file ends inside an N-step block")
        if partial:
            self.assertTrue(self.ref_events[n].startswith(partial), partial)

        # continue from the last restart file the run wrote
        rst = max(int(n.split(".")[1]) for n in os.listdir(cwd) if n.startswith("rst."))
        self.assertGreaterEqual(rst, NRST)
        r2 = run_text(rd.deck(nfrac=NFRAC, restart=f"rst.{rst}", append=True,
                                    runs=(rd.STEPS - rst,), dumpfile="pos2.dump"),
                            np=2, cwd=cwd)
        self.assertEqual(r2.rc, 0, r2.out[-2000:])
        lines2, partial2 = parse_lines(os.path.join(cwd, "events.txt"))
        self.assertEqual(partial2, "")
        for ln in lines2:
            self.assertEqual(len(ln.split()), 15, ln)
        steps2 = [int(ln.split()[0]) for ln in lines2]
        self.assertEqual(steps2, sorted(steps2), "log not in step order")
        # up to the restart step: the uninterrupted run's lines exactly
        before = [e for e in self.ref_events if int(e.split()[0]) <= rst]
        self.assertEqual(lines2[:len(before)], before)
        # after it: no event twice, and the continuation's own counters agree
        keys = [tuple(ln.split()[2:4]) for ln in lines2]
        self.assertEqual(len(keys), len(set(keys)), "a bond ruptured twice in the log")
        th = r2.thermo()
        self.assertEqual(th["f_fr[1]"][-1], len(lines2))
        cleanup(cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
