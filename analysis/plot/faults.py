#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Figures of `bondgran-analyze faults` (reads the files in DIR).

usage: faults.py DIR

Writes into DIR:
  faults.<step>.png          the frame's strain map (shear_grid.<step>.csv, cell means,
                             log colour scale) with the faults drawn: solid = active,
                             dashed = inactive, thin = not detected in this frame
                             (last/next known geometry), labelled with the fault id;
                             each line is clipped to the material (valid grid cells)
  faults_activity.png        shear share of every fault through the frames
                             (filled markers = active)
  fault_fracture_density.png fracture density against distance from each fault
                             (only when fault_fracture_density.csv exists)
"""
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    if not os.path.exists(path):
        return None
    return np.genfromtxt(path, delimiter=",", names=True, ndmin=1)


def read_grid(path):
    with open(path) as f:
        f.readline()
        meta = f.readline().lstrip("#").split()
        vals = np.genfromtxt(f, delimiter=",", ndmin=2)
    x0, z0, h = float(meta[0]), float(meta[1]), float(meta[2])
    return x0, z0, h, vals, float(meta[5])


def clip_to_material(r, x0, z0, h, v):
    """Part of the fault segment (x0,z0)-(x1,z1) of row r between its first and
    last point inside a valid grid cell (finite value: inside the material at this
    step); None when it crosses none (e.g. an old fault where the material is gone)."""
    t = np.linspace(0.0, 1.0, 201)
    xs = r["x0"] + (r["x1"] - r["x0"]) * t
    zs = r["z0"] + (r["z1"] - r["z0"]) * t
    i = np.floor((xs - x0) / h).astype(int)
    k = np.floor((zs - z0) / h).astype(int)
    inside = (i >= 0) & (i < v.shape[1]) & (k >= 0) & (k < v.shape[0])
    ok = np.zeros_like(inside)
    ok[inside] = np.isfinite(v[k[inside], i[inside]])
    if not ok.any():
        return None
    a, b = np.flatnonzero(ok)[[0, -1]]
    return xs[a], zs[a], xs[b], zs[b]


def main(argv):
    if len(argv) != 1:
        sys.stderr.write(__doc__)
        return 2
    out = argv[0]
    fl = load(os.path.join(out, "faults.csv"))
    grids = {}
    for p in glob.glob(os.path.join(out, "shear_grid.*.csv")):
        m = re.search(r"shear_grid\.(-?\d+)\.csv$", p)
        if m:
            grids[int(m.group(1))] = p
    cmap = plt.get_cmap("tab10")
    for step in sorted(grids):
        x0, z0, h, v, thr = read_grid(grids[step])
        fig, ax = plt.subplots(figsize=(12, 2.8))
        pos = v[np.isfinite(v) & (v > 0)]
        norm = None
        if pos.size:
            lo, hi = np.percentile(pos, 2), pos.max()
            if hi > lo > 0:
                norm = mcolors.LogNorm(vmin=lo, vmax=hi)
        im = ax.imshow(np.ma.masked_invalid(v), origin="lower", cmap="magma", norm=norm,
                       extent=(x0, x0 + h * v.shape[1], z0, z0 + h * v.shape[0]), aspect="equal",
                       interpolation="nearest")
        fig.colorbar(im, ax=ax, label="shear strain increment (cell mean)")
        if fl is not None and fl.size > 0:
            for r in fl[fl["step"] == step]:
                c = cmap((int(r["fault"]) - 1) % 10)
                ls = "-" if r["active"] else "--"
                lw = 2.2 if r["detected"] else 0.8
                seg = clip_to_material(r, x0, z0, h, v)
                if seg is None:
                    continue
                ax.plot([seg[0], seg[2]], [seg[1], seg[3]], ls=ls, lw=lw, color=c)
                ax.annotate("f%d" % r["fault"], (seg[2], seg[3]), color=c, fontsize=9,
                            xytext=(2, 2), textcoords="offset points")
        ax.set_title("step %d: faults (solid active, dashed inactive, thin not detected)" % step,
                     fontsize=9)
        ax.set_xlabel("x")
        ax.set_ylabel("z")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "faults.%d.png" % step), dpi=110)
        plt.close(fig)

    if fl is not None and fl.size > 0:
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for f in np.unique(fl["fault"]):
            r = fl[fl["fault"] == f]
            c = cmap((int(f) - 1) % 10)
            ax.plot(r["step"], r["shear_share"], "-", color=c, label="f%d" % f)
            a = r["active"] > 0
            ax.plot(r["step"][a], r["shear_share"][a], "o", color=c)
            ax.plot(r["step"][~a], r["shear_share"][~a], "o", mfc="none", color=c)
        ax.set_xlabel("step (end of increment)")
        ax.set_ylabel("share of the frame's shear strain")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "faults_activity.png"), dpi=120)
        plt.close(fig)

    dens = load(os.path.join(out, "fault_fracture_density.csv"))
    if dens is not None and dens.size > 0:
        fig, ax = plt.subplots(figsize=(6, 4))
        for f in np.unique(dens["fault"]):
            r = dens[dens["fault"] == f]
            dm = 0.5 * (r["d_lo"] + r["d_hi"])
            c = cmap((int(f) - 1) % 10)
            ax.plot(dm, r["density"], "o-", color=c, label="f%d" % f)
            ax.plot(dm, r["density_hw"], ":", color=c)
            ax.plot(dm, r["density_fw"], "--", color=c)
        ax.set_xlabel("distance from the fault plane")
        ax.set_ylabel("fractures per unit area (x-z)")
        ax.set_title("solid both sides, dotted hanging wall, dashed footwall", fontsize=8)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "fault_fracture_density.png"), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
