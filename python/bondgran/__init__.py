# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""Register the BONDGRAN styles into a running LAMMPS instance.

    from lammps import lammps
    import bondgran
    lmp = lammps()
    bondgran.register(lmp)
    lmp.file("in.mydeck")

The shared library is looked up in $BONDGRAN_LIBRARY, then in build/ of the
source tree this package lives in, then on the system library path.
"""
import ctypes
import os

__all__ = ["register", "library_path"]

_lib = None


def library_path():
    env = os.environ.get("BONDGRAN_LIBRARY")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    cand = os.path.join(here, "..", "..", "build", "libbondgran.so")
    if os.path.exists(cand):
        return os.path.normpath(cand)
    return "libbondgran.so"


def _load():
    global _lib
    if _lib is None:
        path = library_path()
        try:
            _lib = ctypes.CDLL(path, mode=ctypes.RTLD_GLOBAL)
        except OSError as exc:
            raise RuntimeError(
                "bondgran: cannot load %s (%s); build it with cmake or set BONDGRAN_LIBRARY"
                % (path, exc)) from exc
        _lib.bondgran_register.argtypes = [ctypes.c_void_p]
        _lib.bondgran_register.restype = ctypes.c_int
    return _lib


def register(lmp):
    """Register pair bondgran, bondgran/create and the BONDGRAN fixes into `lmp`
    (a lammps.lammps object or its raw handle)."""
    handle = getattr(lmp, "lmp", lmp)
    if handle is None:
        raise ValueError("bondgran.register: LAMMPS instance is not open")
    status = _load().bondgran_register(handle)
    if status != 0:
        raise RuntimeError("bondgran.register failed (status %d)" % status)
    return lmp
