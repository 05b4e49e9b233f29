#!/usr/bin/python3
# BONDGRAN against LAMMPS's BPM package: cost per atom-step on the same bonded
# packing, with a modern LAMMPS (PLUGIN, GRANULAR, BPM; tests/modern-lammps.sh
# builds one) and bondgranplugin.so.
#   BONDGRAN: pair bondgran (bonds and contacts in one pair style), nve/sphere
#   BPM:      bond bpm/rotational (the same bonds) + pair gran/hooke/history
#             (contacts of unbonded pairs), nve/bpm/sphere
# The packing is bench/pair/packing.lmp; the bond network is the one
# bondgran/create gamma 1.01 makes (D < 1.01 (Ra + Rb)), computed here and
# written into the BPM data file, so both sides carry exactly the same bonds.
# Writes bench/results/bpm.csv. See bench/bpm/README.md.
# SPDX-License-Identifier: GPL-2.0-only
"""Cost per atom-step of pair bondgran against LAMMPS's BPM package on the same
bonded packing, with LAMMPS 4Feb2025 and bondgranplugin.so (tests/modern-lammps.sh
builds both). Writes bench/results/bpm.csv; see bench/bpm/README.md.

Environment: BENCH_N (spheres, 8000), BENCH_STEPS (2000), BENCH_REPEATS (3);
BONDGRAN_LMP, BONDGRAN_PLUGIN, BONDGRAN_MODERN_CACHE, BONDGRAN_MODERN_BUILD
(bondgran.paths)."""
import argparse
import os
import re
import statistics
import sys
import time

import numpy as np
from scipy.spatial import cKDTree

from bondgran import paths, readers, run

HERE = os.path.dirname(os.path.abspath(__file__))
LMP = paths.modern_lmp()
PLUGIN = paths.modern_plugin()
WORK = paths.modern_build("bench-bpm")
N = int(os.environ.get("BENCH_N", "8000"))
STEPS = int(os.environ.get("BENCH_STEPS", "2000"))
REPEATS = int(os.environ.get("BENCH_REPEATS", "3"))
GAMMA = 1.01
# the same stiffness and strength scale as pair_coeff * * 5e9 0.333333 4.5e6 5e6 at the
# mean radius R = 0.75 m (BPM bond coefficients are per bond type, not per radius)
RMEAN = 0.75
KR = 5e9 * RMEAN
KS = 0.333333 * KR
AREA = np.pi * RMEAN ** 2
FRC = 4.5e6 * AREA
FSC = 5e6 * AREA
COMMCUT = 2.6


def lmp(deck, variables, cwd):
    """Run input file `deck` (screen off): (log text, CPU seconds). Stops on failure."""
    r = run.run(deck, cwd=cwd, variables=variables, screen=False, lmp=LMP)
    if r.rc != 0:
        sys.exit("lammps failed: " + " ".join(r.cmd) + "\n" + r.log[-3000:] + r.err[-2000:])
    return r.log, r.cpu


def timings(log):
    """Loop time, steps, atoms, the avg time of the force sections (Pair + Bond) of
    the last run, and the pressure at its last step."""
    last = readers.loops(log)[-1]
    sec = last["sections"]
    force = sum(sec.get(name, {}).get("avg", 0.0) for name in ("Pair", "Bond"))
    th = readers.thermo(log)
    press = float(th["Press"][th["Step"] == 200 + STEPS][-1])
    return last["time"], last["steps"], last["atoms"], force, press


def bonds_of(box, a):
    lo = np.array([box[c][0] for c in "xyz"])
    L = np.array([box[c][1] - box[c][0] for c in "xyz"])
    x = np.mod(a[:, 4:7] - lo, L)
    x[x >= L] = 0.0
    r = 0.5 * a[:, 2]
    tree = cKDTree(x, boxsize=L)
    pairs = tree.query_pairs(GAMMA * 2 * r.max(), output_type="ndarray")
    d = x[pairs[:, 0]] - x[pairs[:, 1]]
    d -= L * np.round(d / L)
    dist = np.sqrt((d * d).sum(axis=1))
    keep = dist < GAMMA * (r[pairs[:, 0]] + r[pairs[:, 1]])
    return pairs[keep]


def write_data(path, box, a, style, bonds=None):
    with open(path, "w") as f:
        f.write(f"bench/bpm packing ({style})\n\n{len(a)} atoms\n1 atom types\n")
        if bonds is not None:
            f.write(f"{len(bonds)} bonds\n1 bond types\n")
        for c in "xyz":
            f.write(f"{box[c][0]:.16g} {box[c][1]:.16g} {c}lo {c}hi\n")
        f.write(f"\nAtoms # {style}\n\n")
        for row in a:
            i, t, dia, rho = int(row[0]), int(row[1]), row[2], row[3]
            xyz = " ".join(f"{v:.16g}" for v in row[4:7])
            if style == "sphere":
                f.write(f"{i} {t} {dia:.16g} {rho:.16g} {xyz}\n")
            else:
                f.write(f"{i} 0 {t} {dia:.16g} {rho:.16g} {xyz}\n")
        if bonds is not None:
            f.write("\nBonds\n\n")
            ids = a[:, 0].astype(int)
            for k, (p, q) in enumerate(bonds):
                f.write(f"{k + 1} 1 {ids[p]} {ids[q]}\n")


