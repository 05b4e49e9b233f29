#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-only
# Benchmark of bondgran-analyze (not a test). Usage: bench/analysis/run.sh [BUILD_DIR]
# Writes bench/results/analysis.csv. Needs ~1 GB in $BGA_BENCH_TMP (default /tmp/bga_bench).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${1:-$ROOT/build}"
TMP="${BGA_BENCH_TMP:-/tmp/bga_bench}"
N="${BGA_BENCH_N:-1000000}"
mkdir -p "$TMP" "$ROOT/bench/results"
cmake --build "$BUILD" --target bondgran-analyze bga_bench_gen -j2 >/dev/null
GEN="$BUILD/analysis/bga_bench_gen"
EXE="$BUILD/bondgran-analyze"
DUMP="$TMP/pair_$N.dump"
[ -f "$DUMP" ] || "$GEN" gen "$N" 2 "$DUMP"
# parse rate: best of 3 (file in the page cache)
best=0
for i in 1 2 3; do
  r=$("$GEN" read "$DUMP" | sed -n 's/.*: \([0-9.]*\) MB\/s/\1/p')
  best=$(/usr/bin/python3 -c "print(max($best, $r))")
done
# strain of one frame pair (tessellation, strain, .vtu + particle dump), wall time
rm -rf "$TMP/out"
t0=$(date +%s.%N)
"$EXE" strain --no-plots --quiet --out "$TMP/out" "$DUMP"
t1=$(date +%s.%N)
wall=$(/usr/bin/python3 -c "print(round($t1 - $t0, 2))")
"$EXE" strain --no-plots --out "$TMP/out2" --no-vtu "$DUMP" 2> "$TMP/detail.txt"
t2=$(date +%s.%N)
novtu=$(/usr/bin/python3 -c "print(round($t2 - $t1, 2))")
mb=$(du -m "$DUMP" | cut -f1)
CSV="$ROOT/bench/results/analysis.csv"
{
  echo "metric,value,unit,target,command"
  echo "text_dump_parse_rate,$best,MB/s,>=100,bench/analysis/run.sh (bga_bench_gen read $((mb)) MB dump of 2 frames x $N atoms; best of 3)"
  echo "strain_frame_pair_wall,$wall,s,<=10,bench/analysis/run.sh (bondgran-analyze strain --no-plots --quiet --out DIR pair_$N.dump: read 2 frames + Delaunay + strain + .vtu + particle dump)"
  echo "strain_frame_pair_wall_no_vtu,$novtu,s,,bench/analysis/run.sh (same with --no-vtu)"
} > "$CSV"
cat "$CSV"
cat "$TMP/detail.txt"
