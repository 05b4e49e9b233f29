#!/usr/bin/python3
# BONDGRAN - run time against error for the two decks (a Pareto study)
# SPDX-License-Identifier: GPL-2.0-only
"""Run time against error of the triaxial test and of the sandbox.

  bench/pareto/run_pareto.py [triaxial|sandbox|all] [--jobs N] [--work DIR]

Every run of a study starts from the same prepared sample: the decks' loading
stage has its own time step fraction (dtfracl) and damping (dampl), so only the
loading is changed. The reference is the most expensive run (smallest time step,
slowest loading). The error of a run is measured against that reference:

  triaxial (inputs/triaxial/in.triaxial, sigma_3 = 15 MPa, several samples):
    |E - E_ref| / E_ref and |q_peak - q_peak_ref| / q_peak_ref
  sandbox (inputs/sandbox/in.sandbox, scale quick):
    fracture counts per 2% of shortening, sum |n - n_ref| / sum n_ref;
    position of the deformation front (median distance of the new breaks
    from the moving wall, per interval), rms difference in m;
    faults (bondgran-analyze faults): mean |dip - dip_ref| of matched faults.

The chaotic part of the error - what two runs of the same settings differ by
when only round-off differs - is measured with the same settings on another
number of MPI ranks (the samples do not depend on it): no setting can be more
accurate than that floor.

Cost: CPU seconds of the loading stage (LAMMPS loop times x ranks) and wall
time of the whole run. Runs are kept in --work (default build/bench-pareto)
and reused when complete; results go to bench/results/pareto_*.csv, pareto.md
and pareto_*.png.
"""
import argparse
import csv
import math
import os
import subprocess
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from bondgran import paths, readers, run
from bondgran.triaxial import read_run, young

ROOT = paths.source()
RES = paths.source("bench", "results")

# ----------------------------------------------------------------- the runs
# triaxial: (dtfracl, erate, dampl, skin, np); baseline = the first calibration's
# settings 0.15, 0.01, 0.2, 0.2 (the deck's defaults before this study)
TRI_DEFAULT = (0.15, 0.01, 0.2, 0.2, 1)
TRI_REF = (0.05, 0.0025, 0.2, 0.2, 1)
TRI_RUNS = [TRI_REF, TRI_DEFAULT,
            (0.075, 0.01, 0.2, 0.2, 1), (0.3, 0.01, 0.2, 0.2, 1), (0.6, 0.01, 0.2, 0.2, 1),
            (0.15, 0.0025, 0.2, 0.2, 1), (0.15, 0.005, 0.2, 0.2, 1), (0.15, 0.02, 0.2, 0.2, 1),
            (0.15, 0.04, 0.2, 0.2, 1), (0.15, 0.08, 0.2, 0.2, 1),
            (0.3, 0.02, 0.2, 0.2, 1), (0.3, 0.04, 0.2, 0.2, 1), (0.6, 0.04, 0.2, 0.2, 1),
            (0.15, 0.01, 0.1, 0.2, 1), (0.15, 0.01, 0.4, 0.2, 1), (0.15, 0.01, 0.7, 0.2, 1),
            (0.15, 0.01, 0.2, 0.1, 1), (0.15, 0.01, 0.2, 0.4, 1), (0.15, 0.01, 0.2, 0.8, 1),
            (0.15, 0.01, 0.2, 0.2, 2)]   # round-off floor: same settings, 2 ranks
TRI_PREP_DTFRAC = 0.15                   # time step fraction of the preparation
TRI_NOUT = 100                           # output interval of the loading [steps]
TRI_SEEDS = (2293, 7411, 9127)           # three samples of the test scale (~400 spheres)
TRI_PCONF = 15
# the lowest pressure has the largest inertial number (I ~ erate sqrt(rho/p)):
# the reference, the default and the cheap candidates again at 5 MPa
TRI_CHECK_PCONF = 5
TRI_CHECK = [TRI_REF, TRI_DEFAULT, (0.3, 0.02, 0.2, 0.2, 1), (0.3, 0.04, 0.2, 0.2, 1),
             (0.6, 0.04, 0.2, 0.2, 1)]
# recommended: cheapest time step and rate with both errors below 1% at both
# pressures. The skin does not change the physics (the lists are rebuilt when
# needed), only the order of the pair sums: its "error" is the round-off floor,
# so it is chosen by cost alone.
TRI_TOL = 0.01

