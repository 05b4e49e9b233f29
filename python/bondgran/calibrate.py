# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""Calibration: from target rock properties to the micro parameters of pair
bondgran (doc/calibration.md).

    from bondgran import calibrate
    cfg = calibrate.Config(targets={"E_GPa": 15.34, "friction_deg": 28.06,
                                    "cohesion_MPa": 0.5},
                           out="calib-study", scale="test", jobs=2)
    res = calibrate.calibrate(cfg)        # runs, progress on stdout
    res.best.micro, res.final.mean, res.final.sd   # micro set, macro values, spread

    bondgran-calibrate targets.toml       # the same from a TOML file (scripts/)

Targets (any subset, each with a weight): E_GPa (Young's modulus), nu (Poisson's
ratio), ucs_MPa (unconfined compressive strength), tensile_MPa (Brazilian
indirect tensile strength), friction_deg and cohesion_MPa (Mohr-Coulomb
envelope of triaxial peaks). Micro parameters found: Emod (Eeq), ratio (ks/kn),
tens (t), coh (c), fric (phi_b), and resid (phi_r) when listed in `free`; gamma
and rho stay fixed.

The tests are the project's decks: inputs/triaxial/in.triaxial (triaxial at
each confining pressure; with pconf 0 the unconfined compression test, giving
E, nu and the UCS) and inputs/brazilian/in.brazilian (on the unconfined test's
prepared sample). Every run is one process: `python3 -m bondgran.calibrate
--worker DIR` that runs the deck through Debian's python3-lammps with
bondgran.register (backend "python") or through lmp_bondgran (backend "lmp"),
at most `jobs` at a time, under nice. A finished run is kept in the cache
directory under a key of its test, micro set, scale, seed and the decks'
contents: a calibration that is stopped and started again reuses every
finished run.

