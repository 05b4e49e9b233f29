#!/usr/bin/python3
# BONDGRAN same-state triaxial comparison with YADE JCFpm, the runs: for each
# (scale, seed, pressure) (a) in.triaxial writes the bonded state right after
# bondgran/create, (b) LAMMPS loads it as the deck does (same_state.lmp), (c) YADE
# JCFpm loads the same state identically (jcfpm_triax.py). One simulation at a time.
#   /usr/bin/python3 bench/yade/triaxial/run_triax.py --scale small --seeds 1187,2291 \
#       --pconf 5 [--emax 0.03] [--work build/yade-triax/src-<last commit of src/>]
# Each run goes to WORK/<scale>-p<pconf>-s<seed>/ (state, records, run.json with
# the wall times and bond counts); a run whose run.json exists is kept.
# Then compare_triax.py writes the tables and the figure. See bench/yade/README.md.
# SPDX-License-Identifier: GPL-2.0-only
import argparse
import json
import os
import sys

import triaxcmp as tc


def run_one(work, scale, seed, pconf, emax, only_lammps=False):
    d = os.path.join(work, f"{scale}-p{pconf:g}-s{seed}")
    done = os.path.join(d, "run.json")
    if os.path.exists(done):
        return json.load(open(done))
    os.makedirs(d, exist_ok=True)
    info = {"scale": scale, "seed": seed, "pconf": pconf, "emax": emax,
            "commit": tc.source_commit()}
    info["wall_state"] = tc.make_state(d, scale, seed, pconf)
    print(f"{d}: state {info['wall_state']:.0f} s", flush=True)
    lmp = tc.run_lammps(d, emax)
    info.update(wall_lammps=lmp["wall"], bonds_lammps=lmp["bonds_created"], niso=lmp["niso"])
    print(f"{d}: LAMMPS {lmp['wall']:.0f} s, {lmp['bonds_created']} bonds, re-load {lmp['niso']} steps",
          flush=True)
    if only_lammps:
        return info
    y = tc.run_yade(d, lmp["niso"], emax)
    info.update(wall_yade=y["wall"], bonds_yade=y["bonds_created"], atoms=y["atoms"],
                yade_intact_check=[y["intact_end_counted"], y["intact_end_formula"]],
                yade_version=y["yade_version"])
    print(f"{d}: YADE {y['wall']:.0f} s, {y['bonds_created']} bonds", flush=True)
    json.dump(info, open(done, "w"), indent=1)
    return info


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scale", default="small", choices=["full", "small", "test"])
    ap.add_argument("--seeds", default="4928", help="comma-separated seeds of in.triaxial")
    ap.add_argument("--pconf", default="5", help="comma-separated confining pressures [MPa]")
    ap.add_argument("--emax", type=float, default=None,
                    help="largest axial strain (default 0.03 at 5 MPa, scaled with pconf)")
    ap.add_argument("--work", default=tc.default_work())
    a = ap.parse_args()
    if not tc.have_yade():
        sys.exit("yade not found (apt-get install yade)")
    for p in [float(v) for v in a.pconf.split(",")]:
        # the peak strain grows with the confinement (about 1% at 5 MPa, 6% at 30 MPa in
        # inputs/triaxial/results): 3% at 5 MPa, 0.3% per MPa above 5 MPa
        emax = a.emax if a.emax else 0.03 + 0.003 * max(0.0, p - 5.0)
        for s in [int(v) for v in a.seeds.split(",")]:
            run_one(os.path.abspath(a.work), a.scale, s, p, emax)


if __name__ == "__main__":
    main()
