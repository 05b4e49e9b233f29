# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""The numerical stability stress tests: deck builder, runs and output checks,
shared by bench/stability/run_stability.py (long runs, tables, plots),
tests/lammps/test_stability.py and tests/reliability/test_timestep.py (short
versions in ctest).

Decks for a small bonded periodic block (n^3 spheres) and helpers that run
them through the LAMMPS executable (bondgran.run) and check their thermo output.

Two packings:
  rr = 1: jittered simple-cubic lattice (spacing 2.06 m), diameters in
          [1.96, 2.04] m by a hash of the atom id, bonded with gamma 1.1 (every lattice neighbour: 3 n^3 bonds)
          (the block of tests/lammps/test_pair_packing.py, there with gamma 1.03);
  rr = 3: radii uniform in [1, 3] m (hash of the id), lattice of spacing 6.2 m
          compacted by a frictionless, viscously damped gran/hooke gas to a
          packing fraction of 0.5, then bonded with gamma 1.5.
The time step is a fraction of the pair style's own critical estimate
min sqrt(m_eff/kn): a setup-only pass (run 0) reads the estimate from the
"Pair bondgran: critical time step estimate" line, the real run uses
dt = fraction * estimate and the driver checks the fraction the style prints.

Energy (shadow > 0): besides the thermo snapshots, fix ave/time writes block
means over every step (blocks of `shadow` steps, energy_avg.txt) of pe, ke,
erotate/sphere, E = pe + ke + erot and the velocity-Verlet shadow energy

    H~ = E - dt^2/8 sum_i (|F_i|^2/m_i + |T_i|^2/I_i),   I_i = 0.4 m_i R_i^2.

Velocity Verlet (nve/sphere: the same kick-drift-kick for omega with the
torque) gives v_{n+-1/2} = v_n +- dt/(2m) F_n, so
    m v_{n+1/2}.v_{n-1/2} / 2 = m |v_n|^2 / 2 - dt^2/(8m) |F_n|^2,
