#!/usr/bin/python3
# BONDGRAN reliability: the bad-input table (bad_inputs.tsv). Every case must
# end in a LAMMPS ERROR whose line contains the expected text (naming the
# argument): exit status 1, no signal, no exit 0.
# SPDX-License-Identifier: GPL-2.0-only
import os
import unittest

from bondgran.run import cleanup, run_text

TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bad_inputs.tsv")

HEADS = {
    "sphere": ("atom_style sphere", "comm_modify vel yes", "f f f"),
    "atomic": ("atom_style atomic", "comm_modify vel yes", "f f f"),
    "novel": ("atom_style sphere", "", "f f f"),
    "periodic": ("atom_style sphere", "comm_modify vel yes", "p f f"),
}


def head(kind):
    style, comm, boundary = HEADS[kind]
    text = f"""units si
{style}
atom_modify map array
boundary {boundary}
{comm}
region box block -5 5 -5 5 -5 5
create_box 2 box
create_atoms 1 single 0 0 0
create_atoms 1 single 2.01 0 0
"""
    if kind == "atomic":
        text += "mass * 1.0\n"
    else:
        text += "set atom * diameter 2.0\nset atom * density 2650\n"
    return text


def read_table(path=TABLE):
    cases = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            cols = line.split("\t")
            if cols[0] == "id":
                continue
            if len(cols) != 4:
                raise ValueError(f"{path}:{n}: {len(cols)} columns, expected 4")
            cid, kind, deck, expected = cols
            if kind not in HEADS:
                raise ValueError(f"{path}:{n}: unknown head '{kind}'")
            cases.append((cid, kind, deck.replace("\\n", "\n"), expected))
    return cases


class BadInputTable(unittest.TestCase):
    def test_table_is_well_formed(self):
        cases = read_table()
        ids = [c[0] for c in cases]
        self.assertEqual(len(ids), len(set(ids)), "duplicate case ids")
        self.assertGreaterEqual(len(cases), 50)
        # every style's arguments are covered
        for prefix in ("ps_", "pc_", "pair_", "create_", "frac_", "damp_", "wall_"):
            self.assertTrue(any(i.startswith(prefix) for i in ids), prefix)

    def test_every_case_errors(self):
        for cid, kind, deck, expected in read_table():
            with self.subTest(case=cid):
                text = head(kind) + deck + "\n"
                if not any(ln.split()[:1] in (["run"], ["minimize"]) for ln in deck.splitlines()):
                    text += "run 0\n"
                r = run_text(text, name="bad-" + cid)
                out = r.out + r.err
                msg = r.error_message()
                self.assertEqual(r.rc, 1, f"{cid}: exit status {r.rc} (want a LAMMPS error, "
                                 f"status 1)\n{out[-1500:]}")
                self.assertTrue(msg.startswith("ERROR"), f"{cid}: no ERROR line\n{out[-1500:]}")
                self.assertIn(expected, msg, f"{cid}")
                self.assertNotIn("Segmentation", out)
                self.assertNotIn("Signal:", out)
                cleanup(r.cwd)


if __name__ == "__main__":
    unittest.main(verbosity=2)
