#!/usr/bin/python3
# BONDGRAN benchmark: cost per atom-step of pair_style bondgran (LAMMPS, 1 MPI
# rank) against YADE's JCFpm (Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM,
# 1 thread) on the same bonded packing with the same parameters, at rest and
# under isotropic compression of the periodic cell. Timed runs are interleaved,
# medians of repeats. An untimed run of each code records the virial pressure
# and the intact bonds over the load run, to show that both compute the same
# scene. Writes bench/results/yade.csv, yade.md and two rows of summary.csv.
#   /usr/bin/python3 bench/yade/bench_yade.py   (BENCH_N, BENCH_STEPS, BENCH_REPEATS)
# See bench/yade/README.md.
# SPDX-License-Identifier: GPL-2.0-only
"""Cost per atom-step of pair bondgran (LAMMPS, 1 rank) against YADE's JCFpm (1
thread) on the same bonded packing, at rest and under isotropic compression, and
the same scene's pressure and intact bonds in both codes. Writes
bench/results/yade.csv, yade.md and two rows of summary.csv; see bench/yade/README.md.

Environment: BENCH_N (spheres, comma-separated list; 5000), BENCH_STEPS (2000),
BENCH_REPEATS (3), BENCH_YADE_COLLIDER ("verletDist=0.1"), BENCH_RESULTS
(bench/results), YADE (the executable); BONDGRAN_BUILD, BONDGRAN_LMP (bondgran.paths)."""
import argparse
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

from bondgran import bench, paths, readers, run
from bondgran.yade import executable as yade_executable

BUILD = paths.build()
LMP = paths.lmp()
WORK = paths.build("bench-yade")
YADE = yade_executable()
NS = [int(v) for v in os.environ.get("BENCH_N", "5000").split(",") if v.strip()]
STEPS = int(os.environ.get("BENCH_STEPS", "2000"))
REPEATS = int(os.environ.get("BENCH_REPEATS", "3"))
# InsertionSortCollider attributes of the YADE scene: verletDist 0.1 m is the
# LAMMPS neighbour skin of cost.lmp (YADE's default, -0.5 = half the smallest
# radius, is slower here: see README.md); "" = YADE's defaults
COLLIDER = os.environ.get("BENCH_YADE_COLLIDER", "verletDist=0.1")
WARMUP = 200        # cost.lmp: run 200, then run ${nsteps}
DT = 2e-5
ERATE = -0.5        # fix deform ... erate -0.5 (each axis)
EVERY = 200         # physics check: record every EVERY steps
HERE = os.path.dirname(os.path.abspath(__file__))
COST = paths.source("bench", "pair", "cost.lmp")
# BENCH_RESULTS: where yade.csv, yade.md and summary.csv are (default bench/results)
RESULTS = os.path.abspath(os.environ.get("BENCH_RESULTS") or paths.source("bench", "results"))


def lmp(deck, variables, cwd, log="log.lammps"):
    """Run input file `deck` (screen off); the text of its log. Stops on failure."""
    r = run.run(deck, cwd=cwd, variables=variables, log=log, screen=False)
    if r.rc != 0:
        sys.exit(f"lammps failed: {' '.join(r.cmd)}\n{r.log[-3000:]}{r.err[-2000:]}")
    return r.log


def yade(args, cwd):
    env = dict(os.environ, OMP_NUM_THREADS="1", YADE_COLLIDER=COLLIDER)
    env.pop("DISPLAY", None)
    out = os.path.join(cwd, "yade.json")
    if os.path.exists(out):
        os.remove(out)
    p = subprocess.run([YADE, "-n", "-x", "-j1", os.path.join(HERE, "jcfpm_scene.py")] + args
                       + [out], cwd=cwd, capture_output=True, text=True, env=env)
    if p.returncode != 0 or not os.path.exists(out):
        sys.exit("yade failed: " + " ".join(args) + "\n" + p.stdout[-3000:] + p.stderr[-3000:])
    return json.load(open(out))


def loop_times(log):
    """(loop time, steps, atoms, pair time, CPU share) of every run in a log."""
    return [(r["time"], r["steps"], r["atoms"], r["sections"]["Pair"]["avg"], r["cpu_use"])
            for r in readers.loops(log)]


