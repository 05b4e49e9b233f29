#!/usr/bin/python3
# BONDGRAN benchmark: the physical limit of the bonded pair loop on this machine.
# SPDX-License-Identifier: GPL-2.0-only
"""The lowest possible time per bond of pair bondgran's loop on this machine, and
our measured time as a fraction of it.

1. Builds and runs bench/roofline/roofline.cpp (STREAM-like triad bandwidth for
   working sets from L2 to DRAM size, peak scalar and vector multiply-add rates,
   sqrt and division throughput, clock; one core, CPU time).
2. Takes the bytes and flops one intact bond costs per step (counted from
   src/BONDGRAN/bondgran_law.h and pair_bondgran.cpp: BYTES and FLOPS below),
   hence the floors: bytes / bandwidth (the working set of a 20,000-sphere
   packing, history included, is 7-8 MB: beyond L2, within L3), flops / peak
   (scalar: the loop is scalar code) and the divider's occupancy (one sqrt and
   one or two divisions per bond); the lowest possible time is the largest of
   them (they can overlap).
3. Reads the measured Pair CPU time per atom-step of bench/results/pair.csv
   (bench/pair/bench_pair.py) and the number of pairs bondgran evaluates per
   atom and step (bonds per atom of each scene, from a short run of its deck),
   hence ns per evaluated bond, as a fraction of the floor.

Writes bench/results/roofline.csv and roofline.md (or to $BENCH_RESULTS).
Environment: BONDGRAN_BUILD (lmp_bondgran for the bond counts), BENCH_N,
BENCH_LATTICE_N (the scenes of bench_pair.py), ROOFLINE_REPEATS (5)."""
import argparse
import csv
import os
import subprocess
import sys
import time

from bondgran import bench, paths, readers, run

HERE = os.path.dirname(os.path.abspath(__file__))
N = int(os.environ.get("BENCH_N", "20000"))
LATTICE_N = int(os.environ.get("BENCH_LATTICE_N", "27"))
REPEATS = int(os.environ.get("ROOFLINE_REPEATS", "5"))

# Memory traffic of one intact bond per step, in bytes, at the level that holds
# the history (it does not fit in L2): what must come in and go out at least.
BYTES = {
    # 9 doubles (flag, d0, shear force 3, largest opening, branch vector 3) read;
    # shear force and branch vector written: the whole 72-byte record goes back
    "history": 72 + 72,
    # the neighbour's index and its history flag read, the flag written
    "neighbour list": 4 + 4 + 4,
    # the partner's x, omega (24 + 24), radius (8), type (4) read, force and
    # torque read and written (2 x 2 x 24): 156 bytes per atom and step, shared
    # by its bonds (3.0 per atom in the half list of both scenes)
    "partner atom (156 B / 3 bonds)": 52,
}

# Floating-point operations of one intact bond on the elastic fast path
# (bond_elastic), counted from the code: additions, subtractions,
# multiplications, one sqrt and the divisions, each counted as one flop.
# idle: no relative motion, no force (the random packing at rest, bonded at zero
# force: the rotation and the twist return at their first test, the tally is
# skipped); loaded: every part (the random packing under load, the lattice in
# both cases, whose bonds are loaded and vibrate).
FLOPS = {
    "idle": {"gather (branch vector, r^2)": 8, "geometry (1 div, 1 sqrt, normal, lever arms)": 14,
             "kinematics (increment, twist)": 48, "stiffness, strengths": 8,
             "normal force": 2, "rotation (|fs|^2 only)": 5, "shear increment": 6,
             "strength check": 8},
    "loaded": {"gather (branch vector, r^2)": 8, "geometry (1 div, 1 sqrt, normal, lever arms)": 14,
             "kinematics (increment, twist)": 48, "stiffness, strengths": 8,
             "normal force": 2, "rotation onto the new plane (1 div)": 33,
             "twist about the normal": 23, "shear increment": 6, "strength check": 8,
             "tally (forces, torques on both)": 33},
}
DIVIDER = {"idle": (1, 1), "loaded": (1, 2)}    # (sqrt, div) per bond


def path(scene, load):
    """Which bond path a scene and case exercise (FLOPS)."""
    return "idle" if (scene, load) == ("random", "rest") else "loaded"


