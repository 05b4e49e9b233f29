# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""Readers of what LAMMPS and the BONDGRAN decks write, into numpy arrays.

    thermo_tables(text)      every thermo table of a log (or of the screen output)
    thermo(text, which=-1)   one of them: {column: array}
    loops(text)              every finished run: loop time, steps, atoms, CPU use,
                             the timing breakdown
    bonds_created(text)      the bonds the first bondgran/create of a log made
    read_log(path)           the text of a log file
    read_dump(path)          the frames of a text dump (gzip-compressed if *.gz)
    dump_frames_text(path)   the frames as text lines (for bit-for-bit comparisons)
    read_fracture_log(path)  the event file of fix bondgran/fracture
    read_columns(path)       a table of numbers with '#' comments: fix print records
                             (the decks' sandbox.txt, triax.txt), fix ave/time files
    read_data(path)          a write_data file of atom_style sphere
    read_vars(path)          a "key value key value ..." line (in.triaxial's PREFIX.vars)

A table is a `Table`: a dict of column name -> numpy array (one value per row),
with `nrows` and the file's comment lines in `header`.
"""
import gzip
import math
import re

import numpy as np

__all__ = ["Table", "Frame", "Data", "thermo_tables", "thermo", "loops", "bonds_created",
           "read_log",
           "read_dump", "dump_frames_text", "read_fracture_log", "FRACTURE_COLUMNS",
           "read_columns", "read_data", "read_vars"]


class Table(dict):
    """Columns of equal length: {name: numpy array}; `header`: the comment lines."""

    def __init__(self, columns=(), header=()):
        super().__init__(columns)
        self.header = list(header)

    @property
    def nrows(self):
        return len(next(iter(self.values()))) if self else 0


def _open(path):
    return gzip.open(path, "rt") if str(path).endswith(".gz") else open(path)


def read_log(path):
    """The text of a LAMMPS log file ("" if there is none)."""
    try:
        with open(path) as f:
            return f.read()
    except FileNotFoundError:
        return ""


# ------------------------------------------------------------------ thermo
def thermo_tables(text):
    """The thermo tables of a LAMMPS log or screen output, in order: a table starts
    at a header line whose first word is `Step` and ends at `Loop time` (or at the
    end of the text: a run that stopped in an ERROR). Lines between that are not
    rows of numbers of the header's width (warnings, messages) are skipped."""
    tables = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        cols = lines[i].split()
        if cols[:1] == ["Step"]:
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
            data = np.array(rows, dtype=float).reshape(len(rows), len(cols))
            tables.append(Table({c: data[:, k] for k, c in enumerate(cols)}))
        i += 1
    return tables


def thermo(text, which=-1):
    """Thermo table number `which` (default: the last) of a log or screen output.
    Raises ValueError when the text has no thermo output, IndexError when it has
    fewer tables."""
    tables = thermo_tables(text)
    if not tables:
        raise ValueError("no thermo output found")
    return tables[which]


RE_LOOP = re.compile(r"^Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms",
                     re.M)
RE_CPU = re.compile(r"^([0-9.]+)% CPU use", re.M)
_SECTION_KEYS = {"min time": "min", "avg time": "avg", "max time": "max", "%varavg": "varavg",
                 "%CPU": "cpu", "%total": "total"}


def loops(text):
    """Every finished run of a log, in order, as a dict: time (loop time, s), procs,
    steps, atoms, cpu_use (the "x% CPU use" line as a fraction, nan if absent) and
    sections: {"Pair": {"min", "avg", "max", "varavg", "total" and, with
    `timer full`, "cpu" (percent)}, ...} from the MPI task timing breakdown (a
    blank cell, as min and max of "Other", is left out)."""
    out = []
    found = list(RE_LOOP.finditer(text))
    for k, m in enumerate(found):
        end = found[k + 1].start() if k + 1 < len(found) else len(text)
        body = text[m.end():end]
        cpu = RE_CPU.search(body)
        run = dict(time=float(m.group(1)), procs=int(m.group(2)), steps=int(m.group(3)),
                   atoms=int(m.group(4)),
                   cpu_use=float(cpu.group(1)) / 100.0 if cpu else math.nan, sections={})
        keys = None
        for line in body.splitlines():
            cells = [c.strip() for c in line.split("|")]
            if cells[0] == "Section" and len(cells) > 1:
                keys = [_SECTION_KEYS.get(c, c) for c in cells[1:]]
                continue
            if keys is None or len(cells) != len(keys) + 1:
                if keys is not None and run["sections"] and not line.startswith("-"):
                    break
                continue
            vals = {}
            for key, c in zip(keys, cells[1:]):
                if c:
                    vals[key] = float(c)
            run["sections"][cells[0]] = vals
        out.append(run)
    return out


RE_BONDS = re.compile(r"bondgran/create: (\d+) bonds created")


def bonds_created(text):
    """The number of bonds of the first "bondgran/create: N bonds created" line of a
    log or screen output, None if there is none."""
    m = RE_BONDS.search(text)
    return int(m.group(1)) if m else None


# -------------------------------------------------------------------- dumps
class Frame:
    """One frame of a text dump: step, natoms, box (3 x 2 array of bounds, a third
    column of tilt factors for a triclinic box), boundary (the words after BOX
    BOUNDS), columns (names), data (natoms x columns array, rows in file order).
    frame["x"] is a column; frame.row(atom_id) and frame.value(atom_id, name) look
    atoms up by the `id` column; frame.rows() is {atom id: row as a list}."""

    def __init__(self, step, box, boundary, columns, data):
        self.step, self.box, self.boundary = step, box, boundary
        self.columns, self.data = list(columns), data
        self._index = None

    @property
    def natoms(self):
        return self.data.shape[0]

    def __getitem__(self, name):
        return self.data[:, self.columns.index(name)]

    def __contains__(self, name):
        return name in self.columns

    def index(self):
        """{atom id: row number}."""
        if self._index is None:
            ids = self["id"].astype(np.int64)
            self._index = {int(i): k for k, i in enumerate(ids)}
        return self._index

    def rows(self):
        """{atom id: the atom's row as a list of floats} (a later row of an id wins)."""
        k = self.columns.index("id")
        return {int(r[k]): r for r in self.data.tolist()}

    def row(self, atom_id):
        """The row of atom `atom_id` (all columns)."""
        return self.data[self.index()[atom_id]]

    def value(self, atom_id, name):
        """Column `name` of atom `atom_id`."""
        return float(self.data[self.index()[atom_id], self.columns.index(name)])


def _dump_frames(path):
    """(step, column names, atom lines, the four BOX BOUNDS lines) per frame."""
    with _open(path) as f:
        lines = f.read().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            yield step, lines[i + 8].split()[2:], lines[i + 9:i + 9 + n], lines[i + 4:i + 8]
            i += 9 + n
        else:
            i += 1


def dump_frames_text(path):
    """The frames of a text dump (`dump custom`/`atom`), in file order, as
    (step, column names, the atom lines as text)."""
    for step, cols, atoms, _ in _dump_frames(path):
        yield step, cols, atoms


def read_dump(path):
    """Every frame of a text dump (gzip-compressed if the name ends in .gz) as a
    list of Frame."""
    frames = []
    for step, cols, atoms, boxlines in _dump_frames(path):
        data = np.array([line.split() for line in atoms], dtype=float).reshape(len(atoms),
                                                                                len(cols))
        box = np.array([line.split() for line in boxlines[1:4]], dtype=float)
        boundary = boxlines[0].split()[3:]
        frames.append(Frame(step, box, boundary, cols, data))
    return frames


# --------------------------------------------------- fix bondgran/fracture
FRACTURE_COLUMNS = ("step", "time", "id1", "id2", "mode", "x", "y", "z", "nx", "ny", "nz",
                    "fn", "fs", "d0", "energy")
_INTEGER = ("step", "id1", "id2", "mode")


def read_fracture_log(path):
    """The events of a fix bondgran/fracture file (doc/fix_bondgran_fracture.rst) as a
    Table of the columns step time id1 id2 mode x y z nx ny nz fn fs d0 energy
    (step, id1, id2, mode as integers). Comment lines, also the header repeated by
    a continued run, go to `header`. A last line without its newline (a killed
    run) is left out; any other line that is not an event raises ValueError."""
    with open(path) as f:
        text = f.read()
    lines = text.split("\n")
    complete = text.endswith("\n") or not text
    header, rows = [], []
    for k, line in enumerate(lines):
        if line.startswith("#"):
            header.append(line)
            continue
        if not line.strip():
            continue
        p = line.split()
        if len(p) != len(FRACTURE_COLUMNS):
            if k == len(lines) - 1 and not complete:
                break
            raise ValueError(f"{path}: line {k + 1} is not an event: {line!r}")
        rows.append(p)
    data = np.array(rows, dtype=float).reshape(len(rows), len(FRACTURE_COLUMNS))
    cols = {}
    for j, c in enumerate(FRACTURE_COLUMNS):
        cols[c] = data[:, j].astype(np.int64) if c in _INTEGER else data[:, j]
    return Table(cols, header)


# ------------------------------------------------------ tables of numbers
def read_columns(path, names=None):
    """A table of numbers in a text file with '#' comment lines: fix print records
    (the decks' sandbox.txt and triax.txt), fix ave/time files. The columns are
    named by `names`, else by the last comment line with as many words (after the
    '#') as a row has numbers, else "c0", "c1", ..."""
    header, rows = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                header.append(line.rstrip("\n"))
            elif line.strip():
                rows.append(line.split())
    width = len(rows[0]) if rows else (len(names) if names else 0)
    data = np.array(rows, dtype=float).reshape(len(rows), width)
    if names is None:
        names = next((h[1:].split() for h in reversed(header)
                      if len(h[1:].split()) == width), None)
        names = names or [f"c{k}" for k in range(width)]
    if len(names) != width:
        raise ValueError(f"{path}: {width} columns, {len(names)} names")
    return Table({n: data[:, k] for k, n in enumerate(names)}, header)


class Data:
    """A write_data file of atom_style sphere: box {"x": (lo, hi), ...}, timestep
    (from the first line, None if absent), atoms (array of rows id type diameter
    density x y z, sorted by id), velocities (rows id vx vy vz wx wy wz in the same
    order; zeros if the file has none)."""

    def __init__(self, box, timestep, atoms, velocities):
        self.box, self.timestep, self.atoms, self.velocities = box, timestep, atoms, velocities


def read_data(path):
    """Read a write_data file of atom_style sphere (see Data)."""
    box, atoms, vel, sect = {}, [], {}, None
    with open(path) as f:
        first = f.readline()
        m = re.search(r"timestep = (\d+)", first)
        for ln in f:
            w = ln.split("#")[0].split()
            if not w:
                continue
            if len(w) == 4 and w[2] in ("xlo", "ylo", "zlo") and w[3] == w[2][0] + "hi":
                box[w[2][0]] = (float(w[0]), float(w[1]))
                continue
            if w[0][0].isalpha():
                sect = w[0]
                continue
            if sect == "Atoms":
                atoms.append([float(v) for v in w[:7]])
            elif sect == "Velocities":
                vel[int(w[0])] = [float(v) for v in w[1:7]]
    a = np.array(sorted(atoms), dtype=float).reshape(len(atoms), 7)
    v = np.zeros((len(a), 7))
    v[:, 0] = a[:, 0]
    for k, i in enumerate(a[:, 0].astype(int)):
        if i in vel:
            v[k, 1:] = vel[i]
    return Data(box, int(m.group(1)) if m else None, a, v)


def read_vars(path, raw=False):
    """A file of one line "key value key value ..." (in.triaxial's PREFIX.vars):
    {key: value}, values as floats where they are numbers (raw=True: every value
    as the text the deck printed)."""
    with open(path) as f:
        w = f.read().split()
    out = {}
    for k, v in zip(w[0::2], w[1::2]):
        if raw:
            out[k] = v
            continue
        try:
            out[k] = float(v)
        except ValueError:
            out[k] = v
    return out