def thermo_rows(log):
    """The rows of every thermo table of a log, as {column: value}."""
    rows = []
    for t in readers.thermo_tables(log):
        cols = {c: v.tolist() for c, v in t.items()}
        rows += [{c: v[k] for c, v in cols.items()} for k in range(t.nrows)]
    return rows


def bonds_created(log):
    n = readers.bonds_created(log)
    if n is None:
        sys.exit("no 'bondgran/create: N bonds created' in the LAMMPS log")
    return n


def prepare(n):
    """Packing restart (bondgran.bench.packing_restart), its data file and the YADE sphere
    file (cell origin at 0, positions wrapped into the cell)."""
    os.makedirs(WORK, exist_ok=True)
    restart = bench.packing_restart(n)
    data = os.path.join(WORK, f"packing-{n}.data")
    spheres = os.path.join(WORK, f"packing-{n}.spheres")
    if not os.path.exists(spheres) or os.path.getmtime(spheres) < os.path.getmtime(restart):
        with open(os.path.join(WORK, "in.todata"), "w") as f:
            f.write(f"read_restart {restart}\nwrite_data {data} nocoeff\n")
        lmp("in.todata", {}, WORK)
        d = readers.read_data(data)
        box, atoms = d.box, d.atoms.tolist()
        lo = [box[c][0] for c in "xyz"]
        L = [box[c][1] - box[c][0] for c in "xyz"]
        with open(spheres + ".tmp", "w") as f:
            f.write("# cell %.17g %.17g %.17g\n" % tuple(L))
            for a in atoms:
                x = [(a[4 + k] - lo[k]) % L[k] for k in range(3)]
                f.write("%.17g %.17g %.17g %.17g %.17g\n" % (x[0], x[1], x[2], 0.5 * a[2], a[3]))
        os.rename(spheres + ".tmp", spheres)
    d = readers.read_data(data)
    box, step0 = d.box, d.timestep
    vol0 = math.prod(box[c][1] - box[c][0] for c in "xyz")
    return restart, spheres, vol0, step0


def matched_rate():
    """YADE's velGrad is a constant true strain rate; cost.lmp's fix deform erate
    is an engineering rate from the box at the start of each run (200 warm-up
    steps, then STEPS): the true rate giving the same box at the end."""
    tw, ts = WARMUP * DT, STEPS * DT
    return math.log((1 + ERATE * tw) * (1 + ERATE * ts)) / (tw + ts)


def timed_lammps(restart, load, nsteps):
    deck = os.path.join(WORK, "in.cost")
    # cost.lmp verbatim, then (untimed, after its runs) the end state
    with open(deck, "w") as f:
        f.write(f"include {COST}\n"
                "compute pv all pressure NULL virial\n"
                "fix frac all bondgran/fracture 100000000 end.txt\n"
                "thermo_style custom step c_pv vol f_frac[4]\n"
                "thermo_modify format float %.10g\nrun 0\n")
    log = lmp(deck, {"restart": restart, "STYLE": "bondgran", "LOAD": load, "nsteps": nsteps},
              WORK)
    runs = loop_times(log)
    loop, steps, natoms, pair, share = runs[-2]    # the timed run (the last is the run 0)
    end = thermo_rows(log)[-1]
    return {"loop": loop, "pair": pair, "cpu": loop * share, "steps": steps, "atoms": natoms,
            "bonds": bonds_created(log), "intact_end": int(end["f_frac[4]"]),
            "press_end": end["c_pv"], "vol_end": end["Volume"]}


def physics_lammps(restart, load, step0):
    log = lmp(os.path.join(HERE, "breaks.lmp"),
              {"restart": restart, "LOAD": load, "nsteps": STEPS, "every": EVERY}, WORK,
              "breaks.log")
    hist = {}
    for r in thermo_rows(log):
        it = int(r["Step"]) - step0
        hist.setdefault(it, {"iter": it, "virial_press": r["c_pv"], "volume": r["Volume"],
                             "bonds_intact": int(r["f_frac[4]"]),
                             "tensile": int(r["f_frac[2]"]), "shear": int(r["f_frac[3]"])})
    return [hist[k] for k in sorted(hist)]


def median(xs):
    return statistics.median(xs)


