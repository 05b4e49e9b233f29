#!/usr/bin/python3
# BONDGRAN - analysis of the triaxial calibration runs (run with /usr/bin/python3)
# SPDX-License-Identifier: GPL-2.0-only
"""Reads <outdir>/p<P>/triax.txt written by in.triaxial, and writes into <outdir>:
  curves.csv          every curve (pconf, step, eps1, epsv, sigma1, sigma3, q, breaks)
  summary.csv         one line per pressure (E, peak, breaks at peak)
  stress_strain.png   deviatoric stress and volumetric strain vs axial strain (study Fig. 6)
  mohr.png            peak Mohr circles and the Mohr-Coulomb envelope (study Fig. 7)
  report.md           table beside the study's macro values

Definitions
  q = sigma1 - sigma3 (sigma3 = mean of the two servo-held lateral stresses)
  E = slope d(sigma1)/d(eps1) (= dq/deps1 at constant sigma3) fitted by least
      squares on the initial part of the curve, q between 5% and 40% of the peak
  Mohr-Coulomb: sigma1_peak = A + B sigma3 fitted by least squares over the
      pressures; sin(phi) = (B - 1)/(B + 1), c = A (1 - sin phi) / (2 cos phi)
"""
import argparse
import glob
import math
import os
import re
import sys

import numpy as np

STUDY = {"E_GPa": 15.34, "phi_deg": 28.06, "c_MPa": 0.5}


def read_run(path):
    meta = {}
    with open(path) as f:
        first = f.readline()
    m = re.search(r"pconf (\S+) MPa scale (\S+) N (\d+) seed (\d+) erate (\S+)", first)
    if not m:
        raise SystemExit(f"{path}: not a triax.txt file (header: {first.strip()})")
    meta.update(pconf=float(m.group(1)), scale=m.group(2), N=int(m.group(3)),
                seed=int(m.group(4)), erate=float(m.group(5)))
    d = np.loadtxt(path, comments="#", ndmin=2)
    if len(d) < 10:
        raise SystemExit(f"{path}: only {len(d)} rows, run incomplete?")
    cols = ["step", "eps1", "epsv", "s1", "sxx", "syy", "q", "ke", "nt", "ns", "ni"]
    return meta, {c: d[:, k] for k, c in enumerate(cols)}


def young(r, lo=0.05, hi=0.40):
    """Slope of q(eps1) for q in [lo, hi] x peak, before the peak."""
    ipk = int(np.argmax(r["q"]))
    qpk = r["q"][ipk]
    sel = np.arange(ipk + 1)
    sel = sel[(r["q"][sel] >= lo * qpk) & (r["q"][sel] <= hi * qpk)]
    # keep the initial contiguous stretch
    if len(sel) < 3:
        return float("nan"), 0
    p = np.polyfit(r["eps1"][sel], r["q"][sel], 1)
    return p[0], len(sel)


