#!/usr/bin/python3
# BONDGRAN - analysis of the triaxial calibration runs (run with /usr/bin/python3)
# SPDX-License-Identifier: GPL-2.0-only
"""Reads <outdir>/p<P>/triax.txt written by in.triaxial, and writes into <outdir>:
  curves.csv          every curve (pconf, step, eps1, epsv, sigma1, sigma3, q, breaks)
  summary.csv         one line per pressure (E, peak, breaks at peak)
  stress_strain.png   deviatoric stress and volumetric strain vs axial strain (study Fig. 6)
  mohr.png            peak Mohr circles and the Mohr-Coulomb envelope (study Fig. 7)
  report.md           table beside the study's macro values

The analysis itself (E, peak, Mohr-Coulomb fit, the affine estimate of E) is
bondgran.triaxial; its docstring gives the definitions.
"""
import argparse
import glob
import math
import os
import re
import sys

import numpy as np

from bondgran import paths
from bondgran.triaxial import STUDY, mohr_coulomb, read_run, summary


def yade_same_state():
    """E (secant 10-50 % of peak) of bondgran and YADE JCFpm on the same bonded
    sample (bench/results/yade_triaxial.csv), if that comparison has been run."""
    path = paths.source("bench", "results", "yade_triaxial.csv")
    if not os.path.exists(path):
        return None
    import csv
    out = []
    with open(path) as f:
        for row in csv.DictReader(f):
            if row.get("quantity") == "E":
                out.append(row)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--scale", default="?")
    a = ap.parse_args()
    files = sorted(glob.glob(os.path.join(a.outdir, "p*", "triax.txt")),
                   key=lambda p: float(re.search(r"p([0-9.]+)", os.path.basename(os.path.dirname(p))).group(1)))
    if len(files) < 2:
        sys.exit(f"analyze_triaxial.py: need at least two runs under {a.outdir}/p*/triax.txt")
    try:
        runs = [read_run(f) for f in files]
        rows = [summary(f) for f in files]
    except ValueError as exc:
        sys.exit(str(exc))

    with open(os.path.join(a.outdir, "curves.csv"), "w") as f:
        f.write("pconf_MPa,step,eps1,epsv,sigma1_MPa,sigma3_MPa,q_MPa,broken_tensile,broken_shear,intact\n")
        for path, (meta, r) in zip(files, runs):
            s3 = 0.5 * (r["sxx"] + r["syy"])
            for k in range(len(r["step"])):
                f.write(f"{meta['pconf']:g},{int(r['step'][k])},{r['eps1'][k]:.6e},{r['epsv'][k]:.6e},"
                        f"{r['s1'][k]:.6f},{s3[k]:.6f},{r['q'][k]:.6f},{int(r['nt'][k])},"
                        f"{int(r['ns'][k])},{int(r['ni'][k])}\n")
    with open(os.path.join(a.outdir, "summary.csv"), "w") as f:
        f.write("pconf_MPa,N,seed,E_GPa,q_peak_MPa,sigma1_peak_MPa,eps1_peak,tensile_at_peak,"
                "shear_at_peak,servo_max_rel_error,q_final_over_peak\n")
        for w in rows:
            f.write(f"{w['p']:g},{w['N']},{w['seed']},{w['E']/1e3:.4f},{w['qpk']:.3f},{w['s1pk']:.3f},"
                    f"{w['epk']:.5f},{w['nt']},{w['ns']},{w['servo']:.4f},{w['pastpeak']:.3f}\n")

    s3 = np.array([w["s3pk"] for w in rows])
    s1 = np.array([w["s1pk"] for w in rows])
    A, B, phi, c, rms = mohr_coulomb(s3, s1)
    # a run whose q never fell after its maximum (strain hardening up to the strain cap)
    # has no peak: its maximum is a lower bound of the strength. Fit without those too.
    for w in rows:
        w["peaked"] = w["pastpeak"] < 0.98
    okp = np.array([w["peaked"] for w in rows])
    fit2 = mohr_coulomb(s3[okp], s1[okp]) if okp.sum() >= 2 and not okp.all() else None
    Es = np.array([w["E"] for w in rows]) / 1e3
    Emean = float(np.mean(Es))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for meta, r in runs:
        ax1.plot(r["eps1"] * 100, r["q"], label=f"{meta['pconf']:g} MPa")
        ax2.plot(r["eps1"] * 100, r["epsv"] * 100, label=f"{meta['pconf']:g} MPa")
    ax1.set_xlabel("axial strain (%)"); ax1.set_ylabel("deviatoric stress q = σ1 − σ3 (MPa)")
    ax2.set_xlabel("axial strain (%)"); ax2.set_ylabel("volumetric strain (%) (+ compaction)")
    ax1.legend(title="σ3"); ax1.grid(alpha=0.3); ax2.grid(alpha=0.3)
    fig.suptitle(f"Triaxial compression, {rows[0]['N']} spheres per sample (cf. study Fig. 6)")
    fig.tight_layout(); fig.savefig(os.path.join(a.outdir, "stress_strain.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 5))
    th = np.linspace(0, math.pi, 200)
    for w in rows:
        cen, rad = 0.5 * (w["s1pk"] + w["s3pk"]), 0.5 * (w["s1pk"] - w["s3pk"])
        ax.plot(cen + rad * np.cos(th), rad * np.sin(th), label=f"σ3 = {w['p']:g} MPa")
    sig = np.linspace(0, max(s1) * 1.05, 10)
    ax.plot(sig, c + sig * math.tan(math.radians(phi)), "k--",
            label=f"fit: c = {c:.2f} MPa, φ = {phi:.1f}°")
    ax.plot(sig, STUDY["c_MPa"] + sig * math.tan(math.radians(STUDY["phi_deg"])), "r:",
            label=f"study: c = {STUDY['c_MPa']} MPa, φ = {STUDY['phi_deg']}°")
    ax.set_xlabel("normal stress σ (MPa)"); ax.set_ylabel("shear stress τ (MPa)")
    ax.set_aspect("equal"); ax.set_xlim(0, max(s1) * 1.05); ax.set_ylim(0, max(s1 - s3) * 0.8)
    ax.legend(fontsize=8); ax.grid(alpha=0.3)
    ax.set_title("Peak Mohr circles and Mohr-Coulomb envelope (cf. study Fig. 7)")
    fig.tight_layout(); fig.savefig(os.path.join(a.outdir, "mohr.png"), dpi=120)
    plt.close(fig)

    def dev(x, ref):
        return f"{(x - ref) / ref * 100:+.0f}%"
    L = []
    L.append(f"# Triaxial calibration report ({a.scale} scale, {rows[0]['N']} spheres per sample)\n")
    L.append("Generated by `inputs/triaxial/analyze_triaxial.py` from the runs of "
             "`inputs/triaxial/run_all.sh`. Periodic cell, lateral stress held by a servo, "
             f"axial strain rate {rows[0]['erate']:g} 1/s. Stresses compression positive.\n")
    L.append("## Macro properties beside the study\n")
    L.append("| property | this run | study | difference |\n| --- | --- | --- | --- |")
    L.append(f"| Young's modulus E (GPa), mean over the pressures | {Emean:.2f} (range {Es.min():.2f}-{Es.max():.2f}) "
             f"| {STUDY['E_GPa']} | {dev(Emean, STUDY['E_GPa'])} |")
    L.append(f"| friction angle (deg) | {phi:.1f} | {STUDY['phi_deg']} | {phi - STUDY['phi_deg']:+.1f} deg |")
    L.append(f"| cohesion (MPa) | {c:.2f} | {STUDY['c_MPa']} | {dev(c, STUDY['c_MPa'])} |")
    L.append(f"\nMohr-Coulomb fit over all pressures: σ1 = {A:.2f} + {B:.3f} σ3 (MPa), rms residual "
             f"{rms:.2f} MPa; unconfined strength implied {A:.1f} MPa.")
    if fit2 is not None:
        nop = ", ".join(f"{w['p']:g}" for w in rows if not w["peaked"])
        L.append(f"At σ3 = {nop} MPa q did not fall after its maximum before the strain cap "
                 "(strain hardening, ductile): that maximum is a lower bound of the strength. "
                 f"Fit without it: σ1 = {fit2[0]:.2f} + {fit2[1]:.3f} σ3, friction angle "
                 f"{fit2[2]:.1f} deg, cohesion {fit2[3]:.2f} MPa (rms {fit2[4]:.2f} MPa).")
    L.append("")
    L.append("## How far from the study, and why\n")
    zs = [w["Z"] for w in rows if np.isfinite(w["Z"])]
    zlo, zhi = (min(zs), max(zs)) if zs else (float("nan"), float("nan"))
    EVs = np.array([w["EV"] for w in rows]) / 1e3
    ratio_v = np.array([w["E"] for w in rows]) / 1e3 / EVs
    yade = yade_same_state()
    ytxt = ""
    if yade:
        y = [r for r in yade if r.get("scale") == "full"] or yade
        y = y[0]
        ly, yy = float(y["lammps"]), float(y["yade"])
        same = abs(ly - yy) <= 0.05 * yy
        ytxt = (f" YADE's JCFpm (the study's own law), loaded from the very same bonded sample in the "
                f"same way, gives E (secant 10-50% of peak) {yy:.2f} GPa against bondgran's {ly:.2f} GPa "
                f"at {float(y['pconf']):g} MPa (`bench/results/yade_triaxial.md`, "
                f"{(ly - yy) / yy * 100:+.1f}%)"
                + (": the gap to the study is not in our implementation of the law; with these micro "
                   f"parameters JCFpm gives {yy:.1f} GPa as well." if same else
                   ", a difference beyond that comparison's 5% tolerance."))
    L.append(f"- **Young's modulus: {Emean:.2f} GPa against 15.34 GPa, {Emean / STUDY['E_GPa']:.2f} of it.** "
             f"Ours is {Emean / 5.0:.2f} x the particles' Eeq = 5 GPa. With the stated law (kn = 2 Eeq Ra Rb/(Ra+Rb), "
             f"i.e. Eeq R for equal radii, ks = kn/3) and gamma_int = 1.01 ({zlo:.1f}-{zhi:.1f} bonds per sphere, measured) a "
             "bonded packing is softer than its particles: the affine (Voigt) estimate, an upper bound in which "
             "every bond follows the macroscopic strain (K = (1/V) sum kn d^2/9, G = (1/V) sum kn d^2 (2 + 3 ks/kn)/30, "
             "from each sample's bond count and cell volume after bonding, see `affine_modulus`), is "
             f"{np.nanmin(EVs):.2f}-{np.nanmax(EVs):.2f} GPa ({np.nanmin(EVs) / 5.0:.2f}-{np.nanmax(EVs) / 5.0:.2f} Eeq); "
             f"the measured moduli are {np.nanmin(ratio_v):.2f}-{np.nanmax(ratio_v):.2f} of it, the non-affine "
             "relaxation of a disordered packing. The study's 15.34 GPa, three times Eeq, is "
             f"{STUDY['E_GPa'] / np.nanmax(EVs):.1f}x even the affine bound: it cannot be reached with these micro "
             "parameters in this law." + ytxt + " The study's Table 1 was lost in extraction (PAPER.md), so its "
             "Eeq, its kn definition or its interaction range must have differed; the calibration issue finds "
             "the micro set that gives the study's rock. (Before the shear springs saw the cell's affine motion, "
             "this report gave 1.70 GPa: fix deform's remap never reached the shear springs, a 29% softer "
             "sample than JCFpm's on the same state.) E rises with the confinement "
             f"({Es.min():.2f} to {Es.max():.2f} GPa) because the sample is bonded after compaction "
             "at that confinement: denser, more bonds per sphere.")
    L.append(f"- **Friction angle: {phi:.1f} deg (all pressures)"
             + (f", {fit2[2]:.1f} deg without the unpeaked run" if fit2 is not None else "")
             + f" against 28.06 deg**: within {max(abs(phi - STUDY['phi_deg']), abs(fit2[2] - STUDY['phi_deg']) if fit2 is not None else 0.0):.1f} deg. The macro friction comes mostly from the "
             "contact friction (18 deg) plus interlocking, so it is the least sensitive to the "
             "lost parameters.")
    L.append(f"- **Cohesion: {c:.2f} MPa"
             + (f" ({fit2[3]:.2f} MPa without the unpeaked run)" if fit2 is not None else "")
             + " against 0.5 MPa.** The intercept of a straight envelope fitted over 5-75 MPa is "
             "the most uncertain number of the calibration: a 1 MPa change of one peak moves it by "
             "about as much as the whole difference. The bonds' own cohesion is 5 MPa; the macro "
             "cohesion is an order of magnitude lower because bonds fail progressively, "
             "long before the peak: when q first reaches 70% of its peak, "
             + ", ".join(f"{w['b70']} bonds have broken at {w['p']:g} MPa ({w['t70']:.0%} tensile)" for w in rows)
             + ". Tensile ruptures dominate only at the lowest confinement; the higher the "
             "confinement, the more the failure is shear.")
    L.append("- Setup differences that also matter: periodic cell instead of walls (no wall "
             "friction or boundary layer), "
             + (f"{rows[0]['N']} spheres instead of 10,000 (scale `{a.scale}`), " if a.scale != "full" else
                f"about 10,000 spheres as in the study ({min(w['N'] for w in rows)}-{max(w['N'] for w in rows)}), ")
             + "frictionless "
             "compaction (the study's compaction procedure is not described), radii [0.5, 1] m "
             "(the study's lost).\n")
    L.append("## Per pressure\n")
    L.append("| σ3 (MPa) | seed | E (GPa) | peak q (MPa) | σ1 at peak (MPa) | ε1 at peak (%) | "
             "tensile / shear breaks at peak | at end | servo max error | q_end / q_peak | peak reached |")
    L.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for w in rows:
        L.append(f"| {w['p']:g} | {w['seed']} | {w['E']/1e3:.2f} | {w['qpk']:.1f} | {w['s1pk']:.1f} | "
                 f"{w['epk']*100:.2f} | {w['nt']} / {w['ns']} | {w['ntf']} / {w['nsf']} | "
                 f"{w['servo']*100:.2f}% | {w['pastpeak']:.2f} | {'yes' if w['peaked'] else 'no (lower bound)'} |")
    L.append("\nFigures: `stress_strain.png` (study Fig. 6), `mohr.png` (study Fig. 7); data: "
             "`curves.csv`, `summary.csv`.\n")
    L.append("![stress-strain](stress_strain.png)\n\n![Mohr circles](mohr.png)\n")
    with open(os.path.join(a.outdir, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    print("\n".join(L[:8]))
    print(f"analyze_triaxial.py: wrote report.md, curves.csv, summary.csv, PNGs in {a.outdir}")


if __name__ == "__main__":
    main()
