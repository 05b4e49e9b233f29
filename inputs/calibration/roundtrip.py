#!/usr/bin/python3
# BONDGRAN - calibration round trip: a known micro set -> its macro values as
# targets -> calibration from another start -> the same macro values
# SPDX-License-Identifier: GPL-2.0-only
"""Round trip of bondgran.calibrate (doc/calibration.md, issue 18 item 3a).

A known micro set ("truth") is run on NSETS seed sets (the unconfined test and
the Brazilian test on its sample; with --envelope also the triaxial tests at the
given pressures); the mean of its macro values become the targets and their
sample standard deviation the seed-to-seed spread. The calibrator then starts
from the study's micro set and must recover the targets within that spread. The
search and the final evaluation use the same NSETS seed sets as the truth (so
the search aims at the truth's own samples), and the recovered values are
compared with the targets in units of the spread.

    inputs/calibration/roundtrip.py [--out DIR] [--scale test] [--sets 3] [--jobs 2]
                                    [--envelope] [--pressures 5,30]
Writes OUT/roundtrip.md (truth, targets, spread, found micro set, recovered
values, cost) and OUT/calibration.md (the calibrator's own report).
"""
import argparse
import os
import time

from bondgran import calibrate as cal

TRUTH = dict(cal.STUDY_MICRO, Emod=1.2e10, ratio=0.2, tens=8.0e6, coh=1.2e7, fric=25.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="roundtrip")
    ap.add_argument("--scale", default="test", choices=("test", "small", "full"))
    ap.add_argument("--sets", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--max-evals", type=int, default=10)
    ap.add_argument("--envelope", action="store_true",
                    help="also friction and cohesion from triaxial tests")
    ap.add_argument("--pressures", default="5,30")
    ap.add_argument("--cache", help="cache of finished runs (default OUT/cache)")
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    cache = os.path.abspath(a.cache) if a.cache else os.path.join(out, "cache")
    os.makedirs(out, exist_ok=True)
    t0 = time.time()
    seeds = [1187, 2293, 3371, 4463, 5591][:a.sets]
    names = ["E_GPa", "nu", "ucs_MPa", "tensile_MPa"]
    if a.envelope:
        names += ["friction_deg", "cohesion_MPa"]
    pressures = [float(p) for p in a.pressures.split(",")]
    # the truth: its tests through the calibrator's own evaluation (no search)
    cfg0 = cal.Config({k: 1.0 for k in names}, start=TRUTH, out=os.path.join(out, "truth"),
                      cache=cache, scale=a.scale, seeds=seeds,
                      search_seeds=a.sets, final_seeds=a.sets, jobs=a.jobs, max_evals=1,
                      pressures=pressures, eprep=cal.STUDY_MICRO["Emod"],
                      ratio_prep=cal.STUDY_MICRO["ratio"], quiet=True, title="truth")
    truth = cal.calibrate(cfg0)
    target = {k: truth.final.mean[k] for k in names}
    spread = {k: truth.final.sd[k] for k in names}
    # the calibration from the study's micro set, on the same seed sets
    cfg = cal.Config(target, out=out, cache=cache, scale=a.scale,
                     seeds=seeds, search_seeds=a.sets, final_seeds=a.sets, jobs=a.jobs,
                     max_evals=a.max_evals, pressures=pressures,
                     title=f"Round trip ({a.scale} scale, {a.sets} seed sets)")
    res = cal.calibrate(cfg)
    rec = res.final.mean
    L = ["# Calibration round trip", "",
         "Written by `inputs/calibration/roundtrip.py` "
         f"(`--scale {a.scale} --sets {a.sets}{' --envelope' if a.envelope else ''}`). "
         "A known micro set (the truth) was run on "
         f"{a.sets} seed sets (seeds {', '.join(map(str, seeds))}); the mean of its macro "
         "values are the targets, their sample standard deviation the spread. The "
         "calibrator started from the study's micro set and used the same seed sets.", "",
         "| micro parameter | truth | start | found |", "| --- | --- | --- | --- |"]
    for k in cal.MICRO:
        L.append(f"| {cal.MICRO_LABEL[k]} | {cal.fmt_micro(TRUTH[k])} | "
                 f"{cal.fmt_micro(cal.STUDY_MICRO[k])} | {cal.fmt_micro(res.best['ev'].micro[k])} |")
    L += ["", "| macro | target (truth's mean) | spread (sd) | recovered | difference / spread |",
          "| --- | --- | --- | --- | --- |"]
    worst = 0.0
    for k in names:
        z = (rec[k] - target[k]) / spread[k] if spread[k] > 0 else float("nan")
        worst = max(worst, abs(z))
        L.append(f"| {k} | {target[k]:.4g} | {spread[k]:.2g} | {rec[k]:.4g} | {z:+.2f} |")
    L += ["", f"Status of the calibration: {res.status}; {len(res.history)} evaluations; "
          f"largest |difference| {worst:.2f} spreads; "
          f"{'all' if worst <= 1.0 else 'not all'} recovered within one spread.", "",
          f"Cost: {time.time() - t0:.0f} s wall in all ({res.wall:.0f} s the calibration), "
          f"{truth.runner.nrun + res.runner.nrun} LAMMPS runs ({res.runner.nrun} of the "
          f"calibration, {res.runner.nhit} reused from the truth's and its own), "
          f"{a.jobs} at a time; machine load (1, 5, 15 min) {res.load[0]} at the start of "
          f"the calibration, {res.load[1]} at the end.", "",
          "The micro set found differs from the truth where the targets do not determine it "
          "(e.g. phi_b when friction is not a target); the macro values are what the round "
          "trip recovers. The calibrator's own report: [calibration.md](calibration.md)."]
    with open(os.path.join(out, "roundtrip.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    print("\n".join(L))
    return 0 if worst <= 1.0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
