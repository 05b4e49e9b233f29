#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""Comparison of the acoustic emission of triaxial runs at several confining pressures
(the outputs of run_events.sh: DIR/p<P>/ae/ of bondgran-analyze events).

usage: plot_events.py DIR P1 [P2 ...]

Writes DIR/events_pressures.png (b-value of the sliding windows and event rate against
the axial strain normalised by the strain at the peak of q) and
DIR/events_pressures.csv (per pressure: events, ruptures, Mc, b of the whole catalogue,
b of the first window, the smallest b before the peak and its strain, b of the window
at the peak, b of the last window)."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    return np.genfromtxt(path, delimiter=",", names=True, ndmin=1)


def summary(path):
    info = {}
    for line in open(path):
        w = line.replace(",", " ").split()
        if line.startswith("events "):
            info["events"], info["ruptures"] = int(w[1]), int(w[3])
        elif line.startswith("completeness magnitude"):
            info["mc"] = float(w[3])
        elif line.startswith("b-value"):
            info["b"] = float(w[w.index("b") + 1])
            info["err"] = float(w[w.index("b") + 3])
        elif line.startswith("stress_column"):
            info["peak_q"] = float(w[w.index("peak") + 1])
            info["peak_strain"] = float(w[w.index("strain") + 1])
    return info


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    out, pressures = argv[0], argv[1:]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7.0, 6.5), sharex=True)
    colors = plt.cm.viridis(np.linspace(0.0, 0.8, len(pressures)))
    rows = []
    for p, c in zip(pressures, colors):
        d = os.path.join(out, "p" + p, "ae")
        info = summary(os.path.join(d, "summary.txt"))
        bw = load(os.path.join(d, "events_bvalue.csv"))
        rate = load(os.path.join(d, "events_rate.csv"))
        ep = info["peak_strain"]
        x = bw["strain_median"] / ep
        ax1.errorbar(x, bw["b"], yerr=bw["err_aki"], fmt="o-", ms=3, lw=1, color=c,
                     ecolor=c, alpha=0.9,
                     label="%s MPa (peak q %.0f MPa at \u03b5\u2081 = %.2f %%)"
                     % (p, info["peak_q"], 100 * ep))
        mid = 0.5 * (rate["strain_begin"] + rate["strain_end"]) / ep
        width = 100 * (rate["strain_end"] - rate["strain_begin"])
        dens = rate["events"] / np.where(width > 0, width, np.nan)
        ax2.plot(mid, dens, "-", color=c, lw=1.5, label="%s MPa" % p)
        pre = x <= 1.0
        kmin = np.nanargmin(np.where(pre, bw["b"], np.nan)) if pre.any() else 0
        kpk = int(np.nanargmin(np.abs(x - 1.0)))
        rows.append((p, info["events"], info["ruptures"], info["mc"], info["b"], info["err"],
                     bw["b"][0], bw["strain_median"][0], bw["b"][kmin], bw["strain_median"][kmin],
                     bw["b"][kpk], bw["strain_median"][kpk], bw["b"][-1], bw["strain_median"][-1],
                     ep))
    for ax in (ax1, ax2):
        ax.axvline(1.0, color="tab:red", ls="--", lw=1)
        ax.grid(alpha=0.3)
    ax2.text(1.01, 0.04, "peak of q", color="tab:red", fontsize=8,
             transform=ax2.get_xaxis_transform())
    ax1.set_ylabel("b-value (sliding windows, \u00b1 b/\u221aN)")
    ax1.legend(fontsize=8, loc="upper left")
    ax2.set_ylabel("event rate (events per 1 % axial strain)")
    ax2.set_xlabel("axial strain / axial strain at the peak of q")
    ax2.set_ylim(bottom=0)
    ax2.legend(fontsize=8, loc="upper right")
    fig.suptitle("Triaxial deck: acoustic emission against axial strain")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "events_pressures.png"), dpi=150)
    with open(os.path.join(out, "events_pressures.csv"), "w") as f:
        f.write("pconf_MPa,events,ruptures,mc,b,b_err,b_first,eps1_first,b_min_prepeak,"
                "eps1_b_min,b_at_peak,eps1_at_peak_window,b_last,eps1_last,eps1_peak\n")
        for r in rows:
            f.write(",".join(str(v) if isinstance(v, (int, str)) else "%.6g" % v for v in r)
                    + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
