#!/usr/bin/python3
# BONDGRAN numerical stability stress tests (issue 6): energy drift of an
# undamped elastic bonded block, time-step sweep to blow-up, non-finite value
# detection, extreme-parameter breakage matrix with long runs.
# SPDX-License-Identifier: GPL-2.0-only
"""Usage: /usr/bin/python3 bench/stability/run_stability.py [--quick] [--only drift,amplitude,sweep,detect,extreme]

Writes bench/results/stability_*.csv, stability.md, stability_*.png and the
stability rows of bench/results/summary.csv. --quick shortens every run
(1e5-step drift runs, no 1e6-step extreme runs) for a look; the committed
results are from the full run.

Drift part: E = pe + ke + erot and the velocity-Verlet shadow energy H~
averaged over every step in 1000 blocks (fix ave/time), besides 1000 thermo
snapshots; drift = secular change (tenth means and least-squares fit of the
block means), the bounded Verlet oscillation of E reported apart."""
import argparse
import csv
import datetime
import os
import platform
import time

from bondgran import paths
from bondgran import stability as sd
from bondgran.bench import cpu_model, lammps_version, source_commit, update_metrics
from bondgran.run import cleanup, run_text

ROOT = paths.source()
RESULTS = os.path.join(ROOT, "bench", "results")
CMD = "/usr/bin/python3 bench/stability/run_stability.py"

# fractions of the critical estimate for the energy drift: 0.1 (the tests),
# 0.2, 0.3 (the triaxial deck's default), 0.4 and 0.5 (the sandbox deck's default)
DRIFT_FRACS = (0.1, 0.2, 0.3, 0.4, 0.5)
# the same block 10 x hotter and 10 x colder than the drift runs' v0 = 0.01 m/s
# (strain amplitude ~5e-6): how the remaining drift scales with the amplitude;
# then the hot block at 0.4 without the shear force (ks/kn 1e-6) and with the
# orientations frozen (fix nve): which part of the law the drift comes from
AMP_CASES = ([(f, 0.1, {}) for f in DRIFT_FRACS if f <= 0.4] + [(0.3, 0.001, {}), (0.4, 0.001, {})]
             + [(0.4, 0.1, dict(ratio=1e-6)), (0.4, 0.1, dict(spin=0))])
SWEEP_FRACS = (0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.2, 1.4, 2.0, 3.0, 5.0)


def machine():
    commit, dirty = source_commit(ROOT)
    return dict(host=platform.node(), cpu=cpu_model(), ncpu=os.cpu_count(),
                load=" ".join(f"{x:.2f}" for x in os.getloadavg()),
                date=datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
                commit=commit + (" (src/ modified)" if dirty else ""),
                lammps=lammps_version())


def write_csv(name, rows, header):
    path = os.path.join(RESULTS, name)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([r.get(h, "") for h in header])
    return path


def update_summary(rows):
    """Replace this benchmark's rows (by metric) in bench/results/summary.csv."""
    update_metrics(os.path.join(RESULTS, "summary.csv"), rows)


def plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as p
    return p


# ------------------------------------------------------------------ drift
DRIFT_COLS = ["fraction", "v0", "ratio", "spin", "printed_fraction", "steps", "block", "warmup", "atoms", "bonds",
              "estimate", "dt", "e0", "offset", "drift", "fit_drift", "drift_warm",
              "fit_drift_warm", "h_drift", "h_fit_drift", "h_drift_warm", "h_fit_drift_warm",
              "max_fluct", "h_max_fluct", "h_over_e_fluct", "snap_drift", "snap_fit_drift",
              "snap_noise", "erot_share_first", "erot_share", "broken", "wall_s", "error"]


