#!/usr/bin/python3
# BONDGRAN - quick-look figures of a sandbox run (run with /usr/bin/python3)
# SPDX-License-Identifier: GPL-2.0-only
"""plot_sandbox.py OUTDIR [--frames N] [--L 300]
Reads OUTDIR/dump.sandbox.* , OUTDIR/fractures.txt and OUTDIR/sandbox.txt written by
in.sandbox and writes into OUTDIR:
  layers.png      x-z sections coloured by layer at N shortening stages, broken
                  bonds of the last interval on top (tensile black, shear red)
  fracture_rate.png  new bond breaks per fracture-log interval (tensile, shear)
                  and the shear share, against shortening
  fracture_stats.txt totals, tensile/shear ratio, the largest bursts
This is an independent check of the bondgran-analyze figures, not a replacement."""
import argparse
import glob
import os

import numpy as np

from bondgran import readers


def read_dump(path):
    """(step, frame) of the first frame of a dump file."""
    frame = readers.read_dump(path)[0]
    return frame.step, frame


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outdir")
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--dpi", type=int, default=110)
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rec = readers.read_columns(os.path.join(a.outdir, "sandbox.txt"))
    step2short = lambda s: np.interp(s, rec["step"], rec["shortening"])
    L = rec["xmax"][0] + 1.0    # right wall ~ xmax + radius
    dumps = sorted(glob.glob(os.path.join(a.outdir, "dump.sandbox.*")), key=lambda p: int(p.split(".")[-1]))
    fr = readers.read_fracture_log(os.path.join(a.outdir, "fractures.txt"))
    # columns step, mode, x, z of the events
    ev = np.column_stack([fr[c] for c in ("step", "mode", "x", "z")]).astype(float)
    pick = np.unique(np.linspace(0, len(dumps) - 1, a.frames).round().astype(int))
    ztop0 = 1.3 * read_dump(dumps[-1])[1]["z"].max() + 2
    fig, axes = plt.subplots(len(pick), 1, figsize=(16, 0.8 + len(pick) * (0.5 + 14 * ztop0 / L)), sharex=True)
    axes = np.atleast_1d(axes)
    ztop = 1.3 * read_dump(dumps[-1])[1]["z"].max() + 2    # same vertical range for all panels
    cmap = plt.get_cmap("tab10")
    for ax, k in zip(axes, pick):
        step, d = read_dump(dumps[k])
        col = [cmap((int(t) - 1) % 6) for t in d["type"]]
        from matplotlib.collections import EllipseCollection
        ax.add_collection(EllipseCollection(2 * d["radius"], 2 * d["radius"], np.zeros(len(d["x"])),
                                            units="xy", offsets=np.c_[d["x"], d["z"]],
                                            transOffset=ax.transData, facecolors=col, lw=0, alpha=0.8))
        ax.set_xlim(0, L)
        kprev = max(k - 1, 0)
        s0 = int(dumps[kprev].split(".")[-1]) if k > 0 else -1
        sel = (ev[:, 0] > s0) & (ev[:, 0] <= step) if len(ev) else np.zeros(0, bool)
        for mode, c in ((1, "k"), (2, "r")):
            m = sel & (ev[:, 1] == mode)
            ax.plot(ev[m, 2], ev[m, 3], ".", ms=1.5, color=c)
        ax.set_aspect("equal"); ax.set_ylim(0, ztop)
        ax.set_title(f"step {step}, shortening {step2short(step) * 100:.1f}% "
                     f"(breaks since previous frame: black tensile, red shear)", fontsize=9)
        ax.set_ylabel("z (m)")
    axes[-1].set_xlabel("x (m)")
    fig.tight_layout(); fig.savefig(os.path.join(a.outdir, "layers.png"), dpi=a.dpi); plt.close(fig)

    # fracture rate per interval of the fracture log
    lines = []
    if len(ev):
        steps = rec["step"]
        edges = np.concatenate([[steps[0] - 1], steps])
        nt, _ = np.histogram(ev[ev[:, 1] == 1, 0], bins=edges)
        ns, _ = np.histogram(ev[ev[:, 1] == 2, 0], bins=edges)
        sh = rec["shortening"] * 100
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
        ax1.bar(sh, nt, width=np.diff(sh, prepend=0).clip(1e-3), color="k", label="tensile", align="edge")
        ax1.bar(sh, ns, bottom=nt, width=np.diff(sh, prepend=0).clip(1e-3), color="r", label="shear", align="edge")
        ax1.set_ylabel("new breaks per interval"); ax1.legend()
        tot = nt + ns
        share = np.where(tot > 0, ns / np.maximum(tot, 1), np.nan)
        ax2.plot(sh, share, ".-", color="r"); ax2.set_ylabel("shear share of new breaks")
        ax2.set_xlabel("shortening (%)")
        fig.tight_layout(); fig.savefig(os.path.join(a.outdir, "fracture_rate.png"), dpi=110); plt.close(fig)
        ntt, nss = int((ev[:, 1] == 1).sum()), int((ev[:, 1] == 2).sum())
        lines.append(f"breaks: {len(ev)}, tensile {ntt}, shear {nss}, tensile/shear {ntt / max(nss, 1):.2f}")
        order = np.argsort(tot)[::-1][:8]
        lines.append("largest bursts (shortening %, new breaks, shear share):")
        for i in sorted(order):
            lines.append(f"  {sh[i]:6.2f}  {tot[i]:5d}  {share[i]:.2f}")
        # where the breaks are: x of the breaks per third of the run
        third = np.array_split(np.arange(len(ev)), 3)
        for j, idx in enumerate(third):
            if len(idx):
                lines.append(f"breaks {j + 1}/3 of the run (by order): median x {np.median(ev[idx, 2]):.1f} m, "
                             f"10-90% x {np.percentile(ev[idx, 2], 10):.1f}-{np.percentile(ev[idx, 2], 90):.1f} m")
    with open(os.path.join(a.outdir, "fracture_stats.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