def spread(xs):
    return (max(xs) - min(xs)) / median(xs) if xs else 0.0


def run_n(n):
    restart, spheres, vol0, step0 = prepare(n)
    rate = matched_rate()
    total = WARMUP + STEPS
    marks = ",".join(str(k) for k in range(EVERY, total + 1, EVERY))
    res = {}
    for load in ("rest", "load"):
        r = {"bondgran": [], "yade": []}
        for rep in range(REPEATS):
            b = timed_lammps(restart, load, STEPS)
            y = yade([spheres, load, str(WARMUP), str(STEPS), f"{rate:.17g}", ""], WORK)
            r["bondgran"].append(b)
            r["yade"].append(y)
            print(f"  N={n} {load} rep {rep + 1}: bondgran {b['loop'] / (STEPS * n) * 1e9:.1f}, "
                  f"yade {y['wall'] / (STEPS * n) * 1e9:.1f} ns/atom-step", flush=True)
        res[load] = r
    # untimed physics records over the run (both codes; at rest both stay at zero)
    phys = {"bondgran": physics_lammps(restart, "load", step0),
            "yade": yade([spheres, "load", str(WARMUP), str(STEPS), f"{rate:.17g}", marks],
                         WORK)}
    return {"n": n, "res": res, "phys": phys, "rate": rate, "vol0": vol0}


def check(out):
    """Both codes must start from the same bond network and stay reproducible."""
    n = out["n"]
    msgs = []
    for load, r in out["res"].items():
        bb = {b["bonds"] for b in r["bondgran"]}
        yb = {y["bonds_created"] for y in r["yade"]}
        if len(bb) != 1 or len(yb) != 1:
            sys.exit(f"N={n} {load}: bond counts differ between repeats: {bb} {yb}")
        if bb != yb:
            msgs.append(f"N={n}: bondgran/create made {bb.pop()} bonds, YADE {yb.pop()} "
                        "cohesive interactions")
    # the timed deck's end state comes from the setup pass of its `run 0`, i.e. at
    # the positions after the last remap: one step (1/(200+STEPS) of the strain)
    # later than the last thermo output of breaks.lmp
    last = out["phys"]["bondgran"][-1]
    b = out["res"]["load"]["bondgran"][0]
    if last["bonds_intact"] != b["intact_end"] or \
            abs(last["virial_press"] - b["press_end"]) > 2.0 / (WARMUP + STEPS) * abs(b["press_end"]):
        msgs.append(f"N={n}: breaks.lmp end state ({last['bonds_intact']} bonds, "
                    f"{last['virial_press']:.6g} Pa) differs from cost.lmp's "
                    f"({b['intact_end']}, {b['press_end']:.6g})")
    py = out["phys"]["yade"]
    y = out["res"]["load"]["yade"][0]
    if py["bonds_intact_end"] != y["bonds_intact_end"] or \
            abs(py["virial_press"] - y["virial_press"]) > 1e-9 * abs(y["virial_press"]):
        msgs.append(f"N={n}: the YADE physics run ends at {py['bonds_intact_end']} bonds, "
                    f"{py['virial_press']:.6g} Pa, the timed runs at {y['bonds_intact_end']}, "
                    f"{y['virial_press']:.6g}")
    return msgs


