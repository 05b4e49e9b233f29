#!/bin/bash
# BONDGRAN main job: build if needed, run the quick compressional sandbox
# (inputs/sandbox/in.sandbox, default scale quick) and analyse it with
# bondgran-analyze. Everything goes under out/sandbox/:
#   dump.sandbox.<step>, fractures.txt, sandbox.txt, log.lammps   (the run)
#   strain/ fractures/ faults/                                   (PNG + VTK)
# Environment: BONDGRAN_NP (MPI ranks, default 2), BONDGRAN_SANDBOX_ARGS
# (extra lmp arguments, e.g. "-var scale paper"), BONDGRAN_OUT (output
# directory instead of out/sandbox).
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
LMP="$ROOT/build/lmp_bondgran"
BGA="$ROOT/build/bondgran-analyze"
if [ ! -x "$LMP" ]; then
  echo "run-main.sh: building (scripts/build.sh)"
  scripts/build.sh
fi
OUT="${BONDGRAN_OUT:-$ROOT/out/sandbox}"
mkdir -p "$OUT"
NP="${BONDGRAN_NP:-2}"
echo "run-main.sh: sandbox ${BONDGRAN_SANDBOX_ARGS:-(scale quick, a few minutes)} on $NP MPI ranks -> $OUT"
start=$(date +%s)
# shellcheck disable=SC2086
mpirun -np "$NP" --oversubscribe --allow-run-as-root "$LMP" -in inputs/sandbox/in.sandbox \
  -echo none -log "$OUT/log.lammps" -var out "$OUT" ${BONDGRAN_SANDBOX_ARGS:-} \
  | grep -E "BONDGRAN-SANDBOX|bondgran/create|ERROR|WARNING" || true
[ -s "$OUT/fractures.txt" ] || { echo "run-main.sh: the run failed, see $OUT/log.lammps" >&2; exit 1; }
echo "run-main.sh: run took $(( $(date +%s) - start )) s"
# The dumps in any order: bondgran-analyze strain orders the files by the TIMESTEP
# of their first frame (and refuses frames going back in time), so nothing here
# depends on the characters of the output path.
DUMPS=("$OUT"/dump.sandbox.*)
if [ ! -x "$BGA" ]; then
  echo "run-main.sh: $BGA is missing (analysis not built); the dumps and the fracture log are in $OUT"
  exit 0
fi
"$BGA" strain --increment --2d --out "$OUT/strain" "${DUMPS[@]}"
"$BGA" fractures --out "$OUT/fractures" "$OUT/fractures.txt"
"$BGA" faults --strain "$OUT/strain" --fractures "$OUT/fractures.txt" --out "$OUT/faults"
echo "run-main.sh: done; figures and VTK files under $OUT/{strain,fractures,faults}"
