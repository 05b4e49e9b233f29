#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Figures of `bondgran-analyze fractures` (reads the CSV files in DIR).

usage: fractures.py DIR

Writes into DIR (time in % shortening when the run was analysed with --wall,
else in steps):
  fractures_per_interval.png  new fractures per interval (tensile and shear stacked),
                              the running-median background and the peak threshold,
                              the detected peaks (P1, P2, ...) and the study's four
                              peaks; below, the shear share per interval
  fractures_map.png           fracture density on the x-z section (fractures per m2 of
                              section, 5 x 5 m bins) and the shortening at which each
                              fracture formed
  fracture_strain_correlation.png  rank correlation between fractures and shear-strain
                              increment per cell, per strain increment (with --strain)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STUDY_PEAKS = [(0.0, 1.0), (6.6, 8.4), (12.3, 14.7), (21.8, 23.6)]   # % shortening


def load(path):
    if not os.path.exists(path):
        return None
    d = np.genfromtxt(path, delimiter=",", names=True, ndmin=1)
    return d if d.size else None


def has(a, name):
    return a is not None and name in a.dtype.names and np.isfinite(a[name]).any()


def main(argv):
    if len(argv) != 1:
        sys.stderr.write(__doc__)
        return 2
    out = argv[0]
    iv = load(os.path.join(out, "fractures_per_interval.csv"))
    pk = load(os.path.join(out, "peaks.csv"))
    if iv is None:
        sys.stderr.write("fractures.py: no fractures_per_interval.csv in %s\n" % out)
        return 1
    short = has(iv, "shortening_begin")
    if short:
        x0, x1 = 100 * iv["shortening_begin"], 100 * iv["shortening_end"]
        xlabel = "shortening (%)"
    else:
        x0, x1 = iv["step_begin"].astype(float), iv["step_end"].astype(float)
        xlabel = "step"
    x0 = np.where(np.isfinite(x0), x0, x1 - np.nanmedian(x1 - x0))
    w = x1 - x0
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(10, 6.2), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1.3]},
                                  constrained_layout=True)
    ax.bar(x0, iv["tensile"], width=w, align="edge", color="#4a7ab0", label="tensile", zorder=2)
    ax.bar(x0, iv["shear"], width=w, bottom=iv["tensile"], align="edge", color="#d0553b",
           label="shear", zorder=2)
    xm = 0.5 * (x0 + x1)
    if has(iv, "baseline"):
        ax.plot(xm, iv["baseline"], "k-", lw=1.2, label="background (running median)")
    if has(iv, "threshold"):
        ax.plot(xm, iv["threshold"], "k:", lw=1.0, label="peak threshold")
    top = float(np.max(iv["total"])) if iv.size else 1.0
    if pk is not None:
        for p in pk:
            if short:
                a, b = 100 * p["first_shortening"], 100 * p["last_shortening"]
            else:
                a, b = p["first_step"], p["last_step"]
            ax.axvspan(a, b, color="#f2b134", alpha=0.5, lw=0, zorder=0)
            ax.annotate("P%d" % p["peak"], (0.5 * (a + b), 0.86), xycoords=("data", "axes fraction"),
                        ha="center", va="bottom", fontsize=8)
    if short:
        for j, (a, b) in enumerate(STUDY_PEAKS):
            ax.axvspan(a, b, ymin=0.93, ymax=1.0, color="0.45", lw=0,
                       label="study's peaks" if j == 0 else None)
    ax.set_ylim(0, top * 1.25)
    ax.set_ylabel("new fractures per interval")
    ax.set_title("new bond breaks; shaded: peaks above the running median (P1...); grey bars at "
                 "the top: the study's four peaks", fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    ss = np.where(iv["total"] > 0, iv["shear"] / np.maximum(iv["total"], 1), np.nan)
    ax2.plot(xm, ss, "o-", color="#d0553b", ms=2.5, lw=1)
    overall = float(np.sum(iv["shear"]) / max(np.sum(iv["total"]), 1))
    ax2.axhline(overall, color="k", ls="--", lw=0.8, label="whole run %.2f" % overall)
    if pk is not None:
        for p in pk:
            a, b = ((100 * p["first_shortening"], 100 * p["last_shortening"]) if short
                    else (p["first_step"], p["last_step"]))
            ax2.axvspan(a, b, color="#f2b134", alpha=0.35, lw=0)
    ax2.set_ylabel("shear share")
    ax2.set_ylim(0, 1)
    ax2.set_xlabel(xlabel)
    ax2.legend(fontsize=8, loc="upper right")
    fig.savefig(os.path.join(out, "fractures_per_interval.png"), dpi=120)
    plt.close(fig)

    ev = load(os.path.join(out, "fracture_events.csv"))
    if ev is not None and len(ev) > 0:
        x, z = ev["x"], ev["z"]
        xlo, xhi = np.min(x), np.max(x)
        zlo, zhi = 0.0, np.max(z) + 2
        b = 5.0
        bx = np.arange(np.floor(xlo / b) * b, xhi + b, b)
        bz = np.arange(0, zhi + b, b)
        H, _, _ = np.histogram2d(x, z, bins=[bx, bz])
        H = H / (b * b)
        wfig = 12.0
        ph = max(1.4, wfig * 0.85 * (zhi - zlo) / (xhi - xlo))
        fig, axs = plt.subplots(2, 1, figsize=(wfig, 2 * ph + 1.6), sharex=True,
                                constrained_layout=True)
        Hm = np.ma.masked_where(H <= 0, H)
        im = axs[0].pcolormesh(bx, bz, Hm.T, cmap="viridis", vmin=0.0,
                               vmax=float(np.percentile(H[H > 0], 99)) if (H > 0).any() else 1.0)
        cb = fig.colorbar(im, ax=axs[0])
        cb.set_label("fractures per m$^2$\nof section (whole run)")
        axs[0].set_title("fracture density over the whole run (5 x 5 m bins of the x-z section; "
                         "positions at the break)", fontsize=9)
        tcol = 100 * ev["shortening"] if has(ev, "shortening") else ev["step"]
        order = np.argsort(tcol)
        sc = axs[1].scatter(x[order], z[order], c=tcol[order], s=1.5, cmap="plasma", lw=0)
        cb = fig.colorbar(sc, ax=axs[1])
        cb.set_label("shortening at break (%)" if has(ev, "shortening") else "step of break")
        axs[1].set_title("where and when the bonds broke (positions at the break)", fontsize=9)
        for a in axs:
            a.set_aspect("equal")
            a.set_ylim(zlo, zhi)
            a.set_ylabel("height z (m)")
        axs[1].set_xlabel("distance along the box x (m); no vertical exaggeration")
        fig.savefig(os.path.join(out, "fractures_map.png"), dpi=120)
        plt.close(fig)

    cor = load(os.path.join(out, "fracture_strain_correlation.csv"))
    if cor is not None and len(cor) > 0:
        fig, ax = plt.subplots(figsize=(8, 3.6), constrained_layout=True)
        if short and has(cor, "shortening_end"):
            xc, lab = 100 * cor["shortening_end"], "shortening at the end of the increment (%)"
        else:
            xc, lab = cor["step_end"], "step at the end of the increment"
        ax.plot(xc, cor["spearman"], "o-", ms=3, label="Spearman (rank)")
        ax.plot(xc, cor["pearson"], "s--", ms=3, label="Pearson")
        ax.axhline(0, color="k", lw=0.6)
        ax.set_ylim(-1, 1)
        ax.set_xlabel(lab)
        ax.set_ylabel("correlation per cell")
        ax.set_title("fractures against shear-strain increment per cell of the x-z grid",
                     fontsize=9)
        ax.legend(fontsize=8)
        fig.savefig(os.path.join(out, "fracture_strain_correlation.png"), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
