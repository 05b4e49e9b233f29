#!/usr/bin/python3
# BONDGRAN benchmark: cost per atom-step of pair bondgran against LAMMPS's own
# gran/hooke/history on the same scene with the same neighbour settings, at
# rest and under loading (isotropic compression). Ratios of the Pair time in
# the same script, medians of interleaved repeats: wall time (LAMMPS' Pair row)
# and CPU time (the same row's %CPU, from `timer full`), which a process sharing
# the cores with other jobs does not accumulate while it is descheduled.
# SPDX-License-Identifier: GPL-2.0-only
"""Cost per atom-step of pair bondgran against gran/hooke/history, at rest and
under isotropic compression, on two scenes:

  random   the benchmark packing (bench/pair/packing.lmp, radii 0.5-1 m, jammed;
           bonds made with gamma 1.01 at zero force; cost.lmp)
  lattice  a contact-dense lattice (lattice.lmp): every sphere overlaps its six
           neighbours, bondgran has one loaded bond per contact

Pair wall and CPU time, medians of interleaved repeats (in each repeat every
style and build runs once, in turn). Writes bench/results/pair.csv (or
$BENCH_RESULTS/pair.csv); see bench/pair/README.md.

Environment: BENCH_N (spheres of the random packing, 20000), BENCH_LATTICE_N
(lattice cells per side, 27: 19,683 spheres), BENCH_STEPS (2000),
BENCH_REPEATS (3), BENCH_SCENES (random,lattice), BENCH_LOADS (rest,load);
BENCH_VARIANTS: more builds of lmp_bondgran to run bondgran from in the same
interleaving, as name=directory[,name=directory...] (a directory holding
lmp_bondgran and its libbondgran.so; e.g. base=/path/to/main/build for an A/B
comparison, native=build-native); each gets its own rows. BONDGRAN_BUILD,
BONDGRAN_LMP (bondgran.paths): the build of the main rows and of the
gran/hooke/history runs."""
import argparse
import os
import statistics
import sys
import time

from bondgran import bench, paths, readers, run

HERE = os.path.dirname(os.path.abspath(__file__))
N = int(os.environ.get("BENCH_N", "20000"))
LATTICE_N = int(os.environ.get("BENCH_LATTICE_N", "27"))
STEPS = int(os.environ.get("BENCH_STEPS", "2000"))
REPEATS = int(os.environ.get("BENCH_REPEATS", "3"))
SCENES = [s for s in os.environ.get("BENCH_SCENES", "random,lattice").split(",") if s]
LOADS = [s for s in os.environ.get("BENCH_LOADS", "rest,load").split(",") if s]


def variants():
    """[(name, lmp executable, extra environment)]: the main build first."""
    out = [("bondgran", None, {})]
    spec = os.environ.get("BENCH_VARIANTS", "")
    for item in [s for s in spec.split(",") if s]:
        name, _, d = item.partition("=")
        d = os.path.abspath(d)
        exe = os.path.join(d, "lmp_bondgran")
        if not name or not os.path.exists(exe):
            sys.exit(f"BENCH_VARIANTS: '{item}' is not name=directory with lmp_bondgran")
        # the executable's RUNPATH points at its original build: LD_LIBRARY_PATH
        # (searched first) makes it load the libbondgran.so next to it
        out.append((name, exe, {"LD_LIBRARY_PATH": d}))
    return out


def lmp(deck, variables, cwd, exe=None, env=None):
    """Run input file `deck` (screen off): the text of its log. Stops on failure."""
    r = run.run(deck, cwd=cwd, variables=variables, screen=False, lmp=exe, env=env)
    if r.rc != 0:
        sys.exit("lammps failed:\n" + r.log[-3000:] + r.err[-2000:])
    return r.log


def pair_times(log):
    """Pair wall time, Pair CPU time, steps, atoms and loop time of the last run in a
    log written with `timer full` (the breakdown's %CPU column)."""
    last = readers.loops(log)[-1]
    pair = last["sections"]["Pair"]
    wall = pair["avg"]
    return wall, wall * pair["cpu"] / 100.0, last["steps"], last["atoms"], last["time"]


def scene_run(scene, style, load, work, exe=None, env=None):
    """(Pair wall, Pair CPU) per atom-step of one run."""
    if scene == "random":
        deck = os.path.join(HERE, "cost.lmp")
        var = {"restart": bench.packing_restart(N)}
    else:
        deck = os.path.join(HERE, "lattice.lmp")
        var = {"n": LATTICE_N}
    var.update({"STYLE": style, "LOAD": load, "nsteps": STEPS})
    tp, tc, steps, natoms, _ = pair_times(lmp(deck, var, work, exe, env))
    return tp / (steps * natoms), tc / (steps * natoms)


