#!/bin/bash
# BONDGRAN: copy the figures of a sandbox run (scripts/run-main.sh output) into
# the committed results directory, as README.md's result sections use them.
#   inputs/sandbox/collect_results.sh OUTDIR DEST STEP [STEP ...]
# OUTDIR: a run-main.sh output (dumps, fractures.txt, sandbox.txt, strain/,
# fractures/, faults/); DEST: e.g. inputs/sandbox/results or .../results/paper;
# STEPs: the dump steps whose fault maps are kept (faults/faults.STEP.png).
# Also runs plot_sandbox.py (layers.png, fracture_rate.png, fracture_stats.txt).
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 OUTDIR DEST STEP [STEP ...]" >&2; exit 2; }
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
# this clone's bondgran package (python/bondgran) for the Python scripts below
export PYTHONPATH="$HERE/../../python${PYTHONPATH:+:$PYTHONPATH}"
OUT="$1"; DEST="$2"; shift 2
for f in sandbox.txt fractures.txt faults/faults_summary.csv faults/faults_activity.png \
         fractures/fractures_map_time.png fractures/fractures_per_interval.png \
         fractures/fractures_per_interval.csv; do
  [ -s "$OUT/$f" ] || { echo "$0: $OUT/$f is missing (run scripts/run-main.sh first)" >&2; exit 1; }
done
mkdir -p "$DEST"
/usr/bin/python3 "$HERE/plot_sandbox.py" "$OUT"
cp "$OUT/layers.png" "$OUT/fracture_rate.png" "$OUT/fracture_stats.txt" "$DEST/"
cp "$OUT/faults/faults_summary.csv" "$OUT/faults/faults_activity.png" "$DEST/"
cp "$OUT/fractures/fractures_map_time.png" "$OUT/fractures/fractures_per_interval.png" "$DEST/"
# the per-interval CSV only where it was committed before (the paper run's)
[ -e "$DEST/fractures_per_interval.csv" ] && cp "$OUT/fractures/fractures_per_interval.csv" "$DEST/"
rm -f "$DEST"/faults.[0-9]*.png
for s in "$@"; do
  [ -s "$OUT/faults/faults.$s.png" ] || { echo "$0: no fault map faults.$s.png in $OUT/faults" >&2; exit 1; }
  cp "$OUT/faults/faults.$s.png" "$DEST/"
done
echo "collect_results.sh: $OUT -> $DEST"
