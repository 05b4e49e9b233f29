#!/bin/bash
# BONDGRAN setup: installs the Debian packages the build and tests need and, unless
# LAMMPS_SOURCE_DIR is given, fetches the src/ tree of exactly the installed LAMMPS
# from Debian's source package into .cache/ (ignored by git).
# Idempotent: when everything is present it only checks and returns.
# Prints, as its last line, the LAMMPS src directory to use.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
CACHE="${BONDGRAN_CACHE:-$ROOT/.cache}"

PKGS=(build-essential cmake lammps liblammps-dev python3-lammps python3-numpy
      python3-matplotlib libopenmpi-dev openmpi-bin libeigen3-dev libcgal-dev
      libgtest-dev googletest zlib1g-dev dpkg-dev xz-utils libtbb-dev
      python3-vtk9)    # python3-vtk9: the section figures read the .vtu cells; VTK reader test
# YADE (the study's own code) for the same-state comparison test
# (lammps_yade_triaxial, skipped without it); BONDGRAN_NO_YADE=1 leaves it out
if [ "${BONDGRAN_NO_YADE:-0}" != 1 ]; then PKGS+=(yade); fi

log() { echo "[setup] $*" >&2; }

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >&2
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# the bondgran Python package (python/bondgran) for Debian's python: bondgran.pth in
# its site directory puts this clone's python/ on the path, an editable install
# (doc/python.md). The last clone to run setup is the one found; ctest and the
# shell drivers set PYTHONPATH to their own. BONDGRAN_NO_PTH=1 leaves it alone.
if [ "${BONDGRAN_NO_PTH:-0}" != 1 ]; then
  SITE="$(/usr/bin/python3 -c 'import site; print(site.getsitepackages()[0])')"
  if [ "$(cat "$SITE/bondgran.pth" 2>/dev/null)" != "$ROOT/python" ]; then
    if mkdir -p "$SITE" 2>/dev/null && { echo "$ROOT/python" > "$SITE/bondgran.pth"; } 2>/dev/null; then
      log "bondgran.pth in $SITE: $ROOT/python"
    else
      log "cannot write $SITE/bondgran.pth: set PYTHONPATH=$ROOT/python to import bondgran"
    fi
  fi
fi

# Installed LAMMPS version, as Debian names it (strip a binNMU suffix "+bN" for the source).
BINVER="$(dpkg-query -W -f='${Version}' liblammps-dev)"
SRCVER="$(dpkg-query -W -f='${source:Version}' liblammps-dev)"
LIBVER="$(sed -n 's/.*PACKAGE_VERSION "\([0-9]*\)".*/\1/p' \
          /usr/lib/*/cmake/LAMMPS/LAMMPSConfigVersion.cmake | head -1)"

# version.h "29 Sep 2021" -> 20210929 (the build's own parser, cmake/LammpsVersion.cmake)
version_h_number() {
  cmake -D LAMMPS_SOURCE_DIR="$1" -P "$ROOT/cmake/LammpsVersion.cmake" 2>/dev/null || echo ""
}

if [ -n "${LAMMPS_SOURCE_DIR:-}" ]; then
  SRC="$LAMMPS_SOURCE_DIR"
else
  DEST="$CACHE/lammps-src/$SRCVER"
  SRC="$(ls -d "$DEST"/lammps-*/src 2>/dev/null | head -1 || true)"
  if [ -z "$SRC" ] || [ ! -f "$SRC/fix_neigh_history.h" ]; then
    log "fetching Debian source package lammps=$SRCVER into $DEST"
    # deb-src entries derived from the existing apt sources
    if ! apt-get source --print-uris -qq "lammps=$SRCVER" >/dev/null 2>&1; then
      for f in /etc/apt/sources.list.d/*.sources; do
        case "$f" in *bondgran-src.sources) continue;; esac
        grep -q '^Types:.*deb' "$f" || continue
        sed -e 's/^Types:.*/Types: deb-src/' "$f"
        echo
      done > /etc/apt/sources.list.d/bondgran-src.sources
      if [ -f /etc/apt/sources.list ]; then
        sed -n 's/^deb \(.*\)/deb-src \1/p' /etc/apt/sources.list > /etc/apt/sources.list.d/bondgran-src.list
      fi
      apt-get update -qq >&2
    fi
    mkdir -p "$DEST"
    ( cd "$DEST" && apt-get source -qq --download-only "lammps=$SRCVER" >&2 )
    ORIG="$(ls "$DEST"/lammps_*.orig.tar.* | head -1)"
    ( cd "$DEST" && tar -xf "$ORIG" --wildcards '*/src/*' )
    SRC="$(ls -d "$DEST"/lammps-*/src | head -1)"
  fi
fi

HDRVER="$(version_h_number "$SRC")"
if [ -z "$HDRVER" ]; then
  log "ERROR: $SRC/version.h not found or unreadable: not a LAMMPS src/ tree"
  exit 1
fi
if [ "$HDRVER" != "$LIBVER" ]; then
  log "ERROR: installed LAMMPS ($BINVER, library version $LIBVER) and headers in $SRC (version $HDRVER) differ."
  log "       Point LAMMPS_SOURCE_DIR at the src/ of the installed version, or unset it to fetch it."
  exit 1
fi
for h in fix_neigh_history.h neigh_request.h fmt/format.h; do
  [ -f "$SRC/$h" ] || { log "ERROR: $SRC lacks $h"; exit 1; }
done
log "LAMMPS $BINVER (version $LIBVER), headers: $SRC"
echo "$SRC"
