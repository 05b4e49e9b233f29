# BONDGRAN test helpers (run with Debian's /usr/bin/python3)
# SPDX-License-Identifier: GPL-2.0-only
"""Helpers for the LAMMPS-level tests: run decks through build/lmp_bondgran
(serial or mpirun), or through Python's lammps module with bondgran.register,
and read back thermo output, dumps and logs."""
import os
import re
import shutil
import subprocess
import tempfile
import unittest

BUILD = os.environ.get("BONDGRAN_BUILD") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "build")
BUILD = os.path.abspath(BUILD)
SOURCE = os.path.abspath(os.environ.get("BONDGRAN_SOURCE") or os.path.join(BUILD, ".."))
# BONDGRAN_LMP: another LAMMPS executable (e.g. a modern lmp with the PLUGIN package);
# BONDGRAN_PLUGIN: bondgranplugin.so, loaded by `plugin load` at the top of every deck
LMP = os.environ.get("BONDGRAN_LMP") or os.path.join(BUILD, "lmp_bondgran")
PLUGIN = os.environ.get("BONDGRAN_PLUGIN", "")

MPIENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
          "OMPI_MCA_rmaps_base_oversubscribe": "1", "OMP_NUM_THREADS": "1"}


class Run:
    def __init__(self, rc, out, err, cwd):
        self.rc, self.out, self.err, self.cwd = rc, out, err, cwd

    @property
    def log(self):
        p = os.path.join(self.cwd, "log.lammps")
        return open(p).read() if os.path.exists(p) else ""

    def thermo(self, which=-1):
        """Thermo table number `which` (default: last run) as dict of column -> list."""
        return parse_thermo(self.out, which)

    def error_message(self):
        m = re.findall(r"^ERROR.*$", self.out + self.err, re.M)
        return m[-1] if m else ""


def workdir(name):
    base = os.path.join(BUILD, "tests-work")
    os.makedirs(base, exist_ok=True)
    d = tempfile.mkdtemp(prefix=name + "-", dir=base)
    return d


def deck_text(deck):
    """The deck as run: prefixed by `plugin load` when BONDGRAN_PLUGIN is set."""
    return (f"plugin load {PLUGIN}\n" if PLUGIN else "") + deck


def run_lmp(deck, np=1, cwd=None, variables=None, extra_args=(), timeout=600, name="deck"):
    """Write `deck` (text) to in.deck in a fresh work dir and run it."""
    cwd = cwd or workdir(name)
    with open(os.path.join(cwd, "in.deck"), "w") as f:
        f.write(deck_text(deck))
    cmd = [LMP, "-in", "in.deck", "-echo", "none"]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    cmd += list(extra_args)
    if np > 1:
        cmd = ["mpirun", "-np", str(np), "--oversubscribe", "--allow-run-as-root"] + cmd
    env = dict(os.environ)
    env.update(MPIENV)
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
    return Run(p.returncode, p.stdout, p.stderr, cwd)


def parse_thermo(text, which=-1):
    tables = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if lines[i].split()[:1] == ["Step"]:
            cols = lines[i].split()
            rows = []
            i += 1
            while i < len(lines) and not lines[i].startswith("Loop time"):
                parts = lines[i].split()
                if len(parts) == len(cols):
                    try:
                        rows.append([float(x) for x in parts])
                    except ValueError:
                        pass
                i += 1
            tables.append({c: [r[k] for r in rows] for k, c in enumerate(cols)})
        i += 1
    if not tables:
        raise AssertionError("no thermo output found")
    return tables[which]


def dump_frame_lines(path):
    """The frames of a text dump in file order: (step, column names, atom lines)."""
    with open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            yield step, lines[i + 8].split()[2:], lines[i + 9:i + 9 + n]
            i += 9 + n
        else:
            i += 1


def read_dump(path):
    """Read a text dump (last frame wins per step) -> list of (step, cols, {id: row})."""
    frames = []
    for step, cols, atoms in dump_frame_lines(path):
        rows = {}
        for line in atoms:
            vals = line.split()
            rows[int(vals[0])] = [float(v) for v in vals]
        frames.append((step, cols, rows))
    return frames


def dump_frames(run, name):
    """All frames of the dump file `name` in the run's work dir (see read_dump)."""
    return read_dump(os.path.join(run.cwd, name))


def col(frame, atom_id, name):
    """Column `name` of atom `atom_id` in a frame of read_dump."""
    step, cols, rows = frame
    return rows[atom_id][cols.index(name)]


class TestCase(unittest.TestCase):
    def run_ok(self, deck, **kw):
        """run_lmp, asserting success; the work dir is removed after the test."""
        r = run_lmp(deck, **kw)
        self.assertEqual(r.rc, 0, f"LAMMPS failed:\n{r.out[-3000:]}\n{r.err[-3000:]}")
        self.addCleanup(cleanup, r.cwd)
        return r


def cleanup(d):
    if os.environ.get("BONDGRAN_KEEP_TEST_WORK") != "1":
        shutil.rmtree(d, ignore_errors=True)
