# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""Analysis of Brazilian tests run with inputs/brazilian/in.brazilian.

The deck writes ${out}.txt: a comment line "# brazilian D d m t l m N n scale s
seed k erate r 1/s ...", the column title, then one line every nout steps:
step closure_m strain force_lo_N force_hi_N sigma_t_MPa ke_J broken_tensile
broken_shear intact (closure = platen gap lost, strain = closure / D, forces the
normal forces of the two platens, sigma_t = 2 F / (pi D t) with F their mean).

    meta, r = read_run("out/braz.txt")   # meta: D, t, N, scale, seed, erate
    k, st, eps = peak(r)                 # index, peak sigma_t (MPa), closure/D there
    s = summary("out/braz.txt")          # dict, below

Formula (README of inputs/brazilian): for a disc of diameter D and thickness t
between two line loads F, the elastic (Hertz-Hondros) stress across the loaded
diameter at the centre is a uniform tension sigma_t = 2 F / (pi D t); the deck's
disc is a periodic cylinder (plane strain), for which the in-plane solution is
the same with t the period.
"""
import math
import re

import numpy as np

__all__ = ["COLUMNS", "read_run", "peak", "sigma_t", "summary"]

COLUMNS = ["step", "closure", "strain", "flo", "fhi", "st", "ke", "nt", "ns", "ni"]


def sigma_t(force, diameter, thickness):
    """Indirect tensile strength 2 F / (pi D t) (force's unit over length^2)."""
    return 2.0 * force / (math.pi * diameter * thickness)


def read_run(path):
    """(meta, record) of a braz.txt: meta {D, t, N, scale, seed, erate}, record
    {column of COLUMNS: numpy array}. ValueError for another file or fewer than
    10 records."""
    with open(path) as f:
        first = f.readline()
    m = re.search(r"# brazilian D (\S+) m t (\S+) m N (\d+) scale (\S+) seed (\S+) erate (\S+)",
                  first)
    if not m:
        raise ValueError(f"{path}: not a Brazilian record (header: {first.strip()})")
    meta = dict(D=float(m.group(1)), t=float(m.group(2)), N=int(m.group(3)), scale=m.group(4),
                seed=m.group(5), erate=float(m.group(6)))
    d = np.loadtxt(path, comments="#", ndmin=2)
    if len(d) < 10:
        raise ValueError(f"{path}: only {len(d)} rows, run incomplete?")
    return meta, {c: d[:, k] for k, c in enumerate(COLUMNS)}


def peak(r):
    """(index, sigma_t, closure/D) at the largest sigma_t of a record."""
    k = int(np.argmax(r["st"]))
    return k, float(r["st"][k]), float(r["strain"][k])


def summary(path):
    """The Brazilian test's results: D, t, N (m, m, spheres), st (peak sigma_t,
    MPa), epk (closure/D there), fpk (peak mean platen force, N), nt, ns (tensile
    and shear breaks at the peak), ntf, nsf (at the end), bonds0 (intact bonds
    at the start), post (sigma_t at the end / peak), imbalance and imbalance_max
    (median and largest |F_lo - F_hi| / (F_lo + F_hi) up to the peak, for F above
    10% of its peak: quasi-static loading balances the two platens; transients at
    the breaks make the largest)."""
    meta, r = read_run(path)
    k, st, epk = peak(r)
    f = 0.5 * (r["flo"] + r["fhi"])
    sel = np.arange(k + 1)
    sel = sel[f[sel] > 0.1 * f[k]]
    im = np.abs(r["flo"][sel] - r["fhi"][sel]) / (r["flo"][sel] + r["fhi"][sel])
    imb = float(np.median(im)) if len(sel) else float("nan")
    imbmax = float(np.max(im)) if len(sel) else float("nan")
    return dict(D=meta["D"], t=meta["t"], N=meta["N"], st=st, epk=epk, fpk=float(f[k]),
                nt=int(r["nt"][k]), ns=int(r["ns"][k]), ntf=int(r["nt"][-1]),
                nsf=int(r["ns"][-1]), bonds0=int(r["ni"][0]),
                post=float(r["st"][-1] / st) if st > 0 else float("nan"), imbalance=imb,
                imbalance_max=imbmax)