def drift_row(r, f, steps, block, warm, est, v0=sd.DEFAULTS["v0"], ratio=sd.DEFAULTS["ratio"],
              spin=1):
    """The energy measures of one drift run (see README: what is measured)."""
    row = dict(fraction=f, v0=v0, ratio=ratio, spin=spin, printed_fraction=(r.printed_fracs or [""])[-1], steps=steps,
               block=block, warmup=warm, atoms=216, bonds=est[1], estimate=est[0],
               dt=f * est[0], error=r.error,
               broken=r.col("f_fr[1]")[-1] if r.col("f_fr[1]") else None)
    if r.run.rc != 0 or not r.etot or not r.avg or not r.first:
        return row
    # E0: the first thermo row (step 0, no elastic energy yet: F = 0, so H~0 = E0)
    e0 = r.etot[0]
    s, E, H = r.avg["Step"], r.avg["E"], r.avg["H"]
    e_all = sd.series_stats(s, E, e0)
    e_warm = sd.series_stats(s, E, e0, warm=warm)
    h_all = sd.series_stats(s, H, e0)
    h_warm = sd.series_stats(s, H, e0, warm=warm)
    snap = sd.energy_stats(r)
    # what the snapshots' tenth-mean difference would be from sampling alone: two
    # means of n/10 snapshots of scatter sigma (after the first 2000 steps), if
    # independent: sqrt(2) sigma / sqrt(n/10)
    es = [e for st, e in zip(r.col("Step"), r.etot) if st > 2000]
    em = sum(es) / len(es)
    sigma = (sum((e - em) ** 2 for e in es) / (len(es) - 1)) ** 0.5
    snap_noise = 2 ** 0.5 * sigma / (len(es) / 10) ** 0.5 / e0
    # largest |E - E0| and |H~ - E0|: every step of the start (first_steps), the
    # thermo snapshots of the whole run (every steps/1000)
    fl = max(max(abs(x - e0) for x in r.first["E"]), max(abs(x - e0) for x in r.etot)) / e0
    hsnap = r.col("v_htil")
    hfl = max(max(abs(x - e0) for x in r.first["H"]), max(abs(x - e0) for x in hsnap)) / e0
    kin = [a + b for a, b in zip(r.avg["ke"], r.avg["erot"])]
    row.update(e0=e0, offset=sum(a - b for a, b in zip(E, H)) / len(E) / e0,
               drift=e_all["drift"], fit_drift=e_all["fit_drift"],
               drift_warm=e_warm["drift"], fit_drift_warm=e_warm["fit_drift"],
               h_drift=h_all["drift"], h_fit_drift=h_all["fit_drift"],
               h_drift_warm=h_warm["drift"], h_fit_drift_warm=h_warm["fit_drift"],
               max_fluct=fl, h_max_fluct=hfl, h_over_e_fluct=hfl / fl,
               snap_drift=snap["drift"], snap_fit_drift=snap["fit_drift"], snap_noise=snap_noise,
               erot_share_first=r.avg["erot"][0] / kin[0],
               erot_share=sum(r.avg["erot"]) / sum(kin))
    return row


