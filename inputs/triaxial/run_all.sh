#!/bin/bash
# BONDGRAN - triaxial calibration driver: the study's five confining pressures
# (independent samples, different seeds), then the analysis (report.md, CSV,
# PNG figures).
#   inputs/triaxial/run_all.sh [scale] [outdir] [jobs]
#     scale   full (10,000 spheres, default) | small (2,000) | test (400)
#     outdir  default out/triaxial-<scale>
#     jobs    runs in parallel (default: number of cores)
# Each run is serial (one MPI rank); the runs go in parallel. Finished runs
# (same scale and seed) are kept, so an interrupted calibration resumes.
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
# this clone's bondgran package (python/bondgran) for the Python scripts below
export PYTHONPATH="$ROOT/python${PYTHONPATH:+:$PYTHONPATH}"
SCALE="${1:-full}"
OUT="${2:-$ROOT/out/triaxial-$SCALE}"
JOBS="${3:-$(nproc)}"
LMP="${BONDGRAN_LMP:-$ROOT/build/lmp_bondgran}"
case "$SCALE" in full|small|test) ;; *) echo "run_all.sh: scale must be full, small or test (got '$SCALE')" >&2; exit 2;; esac
[ -x "$LMP" ] || { echo "run_all.sh: $LMP not found; build first (scripts/build.sh)" >&2; exit 2; }
mkdir -p "$OUT"
PRESSURES=(5 15 30 50 75)       # MPa, the study's confining pressures
SEEDS=(1187 2293 3371 4463 5591) # one independent sample per pressure
run_one() {
  local p="$1" seed="$2" d="$OUT/p$1"
  mkdir -p "$d"
  # resume: a finished run of the same scale and seed is kept
  if grep -q "BONDGRAN-TRIAX: done" "$d/log.lammps" 2>/dev/null && \
     grep -q "scale $SCALE N [0-9]* seed $seed " "$d/triax.txt" 2>/dev/null; then
    echo "run_all.sh: pconf $p MPa already done, kept"; return 0
  fi
  ( cd "$d" && "$LMP" -in "$HERE/in.triaxial" -echo none -screen none -log log.lammps \
      -var pconf "$p" -var scale "$SCALE" -var seed "$seed" -var out triax ) \
    && echo "run_all.sh: pconf $p MPa done" || { echo "run_all.sh: pconf $p MPa FAILED (see $d/log.lammps)" >&2; return 1; }
}
export -f run_one; export OUT LMP HERE SCALE
start=$(date +%s)
pids=(); fail=0
for i in "${!PRESSURES[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do sleep 2; done
  run_one "${PRESSURES[$i]}" "${SEEDS[$i]}" & pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || fail=1; done
echo "run_all.sh: runs took $(( $(date +%s) - start )) s"
[ "$fail" = 0 ] || { echo "run_all.sh: some runs failed" >&2; exit 1; }
/usr/bin/python3 "$HERE/analyze_triaxial.py" "$OUT" --scale "$SCALE"
