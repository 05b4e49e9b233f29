#!/bin/bash
# BONDGRAN against a modern LAMMPS (Debian trixie's lammps 20250204).
# SPDX-License-Identifier: GPL-2.0-only
#
# 1. fetch Debian trixie's source package lammps (20250204) into a cache dir
#    outside the repository (deb-src entries derived from the existing apt sources),
# 2. build a minimal LAMMPS from it ONCE (MPI, PLUGIN, GRANULAR, BPM, EXTRA-FIX,
#    shared library, Release) and reuse that build afterwards,
# 3. build bondgranplugin.so against it (build-modern/ in the repository, ignored by git),
# 4. run the LAMMPS-level regression tests through `lmp` + `plugin load`.
#
# Usage: tests/modern-lammps.sh [--lammps-only | --if-cached] [test_name ...]
#   --lammps-only   stop after step 2 (e.g. to warm the cache in the background)
#   --if-cached     exit 77 (skipped) unless the LAMMPS build is already cached (ctest)
#   test_name       run only these tests/lammps/test_<name>.py (default: core, fixes, decks)
# Environment:
#   BONDGRAN_MODERN_CACHE  cache dir (default /var/cache/bondgran/lammps-20250204)
#   BONDGRAN_MODERN_BUILD  build dir of the plugin (default build-modern/ in the repository)
#   BONDGRAN_JOBS          parallel build jobs (default 2); the build runs under nice -n 19
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
UPSTREAM=20250204
CACHE="${BONDGRAN_MODERN_CACHE:-/var/cache/bondgran/lammps-$UPSTREAM}"
JOBS="${BONDGRAN_JOBS:-2}"
SRCLIST=/etc/apt/sources.list.d/bondgran-trixie-src.sources
PYTHON=/usr/bin/python3

log() { echo "[modern-lammps] $(date +%T) $*" >&2; }

LAMMPS_ONLY=0
IF_CACHED=0
TESTS=()
for a in "$@"; do
  case "$a" in
    --lammps-only) LAMMPS_ONLY=1 ;;
    --if-cached) IF_CACHED=1 ;;
    *) TESTS+=("$a") ;;
  esac
done

LMPBUILD="$CACHE/build"
if [ "$IF_CACHED" = 1 ] && [ ! -f "$LMPBUILD/.bondgran-complete" ]; then
  log "no cached LAMMPS build in $LMPBUILD: skipped (run tests/modern-lammps.sh once)"
  exit 77
fi
mkdir -p "$CACHE"

# ------------------------------------------------------------------ 1. source
fetch_source() {
  if ls -d "$CACHE"/src/lammps-*/src/version.h >/dev/null 2>&1; then
    return
  fi
  if [ ! -f "$SRCLIST" ]; then
    log "writing $SRCLIST (deb-src, trixie) from /etc/apt/sources.list.d/debian.sources"
    # keep the first stanza (the main archive), turn it into a trixie deb-src entry
    awk 'BEGIN{RS=""; ORS="\n\n"} NR==1' /etc/apt/sources.list.d/debian.sources |
      sed -e 's/^Types:.*/Types: deb-src/' -e 's/^Suites:.*/Suites: trixie/' > "$SRCLIST"
  fi
  if ! apt-cache showsrc lammps 2>/dev/null | grep -q "^Version: $UPSTREAM"; then
    log "apt-get update"
    apt-get update -qq >&2
  fi
  local ver
  ver="$(apt-cache showsrc lammps | sed -n "s/^Version: \($UPSTREAM[^ ]*\)$/\1/p" | sort -V | tail -1)"
  [ -n "$ver" ] || { log "ERROR: no lammps source package $UPSTREAM* in the apt sources"; exit 1; }
  log "source package lammps=$ver"
  echo "$ver" > "$CACHE/debian-version"
  mkdir -p "$CACHE/dl" "$CACHE/src"
  rm -rf "$CACHE/src"/lammps-*
  if ( cd "$CACHE/dl" && apt-get source -qq --download-only "lammps=$ver" >&2 ); then
    log "unpacking (dpkg-source -x, Debian patches applied)"
    ( cd "$CACHE/src" && dpkg-source -x --no-check "$CACHE"/dl/lammps_*.dsc >&2 )
  else
    # Some mirrors/proxies serve the tarballs but not the .dsc: fetch the tarballs with
    # apt's own downloader, checked against the SHA256 sums of the (signed) Sources index.
    log "apt-get source failed; fetching the tarballs with apt-helper (hash-checked)"
    apt-get source --print-uris -qq "lammps=$ver" | grep -v '\.dsc' |
      while read -r uri name _size hash; do
        uri="${uri//\'/}"
        [ -f "$CACHE/dl/$name" ] || /usr/lib/apt/apt-helper download-file "$uri" "$CACHE/dl/$name" "$hash" >&2
        echo "${hash#SHA256:}  $CACHE/dl/$name" | sha256sum -c --quiet - >&2
      done
    log "unpacking orig + debian tarballs, applying debian/patches"
    local orig dir
    orig="$(ls "$CACHE"/dl/lammps_*.orig.tar.* | head -1)"
    tar -C "$CACHE/src" -xf "$orig"
    dir="$(ls -d "$CACHE"/src/lammps-*/ | head -1)"
    tar -C "$dir" -xf "$(ls "$CACHE"/dl/lammps_*.debian.tar.* | head -1)"
    if [ -f "$dir/debian/patches/series" ]; then
      grep -v '^\s*#' "$dir/debian/patches/series" | while read -r pt _; do
        [ -n "$pt" ] && patch -d "$dir" -p1 -s -N < "$dir/debian/patches/$pt" >&2
      done
    fi
  fi
}

