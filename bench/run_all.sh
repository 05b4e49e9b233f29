#!/bin/bash
# BONDGRAN: run every benchmark and collect the headline figures.
#   bench/run_all.sh            (needs a build: scripts/build.sh)
# Results: bench/results/*.csv, *.md, *.png and bench/results/summary.csv.
# Timings are ratios against a baseline run in the same script, medians of
# repeats; run on a quiet machine for meaningful wall times.
# SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# this clone's bondgran package (python/bondgran) for the Python scripts below
export PYTHONPATH="$PWD/python${PYTHONPATH:+:$PYTHONPATH}"
run() { echo "== $*"; "$@"; }
run /usr/bin/python3 bench/pair/bench_pair.py
run /usr/bin/python3 bench/fracture/bench.py
run /usr/bin/python3 bench/features/bench_features.py
run bash bench/analysis/run.sh
if [ -f bench/stability/run_stability.py ]; then
  run /usr/bin/python3 bench/stability/run_stability.py
fi
if [ -d /var/cache/bondgran/lammps-20250204 ]; then
  run /usr/bin/python3 bench/bpm/bench_bpm.py
else
  echo "== bench/bpm skipped: needs the LAMMPS 4Feb2025 build of tests/modern-lammps.sh --lammps-only"
fi
if command -v yade >/dev/null 2>&1; then
  run /usr/bin/python3 bench/yade/bench_yade.py
else
  echo "== bench/yade skipped: needs YADE (apt-get install yade)"
fi
run /usr/bin/python3 bench/walls/bench_walls.py --repeats 3
run bash bench/mpi/run_mpi.sh quick
run /usr/bin/python3 bench/pareto/run_pareto.py all
run bash bench/paper/run_paper.sh
run /usr/bin/python3 bench/summarize.py
