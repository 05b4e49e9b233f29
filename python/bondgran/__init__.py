# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""BONDGRAN from Python (doc/python.md).

Register the BONDGRAN styles into a running LAMMPS instance (Debian's
python3-lammps, run with /usr/bin/python3):

    from lammps import lammps
    import bondgran
    lmp = lammps()
    bondgran.register(lmp)
    lmp.file("in.mydeck")

The shared library is $BONDGRAN_LIBRARY, else libbondgran.so in the build
directory ($BONDGRAN_BUILD, default build/ of the source tree this package lives
in), else the name alone, looked up on the system library path (bondgran.paths).

The modules (imported on demand: `from bondgran import run, readers`):
    paths      where the source tree, the build, lmp_bondgran, bondgran-analyze and
               libbondgran.so are (one set of environment variables)
    run        run a deck through lmp_bondgran (serial or mpirun) or in this process
    readers    LAMMPS logs and thermo, dumps, the fracture log, the decks' records
    triaxial   the triaxial analysis: E, Poisson's ratio, peak, Mohr-Coulomb fit
    testing    unittest support for LAMMPS-level tests of decks
    stability, bench, yade
               what the benchmarks and their tests share (bench/)
"""
import ctypes

from . import paths

__all__ = ["register", "library_path"]

_lib = None


def library_path():
    """The libbondgran.so that register() loads (bondgran.paths.library())."""
    return paths.library()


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


def _handle_of(lmp):
    """The LAMMPS_NS::LAMMPS pointer of a lammps.lammps object or of its handle
    (lmp.lmp, a ctypes.c_void_p); anything else is refused: a wrong pointer would
    crash the process inside the library."""
    handle = lmp
    if hasattr(lmp, "lmp") and hasattr(lmp, "command"):
        handle = lmp.lmp
        if handle is None or (isinstance(handle, ctypes.c_void_p) and not handle.value):
            raise ValueError("bondgran.register: this lammps instance is closed")
        if not isinstance(handle, ctypes.c_void_p):
            raise TypeError("bondgran.register: lmp.lmp is %r, not a LAMMPS handle (c_void_p)"
                            % (handle,))
        return handle
    if isinstance(handle, ctypes.c_void_p):
        if not handle.value:
            raise ValueError("bondgran.register: null LAMMPS handle")
        # only the handle of a live lammps object: a stray pointer cannot be checked
        # in C without crashing
        import gc
        for obj in gc.get_objects():
            try:
                inner = getattr(obj, "lmp", None) if hasattr(obj, "command") else None
            except Exception:
                continue
            if isinstance(inner, ctypes.c_void_p) and inner.value == handle.value:
                return handle
        raise ValueError("bondgran.register: %r is not the handle of an open lammps instance "
                         "of this process" % (handle,))
    raise TypeError("bondgran.register expects a lammps.lammps object or its handle "
                    "(lmp.lmp), got %s %r" % (type(lmp).__name__, lmp))


def register(lmp):
    """Register pair bondgran, bondgran/create and the BONDGRAN fixes into `lmp`
    (a lammps.lammps object or its handle lmp.lmp). The styles survive `clear`
    (they are registered again after it, see doc/reliability.md)."""
    handle = _handle_of(lmp)
    status = _load().bondgran_register(handle)
    if status != 0:
        raise RuntimeError("bondgran.register failed (status %d)" % status)
    return lmp
