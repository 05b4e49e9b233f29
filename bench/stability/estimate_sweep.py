#!/usr/bin/python3
# BONDGRAN - stability of the bonded block against the critical time-step
# estimate with the shear-rotation mode (issue 15, doc/pair_bondgran.rst).
# SPDX-License-Identifier: GPL-2.0-only
"""usage: estimate_sweep.py RATIOS FRACTIONS STEPS
e.g.   estimate_sweep.py 0.1,0.3333333333,1 0.6,0.9,1.0,1.1,1.2,1.3,1.5,2.0 20000

Runs the stability block (bondgran.stability: 216 spheres, 648 bonds, undamped)
at dt = fraction x the style's estimate for each ks/kn and prints rc and
max |E|/E0 (stable: rc 0 and max |E|/E0 < 10, as in run_stability.py's sweep).
The style refuses fractions above 1.0; the table in doc/pair_bondgran.rst was
measured with that error turned into a no-op in a local build (the `if` in
PairBondgran::report_dt), which is what it takes to see where the block blows
up. Fractions up to 1.0 run with the committed code."""
import math
import sys

from bondgran import stability as sd
from bondgran.run import cleanup


def main():
    if len(sys.argv) != 4 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        sys.exit(0 if sys.argv[1:2] in (["-h"], ["--help"]) else 2)
    ratios = [float(x) for x in sys.argv[1].split(",")]
    fracs = [float(x) for x in sys.argv[2].split(",")]
    steps = int(sys.argv[3])
    for ratio in ratios:
        est = sd.estimate(name="sweep-est", ratio=ratio)
        for f in fracs:
            r = sd.run_case(f, steps, est=est, name="sweep", ratio=ratio, nthermo=100)
            e = r.etot
            ok = r.run.rc == 0 and e and all(math.isfinite(x) for x in e)
            mx = max(abs(x) for x in e) / e[0] if ok else float("inf")
            print(f"ratio {ratio:.4g} estimate {est[0]:.6g} fraction {f} rc {r.run.rc} "
                  f"max|E|/E0 {mx:.4g} {r.error[:80]}", flush=True)
            cleanup(r.run.cwd)


if __name__ == "__main__":
    main()
