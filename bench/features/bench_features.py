#!/usr/bin/python3
# BONDGRAN benchmark: "skip what a scene doesn't need". Each optional feature is
# timed off and on against a baseline in the same script (medians of
# interleaved repeats): softening (no keyword / zeta 0 / zeta 1), the energy and
# virial tally (thermo every 1000 steps / every step), fracture logging (no fix /
# fix bondgran/fracture), per-atom outputs (no dump / the fix's per-atom values
# dumped every 1000 steps, the fix interval). Writes bench/results/features.csv and features.md.
#   bench/features/bench_features.py     (BENCH_N, BENCH_STEPS, BENCH_REPEATS)
# SPDX-License-Identifier: GPL-2.0-only
"""The cost of each optional feature, off and on against a baseline in the same
script (medians of interleaved repeats), on the benchmark packing. Writes
bench/results/features.csv and features.md.

Environment: BENCH_N (spheres, 5000), BENCH_STEPS (2000), BENCH_REPEATS (5);
BONDGRAN_BUILD, BONDGRAN_LMP (bondgran.paths)."""
import argparse
import os
import statistics
import sys

from bondgran import bench, paths, readers, run

HERE = os.path.dirname(os.path.abspath(__file__))
N = int(os.environ.get("BENCH_N", "5000"))
STEPS = int(os.environ.get("BENCH_STEPS", "2000"))
REPEATS = int(os.environ.get("BENCH_REPEATS", "5"))

# (name, variables, what is timed: "pair" = Pair section, "loop" = whole loop)
BASE = dict(SOFT=-1, NTHERMO=1000, FRAC=0, DUMP=0)
CASES = [
    ("baseline", {}, None),
    ("softening_keyword_zeta0", dict(SOFT=0), "pair"),
    ("softening_zeta1", dict(SOFT=1), "pair"),
    ("energy_tally_every_step", dict(NTHERMO=1), "pair"),
    ("fracture_fix", dict(FRAC=1), "loop"),
    ("fracture_fix_peratom_dump", dict(FRAC=1, DUMP=1000), "loop"),
]


def measure(var, work, restart):
    """(Pair time, loop time) per atom-step of features.lmp with these variables."""
    r = run.run(os.path.join(HERE, "features.lmp"), cwd=work, screen=False,
                variables=dict({"restart": restart, "nsteps": STEPS}, **dict(BASE, **var)))
    if r.rc != 0:
        sys.exit("lammps failed:\n" + r.log[-3000:])
    last = readers.loops(r.log)[-1]
    per = last["steps"] * last["atoms"]
    return last["sections"]["Pair"]["avg"] / per, last["time"] / per


def main():
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    work = paths.build("bench-features")
    os.makedirs(work, exist_ok=True)
    restart = bench.packing_restart(N)
    res = {name: ([], []) for name, _, _ in CASES}
    for rep in range(REPEATS):
        for name, var, _ in CASES:
            p, l = measure(var, work, restart)
            res[name][0].append(p)
            res[name][1].append(l)
    med = {n: (statistics.median(a), statistics.median(b)) for n, (a, b) in res.items()}
    cmd = f"BENCH_N={N} BENCH_STEPS={STEPS} BENCH_REPEATS={REPEATS} bench/features/bench_features.py"
    out = paths.source("bench", "results")
    rows = []
    for name, var, what in CASES:
        if what is None:
            continue
        k = 0 if what == "pair" else 1
        ratio = med[name][k] / med["baseline"][k]
        # spread of the baseline itself: the noise a ratio has to beat
        rows.append((name, what, ratio, med[name][k] * 1e9, med["baseline"][k] * 1e9))
    base_spread = (max(res["baseline"][0]) - min(res["baseline"][0])) / med["baseline"][0]
    with open(os.path.join(out, "features.csv"), "w") as f:
        f.write("metric,value,unit,target,command\n")
        for name, what, ratio, v, b in rows:
            tgt = "1.0 (off = no cost)" if name == "softening_keyword_zeta0" else ""
            f.write(f"feature_cost_{name},{ratio:.3f},x baseline {what} time,{tgt},{cmd}\n")
        f.write(f"feature_cost_baseline_pair,{med['baseline'][0]*1e9:.2f},ns/atom-step,,{cmd}\n")
        f.write(f"feature_cost_baseline_spread,{base_spread:.3f},relative,,{cmd}\n")
    with open(os.path.join(out, "features.md"), "w") as f:
        f.write(f"# Cost of the optional features\n\n`{cmd}`: {N} bonded spheres under isotropic "
                f"compression (the pair benchmark's packing at rest, bonds intact), {STEPS} steps, "
                f"median of {REPEATS} interleaved repeats. Baseline: no softening keyword, thermo "
                f"(energy/virial tally) every 1,000 steps, no fracture fix, no dump. The baseline's "
                f"own pair time spreads by {base_spread:.1%} over the repeats.\n\n")
        f.write("| feature | timed | cost vs baseline | ns/atom-step | baseline ns/atom-step |\n")
        f.write("| --- | --- | --- | --- | --- |\n")
        for name, what, ratio, v, b in rows:
            f.write(f"| {name} | {what} | {ratio:.3f} | {v:.1f} | {b:.1f} |\n")
    for name, what, ratio, v, b in rows:
        print(f"{name}: {ratio:.3f} x baseline ({what})")
    print("wrote", os.path.join(out, "features.csv"))


if __name__ == "__main__":
    main()
