#!/bin/bash
# BONDGRAN: the paper-scale sandbox end to end on this machine (generation,
# settling, bonding, 30% shortening, analysis), timed stage by stage.
#   bench/paper/run_paper.sh [outdir]     (default out/sandbox-paper; ~30 min on 2 cores)
# Runs scripts/run-main.sh with -var scale paper on 2 MPI ranks and writes
# bench/results/paper.csv (metric,value,unit,target,command) and
# bench/results/paper.md (stage times, LAMMPS timing breakdown, counts).
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
OUT="${1:-$ROOT/out/sandbox-paper}"
RES="$ROOT/bench/results"
mkdir -p "$OUT" "$RES"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
cmd="bench/paper/run_paper.sh"
t0=$(date +%s.%N)
BONDGRAN_OUT="$OUT" BONDGRAN_NP=2 BONDGRAN_SANDBOX_ARGS="-var scale paper ${BONDGRAN_PAPER_ARGS:-}" \
  "$ROOT/scripts/run-main.sh" | tee "$OUT/run-main.txt"
t1=$(date +%s.%N)
total=$(echo "$t1 - $t0" | bc -l)
log="$OUT/log.lammps"
# LAMMPS loop times of the stages: settling (first run), relaxation, bonded
# settling, shortening (last run)
mapfile -t LOOPS < <(grep "^Loop time of" "$log" | awk '{print $4}')
n=${#LOOPS[@]}
short=${LOOPS[$((n-1))]}
prep=$(printf "%s\n" "${LOOPS[@]:0:$((n-1))}" | paste -sd+ | bc -l)
lmp_total=$(grep "^Total wall time" "$log" | tail -n 1 | awk '{print $4}')
lmp_s=$(echo "$lmp_total" | awk -F: '{print $1*3600+$2*60+$3}')
analysis=$(echo "$total - $lmp_s" | bc -l)
atoms=$(grep -o "layer [0-9]* spheres" "$log" | awk '{print $2}')
steps=$(grep "^Loop time of" "$log" | tail -n 1 | awk '{print $9}')
{
  echo "metric,value,unit,target,command"
  printf "sandbox_paper_wall_total,%.1f,s,<=1800,%s\n" "$total" "$cmd"
  printf "sandbox_paper_wall_preparation,%.1f,s,,%s\n" "$prep" "$cmd"
  printf "sandbox_paper_wall_shortening,%.1f,s,,%s\n" "$short" "$cmd"
  printf "sandbox_paper_wall_analysis,%.1f,s,,%s\n" "$analysis" "$cmd"
  printf "sandbox_paper_spheres,%d,count,,%s\n" "$atoms" "$cmd"
  printf "sandbox_paper_shortening_steps,%d,steps,,%s\n" "$steps" "$cmd"
} > "$RES/paper.csv"
{
  echo "# Paper-scale sandbox end to end ($(date -u +%Y-%m-%d), commit $(git -C "$ROOT" rev-parse --short HEAD), $(nproc --all) cores, load before start: $(cut -d' ' -f1-3 /proc/loadavg))"
  echo
  echo "Command: \`$cmd\` (= \`BONDGRAN_SANDBOX_ARGS=\"-var scale paper\" BONDGRAN_OUT=$OUT scripts/run-main.sh\` on 2 ranks)."
  echo
  printf "| stage | wall (s) |\n| --- | --- |\n"
  printf "| generation, settling, bonding (LAMMPS) | %.1f |\n" "$prep"
  printf "| shortening to 30%% (LAMMPS, %d steps, %d spheres) | %.1f |\n" "$steps" "$atoms" "$short"
  printf "| analysis (strain, fractures, faults) | %.1f |\n" "$analysis"
  printf "| **total** | **%.1f** (%.1f min; target 30 min) |\n\n" "$total" "$(echo "$total/60" | bc -l)"
  grep "BONDGRAN-SANDBOX" "$log" | sed 's/^/    /'
  echo
  echo "Timing breakdown of the shortening run:"
  echo
  echo '```'
  grep -A 9 "MPI task timing breakdown" "$log" | tail -n 10
  echo '```'
} > "$RES/paper.md"
echo "run_paper.sh: total $total s -> $RES/paper.csv, $RES/paper.md"