def summarize(out):
    n = out["n"]
    per = 1e9 / (STEPS * n)
    s = {"n": n}
    for load, r in out["res"].items():
        bl = [b["loop"] * per for b in r["bondgran"]]
        bp = [b["pair"] * per for b in r["bondgran"]]
        bc = [b["cpu"] * per for b in r["bondgran"]]
        yw = [y["wall"] * per for y in r["yade"]]
        yc = [y["cpu"] * per for y in r["yade"]]
        s[load] = {"bondgran_loop": median(bl), "bondgran_pair": median(bp),
                   "bondgran_cpu": median(bc), "ratio_cpu": median(bc) / median(yc),
                   "yade_wall": median(yw), "yade_cpu": median(yc),
                   "spread_bondgran": spread(bl), "spread_yade": spread(yw),
                   "ratio": median(bl) / median(yw),
                   "bondgran_intact_end": r["bondgran"][0]["intact_end"],
                   "yade_intact_end": r["yade"][0]["bonds_intact_end"],
                   "bondgran_press_end": r["bondgran"][0]["press_end"],
                   "yade_press_end": r["yade"][0]["virial_press"],
                   "bondgran_vol_end": r["bondgran"][0]["vol_end"],
                   "yade_vol_end": r["yade"][0]["volume"],
                   "yade_collider_runs": r["yade"][0]["collider_runs"],
                   "yade_verletDist": r["yade"][0]["verletDist"]}
        s["bonds_bondgran"] = r["bondgran"][0]["bonds"]
        s["bonds_yade"] = r["yade"][0]["bonds_created"]
    py = out["phys"]["yade"]
    s["phys_bondgran"] = out["phys"]["bondgran"]
    s["phys_yade"] = [{"iter": 0, "virial_press": 0.0, "volume": out["vol0"],
                       "bonds_intact": py["bonds_created"]}] + py["history"]
    s["yade_breaks"] = (py["tensile_breaks"], py["shear_breaks"])
    return s


def command():
    parts = [f"BENCH_N={','.join(str(n) for n in NS)}", f"BENCH_STEPS={STEPS}",
             f"BENCH_REPEATS={REPEATS}"]
    if COLLIDER != "verletDist=0.1":
        parts.append(f'BENCH_YADE_COLLIDER="{COLLIDER}"')
    return " ".join(parts) + " bench/yade/bench_yade.py"


