#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-only
# Benchmark of bondgran-analyze (not a test). Usage: bench/analysis/run.sh [BUILD_DIR]
# Writes bench/results/analysis.csv and bench/results/analysis_issue20.csv (the floor).
# Needs ~2.5 GB in $BGA_BENCH_TMP (default /tmp/bga_bench).
#   BGA_BENCH_BASE=/path/to/bondgran-analyze  an older build (a copy: the binary of main may
#                                            be rebuilt meanwhile): its full-output runs are
#                                            interleaved with ours (A/B), outputs compared
#   BGA_BENCH_REPS=3                          repeats of each timed configuration
# Wall times depend on the other load of the machine: the load average is recorded, and
# CPU times (user+sys) and the per-phase profile (BGA_PROFILE=1) are reported too.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${1:-$ROOT/build}"
TMP="${BGA_BENCH_TMP:-/tmp/bga_bench}"
N="${BGA_BENCH_N:-1000000}"
REPS="${BGA_BENCH_REPS:-3}"
BASE="${BGA_BENCH_BASE:-}"
mkdir -p "$TMP" "$ROOT/bench/results"
cmake --build "$BUILD" --target bondgran-analyze bga_bench_gen bga_cgal_floor -j2 >/dev/null
GEN="$BUILD/bench/analysis/bga_bench_gen"
FLOOR="$BUILD/bench/analysis/bga_cgal_floor"
EXE="$BUILD/bondgran-analyze"
DUMP="$TMP/pair_$N.dump"
STREAM="$TMP/stream_$N.dump"
[ -f "$DUMP" ] || "$GEN" gen "$N" 2 "$DUMP"
[ -f "$STREAM" ] || "$GEN" gen "$N" 5 "$STREAM"
py() { /usr/bin/python3 -c "$1"; }
med() { /usr/bin/python3 -c "import statistics,sys; print(round(statistics.median(map(float,sys.argv[1:])),3))" "$@"; }
load=$(cut -d' ' -f1 /proc/loadavg)
# parse rate, best of 3 (files in the page cache): the 2-frame pair (every buffer freshly
# allocated) and a 5-frame stream (buffers reused, the steady state of long dumps), with
# 1 and 2 parse threads
rate() {  # args: threads file
  local best=0 r
  for i in 1 2 3; do
    r=$("$GEN" read --threads "$1" "$2" | sed -n 's/.*: \([0-9.]*\) MB\/s/\1/p')
    best=$(py "print(max($best, $r))")
  done
  echo "$best"
}
rate_pair=$(rate 1 "$DUMP")
rate_stream=$(rate 1 "$STREAM")
rate_stream2=$(rate 2 "$STREAM")
# CPU-time parse rate of the stream (what one idle core achieves)
/usr/bin/time -o "$TMP/time.txt" -f "%U %S" "$GEN" read "$STREAM" >/dev/null
t=$(tail -1 "$TMP/time.txt")
mb=$(py "import os; print(os.path.getsize('$STREAM')/1e6)")
rate_cpu=$(py "u,s=map(float,'$t'.split()); print(round($mb/(u+s),1))")

# strain of one frame pair: read 2 frames, Delaunay, strain, .vtu + particle dump.
# One run: wall, user+sys CPU, peak RSS, load average at its start.
one() {  # args: exe outdir extra options...; appends to the arrays named by $REC
  local exe=$1 out=$2
  shift 2
  rm -rf "$out"
  local l
  l=$(cut -d' ' -f1 /proc/loadavg)
  /usr/bin/time -o "$TMP/time.txt" -f "%e %U %S %M" "$exe" strain --no-plots --quiet "$@" \
    --out "$out" "$DUMP"
  read -r w u s r <<<"$(tail -1 "$TMP/time.txt")"
  R_W+=("$w")
  R_C+=("$(py "print(round($u+$s,2))")")
  R_M+=("$r")
  R_L+=("$l")
}
# full output, A/B interleaved (order alternating) when a baseline is given
declare -a NW NC NM NL BW BC BM BL
for i in $(seq "$REPS"); do
  if [ -n "$BASE" ] && [ $((i % 2)) -eq 1 ]; then
    R_W=() R_C=() R_M=() R_L=(); one "$BASE" "$TMP/out_base"
    BW+=("${R_W[0]}") BC+=("${R_C[0]}") BM+=("${R_M[0]}") BL+=("${R_L[0]}")
  fi
  R_W=() R_C=() R_M=() R_L=(); one "$EXE" "$TMP/out"
  NW+=("${R_W[0]}") NC+=("${R_C[0]}") NM+=("${R_M[0]}") NL+=("${R_L[0]}")
  if [ -n "$BASE" ] && [ $((i % 2)) -eq 0 ]; then
    R_W=() R_C=() R_M=() R_L=(); one "$BASE" "$TMP/out_base"
    BW+=("${R_W[0]}") BC+=("${R_C[0]}") BM+=("${R_M[0]}") BL+=("${R_L[0]}")
  fi
