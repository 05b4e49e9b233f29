#!/bin/bash
# BONDGRAN: copy the results of a sandbox run (scripts/run-main.sh output) into a
# committed results directory, flat, as README.md's result sections use them.
#   inputs/sandbox/collect_results.sh OUTDIR DEST
# OUTDIR: a run-main.sh output (the run, strain/, fractures/, faults/, report.md);
# DEST: inputs/sandbox/results (quick) or inputs/sandbox/results/paper.
# The files of an earlier layout in DEST are removed first.
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 OUTDIR DEST" >&2; exit 2; }
OUT="$1"; DEST="$2"
files=(report.md layers.png fracture_rate.png fracture_stats.txt
       fractures/fractures_per_interval.png fractures/fractures_per_interval.csv
       fractures/peaks.csv fractures/fractures_map.png
       fractures/fracture_strain_correlation.png fractures/fracture_strain_correlation.csv
       faults/faults_timeline.png faults/faults.csv faults/fault_tracks.csv
       faults/fault_fracture_density.png faults/fault_fracture_density.csv
       faults/fault_fracture_ratio.csv faults/fault_fracture_distance.png)
for f in "${files[@]}"; do
  [ -s "$OUT/$f" ] || { echo "$0: $OUT/$f is missing (run scripts/run-main.sh first)" >&2; exit 1; }
done
mkdir -p "$DEST"
find "$DEST" -maxdepth 1 -type f \( -name '*.png' -o -name '*.csv' -o -name '*.txt' -o -name '*.md' \) -delete
for f in "${files[@]}"; do cp "$OUT/$f" "$DEST/"; done
cp "$OUT/faults/summary.txt" "$DEST/faults_summary.txt"
cp "$OUT"/faults/section.*.png "$DEST/"
echo "collect_results.sh: $OUT -> $DEST"