def probe():
    """Build and run the probe: {metric: value}."""
    work = paths.build("bench-roofline")
    os.makedirs(work, exist_ok=True)
    exe = os.path.join(work, "roofline")
    src = os.path.join(HERE, "roofline.cpp")
    subprocess.run(["c++", "-O2", "-fno-math-errno", "-Wall", "-Wextra", "-o", exe, src],
                   check=True)
    out = subprocess.run(["nice", "-n", "10", exe, str(REPEATS)], capture_output=True, text=True,
                         check=True).stdout
    rows = list(csv.DictReader(out.splitlines()))
    return {r["metric"]: float(r["value"]) for r in rows}, rows


def bonds_per_atom(scene):
    """Pairs bondgran evaluates per atom and step in a scene: its bonds per atom."""
    work = paths.build("bench-roofline")
    if scene == "random":
        deck = paths.source("bench", "pair", "cost.lmp")
        var = {"restart": bench.packing_restart(N)}
    else:
        deck = paths.source("bench", "pair", "lattice.lmp")
        var = {"n": LATTICE_N}
    var.update({"STYLE": "bondgran", "LOAD": "rest", "nsteps": 0})
    r = run.run(deck, cwd=work, variables=var, screen=False)
    r.check()
    nb = readers.bonds_created(r.log)
    natoms = readers.loops(r.log)[-1]["atoms"]
    return nb / natoms, nb, natoms


def measured():
    """{(scene, load): (ns per atom-step, CPU, command)} of bench/results/pair.csv."""
    path = paths.source("bench", "results", "pair.csv")
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            for scene, pre in (("random", "pair"), ("lattice", "pair_lattice")):
                for load in ("rest", "load"):
                    if r["metric"] == f"{pre}_cpu_bondgran_{load}":
                        out[(scene, load)] = (float(r["value"]), r["command"])
    return out


