#!/bin/bash
# Are two builds' deck results identical? Runs the triaxial test (scale test,
# pconf 5) and the sandbox (scale test) with the lmp_bondgran of each build and
# compares every output file byte for byte (the log files only in their thermo
# and result lines: timings differ).
#   bench/pair/identical.sh BUILD_A BUILD_B [WORKDIR]
# IDENTICAL_NP=N runs both decks on N MPI ranks (default 1).
# A build is a directory holding lmp_bondgran and its libbondgran.so (its
# RUNPATH may point elsewhere: LD_LIBRARY_PATH selects the one next to it).
# Exit status 0 when every file is identical. SPDX-License-Identifier: GPL-2.0-only
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
A="$(cd "$1" && pwd)"
B="$(cd "$2" && pwd)"
WORK="${3:-$ROOT/build/bench-pair/identical}"
rm -rf "$WORK"
mkdir -p "$WORK"
NP="${IDENTICAL_NP:-1}"
MPI=()
if [ "$NP" != 1 ]; then
  MPI=(mpirun -np "$NP" --oversubscribe --allow-run-as-root -x LD_LIBRARY_PATH -x OMP_NUM_THREADS=1)
fi
run() {    # run BUILD TAG
  local d="$WORK/$2"
  mkdir -p "$d/tri" "$d/sand"
  (cd "$d/tri" && LD_LIBRARY_PATH="$1" nice -n 10 "${MPI[@]}" "$1/lmp_bondgran" -in "$ROOT/inputs/triaxial/in.triaxial" \
    -var scale test -var pconf 5 -var out triax -echo none -screen none -log log.lammps)
  (cd "$d/sand" && LD_LIBRARY_PATH="$1" nice -n 10 "${MPI[@]}" "$1/lmp_bondgran" -in "$ROOT/inputs/sandbox/in.sandbox" \
    -var scale test -var out out -echo none -screen none -log log.lammps)
}
run "$A" a
run "$B" b
status=0
cd "$WORK/a"
while IFS= read -r f; do
  if [[ "$f" == */log.lammps ]]; then
    # thermo rows and printed results, without timings and paths
    grep -vE "Loop time|CPU|^(Pair|Neigh|Comm|Output|Modify|Other|Section|Nlocal|Nghost|Neighs|Total wall|Per MPI|---)|^ *[0-9.]+% " "$f" | grep -vE "^ *$|^(Total|Ave|Neighbor list|Dangerous|LAMMPS|OMP|  using|  \(|  [0-9]+ by)" > "$f.cmp" || true
    grep -vE "Loop time|CPU|^(Pair|Neigh|Comm|Output|Modify|Other|Section|Nlocal|Nghost|Neighs|Total wall|Per MPI|---)|^ *[0-9.]+% " "../b/$f" | grep -vE "^ *$|^(Total|Ave|Neighbor list|Dangerous|LAMMPS|OMP|  using|  \(|  [0-9]+ by)" > "../b/$f.cmp" || true
    f="$f.cmp"
  fi
  if cmp -s "$f" "../b/$f"; then
    echo "identical  $f"
  else
    echo "DIFFERENT  $f"
    status=1
  fi
done < <(find . -type f ! -name "*.cmp" | sort)
exit $status
