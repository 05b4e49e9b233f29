#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-only
# Benchmark of bondgran-analyze (not a test). Usage: bench/analysis/run.sh [BUILD_DIR]
# Writes bench/results/analysis.csv. Needs ~1.5 GB in $BGA_BENCH_TMP (default /tmp/bga_bench).
# Wall times depend on the other load of the machine: the load average is recorded, and
# CPU times (user+sys) are reported too.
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
STREAM="$TMP/stream_$N.dump"
[ -f "$DUMP" ] || "$GEN" gen "$N" 2 "$DUMP"
[ -f "$STREAM" ] || "$GEN" gen "$N" 5 "$STREAM"
py() { /usr/bin/python3 -c "$1"; }
load=$(cut -d' ' -f1 /proc/loadavg)
# parse rate, best of 3 (files in the page cache): the 2-frame pair (every buffer freshly
# allocated) and a 5-frame stream (buffers reused, the steady state of long dumps)
rate() {
  local best=0 r
  for i in 1 2 3; do
    r=$("$GEN" read "$1" | sed -n 's/.*: \([0-9.]*\) MB\/s/\1/p')
    best=$(py "print(max($best, $r))")
  done
  echo "$best"
}
rate_pair=$(rate "$DUMP")
rate_stream=$(rate "$STREAM")
# CPU-time parse rate of the stream (what one idle core achieves)
/usr/bin/time -o "$TMP/time.txt" -f "%U %S" "$GEN" read "$STREAM" >/dev/null
t=$(tail -1 "$TMP/time.txt")
mb=$(py "import os; print(os.path.getsize('$STREAM')/1e6)")
rate_cpu=$(py "u,s=map(float,'$t'.split()); print(round($mb/(u+s),1))")
# strain of one frame pair: read 2 frames, Delaunay, strain, .vtu + particle dump
rm -rf "$TMP/out"
/usr/bin/time -o "$TMP/time.txt" -f "%e %U %S %M" "$EXE" strain --no-plots --out "$TMP/out" "$DUMP" 2>"$TMP/detail.txt"
t=$(tail -1 "$TMP/time.txt")
read -r wall user sys rss <<<"$t"
cpu=$(py "print(round($user+$sys,2))")
rm -rf "$TMP/out2"
/usr/bin/time -o "$TMP/time.txt" -f "%e %U %S" "$EXE" strain --no-plots --quiet --no-vtu --out "$TMP/out2" "$DUMP"
t=$(tail -1 "$TMP/time.txt")
read -r wall2 user2 sys2 <<<"$t"
cpu2=$(py "print(round($user2+$sys2,2))")
load2=$(cut -d' ' -f1 /proc/loadavg)
CSV="$ROOT/bench/results/analysis.csv"
C="bench/analysis/run.sh"
{
  echo "metric,value,unit,target,command"
  echo "text_parse_rate_stream,$rate_stream,MB/s,>=100,$C: bga_bench_gen read stream_$N.dump (5 frames; best of 3; load avg $load)"
  echo "text_parse_rate_stream_cpu,$rate_cpu,MB/s,>=100,$C: same; file size / (user+sys CPU time)"
  echo "text_parse_rate_pair,$rate_pair,MB/s,>=100,$C: bga_bench_gen read pair_$N.dump (2 frames; buffers allocated fresh; best of 3)"
  echo "strain_pair_wall,$wall,s,<=10,$C: bondgran-analyze strain --no-plots --out DIR pair_$N.dump (read + Delaunay + strain + .vtu + dump; load avg $load..$load2)"
  echo "strain_pair_cpu,$cpu,s,,$C: same; user+sys CPU time (2 threads at times)"
  echo "strain_pair_maxrss,$((rss / 1024)),MB,,$C: same; peak resident memory"
  echo "strain_pair_wall_no_vtu,$wall2,s,<=10,$C: same with --no-vtu"
  echo "strain_pair_cpu_no_vtu,$cpu2,s,,$C: same with --no-vtu; user+sys CPU time"
} > "$CSV"
cat "$CSV"
cat "$TMP/detail.txt"
