#!/bin/bash
# The test command: installs what is needed, builds, runs every test (ctest).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/build.sh"
cd "$ROOT/build"
ctest --output-on-failure -j "${BONDGRAN_TEST_JOBS:-2}" "$@"
