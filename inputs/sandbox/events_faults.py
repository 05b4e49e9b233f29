#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Acoustic-emission events of a sandbox run along its faults (the report of issue 19).

usage: events_faults.py RUN_DIR [--near D] [--large DM] [--at 10.5,21,30]

Reads RUN_DIR/events/events.csv (bondgran-analyze events --faults, with the
fault_distance column), RUN_DIR/fractures.txt, RUN_DIR/faults/faults.csv and
RUN_DIR/sandbox.txt; writes into RUN_DIR/events/:
  events_faults_distance.csv  per distance bin from the nearest fault (of the nearest
                              frame): ruptures, events, large events (Mw >= Mc + DM,
                              --large, default 0.2), moment
  events_faults_summary.csv   the shares within --near (default 3 m) of a fault: ruptures,
                              events, large events, moment
  events_faults.png           cumulative share against the distance from the nearest
                              fault for ruptures, events and large events
  events_sections.png         the events of three shortening ranges (ending at --at, %)
                              on the x-z section, coloured by Mw, with the faults of the
                              frame at the end of each range
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_csv(path):
    return np.genfromtxt(path, delimiter=",", names=True, ndmin=1, dtype=None, encoding="utf-8")


def read_fractures(path):
    rows = [ln.split() for ln in open(path) if ln.strip() and not ln.startswith("#")]
    a = np.array([[float(r[0]), float(r[5]), float(r[7])] for r in rows])
    return a[:, 0].astype(np.int64), a[:, 1], a[:, 2]


def segment_distance(x, z, x0, z0, x1, z1):
    dx, dz = x1 - x0, z1 - z0
    l2 = dx * dx + dz * dz
    t = np.where(l2 > 0, ((x - x0) * dx + (z - z0) * dz) / np.where(l2 > 0, l2, 1), 0.0)
    t = np.clip(t, 0.0, 1.0)
    return np.hypot(x0 + t * dx - x, z0 + t * dz - z)


def fault_distance(steps, x, z, faults):
    """Distance from the nearest fault of the frame nearest in step (the earlier on a tie),
    the same rule as bondgran-analyze events."""
    frames = np.unique(faults["step"])
    out = np.full(len(steps), np.nan)
    k = np.searchsorted(frames, steps)
    lo = np.clip(k - 1, 0, len(frames) - 1)
    hi = np.clip(k, 0, len(frames) - 1)
    pick = np.where(np.abs(steps - frames[lo]) <= np.abs(frames[hi] - steps), frames[lo],
                    frames[hi])
    for f in frames:
        sel = pick == f
        if not sel.any():
            continue
        segs = faults[faults["step"] == f]
        d = np.full(sel.sum(), np.inf)
        for s in segs:
            d = np.minimum(d, segment_distance(x[sel], z[sel], s["x_floor"], s["z_floor"],
                                               s["x_tip"], s["z_tip"]))
        out[sel] = d
    return out


