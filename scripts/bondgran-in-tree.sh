#!/bin/bash
# Add the BONDGRAN package to a LAMMPS source tree (see doc/modern_lammps.md).
# SPDX-License-Identifier: GPL-2.0-only
#
#   scripts/bondgran-in-tree.sh <lammps>        (<lammps> = the dir with src/ and cmake/)
#
# 1. copies src/BONDGRAN to <lammps>/src/BONDGRAN, leaving out the files that another
#    package of that LAMMPS has too (src/BONDGRAN/Install.sh host-files: fix
#    damping/cundall in GRANULAR of newer versions, same style, class and file names),
#    so that -D PKG_GRANULAR=on and -D PKG_BONDGRAN=on link together;
# 2. adds BONDGRAN to the STANDARD_PACKAGES list of <lammps>/cmake/CMakeLists.txt, which
#    is how LAMMPS's CMake build knows its packages (creates option PKG_BONDGRAN).
# Idempotent. Afterwards:
#   CMake: cmake -S <lammps>/cmake -B build -D PKG_BONDGRAN=on [-D PKG_GRANULAR=on ...]
#   make:  cd <lammps>/src && make yes-bondgran && make mpi
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LMP="${1:?usage: $0 <lammps source dir (with src/ and cmake/)>}"
LMP="$(cd "$LMP" && pwd)"
[ -f "$LMP/src/version.h" ] || { echo "$LMP/src/version.h not found" >&2; exit 1; }

DEST="$LMP/src/BONDGRAN"
mkdir -p "$DEST"
cp -p "$ROOT"/src/BONDGRAN/* "$DEST/"
# the package's own installer knows which files the host has
for name in $(cd "$DEST" && sh ./Install.sh host-files); do
  rm -f "$DEST/$name"
  echo "  (left out $name: this LAMMPS has its own; enable the package that has it)"
done
echo "copied BONDGRAN into $DEST"

CML="$LMP/cmake/CMakeLists.txt"
if [ -f "$CML" ]; then
  if grep -q '^  BONDGRAN$' "$CML"; then
    echo "BONDGRAN already in STANDARD_PACKAGES of $CML"
  else
    # insert after the opening line of the list
    sed -i 's/^set(STANDARD_PACKAGES$/&\n  BONDGRAN/' "$CML"
    grep -q '^  BONDGRAN$' "$CML" || { echo "could not edit STANDARD_PACKAGES in $CML" >&2; exit 1; }
    echo "added BONDGRAN to STANDARD_PACKAGES in $CML (option PKG_BONDGRAN)"
  fi
fi
