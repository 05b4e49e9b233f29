#!/usr/bin/python3
# BONDGRAN - scripts/setup.sh refuses LAMMPS headers of another version, and
# accepts the ones it fetched for the installed LAMMPS.
# SPDX-License-Identifier: GPL-2.0-only
import os
import subprocess
import tempfile
import unittest

from bondgran import paths

SETUP = paths.source("scripts", "setup.sh")


def run_setup(src=None):
    env = dict(os.environ)
    env.pop("LAMMPS_SOURCE_DIR", None)
    env["BONDGRAN_NO_PTH"] = "1"      # the test leaves the Python path (bondgran.pth) alone
    if src:
        env["LAMMPS_SOURCE_DIR"] = src
    return subprocess.run(["bash", SETUP], capture_output=True, text=True, env=env, timeout=900)


class Setup(unittest.TestCase):
    def test_matching_headers_accepted(self):
        p = run_setup()
        self.assertEqual(p.returncode, 0, p.stderr[-2000:])
        src = p.stdout.strip().splitlines()[-1]
        self.assertTrue(os.path.exists(os.path.join(src, "fix_neigh_history.h")))
        with open(os.path.join(src, "version.h")) as f:
            self.assertIn("29 Sep 2021", f.read())

    def test_other_version_refused(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "version.h"), "w") as f:
                f.write('#define LAMMPS_VERSION "4 Feb 2025"\n')
            for h in ("fix_neigh_history.h", "neigh_request.h"):
                open(os.path.join(d, h), "w").close()
            os.makedirs(os.path.join(d, "fmt"))
            open(os.path.join(d, "fmt", "format.h"), "w").close()
            p = run_setup(d)
            self.assertEqual(p.returncode, 1)
            self.assertIn("differ", p.stderr)
            self.assertIn("20250204", p.stderr)

    def test_not_a_source_tree(self):
        with tempfile.TemporaryDirectory() as d:
            p = run_setup(d)
            self.assertEqual(p.returncode, 1)
            self.assertIn("not a LAMMPS src/ tree", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