def main(argv):
    args = list(argv)
    near, large, at = 3.0, 0.2, [10.5, 21.0, 30.0]
    if "--large" in args:
        k = args.index("--large")
        large = float(args[k + 1])
        del args[k:k + 2]
    if "--near" in args:
        k = args.index("--near")
        near = float(args[k + 1])
        del args[k:k + 2]
    if "--at" in args:
        k = args.index("--at")
        at = [float(v) for v in args[k + 1].split(",")]
        del args[k:k + 2]
    if len(args) != 1:
        sys.stderr.write(__doc__)
        return 2
    run = args[0]
    out = os.path.join(run, "events")
    ev = load_csv(os.path.join(out, "events.csv"))
    faults = load_csv(os.path.join(run, "faults", "faults.csv"))
    fs, fx, fz = read_fractures(os.path.join(run, "fractures.txt"))
    mc = None
    for line in open(os.path.join(out, "summary.txt")):
        if line.startswith("completeness magnitude Mc"):
            mc = float(line.split()[3])
    big = ev["Mw"] >= mc + large - 1e-9
    d_ev = ev["fault_distance"]
    d_fr = fault_distance(fs, fx, fz, faults)

    edges = np.arange(0.0, 62.0, 2.0)
    with open(os.path.join(out, "events_faults_distance.csv"), "w") as f:
        f.write("d_lo,d_hi,ruptures,events,events_large,moment\n")
        for lo, hi in zip(edges[:-1], edges[1:]):
            se = (d_ev >= lo) & (d_ev < hi)
            sr = (d_fr >= lo) & (d_fr < hi)
            f.write("%g,%g,%d,%d,%d,%.6g\n" % (lo, hi, sr.sum(), se.sum(), (se & big).sum(),
                                               ev["M0"][se].sum()))
    ok_e, ok_r = np.isfinite(d_ev), np.isfinite(d_fr)
    share = {
        "ruptures": np.mean(d_fr[ok_r] <= near),
        "events": np.mean(d_ev[ok_e] <= near),
        "events_large": np.mean(d_ev[ok_e & big] <= near),
        "moment": ev["M0"][ok_e & (d_ev <= near)].sum() / ev["M0"][ok_e].sum(),
    }
    within10 = [np.mean(d <= 10.0) for d in (d_fr[ok_r], d_ev[ok_e], d_ev[ok_e & big])]
    # two-sample Kolmogorov-Smirnov: are the large events' distances those of the ruptures?
    try:
        from scipy.stats import ks_2samp
        ks_p = ks_2samp(d_ev[ok_e & big], d_fr[ok_r]).pvalue
    except ImportError:
        ks_p = float("nan")
    with open(os.path.join(out, "events_faults_summary.csv"), "w") as f:
        f.write("near_max,mc,large_from,ruptures,events,events_large,share_ruptures,"
                "share_events,share_events_large,share_moment,median_d_ruptures,"
                "median_d_events,median_d_events_large,within10_ruptures,within10_events,"
                "within10_events_large,ks_p_large_vs_ruptures\n")
        f.write("%g,%g,%g,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.3f,%.3f,%.3f,%.4f,%.4f,%.4f,%.3g\n" % (
            near, mc, mc + large, ok_r.sum(), ok_e.sum(), (ok_e & big).sum(), share["ruptures"],
            share["events"], share["events_large"], share["moment"], np.median(d_fr[ok_r]),
            np.median(d_ev[ok_e]), np.median(d_ev[ok_e & big]), within10[0], within10[1],
            within10[2], ks_p))

    # cumulative share against distance
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for d, lab, c in ((d_fr[ok_r], "ruptures (%d)" % ok_r.sum(), "0.4"),
                      (d_ev[ok_e], "events (%d)" % ok_e.sum(), "tab:blue"),
                      (d_ev[ok_e & big], "events Mw \u2265 Mc + %g = %.1f (%d)"
                       % (large, mc + large, (ok_e & big).sum()), "tab:red")):
        s = np.sort(d)
        ax.plot(s, np.arange(1, len(s) + 1) / len(s), "-", color=c, lw=1.5, label=lab)
    ax.axvline(near, color="k", ls=":", lw=1)
    ax.text(near, 0.02, " %g m" % near, fontsize=8)
    ax.set_xlim(0, 40)
    ax.set_ylim(0, 1)
    ax.set_xlabel("distance from the nearest fault of the nearest frame (m)")
    ax.set_ylabel("cumulative share")
    ax.set_title("Sandbox: events and ruptures against the distance from the faults",
                 fontsize=10)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "events_faults.png"), dpi=150)
    plt.close(fig)

    # sections: events of each shortening range with the faults of its last frame
    short = 100 * ev["strain"]
    bounds = [0.0] + at
    fr_short = 100 * faults["shortening"]
    lo_m, hi_m = np.percentile(ev["Mw"], [1, 99])
    fig, axes = plt.subplots(len(at), 1, figsize=(11.0, 2.4 * len(at) + 0.8), sharex=True)
    axes = np.atleast_1d(axes)
    sc = None
    for ax, a0, a1 in zip(axes, bounds[:-1], bounds[1:]):
        sel = (short > a0) & (short <= a1)
        order = np.argsort(ev["Mw"][sel])
        size = 3 + 40 * np.clip((ev["Mw"][sel] - lo_m) / max(hi_m - lo_m, 1e-9), 0, 1) ** 2
        sc = ax.scatter(ev["x"][sel][order], ev["z"][sel][order], c=ev["Mw"][sel][order],
                        s=size[order], cmap="viridis", vmin=lo_m, vmax=hi_m, edgecolors="none")
        if len(fr_short):
            k = np.argmin(np.abs(fr_short - a1))
            fstep = faults["step"][k]
            for s in faults[faults["step"] == fstep]:
                ax.plot([s["x_floor"], s["x_tip"]], [s["z_floor"], s["z_tip"]], "-", color="k",
                        lw=1.2)
                ax.text(s["x_tip"], s["z_tip"] + 2.0, str(s["fault"]), fontsize=7, ha="center",
                        va="bottom", clip_on=True,
                        bbox=dict(fc="white", ec="none", alpha=0.8, pad=0.5))
            ttl = "%.1f-%.1f %% shortening: %d events; faults at %.1f %%" % (
                a0, a1, sel.sum(), fr_short[k])
        else:
            ttl = "%.1f-%.1f %% shortening: %d events" % (a0, a1, sel.sum())
        ax.set_title(ttl, fontsize=9)
        ax.set_aspect("equal")
        ax.set_ylabel("z (m)")
        ax.set_ylim(bottom=0)
    ztop = max(ax.get_ylim()[1] for ax in axes)
    for ax in axes:
        ax.set_ylim(0, ztop)
    axes[-1].set_xlabel("x (m)")
    fig.tight_layout()
    cb = fig.colorbar(sc, ax=list(axes), shrink=0.9, pad=0.01)
    cb.set_label("moment magnitude Mw")
    fig.savefig(os.path.join(out, "events_sections.png"), dpi=150)
    plt.close(fig)
    print("events_faults.py: within %g m of a fault: ruptures %.3f, events %.3f, large events "
          "%.3f, moment %.3f -> %s" % (near, share["ruptures"], share["events"],
                                        share["events_large"], share["moment"], out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
