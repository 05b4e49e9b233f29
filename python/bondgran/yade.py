# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""YADE (Debian's yade, the study's own code) beside LAMMPS: the executable, and
the same-state triaxial comparison with JCFpm of bench/yade/triaxial (runners of
its three steps, readers of its records, the macro quantities), used by
run_triax.py, compare_triax.py and tests/lammps/test_yade_triaxial.py. See
bench/yade/README.md.

    run_one(work, "test", seed, pconf, emax)   # state, LAMMPS run, YADE run
    rows = lammps_series(d), yade_series(d)    # the loading records
    m = macro(rows)                            # E, peak q, eps1 at peak, nu, breaks

Environment: YADE (the executable; default yade on the PATH), BONDGRAN_NICE
(niceness of the comparison's runs, default 5), and those of bondgran.paths.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import time

from . import bench, paths, readers, run
from .readers import read_vars

# the deck, the LAMMPS loading of the bonded state and YADE's scene
DECK = paths.source("inputs", "triaxial", "in.triaxial")
SAME_STATE = paths.source("bench", "yade", "triaxial", "same_state.lmp")
SCENE = paths.source("bench", "yade", "triaxial", "jcfpm_triax.py")
NICE = int(os.environ.get("BONDGRAN_NICE", "5"))


def executable():
    """YADE: $YADE, else yade on the PATH, else "yade"."""
    return os.environ.get("YADE") or shutil.which("yade") or "yade"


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
    y = executable()
    return shutil.which(y) is not None or os.path.exists(y)


def source_commit():
    """The short HEAD commit, with "+dirty-src" when src/ has changes."""
    c, dirty = bench.source_commit()
    return (c or "?") + ("+dirty-src" if dirty else "")


def default_work():
    """build/yade-triax/src-<last commit of src/>[-dirty]: runs of another pair style
    (a fix in src/) go to a fresh directory; a run whose run.json exists is kept."""
    c = src_commit("HEAD")
    dirty = bench.source_commit()[1]
    return paths.build("yade-triax", "src-" + c + ("-dirty" if dirty else ""))


def src_commit(commit):
    """The last commit that changed src/ (the pair style) up to `commit`."""
    c = commit.split("+")[0]
    try:
        return subprocess.run(["git", "-C", paths.source(), "log", "-1", "--format=%h", c, "--",
                               "src"],
                              capture_output=True, text=True).stdout.strip() or "?"
    except OSError:
        return "?"


def _check(res, what):
    """Stop the script (as the comparison's drivers expect) unless res succeeded."""
    if res.rc != 0:
        sys.exit(f"{what} failed ({res.rc}): {' '.join(res.cmd)}\n"
                 f"{res.out[-3000:]}\n{res.err[-3000:]}")
    return res


def make_state(work, scale, seed, pconf):
    """Runs in.triaxial up to bondgran/create (-var stateonly 1): work/state.data and
    work/state.vars. Returns the wall time (0 if the state was there)."""
    if os.path.exists(os.path.join(work, "state.vars")):
        return 0.0
    os.makedirs(work, exist_ok=True)
    r = run.run(DECK, cwd=work, log="deck.log", screen=False, nice=NICE,
                variables=dict(pconf=pconf, scale=scale, seed=seed, state="state", stateonly=1,
                               out="deck"))
    return _check(r, "in.triaxial (state)").wall


def run_lammps(work, emax):
    """same_state.lmp on work/state.data: work/lammps.txt, lammps.iso.txt, lammps.log."""
    var = dict(state="state.data", emax=emax, out="lammps")
    par = read_vars(os.path.join(work, "state.vars"), raw=True)
    for k, v in par.items():
        if k not in ("scale", "seed", "natoms"):
            var[k] = v     # the deck's own text of each value
    r = _check(run.run(SAME_STATE, cwd=work, log="lammps.log", screen=False, nice=NICE,
                       variables=var), "LAMMPS same-state run")
    iso = read_vars(os.path.join(work, "lammps.iso.txt"))
    return {"wall": r.wall, "bonds_created": readers.bonds_created(r.log), "niso": int(iso["niso"]),
            "iso": iso}


def write_spheres(data, out):
    """The YADE sphere file of a data file: cell, then id x y z radius density v w."""
    d = readers.read_data(data)
    lo = [d.box[c][0] for c in "xyz"]
    L = [d.box[c][1] - d.box[c][0] for c in "xyz"]
    with open(out, "w") as f:
        f.write("# cell %.17g %.17g %.17g\n" % tuple(L))
        for a, v in zip(d.atoms.tolist(), d.velocities.tolist()):
            x = [(a[4 + k] - lo[k]) % L[k] for k in range(3)]
            f.write("%d %.17g %.17g %.17g %.17g %.17g %s\n" % (
                int(a[0]), x[0], x[1], x[2], 0.5 * a[2], a[3], " ".join("%.17g" % w for w in v[1:])))
    return len(d.atoms)


def run_yade(work, niso, emax, postpk=0.85, pastpk=0.005):
    """jcfpm_triax.py on the same state: work/yade.txt, yade.json."""
    par = read_vars(os.path.join(work, "state.vars"))
    par.update(niso=niso, emax=emax, postpk=postpk, pastpk=pastpk)
    json.dump(par, open(os.path.join(work, "yade.params.json"), "w"), indent=1)
    write_spheres(os.path.join(work, "state.data"), os.path.join(work, "state.spheres"))
    env = dict(os.environ, OMP_NUM_THREADS="1")
    env.pop("DISPLAY", None)
    cmd = ["nice", "-n", str(NICE), executable(), "-n", "-x", "-j1", SCENE, "state.spheres",
           "yade.params.json", "yade"]
    t0 = time.time()
    p = subprocess.run(cmd, cwd=work, capture_output=True, text=True, env=env)
    wall = time.time() - t0
    _check(run.Result(p.returncode, p.stdout, p.stderr, work, cmd=cmd), "YADE same-state run")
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


def run_one(work, scale, seed, pconf, emax, only_lammps=False):
    """One comparison run in WORK/<scale>-p<pconf>-s<seed>/: the bonded state of
    in.triaxial, its loading in LAMMPS (same_state.lmp) and in YADE (jcfpm_triax.py);
    the wall times and bond counts in run.json there. A run whose run.json exists
    is kept. Returns that record."""
    d = os.path.join(work, f"{scale}-p{pconf:g}-s{seed}")
    done = os.path.join(d, "run.json")
    if os.path.exists(done):
        return json.load(open(done))
    os.makedirs(d, exist_ok=True)
    info = {"scale": scale, "seed": seed, "pconf": pconf, "emax": emax,
            "commit": source_commit()}
    info["wall_state"] = make_state(d, scale, seed, pconf)
    print(f"{d}: state {info['wall_state']:.0f} s", flush=True)
    res = run_lammps(d, emax)
    info.update(wall_lammps=res["wall"], bonds_lammps=res["bonds_created"], niso=res["niso"])
    print(f"{d}: LAMMPS {res['wall']:.0f} s, {res['bonds_created']} bonds, re-load {res['niso']} steps",
          flush=True)
    if only_lammps:
        return info
    y = run_yade(d, res["niso"], emax)
    info.update(wall_yade=y["wall"], bonds_yade=y["bonds_created"], atoms=y["atoms"],
                yade_intact_check=[y["intact_end_counted"], y["intact_end_formula"]],
                yade_version=y["yade_version"])
    print(f"{d}: YADE {y['wall']:.0f} s, {y['bonds_created']} bonds", flush=True)
    json.dump(info, open(done, "w"), indent=1)
    return info
