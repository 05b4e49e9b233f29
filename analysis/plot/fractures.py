#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Figures of `bondgran-analyze fractures` (reads the CSV files in DIR).

usage: fractures.py DIR

Writes into DIR:
  fractures_per_interval.png  new fractures per interval, tensile/shear stacked,
                              peaks and the peak threshold marked (study Fig. 12)
  fractures_shear_share.png   shear share of the new fractures per interval (Fig. 13)
  fractures_map_mode.png      x-z positions of the fractures, one panel per group of
                              intervals (at most 12 panels), coloured by mode
  fractures_map_time.png      all fractures on the x-z section coloured by step
  fracture_strain_correlation.png  per-interval Pearson/Spearman and the pooled
                              cell scatter (only when the correlation CSVs exist)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    if not os.path.exists(path):
        return None
    d = np.genfromtxt(path, delimiter=",", names=True, ndmin=1)
    return d


def main(argv):
    if len(argv) != 1:
        sys.stderr.write(__doc__)
        return 2
    out = argv[0]
    iv = load(os.path.join(out, "fractures_per_interval.csv"))
    pk = load(os.path.join(out, "peaks.csv"))
    ev = load(os.path.join(out, "fracture_events.csv"))
    if iv is None or iv.size == 0:
        return 0
    mid = 0.5 * (iv["step_begin"] + iv["step_end"])
    width = (iv["step_end"] - iv["step_begin"]) * 0.9

    fig, ax = plt.subplots(figsize=(9, 4))
    ax.bar(mid, iv["tensile"], width, label="tensile", color="tab:blue")
    ax.bar(mid, iv["shear"], width, bottom=iv["tensile"], label="shear", color="tab:red")
    if pk is not None and pk.size > 0:
        ax.axhline(pk["threshold"][0], color="k", ls="--", lw=0.8, label="peak threshold")
        pm = 0.5 * (pk["step_begin"] + pk["step_end"])
        ax.plot(pm, pk["total"], "kv", ms=7, label="peaks")
        for j, (x, y) in enumerate(zip(pm, pk["total"])):
            ax.annotate(str(j + 1), (x, y), textcoords="offset points", xytext=(0, 8), ha="center")
    ax.set_xlabel("step")
    ax.set_ylabel("new fractures per interval")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fractures_per_interval.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 3.5))
    ax.plot(mid, iv["shear_share"], "o-", color="tab:red")
    if pk is not None and pk.size > 0:
        for x in 0.5 * (pk["step_begin"] + pk["step_end"]):
            ax.axvline(x, color="k", ls=":", lw=0.8)
    ax.set_xlabel("step")
    ax.set_ylabel("shear share of new fractures")
    ax.set_ylim(0, 1)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fractures_shear_share.png"), dpi=120)
    plt.close(fig)

    if ev is not None and ev.size > 0:
        n = len(iv)
        npan = min(12, n)
        groups = np.array_split(np.arange(n), npan)
        ncol = 2 if npan > 6 else 1
        nrow = int(np.ceil(npan / ncol))
        xr = max(np.ptp(ev["x"]), 1e-9)
        ratio = min(max(np.ptp(ev["z"]) / xr, 0.05), 1.0)
        pw = 12.0 / ncol
        fig, axs = plt.subplots(nrow, ncol, figsize=(12, nrow * (pw * ratio + 0.45) + 0.8),
                                squeeze=False, sharex=True, sharey=True)
        for a, g in zip(axs.flat, groups):
            sel = (ev["interval"] >= g[0]) & (ev["interval"] <= g[-1])
            for mode, col, lab in ((1, "tab:blue", "tensile"), (2, "tab:red", "shear")):
                m = sel & (ev["mode"] == mode)
                a.scatter(ev["x"][m], ev["z"][m], s=2, c=col, label=lab, lw=0)
            a.set_title("steps %d-%d" % (iv["step_begin"][g[0]], iv["step_end"][g[-1]]), fontsize=8)
            a.set_aspect("equal", adjustable="box")
        for a in list(axs.flat)[npan:]:
            a.axis("off")
        axs.flat[0].legend(fontsize=7, markerscale=4)
        fig.supxlabel("x")
        fig.supylabel("z")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fractures_map_mode.png"), dpi=120)
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(10, 2.8))
        sc = ax.scatter(ev["x"], ev["z"], s=2, c=ev["step"], cmap="viridis", lw=0)
        fig.colorbar(sc, ax=ax, label="step")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x")
        ax.set_ylabel("z")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fractures_map_time.png"), dpi=120)
        plt.close(fig)

    corr = load(os.path.join(out, "fracture_strain_correlation.csv"))
    cells = load(os.path.join(out, "fracture_strain_cells.csv"))
    if corr is not None and corr.size > 0:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 3.8))
        a1.plot(corr["step_end"], corr["pearson"], "o-", label="Pearson")
        a1.plot(corr["step_end"], corr["spearman"], "s-", label="Spearman")
        a1.axhline(0, color="k", lw=0.5)
        a1.set_xlabel("step (end of increment)")
        a1.set_ylabel("correlation: fractures per cell vs strain")
        a1.legend()
        if cells is not None and cells.size > 0:
            a2.scatter(cells["mean_strain"], cells["count"], s=3, alpha=0.5, lw=0)
            a2.set_xlabel("mean strain increment of the cell")
            a2.set_ylabel("new fractures in the cell")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fracture_strain_correlation.png"), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
