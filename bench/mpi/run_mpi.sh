#!/bin/bash
# BONDGRAN: MPI speed-up of the sandbox deck on 1 and 2 ranks (same deck, same
# seed). Writes bench/results/mpi.csv (metric,value,unit,target,command) and
# bench/results/mpi.md with the LAMMPS timing breakdown of each run.
#   bench/mpi/run_mpi.sh [scale]     (default quick; paper takes ~1.5 h)
# Environment: BONDGRAN_MPI_ARGS, extra lmp arguments for both runs (e.g.
# "-var short 0.03": the paper scale to 3% shortening); results of another
# scale than quick go to mpi_<scale>.csv / .md.
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SCALE="${1:-quick}"
EXTRA="${BONDGRAN_MPI_ARGS:-}"
TAG=""
[ "$SCALE" = quick ] || TAG="_$SCALE"
WORK="$ROOT/build/bench-mpi/$SCALE"
RES="$ROOT/bench/results"
mkdir -p "$WORK" "$RES"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
declare -A WALL
for np in 1 2; do
  out="$WORK/np$np"
  rm -rf "$out"; mkdir -p "$out"
  start=$(date +%s.%N)
  mpirun -np "$np" --oversubscribe "$ROOT/build/lmp_bondgran" -in "$ROOT/inputs/sandbox/in.sandbox" \
    -var scale "$SCALE" -var out "$out" -echo none -screen none -log "$out/log.lammps" $EXTRA
  end=$(date +%s.%N)
  WALL[$np]=$(echo "$end - $start" | bc -l)
  echo "np $np: ${WALL[$np]} s"
done
cmd="bench/mpi/run_mpi.sh $SCALE"
[ -z "$EXTRA" ] || cmd="BONDGRAN_MPI_ARGS=\"$EXTRA\" $cmd"
sp=$(echo "${WALL[1]} / ${WALL[2]}" | bc -l)
{
  echo "metric,value,unit,target,command"
  printf "sandbox_%s_wall_np1,%.1f,s,,%s\n" "$SCALE" "${WALL[1]}" "$cmd"
  printf "sandbox_%s_wall_np2,%.1f,s,,%s\n" "$SCALE" "${WALL[2]}" "$cmd"
  printf "sandbox_%s_mpi_speedup_2ranks,%.3f,x,,%s\n" "$SCALE" "$sp" "$cmd"
} > "$RES/mpi$TAG.csv"
{
  echo "# MPI speed-up, sandbox scale $SCALE $EXTRA ($(date -u +%Y-%m-%d), commit $(git -C "$ROOT" rev-parse --short HEAD), $(nproc --all) cores)"
  echo
  printf "1 rank %.1f s, 2 ranks %.1f s, speed-up %.2f\n\n" "${WALL[1]}" "${WALL[2]}" "$sp"
  for np in 1 2; do
    echo "## $np rank(s): timing breakdown of the shortening run (last run of the deck)"
    echo
    echo '```'
    awk '/MPI task timing breakdown/{b=$0; getline; n=""; while ((getline line) > 0 && line != "") n = n line "\n"; last = b "\n" n} END{printf "%s", last}' "$WORK/np$np/log.lammps"
    echo '```'
    echo
  done
} > "$RES/mpi$TAG.md"
cat "$RES/mpi$TAG.csv"
