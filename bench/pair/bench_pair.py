#!/usr/bin/python3
# BONDGRAN benchmark: cost per atom-step of pair bondgran against LAMMPS's own
# gran/hooke/history on the same packing with the same neighbour settings,
# at rest and under loading (isotropic compression). Ratios of the Pair time
# in the same script, medians of repeats: wall time (LAMMPS' Pair row) and CPU
# time (the same row's %CPU, from `timer full`), which a process sharing the
# cores with other jobs does not accumulate while it is descheduled.
# SPDX-License-Identifier: GPL-2.0-only
"""Cost per atom-step of pair bondgran against gran/hooke/history on the benchmark
packing, at rest and under isotropic compression: Pair wall and CPU time, medians
of interleaved repeats. Writes bench/results/pair.csv; see bench/pair/README.md.

Environment: BENCH_N (spheres, 20000), BENCH_STEPS (2000), BENCH_REPEATS (3);
BONDGRAN_BUILD, BONDGRAN_LMP (bondgran.paths)."""
import argparse
import os
import statistics
import sys
import time

from bondgran import bench, paths, readers, run

HERE = os.path.dirname(os.path.abspath(__file__))
N = int(os.environ.get("BENCH_N", "20000"))
STEPS = int(os.environ.get("BENCH_STEPS", "2000"))
REPEATS = int(os.environ.get("BENCH_REPEATS", "3"))


def lmp(deck, variables, cwd):
    """Run input file `deck` (screen off): the text of its log. Stops on failure."""
    r = run.run(deck, cwd=cwd, variables=variables, screen=False)
    if r.rc != 0:
        sys.exit("lammps failed:\n" + r.log[-3000:])
    return r.log


def pair_times(log):
    """Pair wall time, Pair CPU time, steps, atoms and loop time of the last run in a
    log written with `timer full` (the breakdown's %CPU column)."""
    last = readers.loops(log)[-1]
    pair = last["sections"]["Pair"]
    wall = pair["avg"]
    return wall, wall * pair["cpu"] / 100.0, last["steps"], last["atoms"], last["time"]


def main():
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    restart = bench.packing_restart(N)
    work = paths.build("bench-pair")
    rows = []
    load0 = os.getloadavg()
    for load in ("rest", "load"):
        res = {"bondgran": [], "hooke": []}
        cpu = {"bondgran": [], "hooke": []}
        for rep in range(REPEATS):
            for style in ("hooke", "bondgran"):
                log = lmp(os.path.join(HERE, "cost.lmp"),
                          {"restart": restart, "STYLE": style, "LOAD": load, "nsteps": STEPS},
                          work)
                tp, tc, steps, natoms, loop = pair_times(log)
                res[style].append(tp / (steps * natoms))
                cpu[style].append(tc / (steps * natoms))
        b = statistics.median(res["bondgran"])
        h = statistics.median(res["hooke"])
        bc = statistics.median(cpu["bondgran"])
        hc = statistics.median(cpu["hooke"])
        rows.append((load, b, h, b / h, bc, hc, bc / hc))
        print(f"{load}: bondgran {b*1e9:.1f} ns/atom-step, gran/hooke/history {h*1e9:.1f} "
              f"ns/atom-step, ratio {b/h:.3f}; CPU {bc*1e9:.1f} / {hc*1e9:.1f}, ratio {bc/hc:.3f}")
    load1 = os.getloadavg()
    out = paths.source("bench", "results")
    os.makedirs(out, exist_ok=True)
    cmd = f"BENCH_N={N} BENCH_STEPS={STEPS} " + (f"BENCH_REPEATS={REPEATS} " if REPEATS != 3 else "") + \
        "bench/pair/bench_pair.py"
    with open(os.path.join(out, "pair.csv"), "w") as f:
        f.write("metric,value,unit,target,command\n")
        note = f"{cmd} (load average {load0[0]:.2f} before, {load1[0]:.2f} after)"
        for load, b, h, r, bc, hc, rc in rows:
            f.write(f"pair_cost_bondgran_{load},{b*1e9:.2f},ns/atom-step,,{note}\n")
            f.write(f"pair_cost_gran_hooke_history_{load},{h*1e9:.2f},ns/atom-step,,{note}\n")
            f.write(f"pair_cost_ratio_{load},{r:.3f},ratio,<=1.0,{note}\n")
            f.write(f"pair_cpu_bondgran_{load},{bc*1e9:.2f},ns/atom-step,,{note}\n")
            f.write(f"pair_cpu_gran_hooke_history_{load},{hc*1e9:.2f},ns/atom-step,,{note}\n")
            f.write(f"pair_cpu_ratio_{load},{rc:.3f},ratio,<=1.0,{note}\n")
    print("wrote", os.path.join(out, "pair.csv"), time.strftime("%Y-%m-%d"))


if __name__ == "__main__":
    main()