def main():
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    work = paths.build("bench-pair")
    os.makedirs(work, exist_ok=True)
    vs = variants()
    rows = []
    load0 = os.getloadavg()
    for scene in SCENES:
        for load in LOADS:
            wall = {name: [] for name, _, _ in vs}
            cpu = {name: [] for name, _, _ in vs}
            wall["hooke"], cpu["hooke"] = [], []
            for rep in range(REPEATS):
                # interleaved: the contact model, then each build of bondgran in turn
                tw, tc = scene_run(scene, "hooke", load, work)
                wall["hooke"].append(tw)
                cpu["hooke"].append(tc)
                for name, exe, env in vs:
                    tw, tc = scene_run(scene, "bondgran", load, work, exe, env)
                    wall[name].append(tw)
                    cpu[name].append(tc)
            h = statistics.median(wall["hooke"])
            hc = statistics.median(cpu["hooke"])
            for name, _, _ in vs:
                b = statistics.median(wall[name])
                bc = statistics.median(cpu[name])
                # per-repeat ratios too: their median is less sensitive to a slow round
                rw = statistics.median([x / y for x, y in zip(wall[name], wall["hooke"])])
                rc = statistics.median([x / y for x, y in zip(cpu[name], cpu["hooke"])])
                rows.append((scene, load, name, b, h, b / h, bc, hc, bc / hc, rw, rc))
                print(f"{scene} {load} {name}: {b*1e9:.1f} ns/atom-step against "
                      f"gran/hooke/history {h*1e9:.1f}, ratio {b/h:.3f} (median of per-repeat "
                      f"ratios {rw:.3f}); CPU {bc*1e9:.1f} / {hc*1e9:.1f}, ratio {bc/hc:.3f} "
                      f"({rc:.3f})", flush=True)
    load1 = os.getloadavg()
    out = os.environ.get("BENCH_RESULTS") or paths.source("bench", "results")
    os.makedirs(out, exist_ok=True)
    env_part = f"BENCH_N={N} BENCH_STEPS={STEPS} BENCH_REPEATS={REPEATS} "
    if "lattice" in SCENES:
        env_part += f"BENCH_LATTICE_N={LATTICE_N} "
    if os.environ.get("BENCH_VARIANTS"):
        env_part += f"BENCH_VARIANTS={os.environ['BENCH_VARIANTS']} "
    note = f"{env_part}bench/pair/bench_pair.py (load average {load0[0]:.2f} before, " \
        f"{load1[0]:.2f} after)"
    with open(os.path.join(out, "pair.csv"), "w") as f:
        f.write("metric,value,unit,target,command\n")
        for scene, load, name, b, h, r, bc, hc, rc, rw, rcc in rows:
            # the random packing keeps its historical metric names
            pre = "pair" if scene == "random" else f"pair_{scene}"
            who = "bondgran" if name == "bondgran" else f"bondgran_{name}"
            tag = "" if name == "bondgran" else f"_{name}"
            f.write(f"{pre}_cost_{who}_{load},{b*1e9:.2f},ns/atom-step,,\"{note}\"\n")
            if name == "bondgran":
                f.write(f"{pre}_cost_gran_hooke_history_{load},{h*1e9:.2f},ns/atom-step,,"
                        f"\"{note}\"\n")
            f.write(f"{pre}_cost_ratio{tag}_{load},{r:.3f},ratio,<=0.7,\"{note}\"\n")
            f.write(f"{pre}_cost_ratio_of_repeats{tag}_{load},{rw:.3f},ratio,<=0.7,\"{note}\"\n")
            f.write(f"{pre}_cpu_{who}_{load},{bc*1e9:.2f},ns/atom-step,,\"{note}\"\n")
            if name == "bondgran":
                f.write(f"{pre}_cpu_gran_hooke_history_{load},{hc*1e9:.2f},ns/atom-step,,"
                        f"\"{note}\"\n")
            f.write(f"{pre}_cpu_ratio{tag}_{load},{rc:.3f},ratio,<=0.7,\"{note}\"\n")
            f.write(f"{pre}_cpu_ratio_of_repeats{tag}_{load},{rcc:.3f},ratio,<=0.7,\"{note}\"\n")
    print("wrote", os.path.join(out, "pair.csv"), time.strftime("%Y-%m-%d"))


if __name__ == "__main__":
    main()
