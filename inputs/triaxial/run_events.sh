#!/bin/bash
# BONDGRAN - acoustic emission of the triaxial deck: runs in.triaxial with
# `-var events yes` at the given confining pressures (one sample, the deck's
# default seed, so the pressures differ only in confinement), analyses each
# catalogue with `bondgran-analyze events` against the axial strain, and draws the
# comparison (plot_events.py): b-value and event rate against eps1 / eps1(peak).
#   inputs/triaxial/run_events.sh [scale] [outdir] [pressures...]
#     scale      small (2,000 spheres, default; ~40 s a run on a quiet core) | full | test
#     outdir     default out/triaxial-events-<scale>
#     pressures  MPa, default 5 30
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
export PYTHONPATH="$ROOT/python${PYTHONPATH:+:$PYTHONPATH}"
SCALE="${1:-small}"
OUT="${2:-$ROOT/out/triaxial-events-$SCALE}"
shift $(( $# > 2 ? 2 : $# ))
PRESSURES=("${@:-5 30}")
[ $# -eq 0 ] && PRESSURES=(5 30)
LMP="${BONDGRAN_LMP:-$ROOT/build/lmp_bondgran}"
BGA="$ROOT/build/bondgran-analyze"
[ -x "$LMP" ] && [ -x "$BGA" ] || { echo "run_events.sh: build first (scripts/build.sh)" >&2; exit 2; }
mkdir -p "$OUT"
for p in "${PRESSURES[@]}"; do
  d="$OUT/p$p"
  mkdir -p "$d"
  start=$(date +%s)
  ( cd "$d" && "$LMP" -in "$HERE/in.triaxial" -echo none -var pconf "$p" -var scale "$SCALE" \
      -var events yes -var out triax > screen.txt )
  echo "run_events.sh: pconf $p MPa: $(( $(date +%s) - start )) s"
  "$BGA" events --record "$d/triax.txt" --column eps1 --stress-column q_MPa --out "$d/ae" \
    "$d/triax.events.txt"
done
/usr/bin/python3 "$HERE/plot_events.py" "$OUT" "${PRESSURES[@]}"
