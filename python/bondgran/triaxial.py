# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""Analysis of triaxial tests run with inputs/triaxial/in.triaxial.

The deck writes ${out}.txt: a comment line "# triaxial pconf P MPa scale S N n seed s
erate r 1/s ...", the column title, then one line every nout steps of the axial
loading: step eps1 epsv sigma1 sigmaxx sigmayy q ke broken_tensile broken_shear
intact (stresses in MPa, compression positive; eps1 = shortening / initial height,
epsv = -(V - V0)/V0, dilation negative).

    meta, r = read_run("out/p15/triax.txt")   # r["eps1"], r["q"], ... (numpy arrays)
                                              # (pconf 0: the unconfined test, UCS = peak q)
    E, n = young(r)                           # MPa (the modulus fit and its points)
    nu = poisson(r)                           # Poisson's ratio to half the peak
    k, qpk, epk = peak(r)
    s = summary("out/p15/triax.txt")          # all of it, + bonds from log.lammps
    A, B, phi, c, rms = mohr_coulomb(s3, s1)  # envelope over several pressures

Definitions
  q = sigma1 - sigma3 (sigma3 = mean of the two servo-held lateral stresses)
  E = slope d(sigma1)/d(eps1) (= dq/deps1 at constant sigma3) fitted by least
      squares on the initial part of the curve, q between 5% and 40% of the peak
  nu = -eps_lat / eps1 at q = half the peak (linear between records), with the
      two lateral strains taken equal: (1 - eps_lat)^2 = (1 - epsv) / (1 - eps1)
  Mohr-Coulomb: sigma1_peak = A + B sigma3 fitted by least squares over the
      pressures; sin(phi) = (B - 1)/(B + 1), c = A (1 - sin phi) / (2 cos phi)
"""
import math
import os
import re

import numpy as np

from . import readers

__all__ = ["STUDY", "COLUMNS", "read_run", "peak", "young", "poisson", "crossing",
           "mohr_coulomb", "affine_modulus", "cell_volume_after", "summary"]

# the study's macro values (PAPER.md, section 5)
STUDY = {"E_GPa": 15.34, "phi_deg": 28.06, "c_MPa": 0.5}
# the record's columns: step eps1 epsv sigma1 sigma_xx sigma_yy q ke, broken bonds
# (tensile, shear) since the loading started and intact bonds
COLUMNS = ["step", "eps1", "epsv", "s1", "sxx", "syy", "q", "ke", "nt", "ns", "ni"]


def read_run(path):
    """(meta, record) of a triax.txt: meta {pconf, scale, N, seed, erate}, record
    {column of COLUMNS: numpy array}. Raises ValueError for another file or a run
    with fewer than 10 records."""
    meta = {}
    with open(path) as f:
        first = f.readline()
    m = re.search(r"pconf (\S+) MPa scale (\S+) N (\d+) seed (\d+) erate (\S+)", first)
    if not m:
        raise ValueError(f"{path}: not a triax.txt file (header: {first.strip()})")
    meta.update(pconf=float(m.group(1)), scale=m.group(2), N=int(m.group(3)),
                seed=int(m.group(4)), erate=float(m.group(5)))
    # preparation pressure (records since the unconfined test; before: pconf)
    mp = re.search(r"pprep (\S+) MPa", first)
    meta["pprep"] = float(mp.group(1)) if mp else meta["pconf"]
    d = np.loadtxt(path, comments="#", ndmin=2)
    if len(d) < 10:
        raise ValueError(f"{path}: only {len(d)} rows, run incomplete?")
    return meta, {c: d[:, k] for k, c in enumerate(COLUMNS)}


def peak(r):
    """(index, q, eps1) of the largest q of a record."""
    k = int(np.argmax(r["q"]))
    return k, r["q"][k], r["eps1"][k]


def young(r, lo=0.05, hi=0.40):
    """Slope of q(eps1) for q in [lo, hi] x peak, before the peak (MPa), and the
    number of records fitted ((nan, 0) with fewer than 3)."""
    ipk = int(np.argmax(r["q"]))
    qpk = r["q"][ipk]
    sel = np.arange(ipk + 1)
    sel = sel[(r["q"][sel] >= lo * qpk) & (r["q"][sel] <= hi * qpk)]
    if len(sel) < 3:
        return float("nan"), 0
    p = np.polyfit(r["eps1"][sel], r["q"][sel], 1)
    return p[0], len(sel)


def crossing(y, level):
    """First (i, t) where the series y reaches `level`: between entries i - 1 and
    i, at the fraction t of the way (linear); None if it never does."""
    for i in range(1, len(y)):
        if y[i] >= level:
            a, b = y[i - 1], y[i]
            return i, (level - a) / (b - a) if b != a else 1.0
    return None


def _at(x, i, t):
    return x[i - 1] + t * (x[i] - x[i - 1])


def poisson(r, at=0.5):
    """Poisson's ratio -eps_lat/eps1 at the point where q first reaches `at` times
    its peak, from eps1 and epsv with equal lateral strains."""
    e1, ev, q = np.asarray(r["eps1"]), np.asarray(r["epsv"]), np.asarray(r["q"])
    lat = 1.0 - np.sqrt((1.0 - ev) / (1.0 - e1))
    k = int(np.argmax(q))
    i, t = crossing(q[:k + 1], at * q[k])
    return -_at(lat, i, t) / _at(e1, i, t)


def mohr_coulomb(s3, s1):
    """Least-squares envelope sigma1 = A + B sigma3 of peak stresses: (A, B, friction
    angle in degrees, cohesion, rms residual), in the stresses' unit."""
    s3, s1 = np.asarray(s3, dtype=float), np.asarray(s1, dtype=float)
    B, A = np.polyfit(s3, s1, 1)
    sphi = (B - 1.0) / (B + 1.0)
    phi = math.asin(max(-1.0, min(1.0, sphi)))
    c = A * (1.0 - sphi) / (2.0 * math.cos(phi))
    res = s1 - (A + B * s3)
    return A, B, math.degrees(phi), c, float(np.sqrt(np.mean(res ** 2)))