# sandbox: (vwall, dtfracl, dampl, skin, np); default 5, 0.2, 0.2, 0.2, 2
SB_DEFAULT = (5.0, 0.2, 0.2, 0.2, 2)
SB_REF = (1.0, 0.2, 0.2, 0.2, 2)
# the reference's own reproducibility: its settings on 1 rank (the floor that the
# errors against the reference are compared with)
SB_FLOOR = (1.0, 0.2, 0.2, 0.2, 1)
# (in order of importance: the runs go one after the other)
SB_RUNS = [SB_REF, (1.0, 0.4, 0.2, 0.2, 2), (1.0, 0.5, 0.2, 0.2, 2), (1.0, 0.6, 0.2, 0.2, 2),
           SB_DEFAULT, (5.0, 0.4, 0.2, 0.2, 2), (5.0, 0.5, 0.2, 0.2, 2),
           (5.0, 0.2, 0.2, 0.2, 1),      # round-off floor at 5 m/s: same settings, 1 rank
           (2.5, 0.2, 0.2, 0.2, 2), (10.0, 0.2, 0.2, 0.2, 2), (5.0, 0.7, 0.2, 0.2, 2),
           (5.0, 0.2, 0.1, 0.2, 2), (5.0, 0.2, 0.4, 0.2, 2), (5.0, 0.1, 0.2, 0.2, 2),
           SB_FLOOR]
# (no skin runs: the neighbour lists take 1.9% of the paper-scale shortening run,
# bench/results/paper.md, so the skin cannot change the sandbox's cost much)
SB_FLOOR_FACTOR = 1.5
SB_PREP_DTFRAC = 0.2                     # time step fraction of the preparation
SB_QUICK_DEFAULT = (5.0, 0.5, 0.2, 0.2, 2)  # the deck's quick-scale defaults (from this study)
SB_PAPER_DEFAULT = (1.0, 0.5, 0.2, 0.2, 2)  # the deck's paper-scale shortening settings


def tri_name(c, seed, pconf=TRI_PCONF):
    pre = "" if pconf == TRI_PCONF else "p%g_" % pconf
    return pre + "s%d_dt%g_er%g_d%g_sk%g_np%d" % ((seed,) + c)


def sb_name(c):
    return "v%g_dt%g_d%g_sk%g_np%d" % c


# ----------------------------------------------------------------- running
def run_lammps(d, deck, np_, variables, done_marker):
    """Run one deck in directory d unless a finished run is there. Returns wall seconds."""
    os.makedirs(d, exist_ok=True)
    log = os.path.join(d, "log.lammps")
    tfile = os.path.join(d, "wall.txt")
    if os.path.exists(tfile) and os.path.exists(log) and done_marker in open(log).read():
        return float(open(tfile).read())
    r = run.run(deck, cwd=d, np=np_, variables=variables, screen=False)
    if r.rc != 0 or done_marker not in r.log:
        raise RuntimeError(f"run in {d} failed (rc {r.rc}); see {log}\n{r.out[-1500:]}{r.err[-1500:]}")
    with open(tfile, "w") as f:
        f.write("%.3f\n" % r.wall)
    return r.wall


def loop_totals(log, after):
    """Totals of the runs after the first line containing `after`: CPU seconds
    (loop time x ranks, as measured) and sphere-steps (steps x spheres, the cost
    independent of the machine's load)."""
    text = open(log).read()
    start = text.find(after)
    cpu, n = 0.0, 0
    for lp in (readers.loops(text[start:]) if start >= 0 else []):
        cpu += lp["time"] * lp["procs"]
        n += lp["steps"] * lp["atoms"]
    return cpu, n


def pool_run(jobs, slots):
    """jobs: list of (np, callable). Runs them with at most `slots` ranks busy."""
    # simple: group by width; 1-rank jobs run `slots` at a time, wider ones alone
    narrow = [f for n, f in jobs if n == 1]
    wide = [f for n, f in jobs if n > 1]
    out = []
    for f in wide:
        out.append(f())
    with ThreadPoolExecutor(max_workers=slots) as ex:
        out += list(ex.map(lambda f: f(), narrow))
    return out


