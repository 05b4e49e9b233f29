#!/usr/bin/python3
# BONDGRAN - pair bondgran and bondgran/create on good input (the bad-input cases
# are in tests/reliability/bad_inputs.tsv).
# SPDX-License-Identifier: GPL-2.0-only
import unittest

from bondgran.run import cleanup, run_text

BASE = """
units si
atom_style {style}
atom_modify map array
boundary f f f
{comm}
region box block -5 5 -5 5 -5 5
create_box 2 box
create_atoms 1 single 0 0 0
create_atoms 1 single 2.01 0 0
{setdia}
{pre}
pair_style bondgran
pair_coeff {coeff}
{post}
"""

GOOD_COEFF = "* * 5e9 0.333 4.5e6 5e6 18 10"


def deck(style="sphere", comm="comm_modify vel yes", coeff=GOOD_COEFF, pre="", post=""):
    setdia = "set atom * diameter 2.0" if style == "sphere" else ""
    if style != "sphere":
        setdia += "\nmass * 1.0"
    return BASE.format(style=style, comm=comm, coeff=coeff, pre=pre, post=post, setdia=setdia)


class BadInput(unittest.TestCase):
    def expect_error(self, text, *fragments):
        run = run_text(text, name="err")
        self.assertNotEqual(run.rc, 0, "expected an error:\n" + run.out[-1500:])
        msg = run.error_message()
        self.assertTrue(msg.startswith("ERROR"), f"no LAMMPS ERROR line:\n{run.out[-1500:]}\n{run.err[-1500:]}")
        for frag in fragments:
            self.assertIn(frag, msg)
        # a clean error, not a crash (no signal)
        self.assertGreater(run.rc, 0)
        self.assertNotIn("Segmentation", run.out + run.err)
        cleanup(run.cwd)

    def test_good_deck_runs(self):
        run = run_text(deck(post="bondgran/create all\nfix 1 all nve/sphere\nrun 10"), name="ok")
        self.assertEqual(run.rc, 0, run.out[-1500:])
        cleanup(run.cwd)

    # the bad-input cases (pair_coeff values, ranges and keywords, atom style,
    # comm_modify vel, bondgran/create) are rows of tests/reliability/bad_inputs.tsv,
    # run by tests/reliability/test_bad_input.py


class UnbondedTypes(unittest.TestCase):
    def test_zero_strength_type_pair_never_bonds(self):
        # type 2 has tensile = cohesion = 0: pairs 1-2 and 2-2 never bond
        text = """
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -10 10 -10 10 -10 10
create_box 2 box
create_atoms 1 single 0 0 0
create_atoms 1 single 2.0 0 0
create_atoms 2 single 4.0 0 0
create_atoms 2 single 6.0 0 0
set atom * diameter 2.0
set atom * density 2650
pair_style bondgran
pair_coeff 1 1 5e9 0.333 4.5e6 5e6 18 10
pair_coeff 2 2 5e9 0.333 0 0 18 10
bondgran/create all gamma 1.01
"""
        run = run_text(text, name="nobond")
        self.assertEqual(run.rc, 0, run.out[-1500:])
        self.assertIn("1 bonds created", run.out)
        cleanup(run.cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