# Affine (Voigt) estimate of the bonded sample's Young's modulus, an upper bound:
# every bond strained by the macroscopic strain, K = (1/V) sum kn d^2 / 9,
# G = (1/V) sum kn d^2 (2 + 3 ks/kn) / 30, E = 9 K G / (3 K + G). With
# kn = 2 Eeq Ra Rb / (Ra + Rb) and d = Ra + Rb, kn d^2 = 2 Eeq Ra Rb (Ra + Rb),
# whose mean over two radii drawn independently from [Rmin, 2 Rmin] is
# 2 Eeq (2 <R^2> <R>) = 2 Eeq (2 (7/3) Rmin^2 (3/2) Rmin) = 14 Eeq Rmin^3 (1.75 Eeq m^3
# for Rmin = 0.5 m, the deck's).
EEQ = 5.0e9
RATIO = 1.0 / 3.0
RMIN = 0.5


def affine_modulus(nbonds, volume, eeq=EEQ, ratio=RATIO, rmin=RMIN):
    """The affine estimate above, in MPa (as young()), for `nbonds` bonds in the
    cell volume `volume` (m^3), the deck's micro parameters by default."""
    if not (volume > 0):
        return float("nan")
    kd2 = 14.0 * eeq * rmin ** 3
    K = nbonds * kd2 / (9.0 * volume)
    G = nbonds * kd2 * (2.0 + 3.0 * ratio) / (30.0 * volume)
    return 9.0 * K * G / (3.0 * K + G) / 1e6


def cell_volume_after(logtext, pos):
    """Lx Ly Lz of the first thermo line after position pos of the log (the
    cell right after bondgran/create)."""
    head = re.search(r"^\s*Step .*\bLx Ly Lz\s*$", logtext[pos:], re.M)
    if not head:
        return float("nan")
    cols = head.group(0).split()
    line = logtext[pos + head.end():].lstrip("\n").splitlines()[0].split()
    try:
        vals = dict(zip(cols, (float(v) for v in line)))
        return vals["Lx"] * vals["Ly"] * vals["Lz"]
    except (ValueError, KeyError):
        return float("nan")


def summary(path, log=None):
    """The macro quantities of one run: its record `path` (triax.txt) and its log
    (default: log.lammps beside it, for the bonds). A dict of
      p, N, seed, erate      the run's settings (MPa, spheres, seed, 1/s)
      E, nfit, nu            Young's modulus (MPa, young()), records fitted, poisson()
      qpk, s1pk, s3pk, epk   peak q, sigma1 and sigma3 there (MPa), eps1 there
      nt, ns                 tensile and shear breaks at the peak; ntf, nsf at the end
      b70, t70               breaks when q first reached 70% of the peak, tensile share
      efinal, bonds0         last eps1; intact bonds at the start of the loading
      servo                  largest |sigma_lateral - pconf| / pconf of the loading
      pastpeak               q at the end / peak q
      Z, EV                  bonds per sphere at creation, affine_modulus (MPa); nan
                             without the log"""
    meta, r = read_run(path)
    ipk = int(np.argmax(r["q"]))
    s3 = 0.5 * (r["sxx"] + r["syy"])
    E, nfit = young(r)
    # relative to pconf; unconfined (pconf 0): to the preparation pressure
    pref = meta["pconf"] if meta["pconf"] > 0 else meta["pprep"]
    err = np.maximum(np.abs(r["sxx"] - meta["pconf"]),
                     np.abs(r["syy"] - meta["pconf"])) / pref
    # bonds per sphere at creation, from the run's log
    Z = float("nan")
    EV = float("nan")
    logp = log or os.path.join(os.path.dirname(path), "log.lammps")
    if os.path.exists(logp):
        with open(logp) as f:
            logtext = f.read()
        mb = readers.RE_BONDS.search(logtext)
        if mb:
            Z = 2.0 * int(mb.group(1)) / meta["N"]
            EV = affine_modulus(int(mb.group(1)), cell_volume_after(logtext, mb.end()))
    k70 = int(np.argmax(r["q"] >= 0.7 * r["q"][ipk]))
    b70 = int(r["nt"][k70] + r["ns"][k70])
    try:
        nu = poisson(r)
    except (TypeError, ZeroDivisionError):
        nu = float("nan")
    return dict(b70=b70, t70=(r["nt"][k70] / b70) if b70 else 0.0,
                p=meta["pconf"], N=meta["N"], Z=Z, seed=meta["seed"], erate=meta["erate"],
                E=E, nfit=nfit, nu=nu, EV=EV, qpk=r["q"][ipk], s1pk=r["s1"][ipk],
                s3pk=s3[ipk], epk=r["eps1"][ipk], nt=int(r["nt"][ipk]), ns=int(r["ns"][ipk]),
                ntf=int(r["nt"][-1]), nsf=int(r["ns"][-1]), efinal=r["eps1"][-1],
                bonds0=int(r["ni"][0]), servo=float(err.max()),
                pastpeak=r["q"][-1] / r["q"][ipk])
