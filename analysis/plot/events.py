#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Figures of `bondgran-analyze events` (reads the CSV files and summary.txt in DIR).

usage: events.py DIR [--faults FAULTS_CSV]

Writes into DIR:
  events_mfd.png     magnitude-frequency distribution: events per magnitude bin and
                     cumulative N(>= M), the completeness magnitude Mc and the
                     Gutenberg-Richter line of the maximum-likelihood b-value
  events_bvalue.png  against strain (%) when the analysis had a record (else step):
                     the event rate (and the record's stress column), and the b-value
                     of each sliding window with its Aki uncertainty
  events_map.png     the events on the x-z section, coloured by Mw, sized by Mw, with
                     the faults (segments of faults.csv) of the last frame when given
                     (by --faults here or the faults column of events.csv)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    if not os.path.exists(path):
        return None
    d = np.genfromtxt(path, delimiter=",", names=True, ndmin=1, dtype=None, encoding="utf-8")
    return d if d.size else None


def summary(out):
    info = {}
    path = os.path.join(out, "summary.txt")
    if not os.path.exists(path):
        return info
    for line in open(path):
        if line.startswith("strain_column "):
            info["strain"] = line.split()[1]
        elif line.startswith("stress_column "):
            w = line.replace(",", " ").split()
            info["stress"] = w[1]
            try:
                info["peak_strain"] = float(w[w.index("strain") + 1])
            except (ValueError, IndexError):
                pass
        elif line.startswith("completeness magnitude Mc"):
            info["mc"] = float(line.split()[3])
        elif line.startswith("b-value"):
            w = line.replace(",", " ").split()
            if " b " in line:
                info["b"] = float(w[w.index("b") + 1])
                info["err"] = float(w[w.index("b") + 3])
                info["a"] = float(w[w.index("a") + 1])
                info["n"] = int(w[w.index("n") + 1])
        elif line.startswith("faults "):
            info["faults_file"] = line.split()[1].rstrip(":")
        elif line.startswith("magnitude range"):
            w = line.replace(",", " ").split()
            info["dm"] = float(w[-1])
    return info


def strain_label(name):
    return {"eps1": "axial strain (%)", "shortening": "shortening (%)"}.get(
        name, "%s (%%)" % name)


def stress_label(name):
    return {"q_MPa": "deviator stress q (MPa)", "sigma1_MPa": "axial stress (MPa)"}.get(
        name, name)


def fig_mfd(out, mfd, info):
    fig, ax = plt.subplots(figsize=(6.0, 4.5))
    m, cnt, cum = mfd["magnitude"], mfd["count"], mfd["cumulative"]
    nz = cnt > 0
    ax.semilogy(m[nz], cnt[nz], "o", mfc="none", color="tab:blue", label="events per bin")
    ax.semilogy(m, cum, "s", ms=4, color="tab:red", label="cumulative N(\u2265 M)")
    if "b" in info:
        mc = info["mc"]
        # log10 N(binned M >= m) = a - b m, the cumulative points' convention
        mm = np.linspace(mc, m.max(), 50)
        ax.semilogy(mm, 10 ** (info["a"] - info["b"] * mm),
                    "k-", lw=1,
                    label="b = %.2f \u00b1 %.2f (Aki MLE, %d events \u2265 Mc)"
                    % (info["b"], info["err"], info["n"]))
    if "mc" in info:
        ax.axvline(info["mc"], color="grey", ls="--", lw=1,
                   label="Mc = %.2f (maximum curvature)" % info["mc"])
    ax.set_xlabel("moment magnitude Mw")
    ax.set_ylabel("number of events")
    ax.set_title("Magnitude-frequency distribution")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "events_mfd.png"), dpi=150)
    plt.close(fig)


