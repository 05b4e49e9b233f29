#!/bin/bash
# BONDGRAN: instruction counts (valgrind callgrind) of the sandbox deck's fixes,
# a baseline build against this one, on the same deck: deterministic, so usable
# on a shared machine where wall-clock timings are not.
#   bench/modify/run_callgrind.sh BASELINE_BUILD_DIR [scale] [extra lmp args]
# BASELINE_BUILD_DIR holds lmp_bondgran and libbondgran.so of the baseline (copy
# them before rebuilding). Prints the program total and the rows of the fixes
# and the pair style for both builds.
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BASE="$1"; SCALE="${2:-test}"; shift $(( $# >= 2 ? 2 : 1 ))
WORK="$ROOT/build/bench-modify"
mkdir -p "$WORK"
for v in base new; do
  if [ $v = base ]; then B="$BASE"; else B="$ROOT/build"; fi
  rm -rf "$WORK/$v"
  LD_LIBRARY_PATH="$B" valgrind --tool=callgrind --callgrind-out-file="$WORK/cg.$v" \
    "$B/lmp_bondgran" -in "$ROOT/inputs/sandbox/in.sandbox" -var scale "$SCALE" \
    -var out "$WORK/$v" -log "$WORK/$v.log" -echo none -screen none "$@" > /dev/null 2>&1
  echo "== $v ($B)"
  callgrind_annotate "$WORK/cg.$v" 2>/dev/null |
    grep -E "PROGRAM TOTALS|FixDamping|FixWall|FixNVESphere|FixGravity|PairBondgran::eval|shear_increment|NPair|FixNeighHistory" |
    sed 's/\[[^]]*\]//' | head -14
done
