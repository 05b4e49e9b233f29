#!/usr/bin/python3
# BONDGRAN - bonds moved beyond their rupture length outside a force evaluation
# (displace_atoms between runs) break in tension at the next list build and are
# logged; without an atom map the loss is reported as a warning.
# SPDX-License-Identifier: GPL-2.0-only
import os
import unittest

from bondgran.run import cleanup, run_text

DECK = """
units si
atom_style sphere
{mapline}
boundary f f f
comm_modify vel yes
region box block -10 10 -10 10 -10 10
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 2.01 0 0
create_atoms 1 single -2.01 0 0
set atom * diameter 2.0
set atom * density 2650
pair_style bondgran
pair_coeff * * 5e9 0.333 4.5e6 5e6 18 10
neighbor 0.05 bin
bondgran/create all gamma 1.01
group b id 2
fix 1 all nve/sphere
{fracfix}
thermo_style custom step epair {thermo}
timestep 1e-5
run 10
displace_atoms b move 0.5 0 0
run 10
"""


class LostBonds(unittest.TestCase):
    def test_displaced_bond_breaks_in_tension_and_is_logged(self):
        deck = DECK.format(mapline="atom_modify map array",
                           fracfix="fix fr all bondgran/fracture 5 frac.txt",
                           thermo="f_fr[1] f_fr[2] f_fr[4]")
        run = run_text(deck, name="lost")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        self.assertIn("2 bonds created", run.out)
        th = run.thermo()
        self.assertEqual(th["f_fr[1]"][-1], 1.0)    # one rupture in all
        self.assertEqual(th["f_fr[2]"][-1], 1.0)    # tensile
        self.assertEqual(th["f_fr[4]"][-1], 1.0)    # the other bond is intact
        with open(os.path.join(run.cwd, "frac.txt")) as f:
            lines = [l.split() for l in f if not l.startswith("#")]
        self.assertEqual(len(lines), 1)
        step, _, id1, id2, mode = lines[0][:5]
        self.assertEqual((int(step), int(id1), int(id2), int(mode)), (10, 1, 2, 1))
        self.assertNotIn("WARNING: Pair bondgran", run.out)
        cleanup(run.cwd)

    def test_without_atom_map_the_loss_is_a_warning(self):
        deck = DECK.format(mapline="", fracfix="", thermo="")
        run = run_text(deck, name="lost-nomap")
        self.assertEqual(run.rc, 0, run.out[-2000:])
        self.assertIn("WARNING: Pair bondgran: 1 intact bonds were lost since the last run", run.out)
        cleanup(run.cwd)


UNBREAKABLE = """
units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 20 0 20 0 20 units box
create_box 1 box
create_atoms 1 single 10 10 10 units box
create_atoms 1 single 11 10 10 units box
set group all diameter 1.0 density 1.0
group mobile id 2
pair_style bondgran
# tensile*A/kn = 1e6*0.785/500 ~ 1571: a practically unbreakable bond
pair_coeff * * 1000 0.33 1e6 1e6 30 30
bondgran/create all gamma 1.01
timestep 1e-4
velocity mobile set 0.01 0 0
fix n mobile nve/sphere
thermo_style custom step pe
run 2000
{extra}
"""


class PracticallyUnbreakable(unittest.TestCase):
    def test_periodic_box_runs_with_a_bounded_cutoff(self):
        # the list reach is capped at an opening of one radius sum: without the
        # cap the ghost cutoff would be ~1572 in a box of 20
        run = run_text(UNBREAKABLE.format(extra=""), name="unbreakable", timeout=120)
        self.assertEqual(run.rc, 0, run.out[-2000:])
        self.assertIn("1 bonds can open by more than their radius sum", run.out)
        import re
        cut = float(re.search(r"ghost atom cutoff = ([0-9.]+)", run.out).group(1))
        self.assertLess(cut, 1.01 + 1.0 + 0.5)    # d0 + radius sum + skin (lj default 0.3)
        cleanup(run.cwd)

    def test_stretched_beyond_the_reach_is_an_error(self):
        run = run_text(UNBREAKABLE.format(extra="displace_atoms mobile move 3.0 0 0 units box\nrun 10"),
                             name="unbreakable-err", timeout=120)
        self.assertNotEqual(run.rc, 0)
        self.assertIn("stretched beyond the neighbour range", run.error_message())
        cleanup(run.cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
