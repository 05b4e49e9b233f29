# BONDGRAN same-state triaxial comparison with YADE JCFpm: the reusable part
# (runners of the three codes' steps, readers, the macro quantities), imported by
# run_triax.py, compare_triax.py and the ctest test. See bench/yade/README.md.
# SPDX-License-Identifier: GPL-2.0-only
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
DECK = os.path.join(ROOT, "inputs", "triaxial", "in.triaxial")
SAME_STATE = os.path.join(HERE, "same_state.lmp")
SCENE = os.path.join(HERE, "jcfpm_triax.py")
BUILD = os.path.abspath(os.environ.get("BONDGRAN_BUILD") or os.path.join(ROOT, "build"))
LMP = os.environ.get("BONDGRAN_LMP") or os.path.join(BUILD, "lmp_bondgran")
YADE = os.environ.get("YADE") or shutil.which("yade") or "yade"
NICE = ["nice", "-n", os.environ.get("BONDGRAN_NICE", "5")]

# the quantities compared, (key, label, unit)
QUANTITIES = [("E", "E secant 10-50% of peak", "GPa"),
              ("qpk", "peak q", "MPa"),
              ("epk", "eps1 at peak", "%"),
              ("nu", "Poisson ratio to 50% of peak", "-"),
              ("bt", "tensile breaks at peak", "-"),
              ("bs", "shear breaks at peak", "-"),
              ("bt_e", "tensile breaks at YADE's peak strain", "-"),
              ("bs_e", "shear breaks at YADE's peak strain", "-")]
# break counts (integers); the last two compare both codes at one strain, YADE's
# peak strain, since near the flat top of q breaks accumulate by hundreds per
# 0.05% of strain and the counts "at peak" mostly measure where the peak falls
BREAK_KEYS = ("bt", "bs", "bt_e", "bs_e")


def breaks_at(rows, e1):
    """Tensile and shear breaks of a record series at axial strain e1, linear
    between the two records around it (the codes' records fall at different
    strains, and near the peak one record interval holds tens of breaks)."""
    for i in range(1, len(rows)):
        a, b = rows[i - 1], rows[i]
        if a["e1"] <= e1 <= b["e1"]:
            t = (e1 - a["e1"]) / (b["e1"] - a["e1"]) if b["e1"] > a["e1"] else 1.0
            return (round(a["bt"] + t * (b["bt"] - a["bt"])),
                    round(a["bs"] + t * (b["bs"] - a["bs"])))
    last = rows[-1] if e1 > rows[-1]["e1"] else rows[0]
    return last["bt"], last["bs"]


def add_breaks_at_yade_peak(m, rows):
    """m, rows: per code ("lammps", "yade") macro dicts and record series."""
    e = m["yade"]["epk"] / 100.0
    for c in ("lammps", "yade"):
        m[c]["bt_e"], m[c]["bs_e"] = breaks_at(rows[c], e)


def have_yade():
    return shutil.which(YADE) is not None or os.path.exists(YADE)


def source_commit():
    try:
        c = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"],
                           capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--", "src"],
                               capture_output=True, text=True).stdout.strip()
        return c + ("+dirty-src" if dirty else "")
    except OSError:
        return "?"


def default_work():
    """build/yade-triax/src-<last commit of src/>[-dirty]: runs of another pair style
    (a fix in src/) go to a fresh directory; a run whose run.json exists is kept."""
    c = src_commit("HEAD")
    try:
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--", "src"],
                               capture_output=True, text=True).stdout.strip()
    except OSError:
        dirty = ""
    return os.path.join(BUILD, "yade-triax", "src-" + c + ("-dirty" if dirty else ""))


def src_commit(commit):
    """The last commit that changed src/ (the pair style) up to `commit`."""
    c = commit.split("+")[0]
    try:
        return subprocess.run(["git", "-C", ROOT, "log", "-1", "--format=%h", c, "--", "src"],
                              capture_output=True, text=True).stdout.strip() or "?"
    except OSError:
        return "?"


