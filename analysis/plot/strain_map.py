#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""PNG maps of the x-z cross-section coloured by volumetric and deviatoric strain.

usage: strain_map.py [--out DIR] [--2d] [--slab W] PARTICLES_DUMP...

Reads the per-particle dumps written by `bondgran-analyze strain`
(columns id ... x y z ... evol ... shear valid ...) and writes, for each,
DIR/strain_map.<step>.png with two panels: evol = tr(eps) (diverging colour map,
blue = compaction, red = dilation) and shear = sqrt(J2) of the deviator.
In 3D only particles within W (default: 10% of the y extent, at least all of a thin
slab) of the middle y are drawn; with --2d all particles are drawn.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_dump(path):
    with open(path) as f:
        lines = [f.readline() for _ in range(9)]
        if not lines[0].startswith("ITEM: TIMESTEP"):
            raise ValueError(f"{path}: not a LAMMPS text dump")
        step = int(lines[1])
        cols = lines[8].split()[2:]
        data = np.loadtxt(f, ndmin=2)
    if data.size == 0:
        data = np.zeros((0, len(cols)))
    return step, {c: data[:, i] for i, c in enumerate(cols)}


def main(argv):
    out, two_d, slab, files = ".", False, None, []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--out":
            out = argv[i + 1]
            i += 1
        elif a == "--2d":
            two_d = True
        elif a == "--slab":
            slab = float(argv[i + 1])
            i += 1
        else:
            files.append(a)
        i += 1
    if not files:
        print(__doc__, file=sys.stderr)
        return 2
    os.makedirs(out, exist_ok=True)
    for path in files:
        step, d = read_dump(path)
        keep = d["valid"] > 0
        if not two_d and keep.any():
            y = d["y"]
            ymid = 0.5 * (y.min() + y.max())
            w = slab if slab is not None else max(0.05 * (y.max() - y.min()), 1e-300)
            keep &= np.abs(y - ymid) <= w
        x, z = d["x"][keep], d["z"][keep]
        ev, sh = d["evol"][keep], d["shear"][keep]
        size = float(np.clip(2e4 / max(len(x), 1), 0.05, 20))
        fig, axes = plt.subplots(2, 1, figsize=(12, 7), constrained_layout=True)
        lim = float(np.percentile(np.abs(ev), 98)) if len(ev) else 1.0
        lim = lim if lim > 0 else 1.0
        s0 = axes[0].scatter(x, z, c=ev, s=size, cmap="RdBu_r", vmin=-lim, vmax=lim, linewidths=0)
        fig.colorbar(s0, ax=axes[0], label="volumetric strain tr(eps)")
        hi = float(np.percentile(sh, 98)) if len(sh) else 1.0
        hi = hi if hi > 0 else 1.0
        s1 = axes[1].scatter(x, z, c=sh, s=size, cmap="viridis", vmin=0, vmax=hi, linewidths=0)
        fig.colorbar(s1, ax=axes[1], label="deviatoric strain sqrt(J2)")
        for ax in axes:
            ax.set_aspect("equal")
            ax.set_xlabel("x")
            ax.set_ylabel("z")
        axes[0].set_title(f"step {step}: volumetric strain")
        axes[1].set_title(f"step {step}: deviatoric strain")
        png = os.path.join(out, f"strain_map.{step}.png")
        fig.savefig(png, dpi=110)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
