#!/bin/bash
# BONDGRAN main job: build if needed, run the quick compressional sandbox
# (inputs/sandbox/in.sandbox, default scale quick) and analyse it with
# bondgran-analyze. Everything goes under out/sandbox/:
#   dump.sandbox.<step>, fractures.txt, sandbox.txt, log.lammps   (the run)
#   strain/     strain increments: VTK (.vtu/.pvd for ParaView), particle dumps, maps
#   fractures/  fracture counts, peaks, maps, fracture-strain correlation (CSV + PNG)
#   faults/     faults per frame and tracked, sections, timeline, fracture density
#   events/     acoustic-emission statistics (with BONDGRAN_SANDBOX_ARGS="-var events yes")
#   layers.png fracture_rate.png   quick-look figures (inputs/sandbox/plot_sandbox.py)
#   report.md   the study's conclusions as numbers (analysis/plot/report.py)
# Environment: BONDGRAN_NP (MPI ranks, default 2), BONDGRAN_SANDBOX_ARGS
# (extra lmp arguments, e.g. "-var scale paper"), BONDGRAN_OUT (output
# directory instead of out/sandbox).
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
# the scripts import the bondgran package of this clone
export PYTHONPATH="$ROOT/python${PYTHONPATH:+:$PYTHONPATH}"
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
# fracture counts per quarter of the dump interval (0.52 % of shortening at both
# scales): fine enough for the peaks; the correlation with the strain is per dump
STEPS=($(for f in "${DUMPS[@]}"; do echo "${f##*.}"; done | sort -n))
INTERVAL=$(( (STEPS[1] - STEPS[0]) / 4 ))
"$BGA" fractures --wall "$OUT/sandbox.txt" --strain "$OUT/strain" --interval "$INTERVAL" \
  --out "$OUT/fractures" "$OUT/fractures.txt"
"$BGA" faults --strain "$OUT/strain" --wall "$OUT/sandbox.txt" --fractures "$OUT/fractures.txt" \
  --at-shortening "${BONDGRAN_AT_SHORTENING:-10.5,21,30}" --out "$OUT/faults"
# acoustic emission (BONDGRAN_SANDBOX_ARGS="-var events yes"): magnitudes, b-values,
# events along the faults
if [ -s "$OUT/events.txt" ]; then
  "$BGA" events --wall "$OUT/sandbox.txt" --faults "$OUT/faults/faults.csv" \
    --out "$OUT/events" "$OUT/events.txt"
fi
/usr/bin/python3 "$ROOT/inputs/sandbox/plot_sandbox.py" "$OUT"
/usr/bin/python3 "$ROOT/analysis/plot/report.py" --run "$OUT" --fractures "$OUT/fractures" \
  --faults "$OUT/faults" --title "Sandbox ($(grep -o 'scale [a-z]*' "$OUT/log.lammps" | head -1 || echo run))" \
  --out "$OUT/report.md"
echo "run-main.sh: done; report $OUT/report.md, figures and VTK files under $OUT/{strain,fractures,faults}"