def _run(cmd, cwd, what, env=None):
    t0 = time.time()
    p = subprocess.run(NICE + cmd, cwd=cwd, capture_output=True, text=True, env=env)
    wall = time.time() - t0
    if p.returncode != 0:
        sys.exit(f"{what} failed ({p.returncode}): {' '.join(cmd)}\n"
                 f"{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    return p.stdout, wall


def make_state(work, scale, seed, pconf):
    """Runs in.triaxial up to bondgran/create (-var stateonly 1): work/state.data and
    work/state.vars. Returns the wall time (0 if the state was there)."""
    if os.path.exists(os.path.join(work, "state.vars")):
        return 0.0
    os.makedirs(work, exist_ok=True)
    _, wall = _run([LMP, "-echo", "none", "-screen", "none", "-log", "deck.log", "-in", DECK,
                    "-var", "pconf", str(pconf), "-var", "scale", scale, "-var", "seed", str(seed),
                    "-var", "state", "state", "-var", "stateonly", "1", "-var", "out", "deck"],
                   work, "in.triaxial (state)")
    return wall


def read_vars(path, raw=False):
    """PREFIX.vars of in.triaxial: one line of 'key value' pairs (numbers as floats,
    or, raw=True, every value as the text the deck printed)."""
    w = open(path).read().split()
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


def run_lammps(work, emax):
    """same_state.lmp on work/state.data: work/lammps.txt, lammps.iso.txt, lammps.log."""
    par = read_vars(os.path.join(work, "state.vars"), raw=True)
    args = []
    for k, v in par.items():
        if k not in ("scale", "seed", "natoms"):
            args += ["-var", k, v]     # the deck's own text of each value
    _, wall = _run([LMP, "-echo", "none", "-screen", "none", "-log", "lammps.log", "-in",
                    SAME_STATE, "-var", "state", "state.data", "-var", "emax", str(emax),
                    "-var", "out", "lammps"] + args, work, "LAMMPS same-state run")
    log = open(os.path.join(work, "lammps.log")).read()
    m = re.search(r"bondgran/create: (\d+) bonds created", log)
    iso = read_vars(os.path.join(work, "lammps.iso.txt"))
    return {"wall": wall, "bonds_created": int(m.group(1)), "niso": int(iso["niso"]), "iso": iso}


def read_data(path):
    """Box and atoms of a write_data file of atom_style sphere: {id: [type, diameter,
    density, x, y, z, vx, vy, vz, wx, wy, wz]} (zero velocities if none)."""
    box, atoms, sect = {}, {}, None
    with open(path) as f:
        f.readline()
        for ln in f:
            w = ln.split("#")[0].split()
            if not w:
                continue
            if len(w) == 4 and w[2].endswith("lo") and w[3].endswith("hi"):
                box[w[2][0]] = (float(w[0]), float(w[1]))
                continue
            if w[0] in ("Atoms", "Velocities", "Masses", "Pair", "Bonds"):
                sect = w[0]
                continue
            if sect == "Atoms":
                atoms[int(w[0])] = [float(v) for v in w[1:7]] + [0.0] * 6
            elif sect == "Velocities":
                atoms[int(w[0])][6:12] = [float(v) for v in w[1:7]]
    return box, atoms


def write_spheres(data, out):
    """The YADE sphere file of a data file: cell, then id x y z radius density v w."""
    box, atoms = read_data(data)
    lo = [box[c][0] for c in "xyz"]
    L = [box[c][1] - box[c][0] for c in "xyz"]
    with open(out, "w") as f:
        f.write("# cell %.17g %.17g %.17g\n" % tuple(L))
        for i in sorted(atoms):
            a = atoms[i]
            x = [(a[3 + k] - lo[k]) % L[k] for k in range(3)]
            f.write("%d %.17g %.17g %.17g %.17g %.17g %s\n" % (
                i, x[0], x[1], x[2], 0.5 * a[1], a[2], " ".join("%.17g" % v for v in a[6:12])))
    return len(atoms)


def run_yade(work, niso, emax, postpk=0.85, pastpk=0.005):
    """jcfpm_triax.py on the same state: work/yade.txt, yade.json."""
    par = read_vars(os.path.join(work, "state.vars"))
    par.update(niso=niso, emax=emax, postpk=postpk, pastpk=pastpk)
    json.dump(par, open(os.path.join(work, "yade.params.json"), "w"), indent=1)
    write_spheres(os.path.join(work, "state.data"), os.path.join(work, "state.spheres"))
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env.pop("DISPLAY", None)
    out, wall = _run([YADE, "-n", "-x", "-j1", SCENE, "state.spheres", "yade.params.json", "yade"],
                     work, "YADE same-state run", env)
    res = json.load(open(os.path.join(work, "yade.json")))
    res["wall"] = wall
    return res


def read_series(path, start):
    """A loading record (step lx ly lz sxx syy szz ke bt bs intact; stresses in Pa) as
    rows of eps1, epsx, epsy, epsv [-], q, s3 [MPa], bt, bs (breaks since the start of
    the loading), with the state at the start of the loading first. start: dict with
    L (cell lengths), s (stresses, Pa) and bt0, bs0 (counts to subtract)."""
    L0, s0 = start["L"], start["s"]
    V0 = L0[0] * L0[1] * L0[2]
    rows = [{"step": 0, "e1": 0.0, "ex": 0.0, "ey": 0.0, "ev": 0.0,
             "q": (s0[2] - 0.5 * (s0[0] + s0[1])) / 1e6, "s3": 0.5 * (s0[0] + s0[1]) / 1e6,
             "bt": 0, "bs": 0}]
    for ln in open(path):
        if ln.startswith("#") or not ln.strip():
            continue
        w = [float(v) for v in ln.split()]
        if int(w[0]) == 0:
            continue
        lx, ly, lz, sxx, syy, szz = w[1:7]
        rows.append({"step": int(w[0]), "e1": (L0[2] - lz) / L0[2], "ex": (L0[0] - lx) / L0[0],
                     "ey": (L0[1] - ly) / L0[1], "ev": 1.0 - lx * ly * lz / V0,
                     "q": (szz - 0.5 * (sxx + syy)) / 1e6, "s3": 0.5 * (sxx + syy) / 1e6,
                     "ke": w[7], "bt": int(w[8]) - start["bt0"], "bs": int(w[9]) - start["bs0"]})
    return rows


def lammps_series(work):
    iso = read_vars(os.path.join(work, "lammps.iso.txt"))
    return read_series(os.path.join(work, "lammps.txt"),
                       {"L": [iso["lx"], iso["ly"], iso["lz"]],
                        "s": [iso["sxx"], iso["syy"], iso["szz"]],
                        "bt0": int(iso["bt"]), "bs0": int(iso["bs"])})


def yade_series(work):
    res = json.load(open(os.path.join(work, "yade.json")))
    # yade.txt counts from the start of the loading already
    return read_series(os.path.join(work, "yade.txt"),
                       {"L": res["cell_after_iso"], "s": res["stress_after_iso"], "bt0": 0, "bs0": 0})


def _crossing(rows, key, level):
    """First point where rows[key] reaches level, linearly interpolated: (i, t)."""
    for i in range(1, len(rows)):
        if rows[i][key] >= level:
            a, b = rows[i - 1][key], rows[i][key]
            return i, (level - a) / (b - a) if b != a else 1.0
    return None


def _at(rows, i, t, key):
    return rows[i - 1][key] + t * (rows[i][key] - rows[i - 1][key])


def macro(rows):
    """E (secant between 10% and 50% of the peak of q, GPa), peak q (MPa), eps1 at peak
    (%), Poisson ratio from the start to 50% of the peak (-(lateral strain)/eps1),
    tensile and shear breaks since the start of the loading at the peak, and whether
    the run went past it (q below 0.9 of the peak afterwards)."""
    k = max(range(len(rows)), key=lambda j: rows[j]["q"])
    qpk = rows[k]["q"]
    pre = rows[:k + 1]
    i1, t1 = _crossing(pre, "q", 0.1 * qpk)
    i5, t5 = _crossing(pre, "q", 0.5 * qpk)
    e10, e50 = _at(pre, i1, t1, "e1"), _at(pre, i5, t5, "e1")
    lat50 = 0.5 * (_at(pre, i5, t5, "ex") + _at(pre, i5, t5, "ey"))
    return {"E": 0.4 * qpk / (e50 - e10) / 1e3, "qpk": qpk, "epk": 100.0 * rows[k]["e1"],
            "nu": -lat50 / e50, "bt": rows[k]["bt"], "bs": rows[k]["bs"],
            "past_peak": min(r["q"] for r in rows[k:]) < 0.9 * qpk,
            "s3_err": max(abs(r["s3"] - rows[0]["s3"]) for r in rows[1:]) / rows[0]["s3"]}


def rel(a, b):
    """Relative difference of LAMMPS (a) to YADE (b)."""
    return (a - b) / b if b else (0.0 if a == b else math.inf)
