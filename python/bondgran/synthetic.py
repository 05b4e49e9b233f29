# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""A synthetic kinematic sandbox with known faults, for validating fault detection.

A layered quasi-2D particle set (x along the shortening, z up, y the thin direction,
six layers as atom types 1-6) is deformed frame by frame by a prescribed sequence of
pop-ups. A pop-up rooted at floor point x0 is a forethrust F (dipping toward the
moving wall, i.e. rising toward +x from x0, dip thf) and a backthrust B (dipping away
from it, rising toward -x, dip thb). Three rigid blocks:

  foreland   below F, ahead of x0                         stays
  hinterland behind B, on the floor                       slides (d, 0) with the wall
  pop-up     above both F and B                           moves a (cos thf, sin thf)

with a = d / (cos thf + sin thf cot thb) so that the pop-up block slides on F over
the foreland and on B over the hinterland (relative motion parallel to both faults).
The wall advance d of a frame is shared between the pop-ups active in it. B's floor
point moves with the hinterland (x0 + cumulative d); F's stays. Each fault's throw
(vertical offset of the layering across it) grows by a sin thf per active frame, on
F and on B alike.

On top of the faulting, every frame adds a diffuse horizontal shortening of the
whole layer (`background` per frame, with the matching vertical extension) and an
independent Gaussian jitter of every particle (`noise`, m). Frames with no active
pop-up are "undeformed": only background and noise.