def main():
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    m, rows = probe()
    bw = m["triad_8192kB"]          # GB/s = bytes/ns, the loop's working-set size
    bw_dram = m["triad_786432kB"]
    peak = m["peak_scalar_mul_add"]    # GFLOP/s = flops/ns
    nbytes = sum(BYTES.values())
    meas = measured()
    out_rows = []
    md = []
    cmd = "bench/roofline/roofline.py"
    for r in rows:
        out_rows.append({"metric": r["metric"], "value": r["value"], "unit": r["unit"],
                         "target": "", "command": cmd})
    floors = {}
    for load in ("idle", "loaded"):
        flops = sum(FLOPS[load].values())
        nsq, ndiv = DIVIDER[load]
        t_mem = nbytes / bw
        t_flop = flops / peak
        t_div = nsq * m["sqrt_throughput"] + ndiv * m["div_throughput"]
        floor = max(t_mem, t_flop, t_div)
        floors[load] = (flops, t_mem, t_flop, t_div, floor)
        for name, val, unit in (("bytes_per_bond", nbytes, "B"), ("flops_per_bond", flops, "flop"),
                                ("floor_memory", t_mem, "ns/bond"),
                                ("floor_memory_dram", nbytes / bw_dram, "ns/bond"),
                                ("floor_scalar_flops", t_flop, "ns/bond"),
                                ("floor_vector512_flops", flops / m["peak_fma512"], "ns/bond"),
                                ("floor_divider", t_div, "ns/bond"),
                                ("floor", floor, "ns/bond")):
            out_rows.append({"metric": f"bond_{name}_{load}", "value": f"{val:.4g}", "unit": unit,
                             "target": "", "command": cmd})
    scene_rows = []
    for scene in ("random", "lattice"):
        if not any(k[0] == scene for k in meas):
            continue
        bpa, nb, natoms = bonds_per_atom(scene)
        for load in ("rest", "load"):
            if (scene, load) not in meas:
                continue
            ns_atom, pcmd = meas[(scene, load)]
            ns_bond = ns_atom / bpa
            floor = floors[path(scene, load)][4]
            frac = floor / ns_bond
            scene_rows.append((scene, load, path(scene, load), nb, natoms, ns_atom, ns_bond,
                               floor, frac))
            out_rows.append({"metric": f"bond_measured_{scene}_{load}", "value": f"{ns_bond:.2f}",
                             "unit": "ns/bond", "target": "",
                             "command": f"{cmd} (Pair CPU time of bench/results/pair.csv / "
                                        f"{bpa:.3f} bonds per atom)"})
            out_rows.append({"metric": f"bond_floor_fraction_{scene}_{load}",
                             "value": f"{frac:.3f}", "unit": "floor/measured", "target": "",
                             "command": cmd})
    res = os.environ.get("BENCH_RESULTS") or paths.source("bench", "results")
    os.makedirs(res, exist_ok=True)
    with open(os.path.join(res, "roofline.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=bench.METRIC_FIELDS)
        w.writeheader()
        for r in out_rows:
            w.writerow(r)
    commit, dirty = bench.source_commit()
    load_avg = os.getloadavg()
    md.append("# The bonded pair loop against this machine's limits\n")
    md.append(f"- command: `{cmd}` (probe: `bench/roofline/roofline.cpp`, built with "
              f"`c++ -O2 -fno-math-errno`, {REPEATS} repeats, best; one core, timed by its CPU "
              f"time)")
    md.append(f"- date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; commit {commit}"
              f"{' (src modified)' if dirty else ''}; machine: {bench.machine()}; load average "
              f"{load_avg[0]:.2f} {load_avg[1]:.2f} {load_avg[2]:.2f} (shared with other jobs)\n")
    md.append("## The machine (one core)\n")
    md.append("| probe | value |\n| --- | ---: |")
    for r in rows:
        md.append(f"| {r['metric']} | {float(r['value']):.4g} {r['unit']} |")
    md.append("")
    md.append("triad_NkB: STREAM's a = b + s c over three arrays of N kB in all (24 bytes per "
              "element, write allocation not counted); 8,192 kB is the size of the loop's "
              "working set. peak_*: 12 independent multiply-add chains in registers (scalar "
              "mulsd + addsd; 256- and 512-bit FMA). sqrt/div: throughput of independent "
              "scalar operations.\n")
    md.append("## One intact bond per step\n")
    md.append("| bytes | B |\n| --- | ---: |")
    for k, v in BYTES.items():
        md.append(f"| {k} | {v} |")
    md.append(f"| **total** | **{nbytes}** |\n")
    for load in ("idle", "loaded"):
        md.append(f"Flops, {load} bond:\n")
        md.append("| part | flops |\n| --- | ---: |")
        for k, v in FLOPS[load].items():
            md.append(f"| {k} | {v} |")
        md.append(f"| **total** | **{sum(FLOPS[load].values())}** |\n")
    md.append("## Floors (ns per bond)\n")
    md.append("| | memory (L3, 8 MB triad) | memory (DRAM) | scalar flops | 512-bit flops | "
              "divider (sqrt + div) | **floor** (largest) |\n| --- | ---: | ---: | ---: | ---: | "
              "---: | ---: |")
    for load in ("idle", "loaded"):
        flops, t_mem, t_flop, t_div, floor = floors[load]
        md.append(f"| {load} | {t_mem:.2f} | {nbytes / bw_dram:.2f} | {t_flop:.2f} | "
                  f"{flops / m['peak_fma512']:.2f} | {t_div:.2f} | **{floor:.2f}** |")
    md.append("")
    md.append("## Measured against the floor\n")
    md.append("| scene | case | bond path | bonds / atoms | Pair CPU ns/atom-step | ns/bond | "
              "floor ns/bond | floor / measured |\n| --- | --- | --- | --- | ---: | ---: | ---: | "
              "---: |")
    for scene, load, pth, nb, natoms, ns_atom, ns_bond, floor, frac in scene_rows:
        md.append(f"| {scene} | {load} | {pth} | {nb} / {natoms} | {ns_atom:.1f} | {ns_bond:.2f} | "
                  f"{floor:.2f} | **{frac:.2f}** |")
    md.append("")
    md.append("The measured time per bond is the Pair CPU time per atom-step of "
              "`bench/results/pair.csv` divided by the bonds per atom (it also carries the "
              "few unbonded pairs of the list; the at-rest random packing's bonds carry no "
              "force and take the idle path, every other case the loaded one). The scalar-flop floor assumes every flop issues at the peak rate of "
              "independent chains; the loop's own chain of dependent operations per bond is "
              "long (geometry, then kinematics, rotation, twist, check, tally), which is where "
              "the rest of the time goes (bench/results/pair_issue20.md).")
    with open(os.path.join(res, "roofline.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
