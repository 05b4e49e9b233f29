#!/usr/bin/python3
# BONDGRAN same-state triaxial comparison with YADE JCFpm, the runs: for each
# (scale, seed, pressure) (a) in.triaxial writes the bonded state right after
# bondgran/create, (b) LAMMPS loads it as the deck does (same_state.lmp), (c) YADE
# JCFpm loads the same state identically (jcfpm_triax.py). One simulation at a time.
#   /usr/bin/python3 bench/yade/triaxial/run_triax.py --scale small --seeds 1187,2291 \
#       --pconf 5 [--emax 0.03] [--work build/yade-triax/src-<last commit of src/>]
# Each run goes to WORK/<scale>-p<pconf>-s<seed>/ (state, records, run.json with
# the wall times and bond counts; bondgran.yade.run_one); a run whose run.json
# exists is kept.
# Then compare_triax.py writes the tables and the figure. See bench/yade/README.md.
# SPDX-License-Identifier: GPL-2.0-only
import argparse
import os
import sys

from bondgran import yade


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--scale", default="small", choices=["full", "small", "test"])
    ap.add_argument("--seeds", default="4928", help="comma-separated seeds of in.triaxial")
    ap.add_argument("--pconf", default="5", help="comma-separated confining pressures [MPa]")
    ap.add_argument("--emax", type=float, default=None,
                    help="largest axial strain (default 0.03 at 5 MPa, scaled with pconf)")
    ap.add_argument("--work", default=yade.default_work())
    a = ap.parse_args()
    if not yade.have_yade():
        sys.exit("yade not found (apt-get install yade)")
    for p in [float(v) for v in a.pconf.split(",")]:
        # the peak strain grows with the confinement (about 1% at 5 MPa, 6% at 30 MPa in
        # inputs/triaxial/results): 3% at 5 MPa, 0.3% per MPa above 5 MPa
        emax = a.emax if a.emax else 0.03 + 0.003 * max(0.0, p - 5.0)
        for s in [int(v) for v in a.seeds.split(",")]:
            yade.run_one(os.path.abspath(a.work), a.scale, s, p, emax)


if __name__ == "__main__":
    main()
