#!/usr/bin/python3
# BONDGRAN same-state triaxial comparison with YADE JCFpm, the comparison: reads the
# runs of run_triax.py, computes for both codes E (secant 10-50% of the peak of q),
# peak q, eps1 at peak, the Poisson ratio to 50% of the peak and the tensile/shear
# breaks at peak, their relative differences (LAMMPS - YADE)/YADE against the
# tolerance, and the seed-to-seed spread of each code; writes PREFIX.md, PREFIX.csv
# and PREFIX.png (q against axial strain, both codes).
#   /usr/bin/python3 bench/yade/triaxial/compare_triax.py [--work build/yade-triax/src-<last commit of src/>]
#       [--main full] [--tol 0.05] [--label "before the fix"] [--out bench/results/yade_triaxial]
#   --check: print the table and exit 1 if a quantity is out of tolerance (ctest).
# See bench/yade/README.md.
# SPDX-License-Identifier: GPL-2.0-only
import argparse
import csv
import datetime
import json
import os
import statistics
import sys

from bondgran import bench, paths, yade


def load_runs(work):
    runs = []
    for d in sorted(os.listdir(work)):
        p = os.path.join(work, d, "run.json")
        if not os.path.exists(p):
            continue
        info = json.load(open(p))
        info["dir"] = os.path.join(work, d)
        info["rows"] = {"lammps": yade.lammps_series(info["dir"]), "yade": yade.yade_series(info["dir"])}
        info["macro"] = {c: yade.macro(r) for c, r in info["rows"].items()}
        yade.add_breaks_at_yade_peak(info["macro"], info["rows"])
        runs.append(info)
    return runs


def fmt(key, v):
    if key in yade.BREAK_KEYS:
        return "%d" % v
    return {"E": "%.3f", "qpk": "%.2f", "epk": "%.3f", "nu": "%.3f"}[key] % v


def spread(xs):
    """(max - min)/mean and the sample standard deviation / mean."""
    m = statistics.mean(xs)
    sd = statistics.stdev(xs) if len(xs) > 1 else 0.0
    return ((max(xs) - min(xs)) / m, sd / m) if m else (0.0, 0.0)


