# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""Where things are: the source tree, the build directory, the LAMMPS executable,
bondgran-analyze and libbondgran.so. One place, one set of environment variables,
read at every call (a script may set them after importing bondgran):

    BONDGRAN_SOURCE   the source tree            (default: the tree holding this package)
    BONDGRAN_BUILD    the build directory        (default: SOURCE/build)
    BONDGRAN_LMP      the LAMMPS executable      (default: BUILD/lmp_bondgran)
    BONDGRAN_PLUGIN   bondgranplugin.so, loaded by `plugin load` at the top of every
                      deck text run through bondgran.run (default: none; for an
                      executable with the PLUGIN package, e.g. a modern LAMMPS)
    BONDGRAN_ANALYZE  bondgran-analyze           (default: BUILD/bondgran-analyze)
    BONDGRAN_LIBRARY  libbondgran.so for bondgran.register (default: BUILD/libbondgran.so
                      if it exists, else the name alone, found on the library path)

For LAMMPS 4Feb2025 (tests/modern-lammps.sh, doc/modern_lammps.md):

    BONDGRAN_MODERN_CACHE  its LAMMPS build (default /var/cache/bondgran/lammps-20250204)
    BONDGRAN_MODERN_BUILD  the plugin's build directory (default SOURCE/build-modern)

modern_lmp() is BONDGRAN_LMP or MODERN_CACHE/build/lmp, modern_plugin() is
BONDGRAN_PLUGIN or MODERN_BUILD/bondgranplugin.so.
"""
import os

__all__ = ["source", "build", "lmp", "plugin", "analyze", "library", "modern_build",
           "modern_lmp", "modern_plugin"]


def _env(name):
    return os.environ.get(name) or None


def source(*parts):
    """The source tree (joined with `parts`)."""
    root = _env("BONDGRAN_SOURCE") or os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                   "..", "..")
    return os.path.normpath(os.path.join(os.path.abspath(root), *parts))


def build(*parts):
    """The build directory (joined with `parts`)."""
    root = _env("BONDGRAN_BUILD") or source("build")
    return os.path.normpath(os.path.join(os.path.abspath(root), *parts))


def lmp():
    """The LAMMPS executable that runs the decks."""
    return _env("BONDGRAN_LMP") or build("lmp_bondgran")


def plugin():
    """bondgranplugin.so to `plugin load` before a deck text, or "" (none)."""
    return _env("BONDGRAN_PLUGIN") or ""


def analyze():
    """The bondgran-analyze executable."""
    return _env("BONDGRAN_ANALYZE") or build("bondgran-analyze")


def library():
    """libbondgran.so, the library bondgran.register loads."""
    env = _env("BONDGRAN_LIBRARY")
    if env:
        return env
    cand = build("libbondgran.so")
    return cand if os.path.exists(cand) else "libbondgran.so"


def modern_build(*parts):
    """The build directory of bondgranplugin.so for LAMMPS 4Feb2025 (joined with `parts`)."""
    root = _env("BONDGRAN_MODERN_BUILD") or source("build-modern")
    return os.path.normpath(os.path.join(os.path.abspath(root), *parts))


def modern_lmp():
    """The LAMMPS 4Feb2025 executable of tests/modern-lammps.sh."""
    cache = _env("BONDGRAN_MODERN_CACHE") or "/var/cache/bondgran/lammps-20250204"
    return _env("BONDGRAN_LMP") or os.path.join(cache, "build", "lmp")


def modern_plugin():
    """bondgranplugin.so built for LAMMPS 4Feb2025."""
    return plugin() or modern_build("bondgranplugin.so")
