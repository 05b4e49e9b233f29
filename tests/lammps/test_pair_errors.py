#!/usr/bin/python3
# BONDGRAN - bad input to pair bondgran and bondgran/create: a LAMMPS ERROR with a
# clear message naming the problem, never a crash.
# SPDX-License-Identifier: GPL-2.0-only
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bgtest  # noqa: E402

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
        run = bgtest.run_lmp(text, name="err")
        self.assertNotEqual(run.rc, 0, "expected an error:\n" + run.out[-1500:])
        msg = run.error_message()
        self.assertTrue(msg.startswith("ERROR"), f"no LAMMPS ERROR line:\n{run.out[-1500:]}\n{run.err[-1500:]}")
        for frag in fragments:
            self.assertIn(frag, msg)
        # a clean error, not a crash (no signal)
        self.assertGreater(run.rc, 0)
        self.assertNotIn("Segmentation", run.out + run.err)
        bgtest.cleanup(run.cwd)

    def test_good_deck_runs(self):
        run = bgtest.run_lmp(deck(post="bondgran/create all\nfix 1 all nve/sphere\nrun 10"), name="ok")
        self.assertEqual(run.rc, 0, run.out[-1500:])
        bgtest.cleanup(run.cwd)

    def test_wrong_atom_style(self):
        self.expect_error(deck(style="atomic", post="run 0"), "atom style sphere")

    def test_missing_comm_modify_vel(self):
        self.expect_error(deck(comm="", post="run 0"), "comm_modify vel yes")

    def test_negative_coefficients(self):
        self.expect_error(deck(coeff="* * -5e9 0.333 4.5e6 5e6 18 10"), "E must be > 0", "-5e9")
        self.expect_error(deck(coeff="* * 5e9 -0.3 4.5e6 5e6 18 10"), "ratio must be >= 0")
        self.expect_error(deck(coeff="* * 5e9 0.333 -1 5e6 18 10"), "tensile must be >= 0")
        self.expect_error(deck(coeff="* * 5e9 0.333 4.5e6 -5 18 10"), "cohesion must be >= 0")
        self.expect_error(deck(coeff="* * 5e9 0.333 4.5e6 5e6 95 10"), "friction must be in [0, 90)")
        self.expect_error(deck(coeff="* * 5e9 0.333 4.5e6 5e6 18 -1"), "residual must be in [0, 90)")
        self.expect_error(deck(coeff="* * 5e9 0.333 4.5e6 5e6 18 10 softening -2"), "softening zeta")

    def test_non_numeric_coefficient(self):
        self.expect_error(deck(coeff="* * 5e9 abc 4.5e6 5e6 18 10"), "abc")

    def test_too_few_and_unknown_keyword(self):
        self.expect_error(deck(coeff="* * 5e9 0.333 4.5e6"), "pair_coeff I J E ratio")
        self.expect_error(deck(coeff="* * 5e9 0.333 4.5e6 5e6 18 10 stiff 3"), "unknown keyword 'stiff'")

    def test_missing_coeffs_for_a_type(self):
        self.expect_error(deck(coeff="1 1 5e9 0.333 4.5e6 5e6 18 10", post="run 0"),
                          "All pair coeffs are not set")

    def test_gamma_out_of_range(self):
        self.expect_error(deck(post="bondgran/create all gamma 1.6"), "gamma must be in [1.0, 1.5]", "1.6")
        self.expect_error(deck(post="bondgran/create all gamma 0.9"), "gamma must be in [1.0, 1.5]")
        self.expect_error(deck(post="bondgran/create all gamma x"), "x")

    def test_create_before_pair_style(self):
        text = deck().replace("pair_style bondgran", "bondgran/create all\npair_style bondgran")
        self.expect_error(text, "requires pair_style bondgran")

    def test_create_with_other_pair_style(self):
        text = deck(coeff="* *").replace("pair_style bondgran", "pair_style zero 3.0")
        self.expect_error(text + "\nbondgran/create all\n", "requires pair_style bondgran")

    def test_create_unknown_group_and_keyword(self):
        self.expect_error(deck(post="bondgran/create nosuchgroup"), "nosuchgroup")
        self.expect_error(deck(post="bondgran/create all range 1.2"), "unknown keyword 'range'")

    def test_pair_style_arguments(self):
        self.expect_error(deck().replace("pair_style bondgran", "pair_style bondgran 2.0"),
                          "takes no arguments")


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
        run = bgtest.run_lmp(text, name="nobond")
        self.assertEqual(run.rc, 0, run.out[-1500:])
        self.assertIn("1 bonds created", run.out)
        bgtest.cleanup(run.cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
