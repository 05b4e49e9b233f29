#!/bin/bash
# Configure and build BONDGRAN into build/ (runs setup first; idempotent).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SRC="$("$ROOT/scripts/setup.sh" | tail -1)"
JOBS="${BONDGRAN_JOBS:-$(nproc)}"
cmake -S "$ROOT" -B "$ROOT/build" -DLAMMPS_SOURCE_DIR="$SRC" ${BONDGRAN_CMAKE_ARGS:-} >&2
cmake --build "$ROOT/build" -j "$JOBS" >&2
