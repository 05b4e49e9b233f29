#!/usr/bin/python3
# BONDGRAN - the sandbox with two micro sets side by side: faults and fracture
# counts from bondgran-analyze's outputs (scripts/run-main.sh output directories)
# SPDX-License-Identifier: GPL-2.0-only
"""Compare two sandbox runs analysed by scripts/run-main.sh (bondgran-analyze
fractures and faults): fracture counts (tensile, shear), the faults tracked
(forethrusts, backthrusts, those seen in three frames or more, their dips and
distances from the moving wall at birth) and the faults per frame near the
study's shortenings.

    inputs/calibration/compare_sandbox.py STUDY_DIR CALIBRATED_DIR --out compare.md
        [--labels "study micro set,calibrated micro set"] [--note TEXT]
"""
import argparse
import csv
import os
import re

import numpy as np


def find(d, sub, name, flat=None):
    """d/sub/name (a scripts/run-main.sh output directory) or d/flat (the flat
    layout of inputs/sandbox/results, collect_results.sh; default the same name)."""
    p = os.path.join(d, sub, name)
    return p if os.path.exists(p) else os.path.join(d, flat or name)


def fractures(d):
    with open(os.path.join(d, "fracture_stats.txt")) as f:
        text = f.read()
    m = re.search(r"breaks: (\d+), tensile (\d+), shear (\d+)", text)
    if not m:
        raise ValueError(f"{d}: no break counts in fracture_stats.txt")
    return dict(breaks=int(m.group(1)), tensile=int(m.group(2)), shear=int(m.group(3)))


def faults(d):
    with open(find(d, "faults", "fault_tracks.csv")) as f:
        rows = list(csv.DictReader(f))
    lasting = [r for r in rows if int(r["frames"]) >= 3]
    frames = []
    with open(find(d, "faults", "summary.txt", "faults_summary.txt")) as f:
        for ln in f:
            m = re.match(r"step (\d+) \(([\d.]+) %\): (\d+) faults", ln)
            if m:
                frames.append((float(m.group(2)), int(m.group(3)), ln.split(": ", 1)[1].strip()))
    return dict(
        tracked=len(rows), fore=sum(r["polarity"] == "forethrust" for r in rows),
        back=sum(r["polarity"] == "backthrust" for r in rows), lasting=len(lasting),
        dip=float(np.mean([float(r["dip"]) for r in lasting])) if lasting else float("nan"),
        dist=sorted(round(float(r["dist_wall_birth"])) for r in lasting),
        births=sorted(round(100 * float(r["birth_shortening"]), 1) for r in lasting),
        frames=frames)


def near(frames, s):
    if not frames:
        return None
    return min(frames, key=lambda f: abs(f[0] - s))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--out", required=True)
    ap.add_argument("--labels", default="study micro set,calibrated micro set")
    ap.add_argument("--note", default="")
    a = ap.parse_args()
    la, lb = a.labels.split(",")
    fa, fb = fractures(a.a), fractures(a.b)
    ga, gb = faults(a.a), faults(a.b)
    L = ["# The sandbox with the calibrated micro set", "",
         "Written by `inputs/calibration/compare_sandbox.py` from two runs of "
         "`scripts/run-main.sh` (quick scale, `bondgran-analyze` fractures and faults)."
         + (" " + a.note if a.note else ""), "",
         f"| | {la} | {lb} | ratio |", "| --- | --- | --- | --- |"]

    def row(name, x, y, fmt="{:d}"):
        r = (y / x) if isinstance(x, (int, float)) and x else float("nan")
        L.append(f"| {name} | {fmt.format(x)} | {fmt.format(y)} | {r:.2f} |")
    row("bond breaks", fa["breaks"], fb["breaks"])
    row("tensile", fa["tensile"], fb["tensile"])
    row("shear", fa["shear"], fb["shear"])
    L.append(f"| tensile / shear | {fa['tensile'] / max(fa['shear'], 1):.2f} | "
             f"{fb['tensile'] / max(fb['shear'], 1):.2f} | |")
    row("faults tracked", ga["tracked"], gb["tracked"])
    row("forethrusts / backthrusts", ga["fore"], gb["fore"])
    L[-1] = (f"| forethrusts / backthrusts | {ga['fore']} / {ga['back']} | "
             f"{gb['fore']} / {gb['back']} | |")
    row("faults seen in 3+ frames", ga["lasting"], gb["lasting"])
    L.append(f"| their mean dip (deg) | {ga['dip']:.1f} | {gb['dip']:.1f} | |")
    L.append(f"| their birth (shortening %) | {', '.join(map(str, ga['births']))} | "
             f"{', '.join(map(str, gb['births']))} | |")
    L.append(f"| their distance from the wall at birth (m) | {', '.join(map(str, ga['dist']))} | "
             f"{', '.join(map(str, gb['dist']))} | |")
    L += ["", "Faults per frame near the study's figures (10.5, 21, 30% shortening):", "",
          f"| shortening | {la} | {lb} |", "| --- | --- | --- |"]
    for s in (10.5, 21.0, 30.0):
        x, y = near(ga["frames"], s), near(gb["frames"], s)
        L.append(f"| {s:g}% | {x[0]:g}%: {x[2] if x else '-'} | {y[0]:g}%: {y[2] if y else '-'} |")
    with open(a.out, "w") as f:
        f.write("\n".join(L) + "\n")
    print("\n".join(L))


if __name__ == "__main__":
    main()