`write_sandbox(out_dir, ...)` writes LAMMPS text dumps `dump.synth.<step>` (columns
id type x y z radius), a wall record `sandbox.txt` in the format of
inputs/sandbox/in.sandbox (step time wall_x shortening ...) and returns the truth: a
list of fault dicts with polarity, dip, floor point, distance from the wall, birth
and death frames (steps), throw per frame and the frames' shortening.
"""
import math
import os

import numpy as np

__all__ = ["PopUp", "default_sequence", "write_sandbox"]


class PopUp:
    """One pop-up: root at `dist` m ahead of the wall at its first active frame,
    forethrust dip `dip_f`, backthrust dip `dip_b` (degrees), active in the frames
    of `frames` (indices of the increments' later frames) with the share `share[k]`
    of that frame's wall advance."""

    def __init__(self, name_f, name_b, dist, dip_f, dip_b, frames, share=None):
        self.name_f, self.name_b = name_f, name_b
        self.dist, self.dip_f, self.dip_b = float(dist), float(dip_f), float(dip_b)
        self.frames = list(frames)
        self.share = dict(share or {})
        self.x0 = None          # floor point of F (lab x), set at the first active frame
        self.xb = None          # floor point of B (lab x), moves with the hinterland


def default_sequence():
    """Two pop-ups in sequence toward the foreland, overlapping in one frame, with
    undeformed frames before, between none, and after: frames 0..9."""
    return [
        PopUp("F1", "B1", 50.0, 30.0, 40.0, [2, 3, 4], share={4: 0.3}),
        PopUp("F2", "B2", 165.0, 35.0, 45.0, [4, 5, 6, 7], share={4: 0.7}),
    ]


def _packing(rng, length, height, width, spacing, rmin, rmax):
    """Jittered triangular lattice in x-z (rows offset by half a spacing), y random."""
    dz = spacing * math.sqrt(3.0) / 2.0
    nz = int(height / dz)
    nx = int(length / spacing)
    x, z = [], []
    for iz in range(nz):
        off = 0.5 * spacing if iz % 2 else 0.0
        for ix in range(nx):
            xx = (ix + 0.25) * spacing + off
            if xx < length:
                x.append(xx)
                z.append((iz + 0.5) * dz)
    x = np.array(x) + rng.uniform(-0.1, 0.1, len(x)) * spacing
    z = np.array(z) + rng.uniform(-0.1, 0.1, len(z)) * spacing
    y = rng.uniform(0.2 * width, 0.8 * width, len(x))
    r = rng.uniform(rmin, rmax, len(x))
    return x, y, z, r


def write_dump(path, step, ids, types, x, y, z, r, box):
    with open(path, "w") as f:
        f.write("ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n%d\n" % (step, len(ids)))
        f.write("ITEM: BOX BOUNDS ff ff fm\n")
        for lo, hi in box:
            f.write("%.16e %.16e\n" % (lo, hi))
        f.write("ITEM: ATOMS id type x y z radius\n")
        for row in zip(ids, types, x, y, z, r):
            f.write("%d %d %.9g %.9g %.9g %.9g\n" % row)


def write_sandbox(out_dir, sequence=None, nframes=10, length=300.0, height=45.0, width=2.0,
                  spacing=1.5, advance=6.0, background=0.002, noise=0.02, seed=1,
                  steps_per_frame=1000, dt=0.001):
    """Write the synthetic run into out_dir and return its truth (see module doc)."""
    os.makedirs(out_dir, exist_ok=True)
    rng = np.random.default_rng(seed)
    seq = default_sequence() if sequence is None else sequence
    x, y, z, r = _packing(rng, length, height, width, spacing, 0.35 * spacing, 0.45 * spacing)
    n = len(x)
    ids = np.arange(1, n + 1)
    types = np.minimum(6, 1 + np.floor(6.0 * z / height).astype(int))
    box = [(-10.0, length + 10.0), (0.0, width), (0.0, 200.0)]
    wall = 0.0
    truth = {f: None for p in seq for f in (p.name_f, p.name_b)}
    faults = {}
    frames = []
    for k in range(nframes):
        step = k * steps_per_frame
        if k > 0:
            active = [p for p in seq if k in p.frames]
            throws = {}
            dx_total = advance
            for p in active:
                d = dx_total * p.share.get(k, 1.0 / len(active))
                if p.x0 is None:
                    p.x0 = wall + p.dist
                    p.xb = p.x0
                tf, tb = math.radians(p.dip_f), math.radians(p.dip_b)
                a = d / (math.cos(tf) + math.sin(tf) / math.tan(tb))
                above_f = z > (x - p.x0) * math.tan(tf)
                above_b = z > (p.xb - x) * math.tan(tb)
                popup = above_f & above_b
                hinter = ~above_b & (x < p.xb)
                x = x.copy()
                z = z.copy()
                x[popup] += a * math.cos(tf)
                z[popup] += a * math.sin(tf)
                x[hinter] += d
                # floor points of all faults behind this pop-up's B ride with the hinterland
                for q in seq:
                    if q is not p and q.x0 is not None and q.xb <= p.xb:
                        q.x0 += d
                        q.xb += d
                p.xb += d
                throws[p.name_f] = throws[p.name_b] = a * math.sin(tf)
            for p in active:
                for name, pol, dip, xf in ((p.name_f, "forethrust", p.dip_f, p.x0),
                                           (p.name_b, "backthrust", p.dip_b, p.xb)):
                    rec = faults.setdefault(name, {"name": name, "polarity": pol, "dip": dip,
                                                   "birth": step, "frames": {}})
                    rec["death"] = step
                    rec["frames"][step] = {"x_floor": xf, "throw_inc": throws[name]}
            # a frame without pop-ups: the wall still advances, taken up by the background
            # diffuse shortening of the whole layer about the wall, plus area-preserving
            # vertical extension
            wall += advance
            xi = np.maximum(x - wall, 0.0)
            x = x - background * xi
            z = z * (1.0 + background)
            x = x + rng.normal(0.0, noise, n)
            z = z + rng.normal(0.0, noise, n)
            z = np.maximum(z, 0.3 * spacing)
        frames.append({"step": step, "wall_x": wall, "shortening": wall / length})
        write_dump(os.path.join(out_dir, "dump.synth.%d" % step), step, ids, types, x, y, z, r, box)
    with open(os.path.join(out_dir, "sandbox.txt"), "w") as f:
        f.write("# step time wall_x shortening atoms\n")
        for fr in frames:
            f.write("%d %.6g %.9g %.9g %d\n" % (fr["step"], fr["step"] * dt, fr["wall_x"],
                                                fr["shortening"], n))
    for rec in faults.values():
        rec["dist_from_wall"] = {}
        cum = 0.0
        rec["throw"] = {}
        for s, fr in sorted(rec["frames"].items()):
            cum += fr["throw_inc"]
            rec["throw"][s] = cum
            w = frames[s // steps_per_frame]["wall_x"]
            rec["dist_from_wall"][s] = fr["x_floor"] - w
    return {"faults": sorted(faults.values(), key=lambda f: (f["birth"], f["name"])),
            "frames": frames, "spacing": spacing, "length": length, "height": height,
            "diameter": 2.0 * float(np.median(r))}
