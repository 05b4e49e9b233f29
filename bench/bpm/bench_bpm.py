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
import os
import re
import statistics
import subprocess
import sys
import time

import numpy as np
from scipy.spatial import cKDTree

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
CACHE = os.environ.get("BONDGRAN_MODERN_CACHE", "/var/cache/bondgran/lammps-20250204")
LMP = os.environ.get("BONDGRAN_LMP") or os.path.join(CACHE, "build", "lmp")
PLUGIN = os.environ.get("BONDGRAN_PLUGIN") or os.path.join(ROOT, "build-modern",
                                                           "bondgranplugin.so")
WORK = os.path.join(ROOT, "build-modern", "bench-bpm")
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


def lmp(args, cwd):
    t0 = os.times()
    p = subprocess.run([LMP, "-echo", "none", "-screen", "none", "-log", "log.lammps"] + args,
                       cwd=cwd, capture_output=True, text=True)
    t1 = os.times()
    log = open(os.path.join(cwd, "log.lammps")).read() if os.path.exists(
        os.path.join(cwd, "log.lammps")) else ""
    if p.returncode != 0:
        sys.exit("lammps failed: " + " ".join(args) + "\n" + log[-3000:] + p.stderr[-2000:])
    cpu = (t1.children_user - t0.children_user) + (t1.children_system - t0.children_system)
    return log, cpu


def timings(log):
    """Loop time, steps, atoms and the avg time of each section of the last run."""
    loop = re.findall(r"Loop time of ([0-9.e+-]+) on \d+ procs for (\d+) steps with (\d+) atoms",
                      log)[-1]
    last = log[log.rfind("Loop time of"):]
    sec = {}
    for name in ("Pair", "Bond", "Neigh", "Comm", "Modify", "Output", "Other"):
        m = re.search(r"^%s\s+\|\s+([0-9.e+-]+)\s+\|\s+([0-9.e+-]+)" % name, last, re.M)
        sec[name] = float(m.group(2)) if m and name != "Other" else (
            float(m.group(1)) if m else 0.0)
    press = float(re.findall(r"^\s*%d\s+(\S+)\s+\S+\s*$" % (200 + STEPS), log, re.M)[-1])
    return float(loop[0]), int(loop[1]), int(loop[2]), sec, press


def read_sphere_data(path):
    lines = open(path).read().splitlines()
    box = {}
    atoms = []
    i = 0
    while i < len(lines):
        ln = lines[i].split("#")[0].split()
        if len(ln) == 4 and ln[2:] in (["xlo", "xhi"], ["ylo", "yhi"], ["zlo", "zhi"]):
            box[ln[2][0]] = (float(ln[0]), float(ln[1]))
        if ln[:1] == ["Atoms"]:
            i += 2
            while i < len(lines) and lines[i].strip():
                atoms.append([float(v) for v in lines[i].split()[:7]])
                i += 1
            continue
        i += 1
    a = np.array(sorted(atoms))
    return box, a    # columns: id type diameter density x y z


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
    for f, what in ((LMP, "LAMMPS executable (BONDGRAN_LMP)"), (PLUGIN, "plugin (BONDGRAN_PLUGIN)")):
        if not os.path.exists(f):
            sys.exit(f"{what} not found: {f}; run tests/modern-lammps.sh first")
    os.makedirs(WORK, exist_ok=True)
    sdata = os.path.join(WORK, f"packing-{N}-sphere.data")
    bdata = os.path.join(WORK, f"packing-{N}-bpm.data")
    if not os.path.exists(bdata):
        lmp(["-in", os.path.join(ROOT, "bench", "pair", "packing.lmp"), "-var", "N", str(N)], WORK)
        with open(os.path.join(WORK, "in.todata"), "w") as f:
            f.write("read_restart packing.restart\nwrite_data packing.data nocoeff\n")
        lmp(["-in", "in.todata"], WORK)
        box, a = read_sphere_data(os.path.join(WORK, "packing.data"))
        bonds = bonds_of(box, a)
        write_data(sdata, box, a, "sphere")
        write_data(bdata + ".tmp", box, a, "bpm/sphere", bonds)
        os.rename(bdata + ".tmp", bdata)
    nbonds = int(re.search(r"^(\d+) bonds", open(bdata).read(), re.M).group(1))
    with open(os.path.join(WORK, "in.bondgran"), "w") as f:
        f.write(f"plugin load {PLUGIN}\n" + open(os.path.join(HERE, "bondgran.lmp")).read())

    common = ["-var", "nsteps", str(STEPS), "-var", "commcut", str(COMMCUT)]
    decks = {
        "bondgran": ["-in", "in.bondgran", "-var", "data", sdata] + common,
        "bpm": ["-in", os.path.join(HERE, "bpm.lmp"), "-var", "data", bdata,
                "-var", "kr", f"{KR:.6g}", "-var", "ks", f"{KS:.6g}",
                "-var", "frc", f"{FRC:.6g}", "-var", "fsc", f"{FSC:.6g}"] + common,
    }
    rows = []
    for load in ("rest", "load"):
        res = {s: {"loop": [], "force": [], "cpu": [], "press": []} for s in decks}
        for rep in range(REPEATS):
            for style, args in decks.items():
                log, cpu = lmp(args + ["-var", "LOAD", load], WORK)
                if style == "bondgran":
                    m = re.search(r"bondgran/create: (\d+) bonds created", log)
                    if not m or int(m.group(1)) != nbonds:
                        sys.exit(f"bond networks differ: bondgran/create made "
                                 f"{m.group(1) if m else '?'}, the BPM data file has {nbonds}")
                loop, steps, natoms, sec, press = timings(log)
                per = 1e9 / (steps * natoms)
                res[style]["loop"].append(loop * per)
                res[style]["force"].append((sec["Pair"] + sec["Bond"]) * per)
                res[style]["cpu"].append(cpu)
                res[style]["press"].append(press)
        med = {s: {k: statistics.median(v) for k, v in d.items()} for s, d in res.items()}
        rows.append((load, med))
        b, p = med["bondgran"], med["bpm"]
        print(f"{load}: loop bondgran {b['loop']:.1f} / bpm {p['loop']:.1f} ns/atom-step "
              f"(ratio {b['loop'] / p['loop']:.3f}); force bondgran {b['force']:.1f} / bpm "
              f"{p['force']:.1f} (ratio {b['force'] / p['force']:.3f}); final press "
              f"{b['press']:.4g} / {p['press']:.4g} Pa")
    out = os.path.join(ROOT, "bench", "results")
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