and for a linear force F = -K x the leapfrog invariant
v_{n+1/2}^T M v_{n-1/2} / 2 + x_n^T K x_n / 2 is conserved exactly (for one
mode of frequency w and unit mass: p^2/2 + (1 - (w dt)^2/4) w^2 x^2/2): H~ is
that invariant written with the end-of-step values (x_n, v_n, F_n, T_n) that
fix ave/time sees.
E oscillates about H~ by dt^2/8 sum |F|^2/m (bounded, one-sided, ~ dt^2);
what H~ does not conserve comes from what is not linear (bond geometry,
rotation of the shear force), O(strain amplitude ~ 1e-5) of E's oscillation.
first_steps > 0 also writes every step's E and H~ of the first first_steps
steps (energy_first.txt; the run is split there) for the per-step maximum.
"""
import math
import os
import re
import time

from . import readers
from .run import cleanup, run_text

# reference material (the decks' granite-like values); strengths are scaled
# with E unless a case says otherwise, so that the rupture opening over the
# radius (t pi R / E ~ 2.8e-3) is the same for every modulus
E_REF = 5e9
T_REF = 4.5e6
C_REF = 5e6
DENSITY = 2650.0

DEFAULTS = dict(n=6, rr=1, E=E_REF, ratio=0.333333333, t=T_REF, c=C_REF, phib=18.0,
                phir=10.0, zeta=0.0, v0=0.01, erate=0.0, erate2=0.0, steps2=0, steps3=0,
                nthermo=100, fracture=0, dump_every=0, boundary="p p p", shadow=0,
                first_steps=0, spin=1)

PACK_RR1 = """
lattice sc 2.06
region box block 0 {n} 0 {n} 0 {n}
create_box 1 box
create_atoms 1 box
displace_atoms all random 0.01 0.01 0.01 4711 units box
variable h atom sin(id*12.9898)*43758.5453
variable d atom 1.96+0.08*(v_h-floor(v_h))
set group all diameter v_d
set group all density {density}
variable gamma equal 1.1
variable skin equal 0.02
"""

# radii uniform in [1, 3] m: lattice wide enough for the largest pair, then a
# damped frictionless gas compacted to phi 0.5 (a loose, nearly touching packing)
PACK_RR3 = """
lattice sc 6.2
region box block 0 {n} 0 {n} 0 {n}
create_box 1 box
create_atoms 1 box
variable h atom sin(id*12.9898)*43758.5453
variable d atom 2.0+4.0*(v_h-floor(v_h))
set group all diameter v_d
set group all density {density}
pair_style gran/hooke 5e9 NULL 0.0 NULL 0.0 0
pair_coeff * *
neighbor 0.1 bin
neigh_modify every 1 delay 0 check yes
fix cnve all nve/sphere
fix cvisc all viscous 2e5
timestep 2e-4
velocity all set 0.0 0.0 0.0
variable Lend equal ({n}^3*4.0/3.0*PI*10.0/0.5)^(1.0/3.0)
fix cdef all deform 1 x final 0 ${{Lend}} y final 0 ${{Lend}} z final 0 ${{Lend}} remap x units box
thermo 1000
run 3000
unfix cdef
run 1000
unfix cvisc
unfix cnve
velocity all set 0.0 0.0 0.0
variable gamma equal 1.5
variable skin equal 0.04
"""

BODY = """
pair_style bondgran
pair_coeff * * {E} {ratio} {t} {c} {phib} {phir} softening {zeta}
neighbor ${{skin}} bin
neigh_modify every 1 delay 0 check yes
bondgran/create all gamma ${{gamma}}
# decomposition-independent random velocities of spread v0 (hash of the id), no net momentum
variable hx atom sin(id*78.233)*43758.5453
variable hy atom sin(id*37.719)*24634.6345
variable hz atom sin(id*93.989)*17563.1879
variable vx atom {v0}*2.0*(v_hx-floor(v_hx)-0.5)
variable vy atom {v0}*2.0*(v_hy-floor(v_hy)-0.5)
variable vz atom {v0}*2.0*(v_hz-floor(v_hz)-0.5)
velocity all set v_vx v_vy v_vz
velocity all zero linear
fix 1 all {integrator}
timestep {dt}
compute erot all erotate/sphere
variable etot equal pe+ke+c_erot
{shadow}{fracfix}
thermo_style custom step pe ke c_erot v_etot {shadowcols}atoms {fraccols}
thermo_modify format float %.17g lost error
thermo {nthermo}
"""


# E and the shadow energy H~ (see the module docstring), block means every step
SHADOW = """
compute epe all pe
compute eke all ke
compute fq all property/atom fx fy fz tqx tqy tqz mass radius
variable f2m atom (c_fq[1]^2+c_fq[2]^2+c_fq[3]^2)/c_fq[7]
variable t2i atom (c_fq[4]^2+c_fq[5]^2+c_fq[6]^2)/(0.4*c_fq[7]*c_fq[8]^2)
compute fsum all reduce sum v_f2m v_t2i
variable eall equal c_epe+c_eke+c_erot
variable htil equal v_eall-dt*dt/8.0*({fsum})
fix eavg all ave/time 1 {block} {block} c_epe c_eke c_erot v_eall v_htil file energy_avg.txt format " %.17g"
"""
AVG_COLS = ("Step", "pe", "ke", "erot", "E", "H")


def deck(dt, steps, **kw):
    """Deck text. dt = absolute time step (s); steps = run length (0: setup only)."""
    p = dict(DEFAULTS)
    p.update(kw)
    text = ("units si\natom_style sphere\natom_modify map array sort 0 0\n"
            f"boundary {p['boundary']}\n")
    text += "comm_modify vel yes\nnewton on\n"
    pack = PACK_RR1 if p["rr"] == 1 else PACK_RR3
    text += pack.format(n=p["n"], density=DENSITY)
    frac = p["fracture"] or steps == 0
    text += BODY.format(
        E=p["E"], ratio=p["ratio"], t=p["t"], c=p["c"], phib=p["phib"], phir=p["phir"],
        zeta=p["zeta"], v0=p["v0"], dt=dt, nthermo=p["nthermo"],
        fracfix=(f"fix fr all bondgran/fracture {p['nthermo']} frac.txt" if frac else ""),
        # spin 0: orientations frozen (fix nve: no rotation, torques unused, no T^2/I in H~)
        integrator="nve/sphere" if p["spin"] else "nve",
        shadow=(SHADOW.format(block=p["shadow"],
                              fsum="c_fsum[1]+c_fsum[2]" if p["spin"] else "c_fsum[1]")
                if p["shadow"] and steps else ""),
        shadowcols=("v_htil " if p["shadow"] and steps else ""),
        fraccols=("f_fr[1] f_fr[2] f_fr[3] f_fr[4]" if frac else ""))
    if p["dump_every"]:
        text += (f"dump x all custom {p['dump_every']} pos.dump id x y z vx vy vz fx fy fz\n"
                 "dump_modify x sort id format float %.17g\n")
    if steps == 0:
        return text + "run 0\n"
    if p["erate"]:
        e = p["erate"]
        text += f"fix def all deform 1 x erate {e} y erate {e} z erate {e} remap x\n"
    first = p["first_steps"] if p["shadow"] else 0
    if 0 < first < steps:
        # every step's E and H~ of the first steps (the start-up transient holds the
        # largest |E - E0|), then the rest of the run: the same trajectory
        text += ("fix efirst all ave/time 1 1 1 v_eall v_htil file energy_first.txt "
                 "format \" %.17g\"\n"
                 f"run {first}\nunfix efirst\nrun {steps - first}\n")
    else:
        text += f"run {steps}\n"
    if p["steps2"]:
        if p["erate"]:
            text += "unfix def\n"
        if p["erate2"]:
            e = p["erate2"]
            text += f"fix def2 all deform 1 x erate {e} y erate {e} z erate {e} remap x\n"
        text += f"run {p['steps2']}\n"
    if p["steps3"]:
        # hold: the box stays as it is
        if p["steps2"] and p["erate2"]:
            text += "unfix def2\n"
        elif p["erate"] and not p["steps2"]:
            text += "unfix def\n"
        text += f"run {p['steps3']}\n"
    return text


RE_EST = re.compile(r"critical time step estimate min\(sqrt\(m_eff/kn\), sqrt\(m_t/ks\)\) = "
                    r"([0-9.eE+-]+); "
                    r"timestep = ([0-9.eE+-]+) \(([0-9.eE+-]+) of it\)")


def estimate(name="est", **kw):
    """(critical estimate, bonds created) of the block with these parameters."""
    r = run_text(deck(1e-6, 0, **kw), name=name)
    if r.rc != 0:
        raise RuntimeError(f"setup pass failed:\n{r.out[-3000:]}{r.err[-2000:]}")
    m = RE_EST.findall(r.out)
    b = readers.bonds_created(r.out)
    if not m or b is None:
        raise RuntimeError("no critical time step estimate / bond count in:\n" + r.out[-3000:])
    cleanup(r.cwd)
    return float(m[-1][0]), b


class Result:
    """A run with its parsed thermo (all tables concatenated) and diagnostics."""

    def __init__(self, run, frac, est, nbonds):
        self.run, self.frac, self.est, self.nbonds = run, frac, est, nbonds
        self.out = run.out + run.err
        self.error = run.error_message()
        self.printed_fracs = [float(m[2]) for m in RE_EST.findall(run.out)]
        self.cols = {}
        self.nonfinite_rows = 0
        self.nan_text = bool(re.search(r"^\s*\d+\s.*\b(-?nan|-?inf)\b", run.out, re.M | re.I))
        for t in readers.thermo_tables(run.out):
            if "v_etot" not in t:
                continue    # compaction runs of the rr = 3 packing
            for c, vals in t.items():
                self.cols.setdefault(c, []).extend(vals.tolist())
        for vals in zip(*self.cols.values()):
            if not all(math.isfinite(v) for v in vals):
                self.nonfinite_rows += 1

        # block means (fix ave/time, shadow > 0) and the per-step start (first_steps)
        self.avg = read_avg(os.path.join(run.cwd, "energy_avg.txt"), AVG_COLS)
        self.first = read_avg(os.path.join(run.cwd, "energy_first.txt"), ("Step", "E", "H"))

    @property
    def etot(self):
        return self.cols.get("v_etot", [])

    def col(self, name):
        return self.cols.get(name, [])


def read_avg(path, cols):
    """fix ave/time file -> {column: list}; {} if there is none."""
    if not os.path.exists(path):
        return {}
    t = readers.read_columns(path, cols)
    return {c: t[c].tolist() for c in cols}


def run_case(frac, steps, np=1, name="stab", est=None, timeout=3600, **kw):
    """Run the block at dt = frac * (its critical estimate)."""
    if est is None:
        est = estimate(name=name + "-est", **kw)
    dt = frac * est[0]
    r = run_text(deck(dt, steps, **kw), np=np, name=name, timeout=timeout)
    return Result(r, frac, est[0], est[1])


def series_stats(s, e, e0, warm=0):
    """Energy series e at steps s (samples with s > warm), relative to e0:
    drift = (mean of the last tenth - mean of the first tenth) / e0,
    fit_drift = least-squares slope x (last - first step) / e0,
    fluct = max |e - e0| / e0, mean = mean(e) / e0 - 1."""
    pts = [(a, b) for a, b in zip(s, e) if a > warm]
    s = [a for a, _ in pts]
    e = [b for _, b in pts]
    n = len(e)
    w = max(1, n // 10)
    drift = (sum(e[-w:]) / w - sum(e[:w]) / w) / e0
    sm = sum(s) / n
    em = sum(e) / n
    sxx = sum((a - sm) ** 2 for a in s)
    slope = sum((a - sm) * (b - em) for a, b in zip(s, e)) / sxx if sxx > 0 else 0.0
    return dict(drift=drift, fit_drift=slope * (s[-1] - s[0]) / e0,
                fluct=max(abs(x - e0) for x in e) / e0, mean=em / e0 - 1.0, samples=n)


def energy_stats(res, skip=0):
    """Thermo snapshots of E: drift (relative change of the mean total energy
    between the first and the last tenth of the run), max fluctuation |E - E0|/E0,
    least-squares slope times run length over E0 (a step repeated where the run
    is split counts once)."""
    e, s = [], []
    for a, b in zip(res.col("Step")[skip:], res.etot[skip:]):
        if not s or a > s[-1]:
            s.append(a)
            e.append(b)
    e0 = e[0]
    n = len(e)
    w = max(1, n // 10)
    first = sum(e[:w]) / w
    last = sum(e[-w:]) / w
    drift = (last - first) / e0
    fluct = max(abs(x - e0) for x in e) / e0
    sm = sum(s) / n
    em = sum(e) / n
    sxx = sum((a - sm) ** 2 for a in s)
    slope = sum((a - sm) * (b - em) for a, b in zip(s, e)) / sxx if sxx > 0 else 0.0
    fit = slope * (s[-1] - s[0]) / e0
    return dict(drift=drift, fluct=fluct, fit_drift=fit, e0=e0, samples=n)


def counter_checks(res, all_broken=False):
    """List of failed checks on the fix bondgran/fracture counters and thermo."""
    bad = []
    if res.nonfinite_rows or res.nan_text:
        bad.append(f"non-finite thermo values ({res.nonfinite_rows} rows)")
    atoms = res.col("Atoms")
    if atoms and (min(atoms) != max(atoms)):
        bad.append(f"atom count changed {atoms[0]} -> {min(atoms)}")
    f1, f2, f3, f4 = (res.col(f"f_fr[{k}]") for k in (1, 2, 3, 4))
    if not f1:
        return bad + ["no fracture counters in thermo"]
    for name, c in (("[1]", f1), ("[2]", f2), ("[3]", f3)):
        if any(b < a for a, b in zip(c, c[1:])):
            bad.append(f"counter {name} decreases")
    if any(b > a for a, b in zip(f4, f4[1:])):
        bad.append("intact count [4] increases")
    if any(a != b + c for a, b, c in zip(f1, f2, f3)):
        bad.append("[1] != [2] + [3]")
    if any(a + d != res.nbonds for a, d in zip(f1, f4)):
        bad.append(f"[1] + [4] != bonds created ({res.nbonds})")
    if all_broken and f4[-1] != 0:
        bad.append(f"{int(f4[-1])} of {res.nbonds} bonds still intact")
    return bad


# ------------------------------------------------- non-finite values injected
# (the `set` command that injects them into atom 22 of a 4^3 block at step 20)
DETECT = {
    "vx_nan": "set group one vx v_nan",
    "vx_inf": "set group one vx v_inf",
    "omega_nan": "set group one omega v_nan 0 0",
    "omega_inf": "set group one omega v_inf 0 0",
}


def detect_deck(inject):
    return deck(1e-4, 20, n=4) + (
        "variable nan atom 1e308*10-1e308*10\nvariable inf atom 1e308*10\n"
        f"group one id 22\n{inject}\nrun 50\n")


# ------------------------------------------ extreme parameters, heavy breakage
def scaled(E, **kw):
    """Case parameters with strengths scaled by E/E_REF and velocity by sqrt(E/E_REF)."""
    s = E / E_REF
    p = dict(E=E, t=T_REF * s, c=C_REF * s, v0=0.01 * s ** 0.5)
    p.update(kw)
    return p


CASES = [
    ("E1e6", scaled(1e6)),
    ("E1e9", scaled(1e9)),
    ("E1e12", scaled(1e12)),
    ("E1e12_brittle", scaled(1e12, t=T_REF, c=C_REF)),
    ("radii1-3_gamma1.5", scaled(E_REF, rr=3)),
    ("zeta0", scaled(E_REF, zeta=0.0)),
    ("zeta1", scaled(E_REF, zeta=1.0)),
    ("zeta10", scaled(E_REF, zeta=10.0)),
    ("friction0_residual0", scaled(E_REF, phib=0.0, phir=0.0)),
    ("cohesion0", scaled(E_REF, c=0.0)),
    ("tensile0", scaled(E_REF, t=0.0)),
    ("worst_mix", scaled(1e12, rr=3, zeta=10.0, phib=0.0, phir=0.0)),
]
FRAC = 0.1
# isotropic expansion at a strain rate of 1e-3 per critical estimate (1e-4 per
# step at dt = 0.1 estimate) to +50 %, then compression back to 0.95 of the
# initial size: every bond is stretched far beyond its rupture opening, then the
# broken pieces are pressed into a dense frictional packing
RATE = 1e-3
EXPAND = 0.5
SQUEEZE = 0.95 / (1.0 + EXPAND) - 1.0


def extreme_case(name, p, steps1, steps2, nthermo, np=1, steps3=0):
    """Case `name` (parameters p, see CASES) at dt = FRAC x its estimate: expansion
    over steps1 steps, compression over steps2, then steps3 steps holding. Returns
    (the row of checks and counts, (steps, broken fraction) series)."""
    est = estimate(name=f"x-{name}-est", **p)
    dt = FRAC * est[0]
    erate = EXPAND / (steps1 * dt)
    erate2 = SQUEEZE / (steps2 * dt)
    t0 = time.time()
    r = run_case(FRAC, steps1, np=np, est=est, name=f"x-{name}", fracture=1,
                 nthermo=nthermo, erate=erate, erate2=erate2, steps2=steps2, steps3=steps3, **p)
    bad = counter_checks(r, all_broken=True)
    if r.run.rc != 0:
        bad.insert(0, f"rc {r.run.rc}: {r.error}")
    # the first run's estimate (the compression run's is over the contacts left then)
    if r.printed_fracs and abs(r.printed_fracs[0] - FRAC) > 0.01 * FRAC:
        bad.append(f"printed fraction {r.printed_fracs[0]}")
    f1 = r.col("f_fr[1]")
    steps = r.col("Step")
    # step at which all bonds were broken
    # steps counted from the start of the loading (the rr = 3 packing's compaction
    # runs come first)
    allb = next((s - steps[0] for s, a in zip(steps, f1) if a == est[1]), None) if steps else None
    row = dict(case=name, E=p.get("E"), t=p.get("t"), c=p.get("c"), zeta=p.get("zeta", 0),
               phib=p.get("phib", 18.0), phir=p.get("phir", 10.0), rr=p.get("rr", 1),
               steps=steps1 + steps2 + steps3, ranks=np, bonds=est[1], estimate=est[0], dt=dt,
               broken=f1[-1] if f1 else "", tensile=(r.col("f_fr[2]") or [""])[-1],
               shear=(r.col("f_fr[3]") or [""])[-1], intact=(r.col("f_fr[4]") or [""])[-1],
               all_broken_step=allb, emax_over_e0=(max(r.etot) / r.etot[0]) if r.etot else "",
               passed=not bad, failures="; ".join(bad), wall_s=round(time.time() - t0, 1))
    series = ([s - steps[0] for s in steps], [a / est[1] for a in f1])
    cleanup(r.run.cwd)
    return row, series
