#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""bondgran-analyze faults on a synthetic kinematic sandbox with known faults.

bondgran.synthetic deforms a layered particle set by two pop-ups in sequence (a
forethrust and a backthrust each, four faults of known floor point, dip, throw and
activity frames), with noise, a diffuse background shortening and undeformed frames
(python/bondgran/synthetic.py). The tool must report exactly those faults, with:
  floor point within 1.5 median particle diameters of the truth in every frame,
  dip within 3 deg, birth and death within one frame, throw within 0.5 diameters
  (+10%), polarity right, and no fault on the undeformed frames.
Three seeds, and one run with twice the noise.
"""
import os
import shutil
import subprocess
import tempfile
import unittest

import numpy as np

from bondgran import paths, synthetic


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        raise AssertionError("%s failed (%d):\n%s" % (" ".join(cmd), p.returncode, p.stdout))
    return p.stdout


def load(path):
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8", ndmin=1)


class FaultSandbox(unittest.TestCase):
    def check(self, seed, noise=0.02):
        work = tempfile.mkdtemp(prefix="bga_synth_")
        try:
            truth = synthetic.write_sandbox(os.path.join(work, "run"), seed=seed, noise=noise)
            dumps = sorted(os.listdir(os.path.join(work, "run")))
            dumps = [os.path.join(work, "run", f) for f in dumps if f.startswith("dump.")]
            run([paths.analyze(), "strain", "--increment", "--2d", "--quiet", "--no-plots",
                 "--out", os.path.join(work, "strain")] + dumps)
            run([paths.analyze(), "faults", "--strain", os.path.join(work, "strain"), "--wall",
                 os.path.join(work, "run", "sandbox.txt"), "--no-plots", "--out",
                 os.path.join(work, "faults")])
            rows = load(os.path.join(work, "faults", "faults.csv"))
            tracks = load(os.path.join(work, "faults", "fault_tracks.csv"))
            d = truth["diameter"]
            frame_steps = [f["step"] for f in truth["frames"]]
            dt = frame_steps[1] - frame_steps[0]
            # exactly the true faults
            self.assertEqual(len(tracks), len(truth["faults"]),
                             "tracks %s" % list(tracks["fault"]))
            active = set()
            for tf in truth["faults"]:
                pol = tf["polarity"]
                cand = [t for t in tracks if t["polarity"] == pol and
                        abs(t["birth_step"] - tf["birth"]) <= dt and
                        abs(t["death_step"] - tf["death"]) <= dt]
                best, err = None, None
                for t in cand:
                    r = rows[rows["fault"] == t["fault"]]
                    e = np.mean([abs(x - tf["frames"].get(int(s), {"x_floor": 1e9})["x_floor"])
                                 for s, x in zip(r["step"], r["x_floor"])])
                    if err is None or e < err:
                        best, err = t, e
                self.assertIsNotNone(best, "no track for %s (%s, born %d, dies %d)" %
                                     (tf["name"], pol, tf["birth"], tf["death"]))
                r = rows[rows["fault"] == best["fault"]]
                for s, fr in tf["frames"].items():
                    active.add(s)
                    m = r[r["step"] == s]
                    self.assertEqual(len(m), 1, "%s not detected at step %d" % (tf["name"], s))
                    m = m[0]
                    self.assertLessEqual(abs(m["x_floor"] - fr["x_floor"]), 1.5 * d,
                                         "%s at %d: floor %.2f, truth %.2f" %
                                         (tf["name"], s, m["x_floor"], fr["x_floor"]))
                    self.assertLessEqual(abs(m["dip"] - tf["dip"]), 3.0,
                                         "%s at %d: dip %.2f, truth %.2f" %
                                         (tf["name"], s, m["dip"], tf["dip"]))
                    th = tf["throw"][s]
                    self.assertLessEqual(abs(m["throw"] - th), 0.5 * d + 0.1 * th,
                                         "%s at %d: throw %.2f, truth %.2f" %
                                         (tf["name"], s, m["throw"], th))
                    self.assertGreater(m["activity"], 0.05)
            # nothing on the undeformed frames
            quiet = [s for s in frame_steps[1:] if s not in active]
            self.assertTrue(quiet)
            for s in quiet:
                self.assertEqual(int(np.sum(rows["step"] == s)), 0, "faults at undeformed step %d" % s)
        finally:
            shutil.rmtree(work, ignore_errors=True)

    def test_seed_1(self):
        self.check(1)

    def test_seed_2(self):
        self.check(2)

    def test_seed_3(self):
        self.check(3)

    def test_double_noise(self):
        self.check(4, noise=0.04)


if __name__ == "__main__":
    unittest.main()
