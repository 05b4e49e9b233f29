#!/usr/bin/python3
# BONDGRAN: cost of the sandbox walls, fix wall/bondgran against LAMMPS's own
# wall fixes, on the sandbox deck itself.
#   /usr/bin/python3 bench/walls/bench_walls.py [--scale quick] [--repeats 2] [--np 2]
# The baseline is the same deck with its one fix wall/bondgran replaced by the
# four fixes it was written with before (wall/gran hooke/history for the floor
# and the far wall, wall/gran hooke for the frictionless front/back pair,
# wall/gran/region hooke/history on a moving plane region for the pushing wall;
# zero damping written as 1e-300). Runs alternate (A B A B ...), the loop time
# of the shortening run is compared as the median of the repeats.
# Writes bench/results/walls.md and walls.csv.
# SPDX-License-Identifier: GPL-2.0-only
import argparse
import csv
import os
import re
import statistics
import tempfile
import time

from bondgran import bench, paths, readers, run

DECK = paths.source("inputs", "sandbox", "in.sandbox")
RES = paths.source("bench", "results")


def replace_once(text, old, new):
    if text.count(old) != 1:
        raise SystemExit(f"bench_walls: the deck no longer contains exactly one '{old[:60]}...'")
    return text.replace(old, new)


def stock_deck(text):
    """The deck with LAMMPS's wall fixes instead of fix wall/bondgran."""
    def walls_block(kn, kt):
        return (f"fix             walls all wall/bondgran xlo v_xw {kn} {kt} ${{mus}} xhi ${{L}} "
                f"{kn} {kt} ${{mus}} &\n"
                f"                ylo 0.0 {kn} {kt} ${{mufb}} yhi ${{W}} {kn} {kt} ${{mufb}} &\n"
                f"                zlo 0.0 {kn} {kt} ${{muf}}\n")

    def stock_block(kn, kt, region):
        return (f"fix             floor all wall/gran hooke/history {kn} {kt} 1e-300 0.0 ${{muf}} 1 "
                "zplane 0.0 NULL\n"
                f"fix             right all wall/gran hooke/history {kn} {kt} 1e-300 0.0 ${{mus}} 1 "
                "xplane NULL ${L}\n"
                f"fix             fb all wall/gran ${{fbmodel}} {kn} {kt} 1e-300 0.0 ${{mufb}} 1 "
                "yplane 0.0 ${W}\n"
                f"fix             left all wall/gran/region hooke/history {kn} {kt} 1e-300 0.0 "
                f"${{mus}} 1 region {region}\n")

    t = replace_once(text, walls_block("${kws}", "${kwts}"),
                     'if "${ffb} == 0" then "variable fbmodel string hooke" '
                     'else "variable fbmodel string hooke/history"\n'
                     "region          lwall plane 0.0 0 0 1 0 0 side in units box\n"
                     + stock_block("${kws}", "${kwts}", "lwall"))
    t = replace_once(t, "unfix           walls\n",
                     "unfix           floor\nunfix           right\nunfix           fb\n"
                     "unfix           left\n")
    t = replace_once(t, walls_block("${kw}", "${kwt}"), stock_block("${kw}", "${kwt}", "lwall"))
    t = replace_once(t, "variable        xw   equal v_xwt\n",
                     "region          lwmove plane 0.0 0 0 1 0 0 side in units box move v_xwt "
                     "NULL NULL\nunfix           left\n"
                     "fix             left all wall/gran/region hooke/history ${kw} ${kwt} 1e-300 "
                     "0.0 ${mus} 1 region lwmove\n")
    # the depth check and the record from atom variables instead of the fix's vector
    t = replace_once(t, "variable        wallpen equal "
                     "0.5*(f_walls[4]+f_walls[20]+abs(f_walls[4]-f_walls[20]))\n",
                     "compute         rad all property/atom radius\n"
                     "variable        penw atom v_xwt+c_rad-x\n"
                     "variable        penf atom c_rad-z\n"
                     "variable        pen  atom 0.5*(v_penw+v_penf+abs(v_penw-v_penf))\n"
                     "compute         penmax all reduce max v_pen\n"
                     "variable        wallpen equal c_penmax\n")
    t = replace_once(t, " $(f_walls[2]:%.6g) $(f_walls[4]:%.6g)", "")
    t = replace_once(t, " wall_force wall_overlap", "")
    code = "\n".join(ln.split("#")[0] for ln in t.splitlines())
    if "f_walls" in code or "wall/bondgran" in code:
        raise SystemExit("bench_walls: the stock deck still uses fix walls")
    return t