def mohr_coulomb(s3, s1):
    B, A = np.polyfit(s3, s1, 1)
    sphi = (B - 1.0) / (B + 1.0)
    phi = math.asin(max(-1.0, min(1.0, sphi)))
    c = A * (1.0 - sphi) / (2.0 * math.cos(phi))
    res = s1 - (A + B * s3)
    return A, B, math.degrees(phi), c, float(np.sqrt(np.mean(res ** 2)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--scale", default="?")
    a = ap.parse_args()
    files = sorted(glob.glob(os.path.join(a.outdir, "p*", "triax.txt")),
                   key=lambda p: float(re.search(r"p([0-9.]+)", os.path.basename(os.path.dirname(p))).group(1)))
    if len(files) < 2:
        sys.exit(f"analyze_triaxial.py: need at least two runs under {a.outdir}/p*/triax.txt")
    runs = [read_run(f) for f in files]

    rows = []
    with open(os.path.join(a.outdir, "curves.csv"), "w") as f:
        f.write("pconf_MPa,step,eps1,epsv,sigma1_MPa,sigma3_MPa,q_MPa,broken_tensile,broken_shear,intact\n")
        for meta, r in runs:
            s3 = 0.5 * (r["sxx"] + r["syy"])
            for k in range(len(r["step"])):
                f.write(f"{meta['pconf']:g},{int(r['step'][k])},{r['eps1'][k]:.6e},{r['epsv'][k]:.6e},"
                        f"{r['s1'][k]:.6f},{s3[k]:.6f},{r['q'][k]:.6f},{int(r['nt'][k])},"
                        f"{int(r['ns'][k])},{int(r['ni'][k])}\n")
            ipk = int(np.argmax(r["q"]))
            E, nfit = young(r)
            err = np.maximum(np.abs(r["sxx"] - meta["pconf"]), np.abs(r["syy"] - meta["pconf"])) / meta["pconf"]
            rows.append(dict(p=meta["pconf"], N=meta["N"], seed=meta["seed"], erate=meta["erate"],
                             E=E, nfit=nfit, qpk=r["q"][ipk], s1pk=r["s1"][ipk], s3pk=s3[ipk],
                             epk=r["eps1"][ipk], nt=int(r["nt"][ipk]), ns=int(r["ns"][ipk]),
                             ntf=int(r["nt"][-1]), nsf=int(r["ns"][-1]), efinal=r["eps1"][-1],
                             bonds0=int(r["ni"][0]), servo=float(err.max()),
                             pastpeak=r["q"][-1] / r["q"][ipk]))
    with open(os.path.join(a.outdir, "summary.csv"), "w") as f:
        f.write("pconf_MPa,N,seed,E_GPa,q_peak_MPa,sigma1_peak_MPa,eps1_peak,tensile_at_peak,"
                "shear_at_peak,servo_max_rel_error,q_final_over_peak\n")
        for w in rows:
            f.write(f"{w['p']:g},{w['N']},{w['seed']},{w['E']/1e3:.4f},{w['qpk']:.3f},{w['s1pk']:.3f},"
                    f"{w['epk']:.5f},{w['nt']},{w['ns']},{w['servo']:.4f},{w['pastpeak']:.3f}\n")

    s3 = np.array([w["s3pk"] for w in rows])
    s1 = np.array([w["s1pk"] for w in rows])
    A, B, phi, c, rms = mohr_coulomb(s3, s1)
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
    L.append(f"\nMohr-Coulomb fit σ1 = {A:.2f} + {B:.3f} σ3 (MPa), rms residual {rms:.2f} MPa; "
             f"unconfined strength implied {A:.1f} MPa.\n")
    L.append("## Per pressure\n")
    L.append("| σ3 (MPa) | seed | E (GPa) | peak q (MPa) | σ1 at peak (MPa) | ε1 at peak (%) | "
             "tensile / shear breaks at peak | at end | servo max error | q_end / q_peak |")
    L.append("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for w in rows:
        L.append(f"| {w['p']:g} | {w['seed']} | {w['E']/1e3:.2f} | {w['qpk']:.1f} | {w['s1pk']:.1f} | "
                 f"{w['epk']*100:.2f} | {w['nt']} / {w['ns']} | {w['ntf']} / {w['nsf']} | "
                 f"{w['servo']*100:.2f}% | {w['pastpeak']:.2f} |")
    L.append("\nFigures: `stress_strain.png` (study Fig. 6), `mohr.png` (study Fig. 7); data: "
             "`curves.csv`, `summary.csv`.\n")
    L.append("![stress-strain](stress_strain.png)\n\n![Mohr circles](mohr.png)\n")
    with open(os.path.join(a.outdir, "report.md"), "w") as f:
        f.write("\n".join(L) + "\n")
    print("\n".join(L[:8]))
    print(f"analyze_triaxial.py: wrote report.md, curves.csv, summary.csv, PNGs in {a.outdir}")


if __name__ == "__main__":
    main()