def write_results(sums, notes):
    cmd = command()
    os.makedirs(RESULTS, exist_ok=True)
    with open(os.path.join(RESULTS, "yade.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["metric", "value", "unit", "target", "command"])
        for s in sums:
            t = f"_n{s['n']}"
            w.writerow([f"atoms{t}", s["n"], "count", "", cmd])
            w.writerow([f"bonds_bondgran{t}", s["bonds_bondgran"], "count", "", cmd])
            w.writerow([f"bonds_yade{t}", s["bonds_yade"], "count", "", cmd])
            for load in ("rest", "load"):
                d = s[load]
                w.writerow([f"loop_cost_bondgran_{load}{t}", f"{d['bondgran_loop']:.2f}",
                            "ns/atom-step", "", cmd])
                w.writerow([f"pair_cost_bondgran_{load}{t}", f"{d['bondgran_pair']:.2f}",
                            "ns/atom-step", "", cmd])
                w.writerow([f"run_cost_yade_{load}{t}", f"{d['yade_wall']:.2f}",
                            "ns/atom-step", "", cmd])
                w.writerow([f"run_cpu_yade_{load}{t}", f"{d['yade_cpu']:.2f}",
                            "ns/atom-step", "", cmd])
                w.writerow([f"loop_cpu_bondgran_{load}{t}", f"{d['bondgran_cpu']:.2f}",
                            "ns/atom-step", "", cmd])
                w.writerow([f"cost_ratio_{load}{t}", f"{d['ratio']:.3f}", "bondgran/yade", "",
                            cmd])
                w.writerow([f"cpu_ratio_{load}{t}", f"{d['ratio_cpu']:.3f}", "bondgran/yade", "",
                            cmd])
            pb, py = s["phys_bondgran"][-1], s["phys_yade"][-1]
            for code, h in (("bondgran", pb), ("yade", py)):
                w.writerow([f"intact_bonds_end_{code}_load{t}", h["bonds_intact"], "count", "",
                            cmd])
                w.writerow([f"virial_press_end_{code}_load{t}", f"{h['virial_press']:.6g}", "Pa",
                            "", cmd])
            w.writerow([f"breaks_tensile_bondgran_load{t}", pb["tensile"], "count", "", cmd])
            w.writerow([f"breaks_shear_bondgran_load{t}", pb["shear"], "count", "", cmd])
            w.writerow([f"breaks_tensile_yade_load{t}", s["yade_breaks"][0], "count", "", cmd])
            w.writerow([f"breaks_shear_yade_load{t}", s["yade_breaks"][1], "count", "", cmd])
    # headline rows: the largest N
    s = max(sums, key=lambda x: x["n"])
    mine = {f"cost_ratio_vs_yade_jcfpm_{load}": [f"cost_ratio_vs_yade_jcfpm_{load}",
                                                  f"{s[load]['ratio']:.3f}", "bondgran/yade", "",
                                                  cmd + f" (N={s['n']})"]
            for load in ("rest", "load")}
    bench.update_metrics(os.path.join(RESULTS, "summary.csv"),
                         [dict(zip(bench.METRIC_FIELDS, v)) for v in mine.values()])
    write_md(sums, notes, cmd)


def write_md(sums, notes, cmd):
    commit, dirty = bench.source_commit()
    lmp_time = time.strftime("%Y-%m-%d %H:%M", time.gmtime(os.path.getmtime(LMP)))
    yv = subprocess.run([YADE, "--version"], capture_output=True, text=True).stdout.strip()
    yv = yv.splitlines()[-1] if yv else "?"
    load = os.getloadavg()
    L = []
    L.append("# pair_style bondgran against YADE's JCFpm: cost per atom-step\n")
    L.append(f"- command: `{cmd}`")
    L.append(f"- date: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; commit {commit}"
             + (" (src/ modified in the work tree)" if dirty else "")
             + f"; `{LMP}` built {lmp_time} UTC")
    L.append(f"- machine: {bench.machine()}; load average at the end "
             f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f} (shared with other jobs)")
    L.append(f"- YADE: `{YADE}` ({yv}), `-j1` (OMP_NUM_THREADS=1), InsertionSortCollider "
             f"`{COLLIDER or 'defaults'}`; LAMMPS: 1 MPI rank, `bench/pair/cost.lmp`")
    L.append(f"- {WARMUP} warm-up steps, then {STEPS} timed steps, dt {DT:g} s; median of "
             f"{REPEATS} interleaved repeats. bondgran: LAMMPS loop time (whole time step); "
             "YADE: wall time of `O.run` (all engines). Per atom-step = time / (steps x atoms).")
    L.append(f"- load: LAMMPS `fix deform erate -0.5` (each axis; engineering rate from the box "
             f"at the start of each run), YADE `O.cell.velGrad = diag(g, g, g)` with the true "
             f"rate g = {matched_rate():.5f}/s that gives the same box at "
             f"the end (final volume below)\n")
    L.append("## Cost per atom-step (ns)\n")
    L.append("| N | case | bondgran loop | (of which Pair) | YADE run | bondgran/YADE | "
             "spread bondgran / YADE | CPU: bondgran / YADE | CPU ratio |")
    L.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for s in sums:
        for load in ("rest", "load"):
            d = s[load]
            L.append(f"| {s['n']} | {load} | {d['bondgran_loop']:.1f} | {d['bondgran_pair']:.1f} "
                     f"| {d['yade_wall']:.1f} | **{d['ratio']:.3f}** | "
                     f"{100 * d['spread_bondgran']:.0f}% / {100 * d['spread_yade']:.0f}% | "
                     f"{d['bondgran_cpu']:.1f} / {d['yade_cpu']:.1f} | {d['ratio_cpu']:.3f} |")
    L.append("\n(wall times; spread = (max - min) / median over the repeats; CPU = LAMMPS's loop "
             "time x its `% CPU use`, and the process CPU time of YADE's timed `O.run` calls: "
             "less sensitive to other jobs on the machine.) YADE's InsertionSortCollider ran "
             + ", ".join(f"{s['rest']['yade_collider_runs']} time(s) at rest and "
                         f"{s['load']['yade_collider_runs']} times under load (N = {s['n']})"
                         for s in sums)
             + f" in the {WARMUP + STEPS} steps (verletDist {sums[0]['rest']['yade_verletDist']:g} m);"
             " LAMMPS rebuilds its neighbour list only when an atom moved half the skin.\n")
    L.append("## Same scene?\n")
    L.append("| N | bonds: bondgran/create | YADE cohesive interactions | rest: intact at end "
             "bondgran / YADE | rest: virial pressure at end bondgran / YADE (Pa) | load: intact "
             "at end bondgran / YADE | load: virial pressure at end bondgran / YADE (MPa) | load: "
             "volume at end bondgran / YADE (m^3) |")
    L.append("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for s in sums:
        r, d = s["rest"], s["load"]
        pb, py = s["phys_bondgran"][-1], s["phys_yade"][-1]
        L.append(f"| {s['n']} | {s['bonds_bondgran']} | {s['bonds_yade']} | "
                 f"{r['bondgran_intact_end']} / {r['yade_intact_end']} | "
                 f"{r['bondgran_press_end'] + 0.0:.3g} / {r['yade_press_end'] + 0.0:.3g} | "
                 f"{pb['bonds_intact']} / {py['bonds_intact']} | "
                 f"{pb['virial_press'] / 1e6:.2f} / {py['virial_press'] / 1e6:.2f} | "
                 f"{pb['volume']:.1f} / {py['volume']:.1f} |")
    for s in sums:
        pb = {h["iter"]: h for h in s["phys_bondgran"]}
        py = {h["iter"]: h for h in s["phys_yade"]}
        L.append(f"\nLoad run, N = {s['n']} (untimed runs: `bench/yade/breaks.lmp`, and the "
                 "YADE scene recording at the same steps). Ruptures at the end: bondgran "
                 f"{s['phys_bondgran'][-1]['tensile']} tensile + "
                 f"{s['phys_bondgran'][-1]['shear']} shear, YADE {s['yade_breaks'][0]} "
                 f"tensile + {s['yade_breaks'][1]} shear.\n")
        L.append("| step | volumetric strain bondgran / YADE | virial pressure bondgran / YADE "
                 "(MPa) | ratio | intact bonds bondgran / YADE |")
        L.append("| --- | --- | --- | --- | --- |")
        v0 = py[0]["volume"]
        for it in sorted(set(pb) & set(py)):
            a, b = pb[it], py[it]
            ratio = a["virial_press"] / b["virial_press"] if b["virial_press"] else float("nan")
            ea, eb = (round(1 - h["volume"] / v0, 6) + 0.0 for h in (a, b))
            L.append(f"| {it} | {ea:.5f} / {eb:.5f} | "
                     f"{a['virial_press'] / 1e6:.2f} / {b['virial_press'] / 1e6:.2f} | "
                     f"{ratio:.3f} | {a['bonds_intact']} / {b['bonds_intact']} |")
    if notes:
        L.append("\n## Notes\n")
        L += [f"- {m}" for m in notes]
    L.append("\nSee `bench/yade/README.md` for the parameter mapping and the differences "
             "between the two laws.")
    with open(os.path.join(RESULTS, "yade.md"), "w") as f:
        f.write("\n".join(L) + "\n")


def main():
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    if not os.path.exists(LMP):
        sys.exit(f"{LMP} not found (BONDGRAN_BUILD); run scripts/build.sh first")
    if not shutil.which(YADE):
        sys.exit(f"{YADE} not found: apt-get install yade (Debian 12: YADE 2023.02a)")
    def build_stamp():
        return [os.path.getmtime(f) for f in (LMP, os.path.join(BUILD, "libbondgran.so"))
                if os.path.exists(f)]

    stamp = build_stamp()
    sums, notes = [], []
    for n in NS:
        out = run_n(n)
        notes += check(out)
        s = summarize(out)
        sums.append(s)
        for load in ("rest", "load"):
            d = s[load]
            print(f"N={n} {load}: bondgran {d['bondgran_loop']:.1f} ns/atom-step (Pair "
                  f"{d['bondgran_pair']:.1f}), YADE {d['yade_wall']:.1f}; ratio {d['ratio']:.3f}; "
                  f"intact at end {d['bondgran_intact_end']} / {d['yade_intact_end']}", flush=True)
        pb, py = s["phys_bondgran"][-1], s["phys_yade"][-1]
        print(f"N={n} load, end: virial pressure {pb['virial_press'] / 1e6:.2f} / "
              f"{py['virial_press'] / 1e6:.2f} MPa, intact bonds {pb['bonds_intact']} / "
              f"{py['bonds_intact']}", flush=True)
    if build_stamp() != stamp:
        notes.append(f"{LMP} (or libbondgran.so) was rebuilt during this run: the bondgran "
                     "times may mix two builds")
    for m in notes:
        print("note:", m)
    write_results(sums, notes)
    print("wrote", os.path.join(RESULTS, "yade.csv"), os.path.join(RESULTS, "yade.md"),
          "and 2 rows of summary.csv")


if __name__ == "__main__":
    main()