def run_deck(deck_path, out, scale, np):
    r = run.run(deck_path, cwd=paths.source(), np=np, log=os.path.join(out, "log.lammps"),
                variables={"out": out, "scale": scale})
    if r.rc != 0:
        raise SystemExit(f"bench_walls: run failed:\n{r.out[-2000:]}\n{r.err[-2000:]}")
    last = readers.loops(r.log)[-1]
    done = re.search(r"BONDGRAN-SANDBOX: done, shortening (\S+), broken (\d+), tensile (\d+), "
                     r"shear (\d+)", r.out)
    return {"wall": r.wall, "loop": last["time"], "steps": last["steps"], "atoms": last["atoms"],
            "modify": last["sections"]["Modify"]["avg"],
            "broken": int(done.group(2)), "tensile": int(done.group(3))}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scale", default="quick")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--np", type=int, default=2)
    a = ap.parse_args()
    load0 = os.getloadavg()
    work = tempfile.mkdtemp(prefix="bench-walls-")
    stock = os.path.join(work, "in.sandbox.stock")
    with open(DECK) as f:
        text = f.read()
    with open(stock, "w") as f:
        f.write(stock_deck(text))
    res = {"wall/bondgran": [], "wall/gran": []}
    for r in range(a.repeats):
        for name, deck in (("wall/bondgran", DECK), ("wall/gran", stock)):
            out = os.path.join(work, f"{name.replace('/', '_')}-{r}")
            os.makedirs(out)
            res[name].append(run_deck(deck, out, a.scale, a.np))
            x = res[name][-1]
            print(f"{name:14s} repeat {r}: loop {x['loop']:.2f} s, modify {x['modify']:.2f} s, "
                  f"broken {x['broken']}", flush=True)

    def med(name, key):
        return statistics.median(x[key] for x in res[name])
    ours, base = "wall/bondgran", "wall/gran"
    ratio = med(ours, "loop") / med(base, "loop")
    mod_ratio = med(ours, "modify") / med(base, "modify")
    saved = 1.0 - ratio
    cmd = f"/usr/bin/python3 bench/walls/bench_walls.py --scale {a.scale} --repeats {a.repeats} --np {a.np}"
    os.makedirs(RES, exist_ok=True)
    rows = [
        ("walls_loop_ratio_vs_wall_gran", f"{ratio:.4f}", "ratio", "<= 1.0", cmd),
        ("walls_modify_ratio_vs_wall_gran", f"{mod_ratio:.4f}", "ratio", "", cmd),
        ("walls_loop_bondgran", f"{med(ours, 'loop'):.2f}", "s", "", cmd),
        ("walls_loop_wall_gran", f"{med(base, 'loop'):.2f}", "s", "", cmd),
    ]
    with open(os.path.join(RES, "walls.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["metric", "value", "unit", "target", "command"])
        w.writerows(rows)
    atoms = res[ours][0]["atoms"]
    steps = res[ours][0]["steps"]
    with open(os.path.join(RES, "walls.md"), "w") as f:
        f.write("# Sandbox walls: fix wall/bondgran against LAMMPS's wall fixes\n\n")
        commit, dirty = bench.source_commit()
        f.write(f"`{cmd}`  \n{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, commit "
                f"{commit}{' (src/ modified)' if dirty else ''}, {bench.cpu_model()}, {a.np} MPI ranks, "
                f"load before start {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}\n\n")
        f.write(f"Shortening run of the {a.scale} sandbox ({atoms} spheres, {steps} steps), the "
                "same deck with its walls as one `fix wall/bondgran` or as LAMMPS's four "
                "(`wall/gran hooke/history` floor and far wall, `wall/gran hooke` front/back, "
                "`wall/gran/region hooke/history` on a moving plane region), runs alternating. "
                "Loop = LAMMPS's loop time of the shortening run (median of the repeats), "
                "Modify = its Modify section (mean over ranks). The two decks differ in "
                "round-off only (tests/lammps/test_wall.py), which the bonded layer amplifies: "
                "the break counts differ as two equal-settings runs on different rank counts "
                "would.\n\n")
        f.write("| walls | repeat | loop (s) | Modify (s) | broken | tensile |\n")
        f.write("| --- | --- | ---: | ---: | ---: | ---: |\n")
        for name in (ours, base):
            for r, x in enumerate(res[name]):
                f.write(f"| {name} | {r} | {x['loop']:.2f} | {x['modify']:.2f} | {x['broken']} "
                        f"| {x['tensile']} |\n")
        f.write(f"\nLoop ratio wall/bondgran / wall/gran: **{ratio:.3f}** ({100 * saved:.1f}% of "
                f"the loop saved); Modify ratio {mod_ratio:.3f}.\n")
    print(f"loop ratio {ratio:.4f}, modify ratio {mod_ratio:.4f} -> {RES}/walls.md")


if __name__ == "__main__":
    main()