def drift(steps, log):
    est = sd.estimate(name="drift-est")
    block = max(1, steps // 1000)      # 1000 block means over every step
    warm = steps // 10                 # warm-up left out in the *_warm measures
    rows, series = [], {}
    for f in DRIFT_FRACS:
        t0 = time.time()
        r = sd.run_case(f, steps, est=est, name=f"drift-{f}", nthermo=block, fracture=1,
                        shadow=block, first_steps=2000)
        row = drift_row(r, f, steps, block, warm, est)
        row["wall_s"] = round(time.time() - t0, 1)
        rows.append(row)
        if row.get("e0"):
            e0 = row["e0"]
            series[f] = dict(snap=(r.col("Step"), [e / e0 - 1.0 for e in r.etot]),
                             E=(r.avg["Step"], [e / e0 - 1.0 for e in r.avg["E"]]),
                             H=(r.avg["Step"], [h / e0 - 1.0 for h in r.avg["H"]]),
                             first=(r.first["Step"], [e / e0 - 1.0 for e in r.first["E"]],
                                    [h / e0 - 1.0 for h in r.first["H"]]))
        log(f"drift f={f}: {row}")
        cleanup(r.run.cwd)
    write_csv("stability_drift.csv", rows, DRIFT_COLS)
    p = plt()
    fig, ax = p.subplots(len(series), 3, figsize=(14, 2.5 * len(series)), squeeze=False,
                         gridspec_kw=dict(width_ratios=[1.0, 2.2, 2.2]))
    for k, (f, d) in enumerate(series.items()):
        a0, a1, a2 = ax[k]
        fs, fe, fh = d["first"]
        a0.plot(fs, fe, lw=0.6, label="E, every step")
        a0.plot(fs, fh, lw=0.8, color="C3", label="H~, every step")
        a0.set_xlim(0, 200)
        a0.set_ylabel(f"dt = {f} est\n(x - E0)/E0")
        a0.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
        a1.plot(*d["snap"], lw=0.4, color="0.6", label=f"E, snapshot every {block} steps")
        a1.plot(*d["E"], lw=0.9, color="C0", label=f"E, mean of each {block} steps")
        a1.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
        a2.plot(*d["H"], lw=0.9, color="C3", label=f"H~, mean of each {block} steps")
        a2.axhline(0, color="k", lw=0.5)
        a2.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
        for a in (a1, a2):
            a.axvline(warm, color="g", lw=0.6, ls=":")
        if k == 0:
            a0.set_title("start: E and H~ every step")
            a1.set_title("E = pe + ke + erot: (E - E0)/E0")
            a2.set_title("H~ = E - dt^2/8 sum(F^2/m + T^2/I): (H~ - E0)/E0")
            for a in (a0, a1, a2):
                a.legend(fontsize=6, loc="lower right")
    for a in ax[-1]:
        a.set_xlabel("step")
    fig.suptitle(f"Undamped bonded block (216 spheres, {est[1]} bonds); dotted: end of the "
                 f"warm-up left out in the *_warm measures", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(RESULTS, "stability_energy.png"), dpi=110)
    return rows


def amplitude(steps, log):
    """The drift runs at other velocity spreads v0 (AMP_CASES), no plot."""
    est = sd.estimate(name="amp-est")
    block, warm = max(1, steps // 1000), steps // 10
    rows = []
    for f, v0, kw in AMP_CASES:
        t0 = time.time()
        r = sd.run_case(f, steps, est=est, name=f"amp-{f}-{v0}", nthermo=block, fracture=1,
                        shadow=block, first_steps=2000, v0=v0, **kw)
        row = drift_row(r, f, steps, block, warm, est, v0=v0,
                        ratio=kw.get("ratio", sd.DEFAULTS["ratio"]), spin=kw.get("spin", 1))
        row["wall_s"] = round(time.time() - t0, 1)
        rows.append(row)
        log(f"amplitude f={f} v0={v0}: {row}")
        cleanup(r.run.cwd)
    write_csv("stability_amplitude.csv", rows, DRIFT_COLS)
    return rows


# ------------------------------------------------------------------ sweep
def sweep(steps, log):
    rows = []
    configs = [("p p p", 1), ("p p p", 2)]
    for bd, np in configs:
        est = sd.estimate(name="sweep-est", boundary=bd)
        for f in SWEEP_FRACS:
            if np == 2 and f < 1.0:
                continue
            t0 = time.time()
            r = sd.run_case(f, steps, np=np, est=est, name=f"sweep-{f}", nthermo=100,
                            fracture=1, boundary=bd)
            e = r.etot
            growth = max(abs(x) for x in e) / e[0] if e else float("nan")
            fl = max(abs(x / e[0] - 1) for x in e) if e else float("nan")
            unstable = r.run.rc != 0 or growth > 10.0
            rows.append(dict(boundary=bd, ranks=np, fraction=f,
                             printed_fraction=(r.printed_fracs or [""])[-1], steps=steps,
                             rc=r.run.rc, emax_over_e0=growth, max_fluct=fl,
                             broken=(r.col("f_fr[1]") or [""])[-1], bonds=est[1],
                             nonfinite_thermo_rows=r.nonfinite_rows + int(r.nan_text),
                             last_step=(r.col("Step") or [""])[-1],
                             stable=not unstable, error=r.error, wall_s=round(time.time() - t0, 1)))
            log(f"sweep {bd} np={np} f={f}: {rows[-1]}")
            cleanup(r.run.cwd)
    write_csv("stability_sweep.csv", rows,
              ["boundary", "ranks", "fraction", "printed_fraction", "steps", "rc", "stable",
               "emax_over_e0", "max_fluct", "broken", "bonds", "nonfinite_thermo_rows",
               "last_step", "error", "wall_s"])
    p = plt()
    fig, ax = p.subplots(figsize=(7, 4.2))
    for bd, np in configs:
        pts = [(r["fraction"], r["max_fluct"]) for r in rows
               if r["boundary"] == bd and r["ranks"] == np and r["rc"] == 0]
        bad = [r["fraction"] for r in rows
               if r["boundary"] == bd and r["ranks"] == np and r["rc"] != 0]
        if pts:
            ax.loglog(*zip(*pts), "o-", label=f"{bd}, {np} rank(s): max |E/E0-1|")
        for b in bad:
            ax.axvline(b, color="r", lw=0.6, ls=":")
    fs = [f for f in SWEEP_FRACS if f <= 0.7]
    ax.loglog(fs, [0.25 * x * x for x in fs], "k--", lw=0.7, label="(dt/est)^2 / 4")
    ax.axvline(0.2, color="g", lw=0.8, label="pair warns above 0.2")
    ax.set_xlabel("dt / critical estimate")
    ax.set_ylabel("max |E/E0 - 1| over the run")
    ax.set_title(f"Time-step sweep, {steps} steps (red dotted: run ended in an ERROR)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(RESULTS, "stability_sweep.png"), dpi=110)
    return rows


# --------------------------------------------------------------- detection
# (the injections and their deck: bondgran.stability)
def detect(log):
    rows = []
    for name, inj in sd.DETECT.items():
        for np in (1, 2):
            r = run_text(sd.detect_deck(inj), np=np, name=f"detect-{name}")
            th = sd.Result(r, 0.1, 0, 0)
            # rows after the injection (step > 20): the setup row of the second run
            # shows the injected value itself
            steps = th.col("Step")
            later = sum(1 for k, s in enumerate(steps) if s > 20 and
                        any(v != v or abs(v) == float("inf") for v in
                            (th.cols[c][k] for c in th.cols)))
            rows.append(dict(injection=name, ranks=np, command=inj, rc=r.rc, error=r.error_message(),
                             nonfinite_rows_after=later))
            log(f"detect {name} np={np}: {rows[-1]}")
            cleanup(r.cwd)
    write_csv("stability_detect.csv", rows,
              ["injection", "ranks", "command", "rc", "error", "nonfinite_rows_after"])
    return rows


# ---------------------------------------------------------------- extreme
# (the cases and extreme_case: bondgran.stability)
LONG = ("zeta10", "radii1-3_gamma1.5", "worst_mix")
# (a 20x slower expansion, +50 % over 1e5 steps, leaves bonded clusters: 36 of
# 1318 bonds of radii1-3_gamma1.5 intact; quasi-static clusters contract
# against the remap instead of tearing)


def extreme(long_steps, log):
    rows, series = [], {}
    for name, p in sd.CASES:
        row, s = sd.extreme_case(name, p, 5000, 5000, 50)
        rows.append(row)
        series[name] = s
        log(f"extreme {name}: {row}")
    for name, p in sd.CASES:
        if name in ("zeta10", "worst_mix"):
            row, _ = sd.extreme_case(name, p, 5000, 5000, 50, np=2)
            rows.append(row)
            log(f"extreme {name} np=2: {row}")
    long_series = {}
    if long_steps:
        for name, p in sd.CASES:
            if name not in LONG:
                continue
            # the short case's expansion and compression (every bond broken), then
            # the rest of the 1e6 steps holding the broken pieces in the dense
            # frictional packing. (Compressing over the whole 1e6 steps instead left
            # 2 of the 648 zeta = 10 bonds intact: softened bonds break during the
            # compression, and a 200x slower one never stresses them enough.)
            n1 = n2 = 5000
            row, s = sd.extreme_case(name, p, n1, n2, 1000, steps3=long_steps - n1 - n2)
            row["case"] = name + "_long"
            rows.append(row)
            long_series[name] = s
            log(f"extreme long {name}: {row}")
    write_csv("stability_extreme.csv", rows,
              ["case", "E", "t", "c", "zeta", "phib", "phir", "rr", "steps", "ranks", "bonds",
               "estimate", "dt", "broken", "tensile", "shear", "intact", "all_broken_step",
               "emax_over_e0", "passed", "failures", "wall_s"])
    p = plt()
    fig, ax = p.subplots(1, 2 if long_series else 1, figsize=(12 if long_series else 7, 4.2),
                         squeeze=False)
    for name, (s, b) in series.items():
        ax[0][0].plot(s, b, lw=0.8, label=name)
    ax[0][0].set_xlabel("step (expansion to +50 % in 5000 steps, then compression)")
    ax[0][0].set_ylabel("broken / created bonds")
    ax[0][0].set_xlim(0, 1500)
    ax[0][0].legend(fontsize=6)
    ax[0][0].set_title("Extreme parameters: breakage")
    if long_series:
        for name, (s, b) in long_series.items():
            ax[0][1].plot(s, b, lw=0.8, label=name)
        ax[0][1].set_xlabel("step (1e6-step runs: expansion and compression as the short runs, then hold)")
        ax[0][1].set_xscale("log")
        ax[0][1].legend(fontsize=7)
        ax[0][1].set_title("Long runs")
    fig.tight_layout()
    fig.savefig(os.path.join(RESULTS, "stability_extreme.png"), dpi=110)
    return rows


# ----------------------------------------------------------------- report
def fmt(x, spec=".3g"):
    return format(x, spec) if isinstance(x, float) else str(x)


def md_table(rows, cols):
    out = ["| " + " | ".join(cols) + " |", "|" + " --- |" * len(cols)]
    for r in rows:
        out.append("| " + " | ".join(fmt(r.get(c, "")) for c in cols) + " |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", default="drift,amplitude,sweep,detect,extreme")
    a = ap.parse_args()
    parts = a.only.split(",")
    os.makedirs(RESULTS, exist_ok=True)
    logf = open(os.path.join(paths.build(), "stability-bench.log"), "a")

    def log(s):
        print(s, flush=True)
        logf.write(s + "\n")
        logf.flush()

    mach = machine()
    log(f"machine: {mach}")
    drift_steps = 100000 if a.quick else 1000000
    long_steps = 0 if a.quick else 1000000
    res = {}
    if "drift" in parts:
        res["drift"] = drift(drift_steps, log)
    if "amplitude" in parts:
        res["amplitude"] = amplitude(drift_steps, log)
    if "sweep" in parts:
        res["sweep"] = sweep(20000, log)
    if "detect" in parts:
        res["detect"] = detect(log)
    if "extreme" in parts:
        res["extreme"] = extreme(long_steps, log)
    # parts not re-run: their committed tables
    for part in ("drift", "amplitude", "sweep", "detect", "extreme"):
        if part not in res and os.path.exists(os.path.join(RESULTS, f"stability_{part}.csv")):
            res[part] = load_csv(f"stability_{part}.csv")
    report(res, mach, a, drift_steps)


def load_csv(name):
    def conv(v):
        for t in (int, float):
            try:
                return t(v)
            except ValueError:
                pass
        return {"True": True, "False": False}.get(v, v)
    with open(os.path.join(RESULTS, name), newline="") as f:
        return [{k: conv(v) for k, v in r.items()} for r in csv.DictReader(f)]


def report(res, mach, a, drift_steps):
    cmd = CMD + (" --quick" if a.quick else "")
    md = ["# Numerical stability stress tests\n",
          f"`{cmd}`  \n{mach['date']}, commit {mach['commit']}, host {mach['host']} "
          f"({mach['cpu']}, {mach['ncpu']} cores shared, load {mach['load']}), "
          f"LAMMPS {mach['lammps']}\n"]
    summary = []
    if "drift" in res:
        rows = res["drift"]
        md.append("## Energy drift, undamped elastic bonded block\n")
        md.append("Drift = the secular change of the energy. E = pe + ke + erotate/sphere is "
                  "averaged over every step (fix ave/time block means); H~ = E - dt^2/8 "
                  "sum_i (|F_i|^2/m_i + |T_i|^2/I_i) is the shadow energy that velocity Verlet "
                  "conserves exactly for a linear system. All values relative to E0 (step 0).\n")
        md.append(md_table(rows, ["fraction", "printed_fraction", "steps", "dt", "drift",
                                  "fit_drift", "drift_warm", "fit_drift_warm", "h_drift",
                                  "h_fit_drift", "h_drift_warm", "h_fit_drift_warm"]))
        md.append("\n`drift` = (mean of the last tenth - mean of the first tenth) / E0 of the "
                  "block means of E (every step averaged, blocks of "
                  f"{fmt(rows[0].get('block'))} steps), `fit_drift` = least-squares slope of "
                  "the block means x run length / E0; `h_` the same for H~; `_warm`: the "
                  f"first {fmt(rows[0].get('warmup'))} steps left out (tenths and fit over "
                  "the rest).\n")
        md.append("Bounded fluctuation (not drift) and the old snapshot measure:\n")
        md.append(md_table(rows, ["fraction", "offset", "max_fluct", "h_max_fluct",
                                  "h_over_e_fluct", "snap_drift", "snap_fit_drift", "snap_noise",
                                  "erot_share_first", "erot_share", "broken", "wall_s"]))
        md.append("\n`offset` = mean (E - H~) / E0 = dt^2/8 <sum F^2/m + T^2/I> / E0, the "
                  "Verlet offset of E (set within the first steps, then constant); "
                  "`max_fluct` = max |E - E0| / E0 and `h_max_fluct` = max |H~ - E0| / E0 "
                  "(every step of the first 2000, then thermo snapshots); `snap_drift`, "
                  "`snap_fit_drift`: tenth-mean difference and fit of E from thermo snapshots "
                  f"every {fmt(rows[0].get('block'))} steps (the measure used before), "
                  "`snap_noise` = sqrt(2) x the snapshots' scatter / sqrt(snapshots per "
                  "tenth): the difference that sampling the bounded oscillation alone "
                  "gives, for independent snapshots; "
                  "`erot_share` = erot / (ke + erot) in the first block and over the run "
                  "(the block starts with zero spin). Plot: `stability_energy.png`.\n")
        label = {0.1: "the tests'", 0.2: "", 0.3: "the triaxial deck's default",
                 0.5: "the sandbox deck's default"}
        for rr in rows:
            frac = rr["fraction"]
            if rr.get("drift") in (None, ""):
                continue
            what = f"dt = {frac} estimate" + (f", {label[frac]}" if label.get(frac) else "")
            sfx = "" if frac == 0.1 else f"_dt{frac}"
            c = cmd + f" (216 spheres, {what}"
            summary += [
                dict(metric=f"energy_drift_1e6_steps{sfx}", value=fmt(abs(rr["drift"])),
                     unit="relative", target="<1e-4",
                     command=c + "; E block means over every step, last - first tenth)"),
                dict(metric=f"energy_fit_drift_1e6_steps{sfx}", value=fmt(abs(rr["fit_drift"])),
                     unit="relative", target="<1e-4",
                     command=c + "; E block means, least-squares slope x run length)"),
                dict(metric=f"shadow_energy_drift_1e6_steps{sfx}",
                     value=fmt(abs(rr["h_drift"])), unit="relative", target="<1e-4",
                     command=c + "; shadow energy H~ block means, last - first tenth)"),
                dict(metric=f"shadow_energy_fit_drift_1e6_steps{sfx}",
                     value=fmt(abs(rr["h_fit_drift"])), unit="relative", target="<1e-4",
                     command=c + "; H~ block means, least-squares slope x run length)"),
                dict(metric=f"energy_max_fluct_1e6_steps{sfx}", value=fmt(rr["max_fluct"]),
                     unit="relative", target="",
                     command=c + "; max |E - E0|/E0: bounded Verlet oscillation, not drift)"),
                dict(metric=f"energy_snapshot_drift_1e6_steps{sfx}",
                     value=fmt(abs(rr["snap_drift"])), unit="relative", target="",
                     command=c + f"; E thermo snapshots every {rr['block']} steps, last - first tenth: "
                                 "dominated by the sampling of the bounded oscillation)")]
    if "amplitude" in res:
        # (the drift runs: the default ks/kn and spin)
        rows = sorted(res["amplitude"] + [dict(dict(ratio=sd.DEFAULTS["ratio"], spin=1), **{
                          k: v for k, v in r.items() if v != ""}) for r in res.get("drift", [])],
                      key=lambda r: (r["fraction"], r.get("v0", sd.DEFAULTS["v0"]),
                                     -r.get("ratio", sd.DEFAULTS["ratio"]), -r.get("spin", 1)))
        md.append("\n## Drift against the amplitude\n")
        md.append("The drift runs (v0 = 0.01 m/s) and the same block with velocity spread "
                  "v0 = 0.1 and 0.001 m/s (strain amplitude ~5e-5 and ~5e-7; still elastic: "
                  "`broken` 0). For a linear block E/E0 and H~/E0 would not depend on v0; "
                  "what does comes from the bond law's nonlinear part. Last two rows at "
                  "0.4, v0 = 0.1: `ratio` = ks/kn 1e-6 (no shear force) and `spin` 0 "
                  "(orientations frozen: fix nve instead of nve/sphere, H~ without the "
                  "torque term).\n")
        md.append(md_table(rows, ["fraction", "v0", "ratio", "spin", "drift", "fit_drift", "h_drift",
                                  "h_fit_drift", "h_fit_drift_warm", "max_fluct", "h_max_fluct",
                                  "broken", "wall_s"]))
        md.append("")
        for rr in res["amplitude"]:
            if (rr.get("h_fit_drift") in (None, "") or rr["v0"] != 0.1 or rr["spin"] != 1
                    or rr["ratio"] != sd.DEFAULTS["ratio"]):
                continue
            frac = rr["fraction"]
            c = cmd + f" (216 spheres, dt = {frac} estimate, velocity spread v0 = 0.1 m/s = 10 x"
            summary += [
                dict(metric=f"energy_fit_drift_1e6_steps_dt{frac}_v0x10",
                     value=fmt(abs(rr["fit_drift"])), unit="relative", target="<1e-4",
                     command=c + "; E block means, least-squares slope x run length)"),
                dict(metric=f"shadow_energy_fit_drift_1e6_steps_dt{frac}_v0x10",
                     value=fmt(abs(rr["h_fit_drift"])), unit="relative", target="<1e-4",
                     command=c + "; H~ block means, least-squares slope x run length)")]
    if "sweep" in res:
        rows = res["sweep"]
        md.append("\n## Time-step sweep\n")
        md.append(md_table(rows, ["boundary", "ranks", "fraction", "stable", "emax_over_e0",
                                  "max_fluct", "broken", "nonfinite_thermo_rows", "last_step",
                                  "error"]))
        per = [r for r in rows if r["boundary"] == "p p p" and r["ranks"] == 1]
        first_bad = next((r["fraction"] for r in per if not r["stable"]), None)
        last_good = max((r["fraction"] for r in per if r["stable"]
                         and (first_bad is None or r["fraction"] < first_bad)), default=None)
        md.append(f"\nPeriodic block, 1 rank: stable up to {last_good} x the estimate, first "
                  f"unstable fraction {first_bad}. Plot: `stability_sweep.png`.\n")
        summary += [
            dict(metric="dt_blowup_over_estimate", value=fmt(first_bad), unit="x estimate",
                 target=">0.2", command=cmd + " (first unstable fraction, 2e4 steps)"),
            dict(metric="dt_stable_max_over_estimate", value=fmt(last_good), unit="x estimate",
                 target=">=0.2", command=cmd + " (largest stable fraction below it)"),
            dict(metric="blowups_with_silent_nan", value=str(sum(
                1 for r in rows if r["nonfinite_thermo_rows"])), unit="count", target="0",
                command=cmd)]
    if "detect" in res:
        rows = res["detect"]
        md.append("\n## Non-finite values injected into one atom\n")
        md.append(md_table(rows, ["injection", "ranks", "command", "rc", "nonfinite_rows_after",
                                  "error"]))
        summary.append(dict(metric="nonfinite_injections_caught",
                            value=str(sum(1 for r in rows if r["rc"] != 0 and
                                          r["nonfinite_rows_after"] == 0 and r["error"])),
                            unit="count", target=str(len(rows)), command=cmd))
    if "extreme" in res:
        rows = res["extreme"]
        md.append("\n## Extreme parameters, heavy breakage\n")
        md.append(md_table(rows, ["case", "E", "t", "c", "zeta", "phib", "phir", "rr", "steps",
                                  "ranks", "bonds", "broken", "tensile", "shear",
                                  "all_broken_step", "emax_over_e0", "passed", "failures"]))
        md.append("\nChecks per case: rc 0, no non-finite thermo value, constant atom count "
                  "(`thermo_modify lost error`), counters [1]-[3] non-decreasing and [4] "
                  "non-increasing, [1] = [2] + [3] and [1] + [4] = bonds created at every "
                  "sample, all bonds broken at the end, printed dt fraction = 0.1. "
                  "Plot: `stability_extreme.png`.\n")
        short = [r for r in rows if not r["case"].endswith("_long")]
        long = [r for r in rows if r["case"].endswith("_long")]
        summary.append(dict(metric="extreme_param_cases_passed",
                            value=str(sum(1 for r in short if r["passed"])), unit="count",
                            target=str(len(short)), command=cmd + " (1e4-step runs)"))
        if long:
            summary.append(dict(metric="extreme_param_long_runs_passed",
                                value=str(sum(1 for r in long if r["passed"])), unit="count",
                                target=str(len(long)), command=cmd + " (1e6-step runs)"))
    with open(os.path.join(RESULTS, "stability.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    if not a.quick:
        update_summary(summary)
    for s in summary:
        print(s)


if __name__ == "__main__":
    main()
