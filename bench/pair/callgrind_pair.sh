#!/bin/bash
# Instruction counts (valgrind callgrind) of the pair compute() of bondgran and
# gran/hooke/history on the benchmark packing (bench/pair/cost.lmp): the
# measured run only (the warm-up run is split off by --dump-before on the
# second Verlet::setup), inclusive of everything compute() calls. Repeatable on
# a shared machine, unlike wall times.
#   bench/pair/callgrind_pair.sh [N] [STEPS]     (default 5000 atoms, 400 steps)
# Environment: BONDGRAN_BUILD (default build/), the build whose lmp_bondgran runs;
# STYLES (default "hooke bondgran"), LOADS (default "rest load").
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
BUILD="$(cd "${BONDGRAN_BUILD:-$ROOT/build}" && pwd)"
N="${1:-5000}"
STEPS="${2:-400}"
WORK="$BUILD/bench-pair/callgrind"
mkdir -p "$WORK"
cd "$WORK"
RESTART="$BUILD/bench-pair/packing-$N.restart"
if [ ! -f "$RESTART" ]; then
  "$BUILD/lmp_bondgran" -echo none -screen none -log packing.log -in "$HERE/packing.lmp" -var N "$N"
  mv packing.restart "$RESTART"
fi
printf "%-6s %-10s %16s\n" load style "Ir(compute)"
for load in ${LOADS:-rest load}; do
  for style in ${STYLES:-hooke bondgran}; do
    case $style in
      hooke) fn='LAMMPS_NS::PairGranHookeHistory::compute(int, int)' ;;
      bondgran) fn='LAMMPS_NS::PairBondgran::compute(int, int)' ;;
    esac
    rm -f cg.$style.$load.out*
    valgrind --tool=callgrind --callgrind-out-file=cg.$style.$load.out \
      --toggle-collect="$fn" --dump-before='LAMMPS_NS::Verlet::setup(int)' \
      "$BUILD/lmp_bondgran" -echo none -screen none -log log.$style.$load \
      -in "$HERE/cost.lmp" -var restart "$RESTART" -var STYLE $style -var LOAD $load \
      -var nsteps "$STEPS" > /dev/null 2> cg.$style.$load.err
    # the final dump (no numeric suffix) holds the measured run
    last=cg.$style.$load.out
    ir=$(callgrind_annotate "$last" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
    printf "%-6s %-10s %16s   %s\n" $load $style "$ir" "$last"
  done
done
