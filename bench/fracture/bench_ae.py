#!/usr/bin/python3
# BONDGRAN: cost of the acoustic-emission events of fix bondgran/fracture (events yes)
# SPDX-License-Identifier: GPL-2.0-only
"""Runs in.bench (README.md) with fix bondgran/fracture without and with `events yes`,
interleaved, `--repeats` times each, for the packing in which no bond breaks and the
one in which bonds break at every step (a burst of ~40 ruptures per step: the worst
case, events open at every step); writes bench/results/ae.csv and prints a table.
The fix's own cost with events no is measured by bench.py (the events code is one
test per step when off)."""
import argparse
import os
import re
import statistics
import subprocess
import tempfile

from bondgran import paths, run

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = paths.source()
CASES = {"intact": "4.5e6", "breaking": "4.5e4"}


def measure(cwd, t, fix, a):
    r = run.run(os.path.join(HERE, "in.bench"), cwd=cwd, log=None,
                variables={"n": a.n, "t": t, "v": "0.05", "steps": a.steps, "fix": fix,
                           "nsync": a.nsync})
    if r.rc != 0:
        raise RuntimeError(f"{r.cmd} failed:\n{r.out[-2000:]}")
    loop = r.loops()[0]["time"]
    m = re.search(r"fix bondgran/fracture fr: (\d+) bond ruptures", r.out)
    nev = None
    cat = os.path.join(cwd, "events.events.txt")
    if fix == 2 and os.path.exists(cat):
        nev = sum(1 for ln in open(cat) if ln.strip() and not ln.startswith("#"))
    return loop, r.cpu, int(m.group(1)) if m else None, nev, \
        " ".join(r.cmd[1:]).replace(ROOT + "/", "")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--n", type=int, default=16)
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--nsync", type=int, default=100)
    p.add_argument("--csv", default=paths.source("bench", "results", "ae.csv"))
    a = p.parse_args()
    load = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    rows, table = [], []
    with tempfile.TemporaryDirectory() as cwd:
        for case, t in CASES.items():
            times = {1: [], 2: []}
            cpus = {1: [], 2: []}
            rupt = nev = None
            cmds = {}
            for _ in range(a.repeats):
                for fix in (1, 2):
                    loop, cpu, ev, ne, cmd = measure(cwd, t, fix, a)
                    times[fix].append(loop)
                    cpus[fix].append(cpu)
                    cmds[fix] = cmd
                    rupt = ev if ev is not None else rupt
                    nev = ne if ne is not None else nev
            m1, m2 = statistics.median(times[1]), statistics.median(times[2])
            c1, c2 = statistics.median(cpus[1]), statistics.median(cpus[2])
            rows += [(f"ae_{case}_loop_events_no", m1, "s", "", cmds[1]),
                     (f"ae_{case}_loop_events_yes", m2, "s", "", cmds[2]),
                     (f"ae_{case}_loop_ratio", m2 / m1, "x", "", cmds[2]),
                     (f"ae_{case}_cpu_ratio", c2 / c1, "x", "", cmds[2]),
                     (f"ae_{case}_ruptures", rupt, "count", "", cmds[2]),
                     (f"ae_{case}_events", nev, "count", "", cmds[2])]
            table.append((case, rupt, nev, m1, m2, m2 / m1, c1, c2, c2 / c1))
    os.makedirs(os.path.dirname(a.csv), exist_ok=True)
    with open(a.csv, "w") as f:
        f.write("metric,value,unit,target,command\n")
        for r in rows:
            v = f"{r[1]:.6g}" if isinstance(r[1], float) else str(r[1])
            f.write(f"{r[0]},{v},{r[2]},{r[3]},\"{r[4]}\"\n")
    print(f"{a.n ** 3} atoms, {a.steps} steps, N = {a.nsync}, median of {a.repeats}, "
          f"interleaved; load: {load}\n")
    print("| case | ruptures | events | loop events no (s) | loop events yes (s) | loop ratio "
          "| CPU no (s) | CPU yes (s) | CPU ratio |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for c, ru, ne, m1, m2, r, c1, c2, rc in table:
        print(f"| {c} | {ru} | {ne} | {m1:.3f} | {m2:.3f} | {r:.3f} | {c1:.3f} | {c2:.3f} "
              f"| {rc:.3f} |")


if __name__ == "__main__":
    main()
