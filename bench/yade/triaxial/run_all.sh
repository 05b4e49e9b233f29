#!/bin/bash
# BONDGRAN same-state triaxial comparison with YADE JCFpm: the runs and the report
# committed in bench/results/yade_triaxial.{md,csv,png}. One simulation at a time
# (the wall time of each run is in the report). Runs go to build/yade-triax/src-<last src commit>/,
# so after a change of the pair style (committed) everything is run again.
#   bench/yade/triaxial/run_all.sh ["label of the report, e.g. after the fix"]
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
# this clone's bondgran package (python/bondgran) for the Python scripts below
export PYTHONPATH="$PWD/../../../python${PYTHONPATH:+:$PYTHONPATH}"
label="${1:-}"
cmd='bench/yade/triaxial/run_all.sh'
/usr/bin/python3 run_triax.py --scale full --seeds 1187 --pconf 5
# (the full scale at 30 MPa too: --pconf 5,30 above)
/usr/bin/python3 run_triax.py --scale small --seeds 1187,2291,3371 --pconf 5,30
/usr/bin/python3 compare_triax.py --label "$label" --command "Command: \`$cmd\`."
