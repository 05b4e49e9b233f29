# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""unittest support for LAMMPS-level tests of decks (tests/lammps, tests/reliability).

    class MyTest(bondgran.testing.TestCase):
        def test_runs(self):
            r = self.run_ok(deck_text, np=2)     # bondgran.run.run_text, asserted rc 0
            self.assertEqual(r.thermo()["Step"][-1], 1000)

The work directory of each run_ok is removed after the test (kept with
BONDGRAN_KEEP_WORK=1).
"""
import unittest

from . import run

__all__ = ["TestCase"]


class TestCase(unittest.TestCase):
    def run_ok(self, deck, **kw):
        """bondgran.run.run_text(deck, **kw), asserting success; the work dir is
        removed after the test."""
        kw.setdefault("timeout", 600)
        r = run.run_text(deck, **kw)
        self.assertEqual(r.rc, 0, f"LAMMPS failed:\n{r.out[-3000:]}\n{r.err[-3000:]}")
        self.addCleanup(run.cleanup, r.cwd)
        return r