done
echo "strain (ours): wall ${NW[*]} s, CPU ${NC[*]} s, load ${NL[*]}" >&2
wall=$(med "${NW[@]}") cpu=$(med "${NC[@]}") rss=$(med "${NM[@]}")
same="no baseline"
if [ -n "$BASE" ]; then
  echo "strain (base): wall ${BW[*]} s, CPU ${BC[*]} s, load ${BL[*]}" >&2
  bwall=$(med "${BW[@]}") bcpu=$(med "${BC[@]}") brss=$(med "${BM[@]}")
  same=identical
  for f in "$TMP"/out_base/*; do
    cmp -s "$f" "$TMP/out/$(basename "$f")" || same="differ: $(basename "$f")"
  done
fi
# the other configurations (ours only)
R_W=() R_C=() R_M=() R_L=()
for i in $(seq "$REPS"); do one "$EXE" "$TMP/out2" --no-vtu; done
wall2=$(med "${R_W[@]}") cpu2=$(med "${R_C[@]}") loads2="${R_L[*]}"
R_W=() R_C=() R_M=() R_L=()
for i in $(seq "$REPS"); do one "$EXE" "$TMP/out3" --threads 1; done
wall3=$(med "${R_W[@]}") cpu3=$(med "${R_C[@]}") loads3="${R_L[*]}"
# per-phase profile of one full run (wall and process CPU of each phase)
rm -rf "$TMP/outp"
lp=$(cut -d' ' -f1 /proc/loadavg)
BGA_PROFILE=1 "$EXE" strain --no-plots --quiet --out "$TMP/outp" "$DUMP" 2>"$TMP/profile.txt"
# the floor: memory bandwidth, CGAL's own Delaunay of the same points
lf=$(cut -d' ' -f1 /proc/loadavg)
"$FLOOR" "$DUMP" "$REPS" >"$TMP/floor.csv"

CSV="$ROOT/bench/results/analysis.csv"
C="bench/analysis/run.sh"
S="bondgran-analyze strain --no-plots --quiet --out DIR pair_$N.dump"
{
  echo "metric,value,unit,target,command"
  echo "text_parse_rate_stream,$rate_stream,MB/s,>=100,$C: bga_bench_gen read stream_$N.dump (5 frames; best of 3; load avg $load)"
  echo "text_parse_rate_stream_2threads,$rate_stream2,MB/s,,$C: bga_bench_gen read --threads 2 stream_$N.dump (best of 3)"
  echo "text_parse_rate_stream_cpu,$rate_cpu,MB/s,>=100,$C: same (1 thread); file size / (user+sys CPU time)"
  echo "text_parse_rate_pair,$rate_pair,MB/s,>=100,$C: bga_bench_gen read pair_$N.dump (2 frames; buffers allocated fresh; best of 3)"
  echo "strain_pair_wall,$wall,s,<=5,$C: $S (read + Delaunay + strain + .vtu + dump; 2 threads; median of $REPS; load avg ${NL[*]})"
  echo "strain_pair_cpu,$cpu,s,,$C: same; user+sys CPU time; median of $REPS"
  echo "strain_pair_maxrss,$(py "print(round(${rss%.*}/1024))"),MB,,$C: same; peak resident memory"
  if [ -n "$BASE" ]; then
    echo "strain_pair_wall_baseline,$bwall,s,,$C: the same command with BGA_BENCH_BASE (interleaved with ours; median of $REPS; load avg ${BL[*]})"
    echo "strain_pair_cpu_baseline,$bcpu,s,,$C: baseline; user+sys CPU time; median of $REPS"
    echo "strain_pair_maxrss_baseline,$(py "print(round(${brss%.*}/1024))"),MB,,$C: baseline; peak resident memory"
    echo "strain_pair_wall_ratio,$(py "print(round($wall/$bwall,3))"),,<1,$C: strain_pair_wall / strain_pair_wall_baseline"
    echo "strain_pair_cpu_ratio,$(py "print(round($cpu/$bcpu,3))"),,<1,$C: strain_pair_cpu / strain_pair_cpu_baseline"
    echo "strain_pair_outputs_vs_baseline,$same,,identical,$C: cmp of every output file of the last runs (dump; .vtu; .pvd; summary csv)"
  fi
  echo "strain_pair_wall_no_vtu,$wall2,s,,$C: same with --no-vtu (median of $REPS; load avg $loads2)"
  echo "strain_pair_cpu_no_vtu,$cpu2,s,,$C: same with --no-vtu; user+sys CPU time"
  echo "strain_pair_wall_1thread,$wall3,s,,$C: same with --threads 1 (median of $REPS; load avg $loads3)"
  echo "strain_pair_cpu_1thread,$cpu3,s,,$C: same with --threads 1; user+sys CPU time"
} >"$CSV"
# the floor and the phases (bench/results/analysis_issue20.md explains them)
CSV2="$ROOT/bench/results/analysis_issue20.csv"
fval() { awk -F, -v m="$1" '$1 == m {print $2}' "$TMP/floor.csv"; }
{
  echo "metric,value,unit,target,command"
  for m in mem_read_bandwidth mem_copy_bandwidth mem_triad_bandwidth mem_first_touch_rate; do
    echo "$m,$(fval $m),GB/s,,$C: bga_cgal_floor pair_$N.dump $REPS (best of $REPS; load avg $lf)"
  done
  echo "read_floor_pair,$(fval read_floor_pair),s,,$C: bytes of pair_$N.dump / mem_read_bandwidth"
  for m in cgal_delaunay_serial cgal_delaunay_parallel2; do
    echo "${m}_wall,$(fval ${m}_wall),s,,$C: bga_cgal_floor: CGAL Delaunay_triangulation_3 of the first frame (Epick; info; range insert); median of $REPS; load avg $lf"
    echo "${m}_cpu,$(fval ${m}_cpu),s,,$C: same; process CPU time"
  done
  outb=$(du -cb "$TMP"/out/* | tail -1 | cut -f1)
  echo "output_bytes_pair,$outb,B,,$C: bytes of the files written by $S"
  echo "write_floor_pair,$(py "print(round($outb/($(fval mem_copy_bandwidth)*1e9),4))"),s,,$C: output_bytes_pair / mem_copy_bandwidth"
  fl=$(py "print(round($(fval read_floor_pair)+$(fval cgal_delaunay_parallel2_wall)+$outb/($(fval mem_copy_bandwidth)*1e9),3))")
  echo "floor_pair_wall,$fl,s,,$C: read_floor_pair + cgal_delaunay_parallel2_wall + write_floor_pair"
  echo "strain_pair_wall_over_floor,$(py "print(round($wall/$fl,2))"),,,$C: strain_pair_wall / floor_pair_wall"
  echo "strain_pair_wall_over_cgal_parallel2_wall,$(py "print(round($wall/$(fval cgal_delaunay_parallel2_wall),2))"),,,$C: strain_pair_wall / cgal_delaunay_parallel2_wall"
  echo "strain_pair_cpu_over_cgal_serial_cpu,$(py "print(round($cpu/$(fval cgal_delaunay_serial_cpu),2))"),,,$C: strain_pair_cpu / cgal_delaunay_serial_cpu"
  echo "strain_pair_cpu_over_cgal_parallel2_cpu,$(py "print(round($cpu/$(fval cgal_delaunay_parallel2_cpu),2))"),,,$C: strain_pair_cpu / cgal_delaunay_parallel2_cpu"
  # phases of the profiled run: "[profile] NAME  W s wall, process CPU C s"
  sed -n 's/^\[profile\] \(.*[^ ]\)  *\([0-9.]*\) s wall, process CPU  *\([0-9.]*\) s$/\1|\2|\3/p' \
    "$TMP/profile.txt" | while IFS='|' read -r name w c; do
    key=$(echo "$name" | tr -c 'a-zA-Z0-9\n' '_' | sed 's/__*/_/g; s/_$//')
    echo "phase_${key}_wall,$w,s,,$C: BGA_PROFILE=1 $S (one run; load avg $lp)"
    echo "phase_${key}_cpu,$c,s,,$C: same; process CPU during the phase (all threads)"
  done
} >"$CSV2"
cat "$CSV" "$CSV2"
cat "$TMP/profile.txt"
