#!/usr/bin/python3
# BONDGRAN: cost of fix bondgran/fracture (see README.md)
# SPDX-License-Identifier: GPL-2.0-only
"""Runs in.bench with and without the fix, interleaved, `--repeats` times each,
for a packing in which no bond breaks and one in which bonds break at every
step; writes bench/results/fracture.csv and prints a Markdown table."""
import argparse
import os
import re
import statistics
import tempfile

from bondgran import paths, run

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = paths.source()
CASES = {"intact": "4.5e6", "breaking": "4.5e4"}
TARGETS = {"intact": 1.02, "breaking": 1.10}


def measure(cwd, t, fix, a):
    r = run.run(os.path.join(HERE, "in.bench"), cwd=cwd, log=None,
                variables={"n": a.n, "t": t, "v": "0.05", "steps": a.steps, "fix": fix,
                           "nsync": a.nsync})
    if r.rc != 0:
        raise RuntimeError(f"{r.cmd} failed")
    loop = r.loops()[0]["time"]     # in.bench has one run
    m = re.search(r"fix bondgran/fracture fr: (\d+) bond ruptures", r.out)
    return loop, r.cpu, int(m.group(1)) if m else None, " ".join(r.cmd[1:]).replace(ROOT + "/", "")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--n", type=int, default=16)
    p.add_argument("--steps", type=int, default=2000)
    p.add_argument("--nsync", type=int, default=100)
    p.add_argument("--csv", default=paths.source("bench", "results", "fracture.csv"))
    a = p.parse_args()
    rows = []
    table = []
    with tempfile.TemporaryDirectory() as cwd:
        for case, t in CASES.items():
            times = {0: [], 1: []}
            cpus = {0: [], 1: []}
            events = None
            cmds = {}
            for _ in range(a.repeats):
                for fix in (0, 1):
                    loop, cpu, ev, cmd = measure(cwd, t, fix, a)
                    times[fix].append(loop)
                    cpus[fix].append(cpu)
                    cmds[fix] = cmd
                    if ev is not None:
                        events = ev
            m0, m1 = statistics.median(times[0]), statistics.median(times[1])
            ratio = m1 / m0
            c0, c1 = statistics.median(cpus[0]), statistics.median(cpus[1])
            rows.append((f"{case}_time_without_fix", m0, "s", "", cmds[0]))
            rows.append((f"{case}_time_with_fix", m1, "s", "", cmds[1]))
            rows.append((f"{case}_ratio", ratio, "x", f"<={TARGETS[case]}", cmds[1]))
            rows.append((f"{case}_cpu_without_fix", c0, "s", "", cmds[0]))
            rows.append((f"{case}_cpu_with_fix", c1, "s", "", cmds[1]))
            rows.append((f"{case}_cpu_ratio", c1 / c0, "x", f"<={TARGETS[case]}", cmds[1]))
            rows.append((f"{case}_events", events, "count", "", cmds[1]))
            table.append((case, events, m0, m1, ratio, c0, c1, c1 / c0))
    os.makedirs(os.path.dirname(a.csv), exist_ok=True)
    with open(a.csv, "w") as f:
        f.write("metric,value,unit,target,command\n")
        for r in rows:
            v = f"{r[1]:.6g}" if isinstance(r[1], float) else str(r[1])
            f.write(f"{r[0]},{v},{r[2]},{r[3]},\"{r[4]}\"\n")
    print(f"{a.n ** 3} atoms, {a.steps} steps, N = {a.nsync}, median of {a.repeats}\n")
    print("| case | ruptures | loop without (s) | loop with (s) | loop ratio | CPU without (s) "
          "| CPU with (s) | CPU ratio |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for c, ev, m0, m1, r, c0, c1, rc in table:
        print(f"| {c} | {ev} | {m0:.3f} | {m1:.3f} | {r:.3f} | {c0:.3f} | {c1:.3f} | {rc:.3f} |")


if __name__ == "__main__":
    main()