# ----------------------------------------------------------------- triaxial
def triaxial(work, slots):
    deck = os.path.join(ROOT, "inputs", "triaxial", "in.triaxial")
    studies = ((TRI_PCONF, TRI_RUNS), (TRI_CHECK_PCONF, TRI_CHECK))
    jobs = []
    for pconf, runs in studies:
        for seed in TRI_SEEDS:
            for c in runs:
                d = os.path.join(work, "triaxial", tri_name(c, seed, pconf))
                # the preparation (compaction, bonding) at the baseline time step, the
                # output interval of the runs recorded here (the deck's defaults have
                # since moved to this study's choices)
                var = dict(scale="test", pconf=pconf, seed=seed, dtfrac=TRI_PREP_DTFRAC,
                           nout=TRI_NOUT, dtfracl=c[0], erate=c[1], dampl=c[2], skin=c[3],
                           out="triax")
                jobs.append((c[4], (lambda d=d, var=var, n=c[4]:
                                    run_lammps(d, deck, n, var, "BONDGRAN-TRIAX: done"))))
    pool_run(jobs, slots)
    rows = []
    for pconf, runs in studies:
        for seed in TRI_SEEDS:
            res = {}
            for c in runs:
                d = os.path.join(work, "triaxial", tri_name(c, seed, pconf))
                meta, r = read_run(os.path.join(d, "triax.txt"))
                E, _ = young(r)
                ipk = int(np.argmax(r["q"]))
                res[c] = dict(E=E / 1e3, qpk=r["q"][ipk], epk=r["eps1"][ipk], N=meta["N"],
                              cpu=loop_totals(os.path.join(d, "log.lammps"), "BONDGRAN-TRIAX: after bonding")[0],
                              wall=float(open(os.path.join(d, "wall.txt")).read()))
            for c in runs:
                w = res[c]
                # the other-rank-count run is compared with the same settings on the
                # default rank count: the round-off floor
                ref = res[TRI_REF] if c[4] == TRI_DEFAULT[4] else res[TRI_DEFAULT]
                rows.append(dict(pconf=pconf, seed=seed, N=w["N"], dtfrac=c[0], erate=c[1], damp=c[2],
                                 skin=c[3], np=c[4], E_GPa=w["E"], q_peak_MPa=w["qpk"],
                                 eps1_peak=w["epk"],
                                 err_E=abs(w["E"] - ref["E"]) / ref["E"],
                                 err_q=abs(w["qpk"] - ref["qpk"]) / ref["qpk"],
                                 cpu_load_s=w["cpu"], wall_s=w["wall"]))
    return rows


def tri_means(rows):
    """Mean over the samples, per pressure and setting."""
    out = []
    seen = []
    for r in rows:
        k = (r["pconf"], r["dtfrac"], r["erate"], r["damp"], r["skin"], r["np"])
        if k not in seen:
            seen.append(k)
    for k in seen:
        sel = [r for r in rows if (r["pconf"], r["dtfrac"], r["erate"], r["damp"], r["skin"], r["np"]) == k]
        m = dict(pconf=k[0], dtfrac=k[1], erate=k[2], damp=k[3], skin=k[4], np=k[5])
        for f in ("E_GPa", "q_peak_MPa", "err_E", "err_q", "cpu_load_s", "wall_s"):
            m[f] = float(np.mean([r[f] for r in sel]))
        m["err_max"] = max(m["err_E"], m["err_q"]) if np.isfinite(m["err_E"]) else float("nan")
        m["sample_spread_E"] = float(np.std([r["E_GPa"] for r in sel]) / np.mean([r["E_GPa"] for r in sel]))
        out.append(m)
    return out


def tri_recommend(mean):
    """Cheapest setting (1 rank) whose mean errors are below TRI_TOL at both pressures."""
    best = None
    for c in TRI_CHECK:
        if c[4] != 1:
            continue
        ms = [m for m in mean if (m["dtfrac"], m["erate"], m["damp"], m["skin"], m["np"]) == c]
        # a nan error (E not measurable: too few points in the fit window) fails
        if len(ms) < 2 or not all(m["err_max"] <= TRI_TOL for m in ms):
            continue
        cost = sum(m["cpu_load_s"] for m in ms)
        if best is None or cost < best[1]:
            best = (c, cost, ms)
    return best


# ----------------------------------------------------------------- sandbox
def read_fractures(path):
    """Columns time, mode, x of a fracture log."""
    t = readers.read_fracture_log(path)
    return np.column_stack((t["time"], t["mode"], t["x"]))