def figure(runs, main, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    pcs = sorted({r["pconf"] for r in runs})
    fig, axs = plt.subplots(1, len(pcs), figsize=(6.2 * len(pcs), 4.6), squeeze=False)
    colors = {"lammps": "tab:blue", "yade": "tab:red"}
    names = {"lammps": "LAMMPS bondgran", "yade": "YADE JCFpm"}
    for ax, p in zip(axs[0], pcs):
        seen = set()
        here = [r for r in runs if r["pconf"] == p]
        largest = max(r["atoms"] for r in here)
        for r in here:
            for c in ("lammps", "yade"):
                rows = r["rows"][c]
                big = r["atoms"] == largest
                lab = (f"{names[c]}, {r['atoms']} spheres, seed {r['seed']}" if big else
                       f"{names[c]}, {r['scale']} scale, other seeds")
                ax.plot([100 * x["e1"] for x in rows], [x["q"] for x in rows], color=colors[c],
                        lw=1.8 if big else 0.8, alpha=1.0 if big else 0.5,
                        ls="-" if big else "--", label=None if lab in seen else lab)
                seen.add(lab)
                m = r["macro"][c]
                if big:
                    ax.plot([m["epk"]], [m["qpk"]], "o", color=colors[c], ms=5)
        ax.set_xlabel("axial strain $\\varepsilon_1$ (%)")
        ax.set_ylabel("deviatoric stress $q = \\sigma_1 - \\sigma_3$ (MPa)")
        ax.set_title(f"same bonded state, $\\sigma_3$ = {p:g} MPa (dots: peaks)", fontsize=10)
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--work", default=yade.default_work())
    ap.add_argument("--main", default="full", help="the scale of the main comparison")
    ap.add_argument("--tol", type=float, default=0.05)
    ap.add_argument("--tol-epk", type=float, default=None, help="tolerance of eps1 at peak")
    ap.add_argument("--tol-breaks", type=float, default=None, help="tolerance of break counts")
    ap.add_argument("--label", default="")
    ap.add_argument("--out", default=paths.source("bench", "results", "yade_triaxial"))
    ap.add_argument("--command", default="", help="the command line to quote in the report")
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    runs = load_runs(a.work)
    if not runs:
        sys.exit("no runs in " + a.work)
    # by pressure, the main scale first
    runs.sort(key=lambda r: (r["pconf"], r["scale"] != a.main, r["seed"]))
    tol = {k: a.tol for k, _, _ in yade.QUANTITIES}
    if a.tol_epk is not None:
        tol["epk"] = a.tol_epk
    if a.tol_breaks is not None:
        for k in yade.BREAK_KEYS:
            tol[k] = a.tol_breaks

    rows, fails = [], []
    for r in runs:
        m = r["macro"]
        for k, label, unit in yade.QUANTITIES:
            d = yade.rel(m["lammps"][k], m["yade"][k])
            ok = abs(d) <= tol[k]
            rows.append({"scale": r["scale"], "atoms": r["atoms"], "pconf": r["pconf"],
                         "seed": r["seed"], "quantity": k, "unit": unit,
                         "lammps": m["lammps"][k], "yade": m["yade"][k], "rel_diff": d,
                         "tolerance": tol[k], "pass": ok, "commit": r["commit"]})
            if not ok:
                fails.append(f"{r['scale']} {r['pconf']:g} MPa seed {r['seed']}: {label} "
                             f"LAMMPS {fmt(k, m['lammps'][k])} YADE {fmt(k, m['yade'][k])} "
                             f"({100 * d:+.1f}%, tolerance {100 * tol[k]:.0f}%)")
        if r["bonds_lammps"] != r["bonds_yade"]:
            fails.append(f"{r['dir']}: bonds {r['bonds_lammps']} (LAMMPS) != {r['bonds_yade']} (YADE)")
        for c in ("lammps", "yade"):
            if not m[c]["past_peak"]:
                fails.append(f"{r['dir']}: {c} did not go past the peak (raise --emax)")

    if a.check:
        for x in rows:
            print("%-5s %4g MPa seed %-5d %-4s LAMMPS %10s YADE %10s %+7.1f%% %s" % (
                x["scale"], x["pconf"], x["seed"], x["quantity"], fmt(x["quantity"], x["lammps"]),
                fmt(x["quantity"], x["yade"]), 100 * x["rel_diff"], "ok" if x["pass"] else "FAIL"))
        for f in fails:
            print("FAIL:", f)
        sys.exit(1 if fails else 0)

    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out + ".csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for x in rows:
            w.writerow({k: ("%.6g" % v if isinstance(v, float) else v) for k, v in x.items()})
    figure(runs, a.main, a.out + ".png")

    commits = sorted({r["commit"] for r in runs})
    L = [f"# Same-state triaxial comparison with YADE JCFpm{' — ' + a.label if a.label else ''}", ""]
    L.append(f"Written by `bench/yade/triaxial/compare_triax.py` on {datetime.date.today()}, "
             f"{bench.machine()}; runs by `bench/yade/triaxial/run_triax.py` at source commit(s) "
             f"{', '.join(commits)} (src/, the pair style, as of "
             f"{', '.join(sorted({yade.src_commit(c) for c in commits}))}); YADE {runs[0].get('yade_version', '?')} (1 thread), LAMMPS "
             f"`lmp_bondgran` (1 MPI rank). {a.command}")
    L.append("")
    L.append("One periodic bonded sample written by `inputs/triaxial/in.triaxial -var state` right "
             "after `bondgran/create`, loaded identically in both codes: bonds formed on the same "
             "positions (gamma 1.01), the deck's isotropic re-load to sigma_3 (press/berendsen law, "
             "same number of steps), then axial shortening at the deck's true strain rate with "
             "the lateral stresses held by the same servo law, same time step and damping "
             "(bench/yade/README.md). Relative difference = (LAMMPS - YADE)/YADE; tolerance "
             + ", ".join(sorted({f"{100 * v:.0f}%" for v in tol.values()})) + " (" +
             "; ".join(f"{k} {100 * v:.0f}%" for k, v in tol.items()) + "). "
             "Breaks are counted from the start of the axial loading.")
    L.append("")
    L.append("![q against axial strain](yade_triaxial.png)")
    L.append("")
    for r in runs:
        m = r["macro"]
        L.append(f"## {r['scale']} scale ({r['atoms']} spheres), sigma_3 = {r['pconf']:g} MPa, "
                 f"seed {r['seed']}")
        L.append("")
        L.append(f"Bonds: LAMMPS {r['bonds_lammps']}, YADE {r['bonds_yade']} "
                 f"({'equal' if r['bonds_lammps'] == r['bonds_yade'] else 'DIFFERENT'}); "
                 f"isotropic re-load {r['niso']} steps; largest lateral stress error during "
                 f"loading {100 * m['lammps']['s3_err']:.2f}% (LAMMPS), "
                 f"{100 * m['yade']['s3_err']:.2f}% (YADE). Wall times: state (deck) "
                 f"{r['wall_state']:.0f} s, LAMMPS {r['wall_lammps']:.0f} s, YADE {r['wall_yade']:.0f} s.")
        L.append("")
        L.append("| quantity | LAMMPS bondgran | YADE JCFpm | difference | within tolerance |")
        L.append("| --- | --- | --- | --- | --- |")
        for k, label, unit in yade.QUANTITIES:
            d = yade.rel(m["lammps"][k], m["yade"][k])
            u = "" if unit == "-" else f" ({unit})"
            L.append(f"| {label}{u} | {fmt(k, m['lammps'][k])} | {fmt(k, m['yade'][k])} | "
                     f"{100 * d:+.1f}% | {'yes' if abs(d) <= tol[k] else '**no**'} |")
        L.append("")
    groups = {}
    for r in runs:
        groups.setdefault((r["scale"], r["pconf"]), []).append(r)
    multi = {g: rs for g, rs in groups.items() if len(rs) > 1}
    if multi:
        L.append("## Seed-to-seed spread")
        L.append("")
        L.append("Independent samples (own seed: own packing and bonds) at the same scale and "
                 "pressure. Spread = (max - min)/mean over the seeds (in brackets: standard "
                 "deviation/mean); the difference column gives the range of (LAMMPS - YADE)/YADE "
                 "over the seeds.")
        L.append("")
        L.append("| scale | sigma_3 (MPa) | seeds | quantity | LAMMPS mean | spread | YADE mean | spread | difference (range) |")
        L.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
        for (sc, p), rs in sorted(multi.items()):
            for k, label, unit in yade.QUANTITIES:
                vl = [r["macro"]["lammps"][k] for r in rs]
                vy = [r["macro"]["yade"][k] for r in rs]
                sl, sy = spread(vl), spread(vy)
                ds = [yade.rel(x, y) for x, y in zip(vl, vy)]
                L.append(f"| {sc} | {p:g} | {','.join(str(r['seed']) for r in rs)} | {label} | "
                         f"{fmt(k, statistics.mean(vl)) if k not in yade.BREAK_KEYS else '%.0f' % statistics.mean(vl)} | "
                         f"{100 * sl[0]:.1f}% ({100 * sl[1]:.1f}%) | "
                         f"{fmt(k, statistics.mean(vy)) if k not in yade.BREAK_KEYS else '%.0f' % statistics.mean(vy)} | "
                         f"{100 * sy[0]:.1f}% ({100 * sy[1]:.1f}%) | "
                         f"{100 * min(ds):+.1f}% to {100 * max(ds):+.1f}% |")
        L.append("")
        wide = sorted({f"{label} ({sc}, {p:g} MPa)" for (sc, p), rs in multi.items()
                       for k, label, _ in yade.QUANTITIES for c in ("lammps", "yade")
                       if spread([r["macro"][c][k] for r in rs])[0] > tol[k]})
        if wide:
            L.append("Quantities whose seed-to-seed spread (max - min) in one code exceeds their "
                     "tolerance: " + "; ".join(wide) + ". For these, agreement within the "
                     "tolerance on one sample is finer than the sample's own scatter.")
            L.append("")
    L.append("## Verdict")
    L.append("")
    L.append("Per run, each quantity within its tolerance (yes) or not (no: the difference).")
    L.append("")
    L.append("| run | bonds equal | " + " | ".join(k for k, _, _ in yade.QUANTITIES) + " |")
    L.append("| --- | --- | " + " | ".join("---" for _ in yade.QUANTITIES) + " |")
    for r in runs:
        cells = []
        for k, _, _ in yade.QUANTITIES:
            d = yade.rel(r["macro"]["lammps"][k], r["macro"]["yade"][k])
            cells.append("yes" if abs(d) <= tol[k] else f"no ({100 * d:+.0f}%)")
        L.append(f"| {r['scale']} {r['pconf']:g} MPa seed {r['seed']} | "
                 f"{'yes' if r['bonds_lammps'] == r['bonds_yade'] else 'no'} | " + " | ".join(cells) + " |")
    L.append("")
    L.append(f"{len(fails)} check(s) out of tolerance." if fails else "All quantities within tolerance.")
    L.append("")
    open(a.out + ".md", "w").write("\n".join(L))
    print("\n".join(L))


if __name__ == "__main__":
    main()