# ------------------------------------------------------------ 2. LAMMPS build
build_lammps() {
  if [ -x "$LMPBUILD/lmp" ] && [ -f "$LMPBUILD/.bondgran-complete" ]; then
    log "reusing LAMMPS build in $LMPBUILD ($(cat "$CACHE/build-time" 2>/dev/null || echo '?') s build)"
    return
  fi
  local src t0 t1
  src="$(ls -d "$CACHE"/src/lammps-*/ | head -1)"
  log "configuring LAMMPS $src -> $LMPBUILD"
  t0=$(date +%s)
  cmake -S "$src/cmake" -B "$LMPBUILD" \
    -D CMAKE_BUILD_TYPE=Release -D BUILD_SHARED_LIBS=on -D BUILD_MPI=on -D BUILD_OMP=off \
    -D BUILD_TOOLS=off -D BUILD_LAMMPS_SHELL=off -D BUILD_DOC=off \
    -D WITH_JPEG=off -D WITH_PNG=off -D WITH_FFMPEG=off -D WITH_GZIP=off \
    -D PKG_PLUGIN=on -D PKG_GRANULAR=on -D PKG_BPM=on -D PKG_EXTRA-FIX=on \
    -D CMAKE_INSTALL_PREFIX="$CACHE/install" >"$CACHE/configure.log" 2>&1 \
    || { tail -30 "$CACHE/configure.log" >&2; exit 1; }
  log "building LAMMPS (nice -n 19, -j$JOBS); log: $CACHE/build.log"
  nice -n 19 cmake --build "$LMPBUILD" -j "$JOBS" >"$CACHE/build.log" 2>&1 \
    || { tail -30 "$CACHE/build.log" >&2; exit 1; }
  t1=$(date +%s)
  echo $((t1 - t0)) > "$CACHE/build-time"
  touch "$LMPBUILD/.bondgran-complete"
  log "LAMMPS built in $((t1 - t0)) s"
}

fetch_source
build_lammps
[ "$LAMMPS_ONLY" = 1 ] && exit 0

LMPSRC="$(ls -d "$CACHE"/src/lammps-*/src | head -1)"
LMP="$LMPBUILD/lmp"
LMPHELP="$("$LMP" -h)"    # (not piped into grep -q: SIGPIPE + pipefail)
grep -qw PLUGIN <<<"$LMPHELP" || { log "ERROR: $LMP lacks the PLUGIN package"; exit 1; }

# ------------------------------------------------------------ 3. the plugin
PBUILD="${BONDGRAN_MODERN_BUILD:-$ROOT/build-modern}"
log "building bondgranplugin.so against $LMPSRC -> $PBUILD"
cmake -S "$ROOT" -B "$PBUILD" -D LAMMPS_SOURCE_DIR="$LMPSRC" -D CMAKE_BUILD_TYPE=Release \
  -D BONDGRAN_PLUGIN=ON -D BONDGRAN_BUILD_ANALYSIS=OFF -D BONDGRAN_BUILD_TESTS=OFF >&2
cmake --build "$PBUILD" --target bondgranplugin -j "$JOBS" >&2
PLUGIN="$PBUILD/bondgranplugin.so"
[ -f "$PLUGIN" ] || { log "ERROR: $PLUGIN not built"; exit 1; }

# --------------------------------------------------------------- 4. the tests
export BONDGRAN_LMP="$LMP" BONDGRAN_PLUGIN="$PLUGIN"
export BONDGRAN_BUILD="$PBUILD" BONDGRAN_SOURCE="$ROOT"
export PYTHONPATH="$ROOT/python"
export LD_LIBRARY_PATH="$LMPBUILD${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

# LAMMPS versions with their own fix damping/cundall (GRANULAR) keep it: the plugin does
# not load BONDGRAN's, so the tests of BONDGRAN's fix (test_damping) do not apply
HOST_DAMPING=0
if grep -qw "damping/cundall" <<<"$LMPHELP"; then
  HOST_DAMPING=1
fi
if [ ${#TESTS[@]} -eq 0 ]; then
  for t in "$ROOT"/tests/lammps/test_*.py; do
    n="$(basename "$t" .py)"
    n="${n#test_}"
    if [ "$n" = damping ] && [ "$HOST_DAMPING" = 1 ]; then
      log "skipping test_damping: this LAMMPS has its own fix damping/cundall (GRANULAR)"
      continue
    fi
    TESTS+=("$n")
  done
fi
fail=0
for n in "${TESTS[@]}"; do
  t="$ROOT/tests/lammps/test_$n.py"
  [ -f "$t" ] || { log "no such test: $t"; fail=1; continue; }
  log "test $n"
  if ( cd "$PBUILD" && "$PYTHON" "$t" ); then
    log "PASS $n"
  else
    log "FAIL $n"; fail=1
  fi
done
[ "$fail" = 0 ] && log "all tests passed under LAMMPS $UPSTREAM" || log "some tests FAILED"
exit "$fail"
