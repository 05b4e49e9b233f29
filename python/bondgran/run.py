# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""Run a deck: through the LAMMPS executable (bondgran.paths.lmp(), serially or
under mpirun), or in this process through Debian's lammps module (python3-lammps)
with the styles registered by bondgran.register.

    r = run("in.triaxial", cwd="out", variables={"scale": "test", "pconf": 5})
    r = run("in.sandbox", np=2, variables={"scale": "quick"})
    r = run_text("units si\\n...", cwd="work")     # a deck as text (written to in.deck)
    r = run_python("in.triaxial", cwd="out", variables={"scale": "test"})
    r.ok, r.wall, r.log_path, r.thermo()["Step"], r.loops()[-1]["time"]

Under mpirun the Open MPI settings of MPI_ENV are added to the environment (root
allowed, more ranks than cores allowed, one OpenMP thread per rank).
"""
import os
import re
import shutil
import subprocess
import tempfile
import time

from . import paths, readers

__all__ = ["Result", "MPI_ENV", "command", "run", "run_text", "run_python", "deck_text",
           "workdir", "cleanup"]

MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1", "OMP_NUM_THREADS": "1"}

RE_ERROR = re.compile(r"^ERROR.*$", re.M)


class Result:
    """A finished run: rc (exit status, 0 = success), out and err (the screen
    output and standard error; "" when not captured), cwd, log_path (None for
    `-log none`), wall (wall time, s), cpu (CPU time of the run's processes, s:
    user + system of the waited-for children, meaningful for one run at a time),
    cmd (the command line, [] for an in-process run)."""

    def __init__(self, rc, out, err, cwd, log_path=None, wall=0.0, cpu=0.0, cmd=()):
        self.rc, self.out, self.err, self.cwd = rc, out, err, cwd
        self.log_path, self.wall, self.cpu, self.cmd = log_path, wall, cpu, list(cmd)

    @property
    def ok(self):
        return self.rc == 0

    @property
    def log(self):
        """The text of the log file ("" if there is none)."""
        return readers.read_log(self.log_path) if self.log_path else ""

    def text(self):
        """The screen output, or the log when the screen was not captured."""
        return self.out or self.log

    def thermo(self, which=-1):
        """Thermo table number `which` (default: the last run) as {column: array}."""
        return readers.thermo(self.text(), which)

    def thermo_tables(self):
        return readers.thermo_tables(self.text())

    def loops(self):
        """The finished runs' loop times and timing breakdowns (readers.loops)."""
        return readers.loops(self.text())

    def error_message(self):
        """The last ERROR line of the output ("" if none)."""
        m = RE_ERROR.findall(self.out + self.err + ("" if self.out else self.log))
        return m[-1] if m else ""

    def check(self):
        """Raise RuntimeError with the end of the output unless the run succeeded."""
        if self.rc != 0:
            raise RuntimeError(f"LAMMPS failed (rc {self.rc}) in {self.cwd}: "
                               f"{' '.join(self.cmd)}\n{self.text()[-3000:]}\n{self.err[-2000:]}")
        return self


def command(deck, np=1, variables=None, args=(), log="log.lammps", screen=True, lmp=None,
            nice=None):
    """The command line that runs input file `deck`: [nice -n N] [mpirun -np NP ...]
    LMP -in DECK -echo none [-screen none] -log LOG [-var K V ...] ARGS."""
    cmd = [lmp or paths.lmp(), "-in", deck, "-echo", "none"]
    if not screen:
        cmd += ["-screen", "none"]
    cmd += ["-log", log or "none"]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    cmd += list(args)
    if np > 1:
        cmd = ["mpirun", "-np", str(np), "--oversubscribe", "--allow-run-as-root"] + cmd
    if nice is not None:
        cmd = ["nice", "-n", str(nice)] + cmd
    return cmd


def run(deck, cwd=None, np=1, variables=None, args=(), log="log.lammps", screen=True,
        timeout=None, env=None, lmp=None, nice=None, check=False):
    """Run input file `deck` in directory `cwd` (default: the current one) through
    the LAMMPS executable, on `np` MPI ranks. variables: {name: value} given as
    -var; args: further command-line arguments; log: the log file (relative to
    cwd; None: no log); screen=False: -screen none. env: extra environment.
    Returns a Result; check=True raises RuntimeError if LAMMPS failed."""
    cwd = os.path.abspath(cwd or os.getcwd())
    cmd = command(deck, np=np, variables=variables, args=args, log=log, screen=screen, lmp=lmp,
                  nice=nice)
    full_env = dict(os.environ)
    full_env.update(MPI_ENV)
    full_env.update(env or {})
    t0, c0 = time.time(), os.times()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout,
                       env=full_env)
    wall, c1 = time.time() - t0, os.times()
    cpu = (c1.children_user - c0.children_user) + (c1.children_system - c0.children_system)
    res = Result(p.returncode, p.stdout, p.stderr, cwd,
                 os.path.join(cwd, log) if log else None, wall, cpu, cmd)
    return res.check() if check else res


def deck_text(text):
    """A deck text as run: with `plugin load` first when BONDGRAN_PLUGIN is set."""
    plugin = paths.plugin()
    return (f"plugin load {plugin}\n" if plugin else "") + text


def run_text(text, cwd=None, name="deck", **kw):
    """Write deck `text` to in.deck in `cwd` (default: a fresh workdir(name)) and
    run it (keywords of run())."""
    cwd = cwd or workdir(name)
    with open(os.path.join(cwd, "in.deck"), "w") as f:
        f.write(deck_text(text))
    return run("in.deck", cwd=cwd, **kw)


def run_python(deck, cwd=None, variables=None, args=(), log="log.lammps"):
    """Run input file `deck` in this process: Debian's lammps module
    (python3-lammps, /usr/bin/python3), the BONDGRAN styles registered by
    bondgran.register, the screen off. One rank. Returns a Result whose thermo
    comes from the log; an error of LAMMPS gives rc 1 and the message in err."""
    from lammps import lammps
    from . import register
    cwd = os.path.abspath(cwd or os.getcwd())
    cmdargs = ["-echo", "none", "-screen", "none", "-log", log or "none"]
    for k, v in (variables or {}).items():
        cmdargs += ["-var", k, str(v)]
    cmdargs += list(args)
    old = os.getcwd()
    t0, c0 = time.time(), time.process_time()
    rc, err = 0, ""
    os.chdir(cwd)
    try:
        lmp = lammps(cmdargs=cmdargs)
        try:
            register(lmp)
            lmp.file(deck)
        except Exception as exc:    # LAMMPS errors arrive as Exception
            rc, err = 1, str(exc)
        finally:
            lmp.close()
    finally:
        os.chdir(old)
    return Result(rc, "", err, cwd, os.path.join(cwd, log) if log else None,
                  time.time() - t0, time.process_time() - c0)


def workdir(name, base=None):
    """A fresh directory NAME-XXXXXX under `base` (default: BUILD/work)."""
    base = base or paths.build("work")
    os.makedirs(base, exist_ok=True)
    return tempfile.mkdtemp(prefix=name + "-", dir=base)


def cleanup(d):
    """Remove work directory d, unless BONDGRAN_KEEP_WORK=1."""
    if os.environ.get("BONDGRAN_KEEP_WORK") != "1":
        shutil.rmtree(d, ignore_errors=True)