The scheme (doc/calibration.md): residuals in log space for the positive
quantities (E, nu, UCS, tensile) and relative to a scale for the envelope
(friction, cohesion); first the scaling step (E proportional to Eeq on one
packing, the unconfined strengths to t and c, nu from ks/kn through the
uniform-strain estimate), then probes of the coordinates no scaling settles
(c/t, phi_b, phi_r, and Eeq and the strengths against the envelope), side by
side, then Levenberg-Marquardt steps in log parameter space inside a trust
region and the bounds, the Jacobian corrected by Broyden's update after every
evaluation.
"""
import argparse
import hashlib
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

from . import brazilian, paths, triaxial

__all__ = ["TARGETS", "MICRO", "STUDY_MICRO", "BOUNDS", "Config", "Evaluation", "Runner",
           "macro_of", "calibrate", "load_config", "main", "write_report"]

VERSION = 1
# target name: (label, unit, residual kind: "log" (positive quantity) or "lin")
TARGETS = {
    "E_GPa": ("Young's modulus E", "GPa", "log"),
    "nu": ("Poisson's ratio", "", "log"),
    "ucs_MPa": ("unconfined compressive strength", "MPa", "log"),
    "tensile_MPa": ("tensile strength (Brazilian)", "MPa", "log"),
    "friction_deg": ("friction angle", "deg", "lin"),
    "cohesion_MPa": ("cohesion", "MPa", "lin"),
}
MICRO = ("Emod", "ratio", "tens", "coh", "fric")
FIXED = ("resid", "gamma", "rho")
# the study's micro set (PAPER.md, section 4): the decks' defaults
STUDY_MICRO = {"Emod": 5.0e9, "ratio": 1.0 / 3.0, "tens": 4.5e6, "coh": 5.0e6, "fric": 18.0,
               "resid": 18.0, "gamma": 1.01, "rho": 4800.0}
BOUNDS = {"Emod": (1.0e7, 1.0e13), "ratio": (0.02, 1.0), "tens": (1.0e3, 1.0e10),
          "coh": (1.0e3, 1.0e10), "fric": (0.0, 60.0), "resid": (0.0, 60.0)}
# default tolerances: relative for the log targets, absolute for the others
TOLERANCE = {"E_GPa": 0.02, "nu": 0.03, "ucs_MPa": 0.03, "tensile_MPa": 0.03,
             "friction_deg": 0.5, "cohesion_MPa": 0.1}
# the search's coordinates: a micro parameter, or strength (log of the factor on
# both t and c), ct (log of the factor on c/t)
FREE_NAMES = ("Emod", "ratio", "tens", "coh", "strength", "ct", "fric", "resid")
ANGLES = ("fric", "resid")
MICRO_UNITS = {"Emod": "Pa", "ratio": "", "tens": "Pa", "coh": "Pa", "fric": "deg",
               "resid": "deg", "gamma": "", "rho": "kg/m3"}
MICRO_LABEL = {"Emod": "Eeq", "ratio": "ks/kn", "tens": "t", "coh": "c", "fric": "phi_b",
               "resid": "phi_r", "gamma": "gamma_int", "rho": "density"}


def fmt_micro(v):
    """The text a micro parameter is passed to LAMMPS (and keyed) with."""
    return "%.6g" % v


def rounded(micro):
    return {k: float(fmt_micro(v)) for k, v in micro.items()}


class Config:
    """What to calibrate and how. targets {name: value or (value, weight)};
    start, fixed: micro parameters (default: the study's); free: the micro
    parameters the calibrator may change (default: those the targets need,
    minus `fixed`); pressures (MPa) of the triaxial envelope; modulus_test
    "ucs" or "triaxial" (the mean over the pressures, as the study's E);
    pprep: preparation pressure of the unconfined and Brazilian samples (MPa);
    eprep, ratio_prep: Eeq and ks/kn of the preparation (compaction before the
    bonds; default: the start's), the same for every micro set;
    scale (test | small | full); seeds: base seeds, one per seed set (set j at
    pressure k uses seeds[j] + 1000 k); search_seeds: seed sets during the
    search, final_seeds: for the final spread; jobs: runs at a time; backend
    "python" | "lmp"; max_evals; tolerance {name: tol}; deck options erate,
    brazilian_erate, postpk; nice; out: the output directory; cache (default
    out/cache)."""

    def __init__(self, targets, start=None, fixed=None, free=None, pressures=(5, 15, 30, 50, 75),
                 modulus_test="ucs", pprep=5.0, scale="test",
                 seeds=(1187, 2293, 3371, 4463, 5591), search_seeds=1, final_seeds=3, jobs=2,
                 backend="python", max_evals=12, tolerance=None, erate=0.02,
                 brazilian_erate=0.01, postpk=0.9, nice=10, out="calibration", cache=None,
                 envelope_with_ucs=False, quiet=False, title=None, eprep=None,
                 ratio_prep=None, scales=None):
        self.targets = {}
        for k, v in targets.items():
            if k not in TARGETS:
                raise ValueError(f"unknown target '{k}' (known: {', '.join(TARGETS)})")
            if isinstance(v, dict):
                val, w = v.get("value"), v.get("weight", 1.0)
            elif isinstance(v, (tuple, list)):
                val, w = v[0], (v[1] if len(v) > 1 else 1.0)
            else:
                val, w = v, 1.0
            val, w = float(val), float(w)
            if TARGETS[k][2] == "log" and not val > 0:
                raise ValueError(f"target {k} must be positive (got {val})")
            if not w > 0:
                raise ValueError(f"weight of target {k} must be positive (got {w})")
            self.targets[k] = (val, w)
        if not self.targets:
            raise ValueError("no targets given")
        self.fixed = dict(fixed or {})
        for k in self.fixed:
            if k not in STUDY_MICRO:
                raise ValueError(f"unknown micro parameter '{k}' in fixed "
                                 f"(known: {', '.join(STUDY_MICRO)})")
        self.start = dict(STUDY_MICRO)
        self.start.update(self.fixed)
        for k, v in (start or {}).items():
            if k not in STUDY_MICRO:
                raise ValueError(f"unknown micro parameter '{k}' in start")
            self.start[k] = float(v)
        for k, (lo, hi) in BOUNDS.items():
            if not lo <= self.start[k] <= hi:
                raise ValueError(f"start {k} = {self.start[k]} outside [{lo}, {hi}]")
        self.pressures = [float(p) for p in pressures]
        if modulus_test not in ("ucs", "triaxial"):
            raise ValueError(f"modulus_test must be 'ucs' or 'triaxial' (got {modulus_test})")
        self.modulus_test = modulus_test
        self.envelope_with_ucs = bool(envelope_with_ucs)
        needs_tri = any(k in self.targets for k in ("friction_deg", "cohesion_MPa")) or (
            modulus_test == "triaxial" and any(k in self.targets for k in ("E_GPa", "nu")))
        if needs_tri and len(self.pressures) < (1 if self.envelope_with_ucs else 2) \
                and any(k in self.targets for k in ("friction_deg", "cohesion_MPa")):
            raise ValueError("the envelope needs two confining pressures or more")
        if any(p <= 0 for p in self.pressures):
            raise ValueError("confining pressures must be positive (the unconfined test is "
                             "run when a target needs it)")
        self.pprep = float(pprep)
        # the preparation's law (every micro set bonded on the same packing):
        # default the starting Eeq and ks/kn
        self.eprep = float(eprep) if eprep is not None else self.start["Emod"]
        self.ratio_prep = float(ratio_prep) if ratio_prep is not None else self.start["ratio"]
        if scale not in ("test", "small", "full"):
            raise ValueError(f"scale must be test, small or full (got {scale})")
        self.scale = scale
        self.seeds = [int(s) for s in seeds]
        self.search_seeds, self.final_seeds = int(search_seeds), int(final_seeds)
        if not 1 <= self.search_seeds <= self.final_seeds <= len(self.seeds):
            raise ValueError("need 1 <= search_seeds <= final_seeds <= len(seeds)")
        self.jobs = max(1, int(jobs))
        if backend not in ("python", "lmp"):
            raise ValueError(f"backend must be 'python' or 'lmp' (got {backend})")
        self.backend = backend
        self.max_evals = int(max_evals)
        self.tolerance = dict(TOLERANCE)
        self.tolerance.update(tolerance or {})
        self.scales = {"cohesion_MPa": 1.0, "friction_deg": 0.0}
        self.scales.update(scales or {})
        self.erate, self.brazilian_erate, self.postpk = float(erate), float(brazilian_erate), \
            float(postpk)
        self.nice = nice
        self.out = os.path.abspath(out)
        self.cache = os.path.abspath(cache) if cache else os.path.join(self.out, "cache")
        self.quiet = quiet
        self.title = title or "Calibration"
        self.free = list(free) if free is not None else self.default_free()
        for k in self.free:
            if k not in FREE_NAMES:
                raise ValueError(f"free parameter '{k}' is not one of {', '.join(FREE_NAMES)}")

    # which micro parameters the targets determine
    def default_free(self):
        """The micro parameters the targets determine: Emod (E), ratio (nu), the
        bond strengths (UCS, tensile, cohesion): 'strength' (t and c scaled
        together) for one such target, with 'ct' (the ratio c/t) for two or more;
        tens or coh alone when the other is fixed; fric (friction)."""
        t = self.targets
        free = []
        if "E_GPa" in t and "Emod" not in self.fixed:
            free.append("Emod")
        if "nu" in t and "ratio" not in self.fixed:
            free.append("ratio")
        nstr = sum(k in t for k in ("ucs_MPa", "tensile_MPa", "cohesion_MPa"))
        ft, fc = "tens" in self.fixed, "coh" in self.fixed
        if nstr >= 1:
            if ft and not fc:
                free.append("coh")
            elif fc and not ft:
                free.append("tens")
            elif not ft and not fc:
                free.append("strength")
                if nstr >= 2:
                    free.append("ct")
        if "friction_deg" in t and "fric" not in self.fixed:
            free.append("fric")
        return free

    def tests(self):
        """(unconfined needed, brazilian needed, triaxial pressures)."""
        t = self.targets
        brz = "tensile_MPa" in t
        unc = brz or "ucs_MPa" in t or (self.modulus_test == "ucs" and
                                        any(k in t for k in ("E_GPa", "nu"))) \
            or (self.envelope_with_ucs and any(k in t for k in ("friction_deg", "cohesion_MPa")))
        tri = any(k in t for k in ("friction_deg", "cohesion_MPa")) or (
            self.modulus_test == "triaxial" and any(k in t for k in ("E_GPa", "nu")))
        return unc, brz, (self.pressures if tri else [])

    def as_dict(self):
        return dict(targets=self.targets, start=self.start, fixed=self.fixed, free=self.free,
                    pressures=self.pressures, modulus_test=self.modulus_test, pprep=self.pprep,
                    eprep=self.eprep, ratio_prep=self.ratio_prep,
                    scale=self.scale, seeds=self.seeds, search_seeds=self.search_seeds,
                    final_seeds=self.final_seeds, jobs=self.jobs, backend=self.backend,
                    max_evals=self.max_evals, tolerance=self.tolerance, erate=self.erate,
                    brazilian_erate=self.brazilian_erate, postpk=self.postpk,
                    envelope_with_ucs=self.envelope_with_ucs)


# ------------------------------------------------------------------ the runs
def deck_paths():
    return (paths.source("inputs", "triaxial", "in.triaxial"),
            paths.source("inputs", "brazilian", "in.brazilian"))


def decks_hash():
    h = hashlib.sha1()
    for p in deck_paths():
        with open(p, "rb") as f:
            h.update(f.read())
    return h.hexdigest()[:12]


def micro_vars(micro):
    return {k: fmt_micro(micro[k]) for k in STUDY_MICRO}


class Job:
    """One run: kind "triaxial" (at pconf) or "unconfined" (UCS, and the
    Brazilian test on its sample when brazilian), a micro set, scale, seed."""

    def __init__(self, kind, micro, scale, seed, pconf=0.0, pprep=5.0, brazilian=False,
                 erate=0.02, brazilian_erate=0.01, postpk=0.9, eprep=5e9, ratio_prep=1 / 3):
        self.kind, self.micro, self.scale, self.seed = kind, rounded(micro), scale, int(seed)
        self.prep = {"Eprep": fmt_micro(eprep), "ratiop": fmt_micro(ratio_prep)}
        self.pconf, self.pprep, self.brazilian = float(pconf), float(pprep), bool(brazilian)
        self.erate, self.brazilian_erate, self.postpk = erate, brazilian_erate, postpk

    def spec(self, dh):
        d = dict(version=VERSION, decks=dh, kind=self.kind, micro=micro_vars(self.micro),
                 prep=self.prep, scale=self.scale, seed=self.seed, erate=self.erate,
                 postpk=self.postpk)
        if self.kind == "triaxial":
            d["pconf"] = self.pconf
        else:
            d.update(pprep=self.pprep, brazilian=self.brazilian,
                     brazilian_erate=self.brazilian_erate)
        return d

    def key(self, dh):
        return hashlib.sha1(json.dumps(self.spec(dh), sort_keys=True).encode()).hexdigest()[:16]

    def label(self):
        if self.kind == "triaxial":
            return f"triaxial {self.pconf:g} MPa seed {self.seed}"
        return f"unconfined{'+brazilian' if self.brazilian else ''} seed {self.seed}"


def _write_json(path, obj):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=1, sort_keys=True)
    os.replace(tmp, path)


def worker(d):
    """Run the job described in d/job.json (in this process), write d/result.json."""
    from . import run as brun
    with open(os.path.join(d, "job.json")) as f:
        spec = json.load(f)
    tri, braz = deck_paths()
    backend = spec.get("backend", "python")

    def go(deck, variables, log):
        if backend == "python":
            r = brun.run_python(deck, cwd=d, variables=variables, log=log)
        else:
            r = brun.run(deck, cwd=d, variables=variables, log=log, screen=False)
        if not r.ok:
            raise RuntimeError(f"{os.path.basename(deck)} failed: {r.error_message() or r.err[-500:]}")
        return r

    t0 = time.time()
    c0 = time.process_time()
    v = dict(spec["micro"])
    v.update(spec["prep"])
    v.update(scale=spec["scale"], seed=spec["seed"], erate=spec["erate"], postpk=spec["postpk"],
             out="triax")
    res = {"spec": spec}
    if spec["kind"] == "triaxial":
        v["pconf"] = spec["pconf"]
        r = go(tri, v, "log.lammps")
        s = triaxial.summary(os.path.join(d, "triax.txt"), os.path.join(d, "log.lammps"))
        res["triaxial"] = {k: (float(x) if isinstance(x, (int, float, np.floating, np.integer))
                               else x) for k, x in s.items()}
    else:
        v.update(pconf=0, pprep=spec["pprep"])
        if spec["brazilian"]:
            v["state"] = "prep"
        r = go(tri, v, "log.lammps")
        s = triaxial.summary(os.path.join(d, "triax.txt"), os.path.join(d, "log.lammps"))
        res["ucs"] = {k: (float(x) if isinstance(x, (int, float, np.floating, np.integer))
                          else x) for k, x in s.items()}
        if spec["brazilian"]:
            vb = dict(spec["micro"])
            vb.update(state="prep", out="braz", seed=spec["seed"], scale=spec["scale"],
                      erate=spec["brazilian_erate"])
            go(braz, vb, "log.brazilian")
            res["brazilian"] = brazilian.summary(os.path.join(d, "braz.txt"))
            os.remove(os.path.join(d, "prep.data"))     # large, not needed any more
    res["wall"] = time.time() - t0
    res["cpu"] = time.process_time() - c0 if backend == "python" else r.cpu
    _write_json(os.path.join(d, "result.json"), res)
    return res


class Runner:
    """Runs jobs, at most `jobs` processes at a time, each `python3 -m
    bondgran.calibrate --worker DIR` under nice; finished results are read from
    the cache (cache/KEY/result.json). Counts runs done and reused."""

    def __init__(self, cache, jobs=2, backend="python", nice=10, log=print):
        self.cache, self.jobs, self.backend, self.nice, self.log = cache, jobs, backend, nice, log
        self.dh = decks_hash()
        self.nrun = self.nhit = self.nfail = 0
        self.cpu = 0.0
        os.makedirs(cache, exist_ok=True)

    def _cmd(self, d):
        cmd = [sys.executable if os.path.basename(sys.executable).startswith("python3")
               else "/usr/bin/python3", "-m", "bondgran.calibrate", "--worker", d]
        if self.nice is not None:
            cmd = ["nice", "-n", str(self.nice)] + cmd
        return cmd

    def run(self, jobs):
        """Results (dicts, or {"error": text}) of `jobs`, in order."""
        results = [None] * len(jobs)
        todo = []
        for i, j in enumerate(jobs):
            d = os.path.join(self.cache, j.key(self.dh))
            rp = os.path.join(d, "result.json")
            if os.path.exists(rp):
                with open(rp) as f:
                    results[i] = json.load(f)
                self.nhit += 1
            elif os.path.exists(os.path.join(d, "failed.json")):
                with open(os.path.join(d, "failed.json")) as f:
                    results[i] = json.load(f)
                self.nhit += 1
            else:
                todo.append(i)
        env = dict(os.environ)
        env["PYTHONPATH"] = os.path.dirname(os.path.dirname(os.path.abspath(__file__))) + (
            ":" + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        env["OMP_NUM_THREADS"] = "1"
        running = {}
        try:
            while todo or running:
                while todo and len(running) < self.jobs:
                    i = todo.pop(0)
                    j = jobs[i]
                    d = os.path.join(self.cache, j.key(self.dh))
                    if os.path.isdir(d):
                        shutil.rmtree(d)            # a run that was killed: start again
                    os.makedirs(d)
                    spec = j.spec(self.dh)
                    spec["backend"] = self.backend
                    _write_json(os.path.join(d, "job.json"), spec)
                    with open(os.path.join(d, "worker.out"), "w") as out:
                        p = subprocess.Popen(self._cmd(d), cwd=d, env=env, stdout=out,
                                             stderr=subprocess.STDOUT)
                    running[i] = (p, d, time.time())
                time.sleep(0.2)
                for i in list(running):
                    p, d, t0 = running[i]
                    if p.poll() is None:
                        continue
                    del running[i]
                    rp = os.path.join(d, "result.json")
                    if p.returncode == 0 and os.path.exists(rp):
                        with open(rp) as f:
                            results[i] = json.load(f)
                        self.nrun += 1
                        self.cpu += results[i].get("cpu", 0.0)
                        self.log(f"  run {jobs[i].label()}: {time.time() - t0:.0f} s")
                    else:
                        tail = ""
                        for name in ("worker.out", "log.brazilian", "log.lammps"):
                            pth = os.path.join(d, name)
                            if os.path.exists(pth):
                                with open(pth, errors="replace") as f:
                                    tail += f"[{name}] " + f.read()[-800:]
                        results[i] = {"error": f"rc {p.returncode}: {tail}", "spec": jobs[i].spec(self.dh)}
                        self.nfail += 1
                        if p.returncode > 0:        # a failure of the run, not a kill
                            _write_json(os.path.join(d, "failed.json"), results[i])
                        self.log(f"  run {jobs[i].label()} FAILED (rc {p.returncode}), see {d}")
        except BaseException:
            for p, d, t0 in running.values():
                p.terminate()
            for p, d, t0 in running.values():
                p.wait()
            raise
        return results


# ------------------------------------------------------------ macro values
def macro_of(cfg, unc, tri):
    """Macro values of one seed set: unc (the unconfined job's result or None),
    tri (the triaxial results, one per pressure, or []). {target name: value},
    plus details."""
    m = {}
    det = {}
    if unc is not None:
        u = unc["ucs"]
        det["ucs_E_GPa"], det["ucs_nu"], det["ucs_MPa"] = u["E"] / 1e3, u["nu"], u["s1pk"]
        m["ucs_MPa"] = u["s1pk"]
        if "brazilian" in unc:
            m["tensile_MPa"] = unc["brazilian"]["st"]
        if cfg.modulus_test == "ucs":
            m["E_GPa"], m["nu"] = u["E"] / 1e3, u["nu"]
    if tri:
        Es = [t["triaxial"]["E"] / 1e3 for t in tri]
        nus = [t["triaxial"]["nu"] for t in tri]
        det["tri_E_GPa"] = Es
        det["tri_nu"] = nus
        s3 = [t["triaxial"]["s3pk"] for t in tri]
        s1 = [t["triaxial"]["s1pk"] for t in tri]
        if cfg.envelope_with_ucs and unc is not None:
            s3 = [unc["ucs"]["s3pk"]] + s3
            s1 = [unc["ucs"]["s1pk"]] + s1
        det["s3pk"], det["s1pk"] = s3, s1
        if len(s3) >= 2:
            A, B, phi, c, rms = triaxial.mohr_coulomb(s3, s1)
            m["friction_deg"], m["cohesion_MPa"] = phi, c
            det["mc_rms_MPa"] = rms
        if cfg.modulus_test == "triaxial":
            m["E_GPa"], m["nu"] = float(np.mean(Es)), float(np.mean(nus))
    return m, det


class Evaluation:
    """A micro set and its macro values: per seed set (macros, details), their
    mean and sample standard deviation (sd nan for one set)."""

    def __init__(self, micro, sets, details):
        self.micro, self.sets, self.details = micro, sets, details
        keys = sorted(set().union(*[s.keys() for s in sets])) if sets else []
        self.mean = {k: float(np.mean([s[k] for s in sets if k in s])) for k in keys}
        self.sd = {k: (float(np.std([s[k] for s in sets if k in s], ddof=1))
                       if sum(k in s for s in sets) > 1 else float("nan")) for k in keys}

    def as_dict(self):
        return dict(micro=self.micro, sets=self.sets, details=self.details, mean=self.mean,
                    sd=self.sd)


def residual_scale(cfg, k):
    """The stress or angle a linear residual is divided by: the target, but at
    least cfg.scales[k] (cohesion: 1 MPa by default, so that a target near zero
    does not outweigh the others; the intercept of a straight envelope moves by
    about that much when one peak moves by 1 MPa)."""
    t = cfg.targets[k][0]
    return max(abs(t), cfg.scales.get(k, 0.0))


def residuals(cfg, mean):
    """Weighted residual vector over the targets (None where a value is missing):
    log(value/target) for the positive ones, (value - target)/residual_scale
    for friction and cohesion."""
    r = []
    for k, (t, w) in cfg.targets.items():
        v = mean.get(k)
        if v is None or not np.isfinite(v):
            return None
        if TARGETS[k][2] == "log":
            if v <= 0:
                return None
            r.append(math.sqrt(w) * math.log(v / t))
        else:
            r.append(math.sqrt(w) * (v - t) / residual_scale(cfg, k))
    return np.array(r)


def errors(cfg, mean):
    """{target: (value, target, error text, within tolerance)}."""
    out = {}
    for k, (t, w) in cfg.targets.items():
        v = mean.get(k, float("nan"))
        tol = cfg.tolerance[k]
        if TARGETS[k][2] == "log":
            e = (v - t) / t
            out[k] = (v, t, f"{100 * e:+.1f}%", abs(e) <= tol)
        else:
            e = v - t
            out[k] = (v, t, f"{e:+.2f} {TARGETS[k][1]}", abs(e) <= tol)
    return out


# ------------------------------------------------------------ the scheme
def _affine_E(a):
    """Uniform-strain Young's modulus for ks/kn = a, up to a constant factor."""
    K, G = 1.0 / 9.0, (2.0 + 3.0 * a) / 30.0
    return 9.0 * K * G / (3.0 * K + G)


def _affine_nu(a):
    return (1.0 - a) / (4.0 + a)


class Space:
    """The free parameters as a vector x: log Emod, log ratio, log tens, log coh;
    strength = log of the common factor on t and c, ct = log of the factor on
    c/t (t by exp(-ct/2), c by exp(ct/2)), both from the start; fric / 10 deg."""

    def __init__(self, cfg):
        self.cfg = cfg
        self.names = list(cfg.free)
        self.base = dict(cfg.start)

    def to_x(self, micro):
        b = self.base
        ls = 0.5 * (math.log(micro["tens"] / b["tens"]) + math.log(micro["coh"] / b["coh"]))
        lct = math.log(micro["coh"] / b["coh"]) - math.log(micro["tens"] / b["tens"])
        x = []
        for n in self.names:
            x.append({"strength": ls, "ct": lct}.get(n) if n in ("strength", "ct")
                     else micro[n] / 10.0 if n in ANGLES else math.log(micro[n]))
        return np.array(x)

    def to_micro(self, x):
        m = dict(self.base)
        v = dict(zip(self.names, x))
        ls, lct = v.get("strength", 0.0), v.get("ct", 0.0)
        if "strength" in v or "ct" in v:
            m["tens"] = self.base["tens"] * math.exp(ls - 0.5 * lct)
            m["coh"] = self.base["coh"] * math.exp(ls + 0.5 * lct)
        for n, val in v.items():
            if n in ANGLES:
                m[n] = 10.0 * val
            elif n in ("Emod", "ratio", "tens", "coh"):
                m[n] = math.exp(val)
        return m

    def bounds(self):
        lo, hi = [], []
        b = self.base
        for n in self.names:
            if n == "strength":
                lo.append(max(math.log(BOUNDS["tens"][0] / b["tens"]),
                              math.log(BOUNDS["coh"][0] / b["coh"])))
                hi.append(min(math.log(BOUNDS["tens"][1] / b["tens"]),
                              math.log(BOUNDS["coh"][1] / b["coh"])))
            elif n == "ct":
                lo.append(-math.log(1e3))
                hi.append(math.log(1e3))
            elif n in ANGLES:
                lo.append(BOUNDS[n][0] / 10.0)
                hi.append(BOUNDS[n][1] / 10.0)
            else:
                lo.append(math.log(BOUNDS[n][0]))
                hi.append(math.log(BOUNDS[n][1]))
        return np.array(lo), np.array(hi)

    def max_step(self):
        """Trust region per coordinate: a factor 10 for the scaled coordinates (the
        scalings are trusted far), twice the probe for the probed ones (their
        response is measured, not known: curved), the probe's size for c/t (the
        UCS follows the weaker of t and c)."""
        pr = self.probed()
        return np.array([self.probe_step(j) if n == "ct" else 2.0 * self.probe_step(j)
                         if j in pr else math.log(10.0) for j, n in enumerate(self.names)])

    def probed(self):
        """Coordinates whose Jacobian column is measured (a finite difference at the
        start) rather than taken from a scaling: c/t, phi_b, a single bond strength,
        and the common strength factor when the envelope is a target (the friction
        part of a triaxial peak does not scale with the bonds)."""
        env = any(k in self.cfg.targets for k in ("friction_deg", "cohesion_MPa"))
        return [j for j, n in enumerate(self.names)
                if n in ("ct", "tens", "coh") + ANGLES or (n in ("strength", "Emod") and env)]

    def probe_step(self, j):
        return 0.5 if self.names[j] in ANGLES else math.log(1.5)

    def scaling_step(self, x, mean):
        """The step the model's scalings give from x with macro values `mean`:
        log Eeq by log(E_target/E); ks/kn so that the uniform-strain nu changes by
        nu_target/nu; the common strength factor by the mean log ratio of the
        strength targets (UCS, tensile: proportional to t and c at zero confinement;
        not the cohesion, an intercept with an offset: at a cohesion near zero its
        ratio to the target says nothing about the bonds). Others unchanged (they
        are probed)."""
        t = self.cfg.targets
        dx = np.zeros(len(x))
        for j, n in enumerate(self.names):
            if n == "Emod" and "E_GPa" in t and mean.get("E_GPa", 0) > 0:
                dx[j] = math.log(t["E_GPa"][0] / mean["E_GPa"])
            elif n == "ratio" and "nu" in t and mean.get("nu", 0) > 0:
                a0 = math.exp(x[j])
                want = _affine_nu(min(a0, 0.95)) * t["nu"][0] / mean["nu"]
                # invert (1 - a)/(4 + a) = want: a = (1 - 4 want)/(1 + want)
                a1 = (1.0 - 4.0 * want) / (1.0 + want)
                a1 = min(max(a1, BOUNDS["ratio"][0]), BOUNDS["ratio"][1])
                dx[j] = math.log(a1 / a0)
            elif n in ("strength", "tens", "coh"):
                logs = [math.log(t[k][0] / mean[k]) for k in ("ucs_MPa", "tensile_MPa")
                        if k in t and mean.get(k, 0) > 0]
                if logs:
                    dx[j] = float(np.mean(logs))
        # E also moves with ks/kn (uniform-strain estimate): Eeq makes up for it
        if "Emod" in self.names and "ratio" in self.names and "E_GPa" in t:
            je, jr = self.names.index("Emod"), self.names.index("ratio")
            a0 = min(math.exp(x[jr]), 0.95)
            a1 = min(math.exp(x[jr] + dx[jr]), 0.95)
            dx[je] -= math.log(_affine_E(a1) / _affine_E(a0))
        lo, hi = self.bounds()
        cap = math.log(10.0)        # a trusted step: up to a factor 10
        dx = np.clip(dx, -cap, cap)
        return np.clip(x + dx, lo, hi) - x

    def exact_mask(self):
        """1 where the Jacobian may be updated, 0 where a scaling fixes the entry:
        the rows of E and nu (Eeq and ks/kn alone set them on one packing) and the
        strength-factor column of the UCS and tensile rows."""
        tk = list(self.cfg.targets)
        M = np.ones((len(tk), len(self.names)))
        for i, k in enumerate(tk):
            for j, n in enumerate(self.names):
                if k in ("E_GPa", "nu") and n not in ("ratio",) and k == "E_GPa":
                    M[i, j] = 0.0
                if k == "nu":
                    M[i, j] = 0.0
                if k in ("ucs_MPa", "tensile_MPa") and n == "strength":
                    M[i, j] = 0.0
        return M

    def prior_jacobian(self, micro, mean):
        """d(residual)/dx from the model's scalings, at `micro` with macro `mean`:
        log E against log Eeq 1 (every micro set on the same packing: exact for the
        elastic part); log nu against log ks/kn and log E against log ks/kn from the
        uniform-strain estimate; log UCS and log tensile strength against the common
        strength factor 1 (bond strengths scale every failure force); the rest 0
        (and the probed columns are measured)."""
        cfg = self.cfg
        tk = list(cfg.targets)
        J = np.zeros((len(tk), len(self.names)))
        a = min(micro["ratio"], 0.95)
        h = 1e-4
        dlogE_dloga = (math.log(_affine_E(a * math.exp(h))) - math.log(_affine_E(a))) / h
        dlognu_dloga = (math.log(_affine_nu(a * math.exp(h))) - math.log(_affine_nu(a))) / h
        for i, k in enumerate(tk):
            t, w = cfg.targets[k]
            sw = math.sqrt(w)
            for j, n in enumerate(self.names):
                d = 0.0
                if k == "E_GPa":
                    d = {"Emod": 1.0, "ratio": dlogE_dloga}.get(n, 0.0)
                elif k == "nu":
                    d = {"ratio": dlognu_dloga}.get(n, 0.0)
                elif k in ("ucs_MPa", "tensile_MPa"):
                    d = {"strength": 1.0}.get(n, 0.0)
                J[i, j] = sw * d
        return J


def lm_step(J, r, lam, lo, hi, x, maxstep):
    """Levenberg-Marquardt step minimising |r + J dx|^2 + lam |D dx|^2 (D the
    diagonal of J^T J) inside the trust region |dx_j| <= maxstep_j and the
    bounds: the coordinate that overshoots its region most is held at the edge
    of it (at 0 if it sits on a bound the step would push through) and the others
    are solved again with that part of the step taken, until the rest fits. An
    unreachable target (a residual no coordinate moves much) thus spends its
    coordinate's region without dragging the others along a clipped direction."""
    n = J.shape[1]
    held = {}
    for _ in range(n + 1):
        act = [j for j in range(n) if j not in held]
        dx = np.zeros(n)
        for j, v in held.items():
            dx[j] = v
        if act:
            Ja = J[:, act]
            JTJ = Ja.T @ Ja
            D = np.diag(np.maximum(np.diag(JTJ), 1e-9))
            d = np.linalg.solve(JTJ + max(lam, 1e-9) * D + 1e-12 * np.eye(len(act)),
                                -Ja.T @ (r + J @ dx))
            dx[act] = d
        push = [j for j in act if (x[j] <= lo[j] + 1e-12 and dx[j] < 0)
                or (x[j] >= hi[j] - 1e-12 and dx[j] > 0)]
        if push:
            for j in push:
                held[j] = 0.0
            continue
        over = [(abs(dx[j]) / maxstep[j], j) for j in act if abs(dx[j]) > maxstep[j]]
        if not over:
            break
        _, j = max(over)
        held[j] = math.copysign(maxstep[j], dx[j])
    dx = np.clip(dx, -maxstep, maxstep)
    xn = np.clip(x + dx, lo, hi)
    return xn - x


class Result:
    def __init__(self, cfg, history, best, final, runner, wall, status, notes, load):
        self.cfg, self.history, self.best, self.final = cfg, history, best, final
        self.runner, self.wall, self.status, self.notes, self.load = runner, wall, status, \
            notes, load


def _uptime():
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "?"


def calibrate(cfg, log=None):
    """Run the calibration of `cfg`; progress on stdout (and out/progress.log);
    writes out/calibration.md and out/calibration.json. Returns a Result."""
    os.makedirs(cfg.out, exist_ok=True)
    plog = open(os.path.join(cfg.out, "progress.log"), "a")

    def say(msg):
        line = f"[{time.strftime('%H:%M:%S')}] {msg}"
        if not cfg.quiet:
            print(line, flush=True)
        plog.write(line + "\n")
        plog.flush()
    log = log or say
    t_start = time.time()
    load0 = _uptime()
    runner = Runner(cfg.cache, cfg.jobs, cfg.backend, cfg.nice, log)
    unc_needed, brz_needed, pressures = cfg.tests()
    space = Space(cfg)
    say(f"calibration of {', '.join(space.names) or '(nothing free)'} to "
        + ", ".join(f"{k} {v[0]:g}" for k, v in cfg.targets.items())
        + f"; tests: {'unconfined ' if unc_needed else ''}{'brazilian ' if brz_needed else ''}"
        + (f"triaxial at {', '.join('%g' % p for p in pressures)} MPa" if pressures else "")
        + f"; scale {cfg.scale}, {cfg.jobs} jobs, load {load0}")

    def evaluate_many(micros, nsets):
        """[(Evaluation or None, error)] of several micro sets, their runs together."""
        jobs, index = [], []
        for im, micro in enumerate(micros):
            for j in range(nsets):
                base = cfg.seeds[j]
                if unc_needed:
                    index.append((im, j, "u"))
                    jobs.append(Job("unconfined", micro, cfg.scale, base, pprep=cfg.pprep,
                                    brazilian=brz_needed, erate=cfg.erate,
                                    brazilian_erate=cfg.brazilian_erate, postpk=cfg.postpk,
                                    eprep=cfg.eprep, ratio_prep=cfg.ratio_prep))
                for k, p in enumerate(pressures):
                    index.append((im, j, "t"))
                    jobs.append(Job("triaxial", micro, cfg.scale, base + 1000 * k, pconf=p,
                                    erate=cfg.erate, postpk=cfg.postpk, eprep=cfg.eprep,
                                    ratio_prep=cfg.ratio_prep))
        res = runner.run(jobs)
        out = []
        for im, micro in enumerate(micros):
            mine = [(j, kind, r) for (i2, j, kind), r in zip(index, res) if i2 == im]
            fails = [r for (_, _, r) in mine if "error" in r]
            if fails:
                out.append((None, fails[0]["error"]))
                continue
            sets, dets = [], []
            for j in range(nsets):
                unc = next((r for (jj, kind, r) in mine if jj == j and kind == "u"), None)
                tri = [r for (jj, kind, r) in mine if jj == j and kind == "t"]
                m, det = macro_of(cfg, unc, tri)
                sets.append(m)
                dets.append(det)
            out.append((Evaluation(rounded(micro), sets, dets), None))
        return out

    def evaluate(micro, nsets):
        return evaluate_many([micro], nsets)[0]

    def show(ev, n, F, best_n):
        errs = errors(cfg, ev.mean)
        mic = " ".join(f"{MICRO_LABEL[k]} {fmt_micro(ev.micro[k])}" for k in MICRO + ("resid",))
        say(f"eval {n}: {mic}")
        say("   " + "  ".join(f"{k} {v:.4g} (target {t:g}, {e}{'' if ok else ' !'})"
                              for k, (v, t, e, ok) in errs.items())
            + f"  objective {F:.3g}; best: eval {best_n}"
            + f"  [{runner.nrun} runs, {runner.nhit} reused, {time.time() - t_start:.0f} s]")
        # the report so far (status "running"), so that a killed calibration leaves
        # its best point on disk (the runs themselves are in the cache)
        try:
            write_report(Result(cfg, history, best, best["ev"], runner, time.time() - t_start,
                                "running", notes, (load0, _uptime())))
        except Exception as exc:      # a report must not stop the calibration
            say(f"(report not written: {exc})")

    history = []
    notes = []
    x = space.to_x(cfg.start)
    lo, hi = space.bounds()
    maxstep = space.max_step()
    # 1. the start
    ev, err = evaluate(space.to_micro(x), cfg.search_seeds)
    if ev is None:
        raise RuntimeError(f"the starting micro set failed: {err}")
    r = residuals(cfg, ev.mean)
    if r is None:
        raise RuntimeError(f"the starting micro set gave no value for a target: {ev.mean}")
    F = float(r @ r)
    history.append(dict(n=1, x=x.tolist(), F=F, kind="start", **ev.as_dict()))
    best = dict(x=x, r=r, F=F, ev=ev, n=1)
    show(ev, 1, F, 1)
    n = 1
    # 2. the scaling step (E by Eeq, strengths by t and c, nu by ks/kn)
    base = dict(x=x, r=r, ev=ev)
    dx = space.scaling_step(x, ev.mean) if space.names else np.zeros(0)
    if len(dx) and np.max(np.abs(dx)) > 1e-6 and n < cfg.max_evals:
        x1 = x + dx
        n += 1
        ev1, err = evaluate(space.to_micro(x1), cfg.search_seeds)
        r1 = residuals(cfg, ev1.mean) if ev1 is not None else None
        if r1 is None:
            notes.append(f"the scaling step (eval {n}) failed: {(err or 'a target without value')[:300]}")
            history.append(dict(n=n, x=x1.tolist(), F=None, kind="scaling",
                                micro=rounded(space.to_micro(x1)), error=(err or "")[:2000]))
        else:
            F1 = float(r1 @ r1)
            history.append(dict(n=n, x=x1.tolist(), F=F1, kind="scaling", **ev1.as_dict()))
            # the scaled point is the incumbent even if its objective is higher (an
            # envelope far off once E is right): the search descends from it
            best = dict(x=x1, r=r1, F=F1, ev=ev1, n=n)
            base = dict(x=x1, r=r1, ev=ev1)
            show(ev1, n, F1, best["n"])
    # 3. at the scaled point, one probe per coordinate whose Jacobian column no
    # scaling gives, the runs side by side
    probes = space.probed() if space.names else []
    J = space.prior_jacobian(base["ev"].micro, base["ev"].mean)
    mask = space.exact_mask()
    rw = np.array([10.0 if k in ("E_GPa", "nu") and any(
        n == {"E_GPa": "Emod", "nu": "ratio"}[k] for n in space.names) else 1.0
        for k in cfg.targets])
    if probes and n < cfg.max_evals and \
            not all(ok for (_, _, _, ok) in errors(cfg, best["ev"].mean).values()):
        xs = [base["x"] + space.probe_step(j) * np.eye(len(x))[j] for j in probes]
        evs = evaluate_many([space.to_micro(xx) for xx in xs], cfg.search_seeds)
        for j, xx, (evp, errp) in zip(probes, xs, evs):
            n += 1
            rp = residuals(cfg, evp.mean) if evp is not None else None
            if rp is None:
                notes.append(f"probe of {space.names[j]} (eval {n}) failed: "
                             f"{(errp or 'a target without value')[:300]}; its column is 0")
                history.append(dict(n=n, x=xx.tolist(), F=None, kind=f"probe {space.names[j]}",
                                    micro=rounded(space.to_micro(xx)), error=(errp or "")[:2000]))
                J[:, j] = 0.0
                continue
            J[:, j] = (rp - base["r"]) / space.probe_step(j)
            Fp = float(rp @ rp)
            history.append(dict(n=n, x=xx.tolist(), F=Fp, kind=f"probe {space.names[j]}",
                                **evp.as_dict()))
            if Fp < best["F"]:
                best = dict(x=xx, r=rp, F=Fp, ev=evp, n=n)
            show(evp, n, Fp, best["n"])
    lam = 1e-3
    status = "max_evals"
    stall = 0
    while True:
        errs = errors(cfg, best["ev"].mean)
        if all(ok for (_, _, _, ok) in errs.values()):
            status = "converged"
            break
        if n >= cfg.max_evals:
            break
        if not space.names:
            status = "nothing free"
            break
        # the step is solved with the rows that a scaling settles exactly (E by Eeq,
        # nu by ks/kn) weighted 10x: their coordinate fixes them, and the search
        # does not trade them for a target it cannot reach (the objective, which
        # decides what is kept, keeps the targets' own weights)
        dx = lm_step(J * rw[:, None], best["r"] * rw, lam, lo, hi, best["x"], maxstep)
        if np.max(np.abs(dx)) < 1e-4:
            at = [space.names[j] for j in range(len(dx))
                  if best["x"][j] <= lo[j] + 1e-9 or best["x"][j] >= hi[j] - 1e-9]
            status = "stuck" + (f" at the bounds of {', '.join(at)}" if at else "")
            break
        xn = best["x"] + dx
        n += 1
        evn, err = evaluate(space.to_micro(xn), cfg.search_seeds)
        if evn is None:
            say(f"eval {n}: failed ({err[:300]}); step halved")
            notes.append(f"eval {n} failed: {err[:300]}")
            maxstep = maxstep * 0.5
            history.append(dict(n=n, x=xn.tolist(), F=None, micro=rounded(space.to_micro(xn)),
                                error=err[:2000]))
            continue
        rn = residuals(cfg, evn.mean)
        if rn is None:
            say(f"eval {n}: a target has no value ({evn.mean}); step halved")
            maxstep = maxstep * 0.5
            history.append(dict(n=n, x=xn.tolist(), F=None, **evn.as_dict()))
            continue
        Fn = float(rn @ rn)
        # Broyden's (good) update of the Jacobian with the step just taken, on the
        # entries no exact scaling fixes (mask): the change of the other residuals
        # must not leak into E's dependence on Eeq
        s = xn - best["x"]
        J = J + mask * np.outer(rn - best["r"] - J @ s, s) / float(s @ s)
        history.append(dict(n=n, x=xn.tolist(), F=Fn, kind="step", **evn.as_dict()))
        if Fn < best["F"]:
            improvement = (best["F"] - Fn) / best["F"]
            best = dict(x=xn, r=rn, F=Fn, ev=evn, n=n)
            lam = max(lam / 3.0, 1e-6)
            stall = 0 if improvement > 0.05 else stall + 1
        else:
            lam = min(lam * 10.0, 1e3)
            maxstep = maxstep * 0.5
            stall += 1
        show(evn, n, Fn, best["n"])
        if stall >= 3:
            status = "no progress"
            break
    # the final spread: the best micro set on final_seeds seed sets
    final = best["ev"]
    if cfg.final_seeds > len(best["ev"].sets):
        say(f"final: the best micro set (eval {best['n']}) on {cfg.final_seeds} seed sets")
        fev, err = evaluate(best["ev"].micro, cfg.final_seeds)
        if fev is None:
            notes.append(f"the final evaluation failed: {err[:300]}")
        else:
            final = fev
    wall = time.time() - t_start
    res = Result(cfg, history, best, final, runner, wall, status, notes,
                 (load0, _uptime()))
    for k, (v, t, e, ok) in errors(cfg, final.mean).items():
        sd = final.sd.get(k, float("nan"))
        say(f"final {k}: {v:.4g} +- {sd:.2g} (target {t:g}, {e})")
    say(f"status {status}; {runner.nrun} runs ({runner.nhit} reused, {runner.nfail} failed), "
        f"{wall:.0f} s wall, {runner.cpu:.0f} s CPU in the runs")
    write_report(res)
    plog.close()
    return res


# ---------------------------------------------------------------- the report
def _fmtv(v, k=None):
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "-"
    return "%.4g" % v


def reachability(res):
    """Notes on targets missed: parameters at their bounds, the direction the
    residual pushes, from the final Jacobian-free evidence of the history."""
    cfg = res.cfg
    out = []
    micro = res.best["ev"].micro
    for k, (v, t, e, ok) in errors(cfg, res.final.mean).items():
        if ok:
            continue
        sd = res.final.sd.get(k, float("nan"))
        within = np.isfinite(sd) and abs(v - t) <= 2.0 * sd
        out.append(f"- {k}: {v:.4g} against {t:g} ({e})"
                   + (f", within two seed-to-seed standard deviations ({sd:.2g})" if within else ""))
    for n in cfg.free:
        names = ["tens", "coh"] if n in ("strength", "ct") else [n]
        for p in names:
            lo, hi = BOUNDS[p]
            if micro[p] <= lo * 1.0001 or micro[p] >= hi * 0.9999:
                out.append(f"- {MICRO_LABEL[p]} ended at its bound ({fmt_micro(micro[p])})")
    return out


def sensitivities(res):
    """(n of the base evaluation, [(probe label, {target: change})]) from the
    history: each probe against the scaled point (or the start)."""
    hist = res.history
    base = next((h for h in hist if h.get("kind") == "scaling" and h.get("F") is not None),
                hist[0] if hist else None)
    if base is None:
        return None
    out = []
    for h in hist:
        kind = h.get("kind", "")
        if not kind.startswith("probe") or h.get("F") is None:
            continue
        name = kind.split()[1]
        bm, pm = base["micro"], h["micro"]
        if name in ANGLES:
            lab = f"{MICRO_LABEL[name]} {bm[name]:.3g} -> {pm[name]:.3g} deg"
        elif name in ("strength", "ct"):
            lab = (f"{name}: t x {pm['tens'] / bm['tens']:.3g}, c x {pm['coh'] / bm['coh']:.3g}")
        else:
            lab = f"{MICRO_LABEL[name]} x {pm[name] / bm[name]:.3g}"
        out.append((lab, {k: h["mean"][k] - base["mean"][k] for k in res.cfg.targets
                          if k in h["mean"] and k in base["mean"]}))
    return (base["n"], out) if out else None


def write_report(res, path=None):
    """calibration.md and calibration.json in the output directory."""
    cfg = res.cfg
    path = path or os.path.join(cfg.out, "calibration.md")
    fin = res.final
    L = [f"# {cfg.title}", ""]
    L.append("Written by `bondgran.calibrate` (doc/calibration.md). Tests: "
             + ", ".join(filter(None, [
                 "unconfined compression" if cfg.tests()[0] else "",
                 "Brazilian" if cfg.tests()[1] else "",
                 ("triaxial at " + ", ".join("%g" % p for p in cfg.tests()[2]) + " MPa")
                 if cfg.tests()[2] else ""]))
             + f"; scale `{cfg.scale}`; E and nu from the "
             + ("unconfined test" if cfg.modulus_test == "ucs" else
                "triaxial tests (mean over the pressures)")
             + f"; unconfined and Brazilian samples prepared at {cfg.pprep:g} MPa; "
             f"every sample prepared (compacted, before the bonds) with Eeq {cfg.eprep:g} Pa and "
             f"ks/kn {cfg.ratio_prep:g}; "
             f"axial strain rate {cfg.erate:g} 1/s; backend `{cfg.backend}`.")
    L.append("")
    L.append(f"Status: **{res.status}** after {len(res.history)} evaluations "
             f"(best: evaluation {res.best['n']}).")
    L += ["", "## Micro parameters found", "", "| parameter | start | found | |",
          "| --- | --- | --- | --- |"]
    for k in list(MICRO) + list(FIXED):
        free = k in cfg.free or (k in ("tens", "coh") and ("strength" in cfg.free or
                                                            "ct" in cfg.free))
        L.append(f"| {MICRO_LABEL[k]} ({k}) {MICRO_UNITS[k]} | {fmt_micro(cfg.start[k])} | "
                 f"**{fmt_micro(res.best['ev'].micro[k])}** | {'calibrated' if free else 'fixed'} |")
    L += ["", f"## Macro values (the found set on {len(fin.sets)} seed set"
          f"{'s' if len(fin.sets) > 1 else ''})", "",
          "| property | target | weight | achieved (mean) | seed-to-seed sd | error | within tolerance |",
          "| --- | --- | --- | --- | --- | --- | --- |"]
    for k, (v, t, e, ok) in errors(cfg, fin.mean).items():
        lab, unit, _ = TARGETS[k]
        tol = cfg.tolerance[k]
        tols = f"{100 * tol:g}%" if TARGETS[k][2] == "log" else f"{tol:g} {unit}"
        L.append(f"| {lab} ({unit or '-'}) | {t:g} | {cfg.targets[k][1]:g} | {_fmtv(v)} | "
                 f"{_fmtv(fin.sd.get(k))} | {e} | {'yes' if ok else 'no'} ({tols}) |")
    others = [k for k in fin.mean if k not in cfg.targets]
    if others:
        L += ["", "Not targeted, measured on the way: " + ", ".join(
            f"{k} {_fmtv(fin.mean[k])}" + (f" +- {_fmtv(fin.sd[k])}"
                                           if np.isfinite(fin.sd.get(k, np.nan)) else "")
            for k in others) + "."]
    L += ["", "Per seed set:", "", "| set | " + " | ".join(fin.mean) + " |",
          "| --- |" + " --- |" * len(fin.mean)]
    for j, s in enumerate(fin.sets):
        L.append(f"| {j} (seed {cfg.seeds[j]}) | " + " | ".join(_fmtv(s.get(k)) for k in fin.mean)
                 + " |")
    if fin.details and "s1pk" in fin.details[0]:
        L += ["", "Peaks of the envelope (seed set 0): " + ", ".join(
            f"sigma3 {a:.2f} / sigma1 {b:.2f}" for a, b in zip(fin.details[0]["s3pk"],
                                                              fin.details[0]["s1pk"]))
              + " MPa; rms residual of the straight envelope "
              + f"{fin.details[0].get('mc_rms_MPa', float('nan')):.2f} MPa."]
    reach = reachability(res)
    if reach:
        L += ["", "## Targets not met", ""] + reach
    sens = sensitivities(res)
    if sens:
        L += ["", "## Sensitivities measured by the probes", "",
              "Change of each macro value from the scaled point (evaluation "
              f"{sens[0]}) to each probe, seed set 0:", "",
              "| probe | " + " | ".join(cfg.targets) + " |",
              "| --- |" + " --- |" * len(cfg.targets)]
        for lab, d in sens[1]:
            L.append(f"| {lab} | " + " | ".join(
                ("%+.3g" % d[k]) if k in d else "-" for k in cfg.targets) + " |")
    L += ["", "## History", "", "Evaluation 1 is the start, the scaling step applies the "
          "model's scalings to it, the probes (run side by side at the scaled point) measure the "
          "Jacobian columns no scaling gives, the steps are Levenberg-Marquardt steps on the "
          "Broyden-updated Jacobian (doc/calibration.md).", "",
          "| eval | kind | " + " | ".join(MICRO_LABEL[k] for k in MICRO + ("resid",)) + " | "
          + " | ".join(cfg.targets) + " | objective |",
          "| --- | --- |" + " --- |" * (len(MICRO) + 1 + len(cfg.targets) + 1)]
    for h in res.history:
        mean = h.get("mean", {})
        L.append(f"| {h['n']} | {h.get('kind', '')} | " + " | ".join(fmt_micro(h["micro"][k]) for k in MICRO + ("resid",)) + " | "
                 + " | ".join(_fmtv(mean.get(k)) for k in cfg.targets) + " | "
                 + (f"{h['F']:.3g}" if h.get("F") is not None else "failed") + " |")
    rn = res.runner
    L += ["", "## Cost", "",
          f"- wall time {res.wall:.0f} s ({res.wall / 60:.1f} min), {rn.nrun} LAMMPS runs done "
          f"here, {rn.nhit} reused from the cache, {rn.nfail} failed; {rn.cpu:.0f} s of CPU in "
          f"the runs done here; {cfg.jobs} runs at a time",
          f"- machine load (1, 5, 15 min) at the start {res.load[0]}, at the end {res.load[1]}"]
    for nt in res.notes:
        L.append(f"- {nt}")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")
    js = dict(config=cfg.as_dict(), status=res.status, best=res.best["ev"].as_dict(),
              best_eval=res.best["n"], final=fin.as_dict(), history=res.history,
              cost=dict(wall=res.wall, runs=rn.nrun, reused=rn.nhit, failed=rn.nfail, cpu=rn.cpu,
                        load=res.load))
    _write_json(os.path.join(cfg.out, "calibration.json"), js)
    write_material(res.best["ev"].micro, os.path.join(cfg.out, "material.lmp"),
                   f"{cfg.title}: {res.status}, {os.path.join(cfg.out, 'calibration.md')}")
    return path


def write_material(micro, path, note=""):
    """The micro set as LAMMPS equal-style variables (Emod ratio tens coh fric
    resid gamma rho), for `include` in a deck (inputs/sandbox: -var material
    calibrated)."""
    L = ["# BONDGRAN micro set written by bondgran.calibrate" + (f" ({note})" if note else "")]
    for k in ("rho", "Emod", "ratio", "fric", "resid", "tens", "coh", "gamma"):
        L.append(f"variable {k:<8} equal {micro[k]:.6g}   # {MICRO_LABEL[k]} [{MICRO_UNITS[k] or '-'}]")
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")
    return path


# ---------------------------------------------------------------- TOML, CLI
def load_config(path, **over):
    """A Config from a TOML file (doc/calibration.md gives the format);
    keyword arguments override its [run] settings."""
    import tomllib
    with open(path, "rb") as f:
        d = tomllib.load(f)
    known = {"title", "targets", "start", "fixed", "free", "tests", "run", "tolerance", "scales"}
    bad = set(d) - known
    if bad:
        raise ValueError(f"{path}: unknown section(s) {', '.join(sorted(bad))} "
                         f"(known: {', '.join(sorted(known))})")
    tests = d.get("tests", {})
    runs = dict(d.get("run", {}))
    base = os.path.dirname(os.path.abspath(path))
    # out and cache: given here (relative to the current directory), else the
    # file's (relative to the file), else NAME-calibration beside the file
    out, cache = over.pop("out", None), over.pop("cache", None)
    fout, fcache = runs.pop("out", None), runs.pop("cache", None)
    if out is None:
        out = os.path.join(base, fout or os.path.splitext(os.path.basename(path))[0]
                           + "-calibration")
    if cache is None and fcache:
        cache = os.path.join(base, fcache)
    runs.update({k: v for k, v in over.items() if v is not None})
    kw = dict(targets=d.get("targets", {}), start=d.get("start"), fixed=d.get("fixed"),
              free=d.get("free", {}).get("names") if isinstance(d.get("free"), dict) else d.get("free"),
              tolerance=d.get("tolerance"), title=d.get("title"), out=out, cache=cache,
              scales=d.get("scales"))
    tk = {"pressures_MPa": "pressures", "modulus_test": "modulus_test", "pprep_MPa": "pprep",
          "envelope_with_ucs": "envelope_with_ucs", "Eprep": "eprep", "ratio_prep": "ratio_prep"}
    for k, v in tests.items():
        if k not in tk:
            raise ValueError(f"{path}: unknown key tests.{k} (known: {', '.join(tk)})")
        kw[tk[k]] = v
    rk = {"scale", "seeds", "search_seeds", "final_seeds", "jobs", "backend", "max_evals",
          "erate", "brazilian_erate", "postpk", "nice", "quiet"}
    for k, v in runs.items():
        if k not in rk:
            raise ValueError(f"{path}: unknown key run.{k} (known: {', '.join(sorted(rk))})")
        kw[k] = v
    return Config(**kw)


def main(argv=None):
    ap = argparse.ArgumentParser(
        prog="bondgran-calibrate",
        description="Calibrate the micro parameters of pair bondgran to target macro "
                    "properties (doc/calibration.md). Writes OUT/calibration.md, "
                    "OUT/calibration.json, OUT/progress.log; finished runs are kept in "
                    "the cache, so a stopped calibration resumes.")
    ap.add_argument("targets", nargs="?", help="targets.toml")
    ap.add_argument("--out", help="output directory (default: [run] out of the file, else "
                                  "NAME-calibration beside it)")
    ap.add_argument("--cache", help="cache of finished runs (default OUT/cache)")
    ap.add_argument("--jobs", type=int, help="runs at a time (default [run] jobs, else 2)")
    ap.add_argument("--scale", choices=("test", "small", "full"))
    ap.add_argument("--backend", choices=("python", "lmp"))
    ap.add_argument("--max-evals", type=int, dest="max_evals")
    ap.add_argument("--worker", metavar="DIR", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    if a.worker:
        worker(a.worker)
        return 0
    if not a.targets:
        ap.error("targets.toml is required")
    try:
        cfg = load_config(a.targets, out=a.out, cache=a.cache, jobs=a.jobs, scale=a.scale,
                          backend=a.backend, max_evals=a.max_evals)
    except (ValueError, OSError) as exc:
        print(f"bondgran-calibrate: {exc}", file=sys.stderr)
        return 2
    # a kill (SIGTERM) ends the runs in flight too (finished runs stay in the cache)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    res = calibrate(cfg)
    print(f"bondgran-calibrate: {res.status}; report {os.path.join(cfg.out, 'calibration.md')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