def fig_bvalue(out, rate, bw, info):
    have_strain = "strain" in info and info["strain"] != "none" and \
        np.isfinite(rate["strain_end"]).any()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True)
    if have_strain:
        x0, x1 = 100 * rate["strain_begin"], 100 * rate["strain_end"]
        xb = 100 * bw["strain_median"] if bw is not None else None
        xlabel = strain_label(info["strain"])
    else:
        x0, x1 = rate["step_begin"].astype(float), rate["step_end"].astype(float)
        xb = bw["step_median"].astype(float) if bw is not None else None
        xlabel = "step"
    width = x1 - x0
    # rate per % strain (or per step)
    dens = np.where(width > 0, rate["events"] / np.where(width > 0, width, 1), np.nan)
    ax1.bar(x0, dens, width=width, align="edge", color="tab:blue", alpha=0.7,
            edgecolor="none", label="events")
    ax1.set_ylabel("events per %% %s" % ("strain" if have_strain else "step")
                   if have_strain else "events per step")
    if have_strain:
        noun = {"eps1": "axial strain", "shortening": "shortening"}.get(info["strain"],
                                                                         info["strain"])
        ax1.set_ylabel("event rate (events per 1 %% %s)" % noun)
    if "stress" in info and np.isfinite(rate["stress_end"]).any():
        ax1b = ax1.twinx()
        ax1b.plot(x1, rate["stress_end"], "k-", lw=1.2, label=stress_label(info["stress"]))
        ax1b.set_ylabel(stress_label(info["stress"]))
        ax1b.set_ylim(bottom=0)
        ax1b.legend(loc="upper right", fontsize=8)
    if have_strain and "peak_strain" in info and np.isfinite(info["peak_strain"]):
        for ax in (ax1, ax2):
            ax.axvline(100 * info["peak_strain"], color="tab:red", ls="--", lw=1)
        ax1.text(100 * info["peak_strain"], ax1.get_ylim()[1] * 0.95, " peak",
                 color="tab:red", va="top", fontsize=8)
    ax1.legend(loc="upper left", fontsize=8)
    ax1.grid(alpha=0.3)
    if bw is not None and np.isfinite(bw["b"]).any():
        ax2.errorbar(xb, bw["b"], yerr=bw["err_aki"], fmt="o-", ms=3, lw=1, color="tab:green",
                     ecolor="0.6", capsize=0,
                     label="b of %d-event windows (\u00b1 Aki b/\u221aN)" % int(bw["n"][0]))
    if "b" in info:
        ax2.axhline(info["b"], color="k", ls=":", lw=1, label="whole catalogue b = %.2f"
                    % info["b"])
    ax2.set_ylabel("b-value")
    ax2.set_xlabel(xlabel)
    ax2.legend(fontsize=8, loc="best")
    ax2.grid(alpha=0.3)
    fig.suptitle("Acoustic emission: event rate and b-value")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "events_bvalue.png"), dpi=150)
    plt.close(fig)


def fig_map(out, ev, faults_csv):
    x, z, mw = ev["x"], ev["z"], ev["Mw"]
    ok = np.isfinite(mw) & (mw > -50)
    xr = np.ptp(x[ok]) if ok.any() else 1.0
    zr = np.ptp(z[ok]) if ok.any() else 1.0
    aspect = max(xr, 1e-9) / max(zr, 1e-9)
    if aspect >= 1:
        size_in = (11.0, min(8.0, max(3.2, 9.0 / aspect + 1.6)))
    else:
        size_in = (min(11.0, max(4.8, 6.0 * aspect + 2.6)), 6.5)
    fig, ax = plt.subplots(figsize=size_in)
    if faults_csv and os.path.exists(faults_csv):
        fl = load(faults_csv)
        if fl is not None:
            last = fl["step"].max()
            for f in fl[fl["step"] == last]:
                ax.plot([f["x_floor"], f["x_tip"]], [f["z_floor"], f["z_tip"]], "-",
                        color="0.3", lw=1.5)
                ax.text(f["x_tip"], f["z_tip"] + 2.0, str(f["fault"]), fontsize=7,
                        color="0.2", ha="center", va="bottom", clip_on=True,
                        bbox=dict(fc="white", ec="none", alpha=0.8, pad=0.5))
            ax.plot([], [], "-", color="0.3", label="faults at step %d" % last)
    order = np.argsort(mw[ok])
    lo, hi = np.percentile(mw[ok], [1, 99]) if ok.sum() > 10 else (mw[ok].min(), mw[ok].max())
    size = 4 + 60 * np.clip((mw[ok] - lo) / max(hi - lo, 1e-9), 0, 1) ** 2
    sc = ax.scatter(x[ok][order], z[ok][order], c=mw[ok][order], s=size[order], cmap="viridis",
                    vmin=lo, vmax=hi, edgecolors="none", alpha=0.85)
    cb = fig.colorbar(sc, ax=ax, shrink=0.8)
    cb.set_label("moment magnitude Mw")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title("Acoustic-emission events (%d)\nx-z section, no vertical exaggeration"
                 % ok.sum(), fontsize=10)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "events_map.png"), dpi=150)
    plt.close(fig)


def main(argv):
    faults = None
    args = list(argv)
    if "--faults" in args:
        k = args.index("--faults")
        faults = args[k + 1]
        del args[k:k + 2]
    if len(args) != 1:
        sys.stderr.write(__doc__)
        return 2
    out = args[0]
    info = summary(out)
    mfd = load(os.path.join(out, "events_mfd.csv"))
    rate = load(os.path.join(out, "events_rate.csv"))
    bw = load(os.path.join(out, "events_bvalue.csv"))
    ev = load(os.path.join(out, "events.csv"))
    if mfd is None or rate is None or ev is None:
        sys.stderr.write("events.py: missing CSV files in %s\n" % out)
        return 1
    if faults is None and "faults_file" in info:
        faults = info["faults_file"]
    fig_mfd(out, mfd, info)
    fig_bvalue(out, rate, bw, info)
    fig_map(out, ev, faults)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