def main():
    argparse.ArgumentParser(description=__doc__,
                            formatter_class=argparse.RawDescriptionHelpFormatter).parse_args()
    for f, what in ((LMP, "LAMMPS executable (BONDGRAN_LMP)"), (PLUGIN, "plugin (BONDGRAN_PLUGIN)")):
        if not os.path.exists(f):
            sys.exit(f"{what} not found: {f}; run tests/modern-lammps.sh first")
    os.makedirs(WORK, exist_ok=True)
    sdata = os.path.join(WORK, f"packing-{N}-sphere.data")
    bdata = os.path.join(WORK, f"packing-{N}-bpm.data")
    if not os.path.exists(bdata):
        lmp(paths.source("bench", "pair", "packing.lmp"), {"N": N}, WORK)
        with open(os.path.join(WORK, "in.todata"), "w") as f:
            f.write("read_restart packing.restart\nwrite_data packing.data nocoeff\n")
        lmp("in.todata", {}, WORK)
        d = readers.read_data(os.path.join(WORK, "packing.data"))
        box, a = d.box, d.atoms
        bonds = bonds_of(box, a)
        write_data(sdata, box, a, "sphere")
        write_data(bdata + ".tmp", box, a, "bpm/sphere", bonds)
        os.rename(bdata + ".tmp", bdata)
    nbonds = int(re.search(r"^(\d+) bonds", open(bdata).read(), re.M).group(1))
    with open(os.path.join(WORK, "in.bondgran"), "w") as f:
        f.write(f"plugin load {PLUGIN}\n" + open(os.path.join(HERE, "bondgran.lmp")).read())

    common = {"nsteps": STEPS, "commcut": COMMCUT}
    decks = {
        "bondgran": ("in.bondgran", dict(data=sdata, **common)),
        "bpm": (os.path.join(HERE, "bpm.lmp"),
                dict(data=bdata, kr=f"{KR:.6g}", ks=f"{KS:.6g}", frc=f"{FRC:.6g}",
                     fsc=f"{FSC:.6g}", **common)),
    }
    rows = []
    for load in ("rest", "load"):
        res = {s: {"loop": [], "force": [], "cpu": [], "press": []} for s in decks}
        for rep in range(REPEATS):
            for style, (deck, var) in decks.items():
                log, cpu = lmp(deck, dict(var, LOAD=load), WORK)
                if style == "bondgran":
                    made = readers.bonds_created(log)
                    if made != nbonds:
                        sys.exit(f"bond networks differ: bondgran/create made "
                                 f"{made if made is not None else '?'}, the BPM data file has "
                                 f"{nbonds}")
                loop, steps, natoms, force, press = timings(log)
                per = 1e9 / (steps * natoms)
                res[style]["loop"].append(loop * per)
                res[style]["force"].append(force * per)
                res[style]["cpu"].append(cpu)
                res[style]["press"].append(press)
        med = {s: {k: statistics.median(v) for k, v in d.items()} for s, d in res.items()}
        rows.append((load, med))
        b, p = med["bondgran"], med["bpm"]
        print(f"{load}: loop bondgran {b['loop']:.1f} / bpm {p['loop']:.1f} ns/atom-step "
              f"(ratio {b['loop'] / p['loop']:.3f}); force bondgran {b['force']:.1f} / bpm "
              f"{p['force']:.1f} (ratio {b['force'] / p['force']:.3f}); final press "
              f"{b['press']:.4g} / {p['press']:.4g} Pa")
    out = paths.source("bench", "results")
    os.makedirs(out, exist_ok=True)
    cmd = f"BENCH_N={N} BENCH_STEPS={STEPS} BENCH_REPEATS={REPEATS} bench/bpm/bench_bpm.py"
    with open(os.path.join(out, "bpm.csv"), "w") as f:
        f.write("metric,value,unit,target,command\n")
        f.write(f"atoms,{N},count,,{cmd}\n")
        f.write(f"bonds,{nbonds},count,,{cmd}\n")
        for load, med in rows:
            b, p = med["bondgran"], med["bpm"]
            for s in ("bondgran", "bpm"):
                f.write(f"loop_cost_{s}_{load},{med[s]['loop']:.2f},ns/atom-step,,{cmd}\n")
                f.write(f"force_cost_{s}_{load},{med[s]['force']:.2f},ns/atom-step,,{cmd}\n")
                f.write(f"process_cpu_{s}_{load},{med[s]['cpu']:.3f},s,,{cmd}\n")
                f.write(f"final_press_{s}_{load},{med[s]['press']:.6g},Pa,,{cmd}\n")
            f.write(f"loop_cost_ratio_{load},{b['loop'] / p['loop']:.3f},bondgran/bpm,,{cmd}\n")
            f.write(f"force_cost_ratio_{load},{b['force'] / p['force']:.3f},bondgran/bpm,,{cmd}\n")
    print("wrote", os.path.join(out, "bpm.csv"), time.strftime("%Y-%m-%d"))


if __name__ == "__main__":
    main()