def sandbox_metrics(d, vwall, L):
    """Fracture counts and front per 2% of shortening, persistent faults."""
    t0 = readers.read_columns(os.path.join(d, "sandbox.txt"))["time"][0]
    fr = read_fractures(os.path.join(d, "fractures.txt"))
    shortening = vwall * (fr[:, 0] - t0) / L
    xw = vwall * (fr[:, 0] - t0)
    edges = np.linspace(0.0, 0.30, 16)          # 15 intervals of 2% shortening
    k = np.clip(np.digitize(shortening, edges) - 1, 0, 14)
    counts = np.bincount(k, minlength=15)
    front = np.array([np.median(fr[k == i, 2] - xw[k == i]) if np.any(k == i) else np.nan
                      for i in range(15)])
    faults = []
    fs = os.path.join(d, "faults", "fault_tracks.csv")
    if os.path.exists(fs):
        with open(fs) as f:
            for r in csv.DictReader(f):
                # persistent faults only: detected in 3 or more frames (dip_dir as before:
                # -1 for a forethrust, which dips toward -x, the moving wall)
                if int(r["frames"]) >= 3 and 0.0 < float(r["x_floor_birth"]) < L:
                    faults.append((float(r["x_floor_birth"]), float(r["dip"]),
                                   -1 if r["polarity"] == "forethrust" else 1))
    return dict(counts=counts, front=front, tensile=float(np.mean(fr[:, 1] == 1)),
                n=len(fr), faults=faults)


def analyse_sandbox(d):
    if os.path.exists(os.path.join(d, "faults", "fault_tracks.csv")):
        return
    dumps = sorted((f for f in os.listdir(d) if f.startswith("dump.sandbox.")),
                   key=lambda f: int(f.split(".")[-1]))
    dumps = [os.path.join(d, f) for f in dumps]
    subprocess.run([paths.analyze(), "strain", "--increment", "--2d", "--out", os.path.join(d, "strain")] + dumps,
                   check=True, capture_output=True)
    subprocess.run([paths.analyze(), "faults", "--strain", os.path.join(d, "strain"), "--fractures",
                    os.path.join(d, "fractures.txt"), "--no-plots", "--out", os.path.join(d, "faults")],
                   check=True, capture_output=True)


def fault_error(run, ref):
    """Mean |dip - dip_ref| and |x - x_ref| over the reference faults, each matched
    to the run's nearest fault of the same dip direction (nan when none)."""
    ddip, dx = [], []
    for x0, dip0, s0 in ref:
        cand = [(abs(x - x0), abs(dip - dip0)) for x, dip, s in run if s == s0]
        if cand:
            a, b = min(cand)
            dx.append(a)
            ddip.append(b)
    if not ddip:
        return float("nan"), float("nan")
    return float(np.mean(ddip)), float(np.mean(dx))


def is_done(d, marker):
    log = os.path.join(d, "log.lammps")
    return os.path.exists(os.path.join(d, "wall.txt")) and os.path.exists(log) and marker in open(log).read()


def sb_errors(m, ref):
    """Errors of run m against run ref: counts per interval (L1, relative), front
    position (rms, m), dip and floor position of ref's faults matched in m."""
    ec = float(np.sum(np.abs(m["counts"] - ref["counts"])) / np.sum(ref["counts"]))
    ok = np.isfinite(m["front"]) & np.isfinite(ref["front"])
    ef = float(np.sqrt(np.mean((m["front"][ok] - ref["front"][ok]) ** 2)))
    edip, ex = fault_error(m["faults"], ref["faults"])
    return ec, ef, edip, ex


def sandbox(work, only_done=False):
    deck = os.path.join(ROOT, "inputs", "sandbox", "in.sandbox")
    L = 300.0
    jobs = []
    for c in SB_RUNS:
        d = os.path.join(work, "sandbox", sb_name(c))
        # the preparation (settling, bonding) at the baseline time step
        var = dict(scale="quick", vwall=c[0], dtfrac=SB_PREP_DTFRAC, dtfracl=c[1], dampl=c[2],
                   skin=c[3], out=".")
        jobs.append((c[4], (lambda d=d, var=var, n=c[4]:
                            run_lammps(d, deck, n, var, "BONDGRAN-SANDBOX: done"))))
    # all sequential: 2-rank runs use both cores; the 1-rank floor run too
    if not only_done:
        for _, f in jobs:
            f()
    met = {}
    for c in SB_RUNS:
        d = os.path.join(work, "sandbox", sb_name(c))
        if only_done and not is_done(d, "BONDGRAN-SANDBOX: done"):
            continue
        analyse_sandbox(d)
        m = sandbox_metrics(d, c[0], L)
        m["cpu"], m["asteps"] = loop_totals(os.path.join(d, "log.lammps"),
                                            "BONDGRAN-SANDBOX: shortening starts")
        m["wall"] = float(open(os.path.join(d, "wall.txt")).read())
        met[c] = m
    pairwise = []
    done = [c for c in SB_RUNS if c in met and c[2] == SB_REF[2] and c[3] == SB_REF[3]]
    for i, a in enumerate(done):
        for b in done[i + 1:]:
            if a[0] != b[0]:
                continue
            ec, ef, d1, _ = sb_errors(met[a], met[b])
            d2 = sb_errors(met[b], met[a])[2]
            pairwise.append(dict(vwall=a[0], a="dt %g np %d" % (a[1], a[4]),
                                 b="dt %g np %d" % (b[1], b[4]), err_counts=ec, err_front_m=ef,
                                 err_dip_deg=0.5 * (d1 + d2)))
    rows = []
    for c in SB_RUNS:
        if c not in met:
            continue
        m = met[c]
        # an other-rank-count run is compared with the same settings on the
        # default rank count: the round-off floor at that wall speed
        same = (c[0], c[1], c[2], c[3], SB_DEFAULT[4])
        ref = met[SB_REF] if c[4] == SB_DEFAULT[4] else met.get(same, met[SB_REF])
        ec, ef, edip, ex = sb_errors(m, ref)
        rows.append(dict(vwall=c[0], dtfrac=c[1], damp=c[2], skin=c[3], np=c[4], breaks=m["n"],
                         tensile_share=m["tensile"], faults=len(m["faults"]),
                         err_counts=ec, err_front_m=ef, err_dip_deg=edip, err_fault_x_m=ex,
                         sphere_steps=float(m["asteps"]), cpu_load_s=m["cpu"], wall_s=m["wall"]))
    return rows, pairwise


