#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Figures of `bondgran-analyze faults` (reads the files it wrote in DIR).

usage: faults.py DIR

Writes into DIR:
  section.<pct>.png        for every selected frame (frames.csv, column selected):
                           the layer section, the deviatoric strain increment
                           sqrt(J2) and the volumetric strain increment, drawn on the
                           Delaunay cells of `bondgran-analyze strain` (strain.<step>.vtu),
                           with the faults living at that frame (F = forethrust,
                           B = backthrust; solid where detected in the frame)
  faults_timeline.png      every fault's life (birth to death, in % shortening) with its
                           share of the frame's shear in colour
  fault_fracture_density.png  fracture density against distance from the faults, bins of
                           a minimum area, 95% Poisson intervals
  fault_fracture_distance.png median distance of a fault's new fractures from its plane
                           against shortening since its birth
Needs python3-matplotlib and python3-vtk9 (Debian).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

LAYER_COLOURS = ["#c9a66b", "#7a9e7e", "#d9cf8f", "#8c7a6b", "#b7c9d9", "#a36f5b",
                 "#6b8caf", "#cfa3a3"]


def load(path):
    if not os.path.exists(path):
        return None
    a = np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8", ndmin=1)
    return a if a.size else None


def read_vtu(path):
    """Triangles (N, 3, 2) in x-z and the per-cell and per-point arrays of a 2D
    strain .vtu of `bondgran-analyze strain --2d`."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    pts = vtk_to_numpy(g.GetPoints().GetData())
    conn = vtk_to_numpy(g.GetCells().GetConnectivityArray()).reshape(-1, 3)
    cells = {}
    cd = g.GetCellData()
    for i in range(cd.GetNumberOfArrays()):
        cells[cd.GetArrayName(i)] = vtk_to_numpy(cd.GetArray(i))
    points = {}
    pd = g.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        points[pd.GetArrayName(i)] = vtk_to_numpy(pd.GetArray(i))
    tri = pts[conn][:, :, [0, 2]]
    return tri, conn, cells, points, pts[:, [0, 2]]


def pct(s):
    return 100.0 * s


def fault_style(pol):
    return ("#0044cc", "F") if pol == "forethrust" else ("#cc2200", "B")


def draw_faults(ax, rows, alive, step, label=True, xlim=None):
    """Traces of the faults living at `step`: solid if detected in this frame,
    dotted (last known trace) if alive but not detected."""
    placed = []
    for name in alive:
        r = rows[rows["fault"] == name]
        here = r[r["step"] == step]
        if len(here):
            row, ls, lw = here[0], "-", 2.0
        else:
            before = r[r["step"] < step]
            if not len(before):
                continue
            row, ls, lw = before[-1], ":", 1.2
        col, _ = fault_style(row["polarity"])
        ax.plot([row["x_floor"], row["x_tip"]], [row["z_floor"], row["z_tip"]], ls, color=col,
                lw=lw, solid_capstyle="round")
        if not label:
            continue
        x, z = row["x_tip"], row["z_tip"] + 3.0
        if xlim is not None:    # keep the label inside the panel, clear of the wall
            x = min(max(x, xlim[0] + 8.0), xlim[1] - 8.0)
        for (px, pz) in placed:
            if abs(px - x) < 14.0 and abs(pz - z) < 7.0:
                z = pz + 7.0
        placed.append((x, z))
        ax.annotate(name, (x, z), ha="center", va="bottom", fontsize=8, color=col,
                    fontweight="bold")


def section_figure(d, fr, rows, tracks, out):
    tri, conn, cells, points, xz = read_vtu(fr["vtu"])
    mesh = mtri.Triangulation(xz[:, 0], xz[:, 1], conn)
    step = int(fr["step"])
    alive = [t["fault"] for t in tracks if t["birth_step"] <= step <= t["death_step"]] \
        if tracks is not None else []
    x = tri[:, :, 0]
    z = tri[:, :, 1]
    xlo, xhi = min(np.percentile(x, 0.05), fr["wall_x"] - 4.0), np.percentile(x, 99.95)
    zlo, zhi = 0.0, np.percentile(z, 99.95) + 8.0
    width = xhi - xlo
    fig_w = 13.0
    panel_h = max(1.2, fig_w * 0.8 * (zhi - zlo) / width)
    fig, axs = plt.subplots(3, 1, figsize=(fig_w, 3 * panel_h + 2.2), sharex=True,
                            constrained_layout=True)
    # layers: per cell the lowest layer of its vertices (the boundaries follow the cells)
    if "type" in points:
        t = points["type"][conn].min(axis=1)
        types = np.unique(t)
        cmap = mcolors.ListedColormap([LAYER_COLOURS[i % len(LAYER_COLOURS)] for i in range(len(types))])
        idx = np.searchsorted(types, t)
        pc = PolyCollection(tri, array=idx, cmap=cmap, norm=mcolors.BoundaryNorm(
            np.arange(len(types) + 1) - 0.5, len(types)), edgecolors="face", linewidths=0.1)
        axs[0].add_collection(pc)
        cb = fig.colorbar(pc, ax=axs[0], ticks=np.arange(len(types)), shrink=0.9)
        cb.ax.set_yticklabels(["%d" % v for v in types])
        cb.set_label("layer (atom type)")
    axs[0].set_title("layers and faults (F forethrust, B backthrust; dotted: alive, not active)",
                     fontsize=9)
    draw_faults(axs[0], rows, alive, step, xlim=(xlo, xhi))
    # deviatoric strain increment: the particles' values (volume-weighted means of
    # their cells) interpolated linearly over the cells
    sh = points.get("shear")
    if sh is not None:
        pos = sh[sh > 0]
        lo = max(np.percentile(pos, 5), 1e-6) if pos.size else 1e-6
        hi = max(np.percentile(pos, 99.5), lo * 10) if pos.size else 1.0
        pc = axs[1].tripcolor(mesh, np.log10(np.clip(sh, lo, hi)), shading="gouraud",
                              cmap="magma", vmin=np.log10(lo), vmax=np.log10(hi))
        pc = plt.cm.ScalarMappable(norm=mcolors.LogNorm(lo, hi), cmap="magma")
        cb = fig.colorbar(pc, ax=axs[1], shrink=0.9)
        cb.set_label("deviatoric strain\nincrement sqrt(J2)")
        draw_faults(axs[1], rows, alive, step, label=False)
    axs[1].set_title("deviatoric strain increment, %.1f to %.1f %% shortening"
                     % (pct(fr["ref_shortening"]), pct(fr["shortening"])), fontsize=9)
    ev = points.get("evol")
    if ev is not None:
        a = np.percentile(np.abs(ev), 98) if ev.size else 1.0
        a = a if a > 0 else 1.0
        pc = axs[2].tripcolor(mesh, np.clip(ev, -a, a), shading="gouraud", cmap="RdBu_r",
                              vmin=-a, vmax=a)
        cb = fig.colorbar(pc, ax=axs[2], shrink=0.9)
        cb.set_label("volumetric strain\nincrement (+ dilation)")
        draw_faults(axs[2], rows, alive, step, label=False)
    axs[2].set_title("volumetric strain increment, %.1f to %.1f %% shortening"
                     % (pct(fr["ref_shortening"]), pct(fr["shortening"])), fontsize=9)
    for ax in axs:
        ax.set_xlim(xlo, xhi)
        ax.set_ylim(zlo, zhi)
        ax.set_aspect("equal")
        ax.set_ylabel("height z (m)")
        ax.axvline(fr["wall_x"], color="0.3", lw=3)
    axs[-1].set_xlabel("distance along the box x (m); grey bar: the moving wall; no vertical "
                       "exaggeration")
    fig.suptitle("%.1f %% shortening (step %d)" % (pct(fr["shortening"]), step), fontsize=11)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def timeline_figure(rows, tracks, frames, out):
    names = [t["fault"] for t in tracks]
    n = len(names)
    fig, ax = plt.subplots(figsize=(10, max(2.5, 0.32 * n + 1.6)), constrained_layout=True)
    cmap = plt.get_cmap("viridis")
    amax = max(0.05, float(np.max(rows["activity"]))) if rows is not None and len(rows) else 1.0
    norm = mcolors.Normalize(0.0, amax)
    sh = {int(f["step"]): (pct(f["ref_shortening"]), pct(f["shortening"])) for f in frames}
    for i, t in enumerate(tracks):
        col, _ = fault_style(t["polarity"])
        r = rows[rows["fault"] == t["fault"]]
        ax.plot([pct(t["birth_shortening"]), pct(t["death_shortening"])], [i, i], color="0.8",
                lw=1, zorder=1)
        for row in r:
            a, b = sh[int(row["step"])]
            ax.barh(i, b - a, left=a, height=0.7, color=cmap(norm(row["activity"])), zorder=2)
    ax.set_yticks(range(n))
    ax.set_yticklabels(names, fontsize=7 if n > 30 else 8)
    for lab, t in zip(ax.get_yticklabels(), tracks):
        lab.set_color(fault_style(t["polarity"])[0])
    ax.set_ylim(-1, n)
    ax.invert_yaxis()
    ax.set_xlim(0, max(pct(f["shortening"]) for f in frames) + 0.5)
    ax.set_xlabel("shortening (%)")
    ax.set_title("fault activity: F forethrust (blue labels), B backthrust (red); a bar per "
                 "frame in which the fault is detected", fontsize=9)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    cb = fig.colorbar(sm, ax=ax)
    cb.set_label("share of the frame's\nshear strain increment")
    fig.savefig(out, dpi=110)
    plt.close(fig)


def density_figure(dens, out):
    fig, ax = plt.subplots(figsize=(7, 4.2), constrained_layout=True)
    for side, col, lab in (("hanging", "#cc5500", "hanging wall"), ("foot", "#0066aa", "footwall"),
                           ("both", "k", "both sides")):
        r = dens[dens["side"] == side]
        if not len(r):
            continue
        mid = 0.5 * (r["d_lo"] + r["d_hi"])
        ax.errorbar(mid, r["density"], yerr=[r["density"] - r["ci_lo"], r["ci_hi"] - r["density"]],
                    xerr=0.5 * (r["d_hi"] - r["d_lo"]), fmt="o-" if side == "both" else "s--",
                    color=col, ms=3, lw=1, capsize=2, label=lab)
    ax.set_xlabel("distance from the fault plane (m)")
    ax.set_ylabel("fractures per m$^2$ of section")
    ax.set_title("fracture density around the detected faults (95% Poisson intervals)",
                 fontsize=9)
    ax.legend(fontsize=8)
    ax.set_ylim(bottom=0)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def distance_figure(ff, out):
    fig, ax = plt.subplots(figsize=(7, 4.2), constrained_layout=True)
    names = list(dict.fromkeys(ff["fault"]))
    cmap = plt.get_cmap("tab20")
    drawn = 0
    for name in names:
        r = ff[(ff["fault"] == name) & (ff["fractures"] > 0)]
        if len(r) < 2:
            continue
        ax.plot(pct(r["since_birth"]), r["median_distance"], "o-", ms=3, lw=1,
                color=cmap(drawn % 20), label=name)
        drawn += 1
    ax.set_xlabel("shortening since the fault's birth (%)")
    ax.set_ylabel("median distance of its new\nfractures from the plane (m)")
    ax.set_title("do fractures appear on the fault plane first, then around it?", fontsize=9)
    if 0 < drawn <= 20:
        ax.legend(fontsize=7, ncol=2, title="fault (seen in 2+ frames)", title_fontsize=7)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    d = sys.argv[1]
    frames = load(os.path.join(d, "frames.csv"))
    rows = load(os.path.join(d, "faults.csv"))
    tracks = load(os.path.join(d, "fault_tracks.csv"))
    if frames is None:
        print("faults.py: no frames.csv in %s" % d, file=sys.stderr)
        return 1
    for fr in frames:
        if int(fr["selected"]) and fr["vtu"]:
            section_figure(d, fr, rows if rows is not None else np.zeros(0), tracks,
                           os.path.join(d, "section.%04.1f.png" % pct(fr["shortening"])))
    if tracks is not None and rows is not None:
        timeline_figure(rows, tracks, frames, os.path.join(d, "faults_timeline.png"))
    dens = load(os.path.join(d, "fault_fracture_density.csv"))
    if dens is not None:
        density_figure(dens, os.path.join(d, "fault_fracture_density.png"))
    ff = load(os.path.join(d, "fault_fractures.csv"))
    if ff is not None:
        distance_figure(ff, os.path.join(d, "fault_fracture_distance.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
