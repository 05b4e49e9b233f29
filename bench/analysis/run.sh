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
GEN="$BUILD/bench/analysis/bga_bench_gen"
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
# strain of one frame pair: read 2 frames, Delaunay, strain, .vtu + particle dump.
# Median of 3 runs (wall, user+sys CPU, peak RSS, load average at the start of each run).
# BGA_BENCH_EXE overrides the executable (e.g. an older build, for before/after figures).
EXE="${BGA_BENCH_EXE:-$EXE}"
med() { /usr/bin/python3 -c "import statistics,sys; print(statistics.median(map(float,sys.argv[1:])))" "$@"; }
strain3() {  # args: extra options; sets s_wall s_cpu s_rss s_loads
  local walls=() cpus=() rsss=() loads=()
  for i in 1 2 3; do
    rm -rf "$TMP/out"
    loads+=("$(cut -d' ' -f1 /proc/loadavg)")
    /usr/bin/time -o "$TMP/time.txt" -f "%e %U %S %M" "$EXE" strain --no-plots "$@" --out "$TMP/out" "$DUMP" 2>"$TMP/detail.txt"
    read -r w u s r <<<"$(tail -1 "$TMP/time.txt")"
    walls+=("$w"); cpus+=("$(py "print(round($u+$s,2))")"); rsss+=("$r")
  done
  s_wall=$(med "${walls[@]}"); s_cpu=$(med "${cpus[@]}"); s_rss=$(med "${rsss[@]}")
  s_loads="${loads[*]}"
  echo "strain $*: wall ${walls[*]} s, CPU ${cpus[*]} s, load ${loads[*]}" >&2
}
strain3
wall=$s_wall cpu=$s_cpu rss=${s_rss%.*} loads=$s_loads
cp "$TMP/detail.txt" "$TMP/detail_full.txt"
strain3 --quiet --no-vtu
wall2=$s_wall cpu2=$s_cpu loads2=$s_loads
strain3 --quiet --threads 1
wall3=$s_wall cpu3=$s_cpu loads3=$s_loads
CSV="$ROOT/bench/results/analysis.csv"
C="bench/analysis/run.sh"
{
  echo "metric,value,unit,target,command"
  echo "text_parse_rate_stream,$rate_stream,MB/s,>=100,$C: bga_bench_gen read stream_$N.dump (5 frames; best of 3; load avg $load)"
  echo "text_parse_rate_stream_cpu,$rate_cpu,MB/s,>=100,$C: same; file size / (user+sys CPU time)"
  echo "text_parse_rate_pair,$rate_pair,MB/s,>=100,$C: bga_bench_gen read pair_$N.dump (2 frames; buffers allocated fresh; best of 3)"
  echo "strain_pair_wall,$wall,s,<=10,$C: bondgran-analyze strain --no-plots --out DIR pair_$N.dump (read + Delaunay + strain + .vtu + dump; 2 threads; median of 3; load avg $loads)"
  echo "strain_pair_cpu,$cpu,s,,$C: same; user+sys CPU time; median of 3"
  echo "strain_pair_maxrss,$((rss / 1024)),MB,,$C: same; peak resident memory"
  echo "strain_pair_wall_no_vtu,$wall2,s,<=10,$C: same with --no-vtu (median of 3; load avg $loads2)"
  echo "strain_pair_cpu_no_vtu,$cpu2,s,,$C: same with --no-vtu; user+sys CPU time"
  echo "strain_pair_wall_1thread,$wall3,s,,$C: same as strain_pair_wall with --threads 1 (median of 3; load avg $loads3)"
  echo "strain_pair_cpu_1thread,$cpu3,s,,$C: same with --threads 1; user+sys CPU time"
} > "$CSV"
cat "$CSV"
cat "$TMP/detail_full.txt"