# ----------------------------------------------------------------- output
def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (("%.6g" % v) if isinstance(v, float) else v) for k, v in r.items()})


def pareto_front(cost, err):
    idx = np.argsort(cost)
    front, best = [], math.inf
    for i in idx:
        if err[i] < best:
            front.append(i)
            best = err[i]
    return front


def plot(path, rows, errkeys, label, title, default_np, costkey="cpu_load_s",
         costlabel="CPU time of the loading stage (s)"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(errkeys), figsize=(5.5 * len(errkeys), 4.5))
    axes = np.atleast_1d(axes)
    allrows = rows
    for ax, (key, name) in zip(axes, errkeys):
        rows = allrows
        # the reference (error 0 by definition) is drawn as a vertical line
        ax.axvline(rows[0][costkey], color="0.5", ls=":", lw=0.8, label="reference run")
        rows = rows[1:]
        cost = np.array([r[costkey] for r in rows])
        err = np.array([r[key] for r in rows])
        for i, r in enumerate(rows):
            ax.scatter(cost[i], max(err[i], 1e-4), s=18, color="C0" if r["np"] == default_np else "C3")
            ax.annotate(label(r), (cost[i], max(err[i], 1e-4)), fontsize=6, xytext=(3, 2),
                        textcoords="offset points")
        # the front over the runs compared with the reference (not the floor run)
        fin = np.isfinite(err) & np.array([r["np"] == default_np for r in rows])
        fr = [i for i in pareto_front(np.where(fin, cost, np.inf), np.where(fin, err, np.inf)) if fin[i]]
        ax.plot(cost[fr], np.maximum(err[fr], 1e-4), "-", color="C1", label="Pareto front")
        floor = [r[key] for r in rows if r["np"] != default_np]
        if floor and np.isfinite(np.mean(floor)):
            ax.axhline(max(np.mean(floor), 1e-4), color="C3", ls="--", lw=0.8,
                       label="round-off floor (other rank count)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(costlabel)
        ax.set_ylabel(name)
        ax.legend(fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def md_table(rows, cols):
    out = ["| " + " | ".join(cols) + " |", "| " + " | ".join("---" for _ in cols) + " |"]
    for r in rows:
        out.append("| " + " | ".join(("%.4g" % r[c]) if isinstance(r[c], float) else str(r[c])
                                     for c in cols) + " |")
    return "\n".join(out)


def header():
    commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    return "%s UTC, commit %s, %d cores, load %s" % (
        time.strftime("%Y-%m-%d %H:%M", time.gmtime()), commit, os.cpu_count() or 1,
        " ".join(open("/proc/loadavg").read().split()[:3]))


def update_headlines(rows):
    """Merge rows (metric, value, unit, target) into bench/results/pareto.csv."""
    path = os.path.join(RES, "pareto.csv")
    old = {}
    if os.path.exists(path):
        with open(path) as f:
            old = {r["metric"]: r for r in csv.DictReader(f)}
    for m, v, u, t, cmd in rows:
        old[m] = dict(metric=m, value="%.4g" % v, unit=u, target=t, command=cmd)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["metric", "value", "unit", "target", "command"])
        w.writeheader()
        w.writerows(old.values())


def write_md_triaxial(path, mean, rec):
    L = ["# Run time against error: triaxial test", "",
         "`/usr/bin/python3 bench/pareto/run_pareto.py triaxial`  ", header(), "",
         "Test scale (about 400 spheres), %d samples (seeds %s); every run of a sample starts "
         "from the same bonded sample and changes only the loading stage: time step fraction "
         "`dtfracl`, strain rate `erate` (1/s), damping `dampl`, neighbour skin (Rmin units; "
         "the skin is also used in the preparation) and the rank count. Reference: dtfrac "
         "%g, erate %g. Errors are means over the samples; the 2-rank row is compared with the "
         "same settings on 1 rank (the round-off floor: the same sample, another order of the "
         "sums, amplified by the chaotic preparation); `sample_spread_E` is the "
         "seed-to-seed spread of E (std/mean), the statistical error of one such sample." %
         (len(TRI_SEEDS), ", ".join(map(str, TRI_SEEDS)), TRI_REF[0], TRI_REF[1]), ""]
    cols = ["pconf", "dtfrac", "erate", "damp", "skin", "np", "E_GPa", "q_peak_MPa", "err_E",
            "err_q", "cpu_load_s", "sample_spread_E"]
    for p in (TRI_PCONF, TRI_CHECK_PCONF):
        L += ["## sigma_3 = %g MPa" % p, "", md_table([m for m in mean if m["pconf"] == p], cols), ""]
    if rec:
        c, cost, ms = rec
        dflt = sum(m["cpu_load_s"] for m in mean if m["np"] == 1 and
                   (m["dtfrac"], m["erate"], m["damp"], m["skin"], m["np"]) == TRI_DEFAULT)
        L += ["## Recommended loading settings", "",
              "Cheapest setting with both errors below %g%% at both pressures: dtfrac %g, erate %g, "
              "damping %g, skin %g: errors %s; loading cost %.3g of the previous default "
              "(dtfrac %g, erate %g)." % (100 * TRI_TOL, c[0], c[1], c[2], c[3],
                                          ", ".join("%g MPa: E %.2f%%, q %.2f%%" % (m["pconf"], 100 * m["err_E"], 100 * m["err_q"]) for m in ms),
                                          cost / dflt if dflt else float("nan"), TRI_DEFAULT[0], TRI_DEFAULT[1]), ""]
    sk = sorted((m["cpu_load_s"], m["skin"]) for m in mean if m["pconf"] == TRI_PCONF and
                (m["dtfrac"], m["erate"], m["damp"], m["np"]) == (TRI_DEFAULT[0], TRI_DEFAULT[1], TRI_DEFAULT[2], 1))
    if sk:
        L += ["Neighbour skin (cost only; its differences are the round-off floor): " +
              ", ".join("skin %g: %.3g s" % (k, c) for c, k in sk) + "; cheapest skin %g." % sk[0][1], ""]
    L += ["Plot: `pareto_triaxial.png` (%g MPa)." % TRI_PCONF, ""]
    open(path, "w").write("\n".join(L))


def sb_recommend(rows):
    """Cheapest setting whose three errors are all within SB_FLOOR_FACTOR x the
    round-off floor (the same settings on another rank count)."""
    fl = [r for r in rows if r["np"] != SB_DEFAULT[4]]
    if not fl:
        return None, None
    # the reference's own floor (1 m/s) when it has been run, else the first one
    at_ref = [r for r in fl if r["vwall"] == SB_REF[0]]
    floor = at_ref[0] if at_ref else fl[0]
    keys = ("err_counts", "err_front_m", "err_dip_deg")
    ok = []
    for r in rows:
        if r["np"] != SB_DEFAULT[4]:
            continue
        if all(np.isfinite(r[k]) and r[k] <= SB_FLOOR_FACTOR * floor[k] for k in keys):
            ok.append(r)
    return floor, (min(ok, key=lambda r: r["sphere_steps"]) if ok else None)


def write_md_sandbox(path, rows, pairwise):
    floor, rec = sb_recommend(rows)
    if floor is None:
        floor = {k: float("nan") for k in ("err_counts", "err_front_m", "err_dip_deg")}
        floor["np"] = 1
    L = ["# Run time against error: sandbox", "",
         "`/usr/bin/python3 bench/pareto/run_pareto.py sandbox`  ", header(), "",
         "Scale quick (300 m box), 2 MPI ranks; every run starts from the same bonded layer and "
         "changes only the shortening stage: wall speed `vwall` (m/s), time step fraction "
         "`dtfracl`, damping `dampl`; the skin (Rmin units) and the rank count also change the "
         "preparation's round-off. Reference: vwall %g m/s, dtfrac %g (the study's wall speed). "
         "Errors against it: `err_counts` = sum |n - n_ref| / sum n_ref of the breaks per 2%% "
         "of shortening; `err_front_m` = rms difference of the median distance of new breaks "
         "from the moving wall, per 2%% interval; `err_dip_deg`, `err_fault_x_m` = mean "
         "difference of dip and floor position of the reference's faults, each matched to "
         "the nearest fault of the same vergence (`bondgran-analyze faults`; persistent faults "
         "only: active in 3 or more dump intervals, rooted inside the box). "
         "Cost: sphere-steps of the shortening run (steps x spheres; the run time is about "
         "0.2 microseconds of CPU per sphere-step on this machine); `cpu_load_s` = loop time x "
         "ranks as measured, inflated by whatever else ran on the 2 cores at the time." % (SB_REF[0], SB_REF[1]), "",
         md_table(rows, ["vwall", "dtfrac", "damp", "skin", "np", "breaks", "tensile_share", "faults",
                         "err_counts", "err_front_m", "err_dip_deg", "err_fault_x_m", "sphere_steps",
                         "cpu_load_s"]),
         "",
         "Round-off floor (vwall %g m/s, dtfrac %g on %d rank(s) instead of %d: same sample, "
         "different order of the sums; rows with np %d are compared with their settings on %d "
         "ranks): counts %.3g, front %.3g m, dip %.3g deg." %
         (floor.get("vwall", float("nan")), floor.get("dtfrac", float("nan")), floor["np"],
          SB_DEFAULT[4], floor["np"], SB_DEFAULT[4], floor["err_counts"], floor["err_front_m"],
          floor["err_dip_deg"]), ""]
    if pairwise:
        L += ["Pairwise differences between runs of one wall speed and damping (each run "
              "against each other one; dip: mean of both directions). Runs that differ only "
              "in the time step differ from one another about as much as from the reference "
              "when the time step does not matter:", "",
              md_table(pairwise, ["vwall", "a", "b", "err_counts", "err_front_m",
                                  "err_dip_deg"]), ""]
    if rec:
        L += ["Cheapest setting within %g x that floor on all three errors: vwall %g m/s, dtfrac %g, "
              "damping %g, skin %g (%.3g sphere-steps, %.3g of the reference's)." %
              (SB_FLOOR_FACTOR, rec["vwall"], rec["dtfrac"], rec["damp"], rec["skin"], rec["sphere_steps"],
               rec["sphere_steps"] / rows[0]["sphere_steps"]), ""]
    L += ["The deck's defaults: vwall %g m/s, dtfrac %g at the quick scale and vwall %g m/s, "
          "dtfrac %g at the paper scale; the time step is the largest fraction at which "
          "pair bondgran does not warn (0.5), not the rule's cheapest (reasons: "
          "`inputs/sandbox/README.md`, \"Run time against error\")." %
          (SB_QUICK_DEFAULT[0], SB_QUICK_DEFAULT[1], SB_PAPER_DEFAULT[0], SB_PAPER_DEFAULT[1]), ""]
    L += ["Plot: `pareto_sandbox.png`.", ""]
    open(path, "w").write("\n".join(L))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", nargs="?", default="all", choices=["triaxial", "sandbox", "all"])
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "bench-pareto"))
    ap.add_argument("--only-done", action="store_true",
                    help="sandbox: analyse the finished runs only, start none")
    a = ap.parse_args()
    os.makedirs(RES, exist_ok=True)
    if a.what in ("triaxial", "all"):
        rows = triaxial(a.work, a.jobs)
        write_csv(os.path.join(RES, "pareto_triaxial.csv"), rows)
        mean = tri_means(rows)
        write_csv(os.path.join(RES, "pareto_triaxial_mean.csv"), mean)
        m15 = [m for m in mean if m["pconf"] == TRI_PCONF]
        plot(os.path.join(RES, "pareto_triaxial.png"), m15,
             [("err_E", "|E - E_ref| / E_ref"), ("err_q", "|q_peak - q_ref| / q_ref")],
             lambda r: "dt%g er%g d%g sk%g%s" % (r["dtfrac"], r["erate"], r["damp"], r["skin"],
                                                 "" if r["np"] == 1 else " np%d" % r["np"]),
             "Triaxial (test scale, sigma3 = %g MPa, mean of %d samples): run time against error"
             % (TRI_PCONF, len(TRI_SEEDS)), TRI_DEFAULT[4])
        rec = tri_recommend(mean)
        write_md_triaxial(os.path.join(RES, "pareto_triaxial.md"), mean, rec)
        if rec:
            c, cost, ms = rec
            base = sum(m["cpu_load_s"] for m in mean if
                       (m["dtfrac"], m["erate"], m["damp"], m["skin"], m["np"]) == TRI_DEFAULT)
            cmd = "bench/pareto/run_pareto.py triaxial"
            update_headlines([
                ("pareto_triaxial_recommended_dtfrac", c[0], "x estimate", "", cmd),
                ("pareto_triaxial_recommended_erate", c[1], "1/s", "", cmd),
                ("pareto_triaxial_recommended_err_E", max(m["err_E"] for m in ms), "relative", "<=0.01", cmd),
                ("pareto_triaxial_recommended_err_qpeak", max(m["err_q"] for m in ms), "relative", "<=0.01", cmd),
                ("pareto_triaxial_recommended_cost_vs_baseline", cost / base, "ratio", "", cmd),
                ("pareto_triaxial_roundoff_floor_err_E",
                 float(np.mean([m["err_E"] for m in mean if m["np"] != 1])), "relative", "", cmd)])
        print("triaxial: %d runs -> bench/results/pareto_triaxial*.csv, .md, .png" % len(rows))
    if a.what in ("sandbox", "all"):
        rows, pairwise = sandbox(a.work, a.only_done)
        write_csv(os.path.join(RES, "pareto_sandbox.csv"), rows)
        plot(os.path.join(RES, "pareto_sandbox.png"), rows,
             [("err_counts", "fracture counts per 2% shortening, L1 rel."),
              ("err_front_m", "deformation front position, rms (m)"),
              ("err_dip_deg", "fault dip, mean abs. difference (deg)")],
             lambda r: "v%g dt%g d%g sk%g%s" % (r["vwall"], r["dtfrac"], r["damp"], r["skin"],
                                                "" if r["np"] == 2 else " np%d" % r["np"]),
             "Sandbox (quick scale): run time against error", SB_DEFAULT[4],
             costkey="sphere_steps", costlabel="sphere-steps of the shortening (about 0.2 us of CPU each)")
        write_md_sandbox(os.path.join(RES, "pareto_sandbox.md"), rows, pairwise)
        floor, rec = sb_recommend(rows)
        cmd = "bench/pareto/run_pareto.py sandbox"
        if floor is not None:
            update_headlines([("pareto_sandbox_roundoff_floor_err_counts", floor["err_counts"], "relative", "", cmd),
                              ("pareto_sandbox_roundoff_floor_err_front", floor["err_front_m"], "m", "", cmd),
                              ("pareto_sandbox_roundoff_floor_err_dip", floor["err_dip_deg"], "deg", "", cmd)])
        for r in rows:
            if (r["vwall"], r["dtfrac"], r["damp"], r["skin"], r["np"]) == SB_PAPER_DEFAULT:
                update_headlines([("pareto_sandbox_paper_default_err_counts", r["err_counts"], "relative", "", cmd),
                                  ("pareto_sandbox_paper_default_err_front", r["err_front_m"], "m", "", cmd),
                                  ("pareto_sandbox_paper_default_err_dip", r["err_dip_deg"], "deg", "", cmd)])
            if (r["vwall"], r["dtfrac"], r["damp"], r["skin"], r["np"]) == SB_QUICK_DEFAULT:
                update_headlines([("pareto_sandbox_quick_default_err_counts", r["err_counts"], "relative", "", cmd),
                                  ("pareto_sandbox_quick_default_err_front", r["err_front_m"], "m", "", cmd),
                                  ("pareto_sandbox_quick_default_cost_vs_reference",
                                   r["sphere_steps"] / rows[0]["sphere_steps"], "ratio", "", cmd)])
        if rec:
            update_headlines([("pareto_sandbox_recommended_vwall", rec["vwall"], "m/s", "", cmd),
                              ("pareto_sandbox_recommended_dtfrac", rec["dtfrac"], "x estimate", "", cmd),
                              ("pareto_sandbox_recommended_err_counts", rec["err_counts"], "relative", "", cmd),
                              ("pareto_sandbox_recommended_err_dip", rec["err_dip_deg"], "deg", "", cmd),
                              ("pareto_sandbox_recommended_cost_vs_reference",
                               rec["sphere_steps"] / rows[0]["sphere_steps"], "ratio", "", cmd)])
        print("sandbox: %d runs -> bench/results/pareto_sandbox.csv, .md, .png" % len(rows))


if __name__ == "__main__":
    main()
