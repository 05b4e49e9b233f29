# BONDGRAN same-state triaxial comparison, YADE side: the bonded state written by
# inputs/triaxial/in.triaxial (-var state PREFIX), converted by the driver, loaded
# in YADE's JCFpm as same_state.lmp loads it in LAMMPS. Run by run_triax.py as
#   yade -n -x -j1 bench/yade/triaxial/jcfpm_triax.py SPHERES PARAMS.json OUT
#   SPHERES  "# cell Lx Ly Lz" then "id x y z radius density vx vy vz wx wy wz" per
#            sphere (positions from the cell origin, in atom-ID order)
#   PARAMS   the deck's settings (FILE.vars) plus niso (steps of the isotropic
#            re-load, from the LAMMPS run), emax (largest axial strain), postpk
#            and pastpk (early stop past the peak; postpk 0 = run to emax)
#   OUT      OUT.txt: the loading, every nout steps, the columns of same_state.lmp;
#            OUT.json: bond counts, checks, timings
# Stress: Love-Weber getStress() (YADE: negative in compression), written with the
# sign flipped so that both codes' files are compression positive.
# The lateral servo is fix press/berendsen's law, evaluated at every step by a
# PyRunner between the InteractionLoop and the NewtonIntegrator (see README.md).
# Runs inside YADE's python (globals O, JCFpmMat, sphere, Matrix3, ...).
# SPDX-License-Identifier: GPL-2.0-only
import json
import math
import os
import sys
import time

spheres, params, out = sys.argv[1:4]
par = json.load(open(params))
with open(spheres) as f:
    head = f.readline().split()
    if head[:2] != ["#", "cell"]:
        raise SystemExit(spheres + ": first line must be '# cell Lx Ly Lz'")
    L0 = [float(v) for v in head[2:5]]
    rows = [[float(v) for v in ln.split()] for ln in f if ln.strip()]

P = par["pconf"] * 1e6
K = par["kservo"]
O.periodic = True
O.cell.hSize = Matrix3(L0[0], 0, 0, 0, L0[1], 0, 0, 0, L0[2])
mat = O.materials.append(JCFpmMat(young=par["Emod"], poisson=par["ratio"], density=par["rho"],
                                  tensileStrength=par["tens"], cohesion=par["coh"],
                                  frictionAngle=math.radians(par["fric"]),
                                  residualFrictionAngle=math.radians(par["resid"])))
for r in rows:
    b = sphere((r[1], r[2], r[3]), r[4], material=mat)
    b.state.mass = 4.0 / 3.0 * math.pi * r[4] ** 3 * r[5]   # the data file's own density
    b.state.inertia = Vector3(1, 1, 1) * 0.4 * b.state.mass * r[4] ** 2
    b.state.vel = Vector3(r[6], r[7], r[8])
    b.state.angVel = Vector3(r[9], r[10], r[11])
    O.bodies.append(b)
ids = [int(r[0]) for r in rows]

# the functors are kept as python objects, not looked up by label (a label such as
# "geom" resolves to the yade.geom module: bench/yade/README.md)
bo1 = Bo1_Sphere_Aabb(aabbEnlargeFactor=par["gamma"])
ig2 = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=par["gamma"])
law = Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM()

# servo state: which axes, relaxation time, the constant axial gradient
servo = {"axes": (0, 1, 2), "pdamp": par["pdampc"], "gzz": None}


def stress():
    """Virial stress, compression positive [Pa] (getStress is negative in compression)."""
    s = getStress()
    return [-s[0, 0], -s[1, 1], -s[2, 2]]


def servo_step():
    """fix press/berendsen per axis: mu = (1 - dt/pdamp (P - P_i)/K)^(1/3), applied
    to the next step as velGrad_ii = (mu - 1)/dt (YADE advances the cell by
    hSize += dt velGrad hSize); the axial axis, if any, keeps its own gradient."""
    s = stress()
    g = [0.0, 0.0, 0.0]
    for i in servo["axes"]:
        mu = (1.0 - O.dt / servo["pdamp"] * (P - s[i]) / K) ** (1.0 / 3.0)
        g[i] = (mu - 1.0) / O.dt
    if servo["gzz"] is not None:
        g[2] = servo["gzz"]
    O.cell.velGrad = Matrix3(g[0], 0, 0, 0, g[1], 0, 0, 0, g[2])


O.engines = [
    ForceResetter(),
    InsertionSortCollider([bo1], verletDist=par["skin"]),
    InteractionLoop([ig2], [Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1)], [law]),
    PyRunner(command="servo_step()", iterPeriod=1),
    NewtonIntegrator(damping=par["damp"]),
]
O.dt = par["dt"]


def intact():
    return sum(1 for i in O.interactions if i.isReal and i.phys.isCohesive)


def kinetic():
    """Translational kinetic energy of the velocities less the affine field [J]."""
    g = O.cell.velGrad
    e = 0.0
    for b in O.bodies:
        v = b.state.vel - g * b.state.pos
        e += 0.5 * b.state.mass * v.squaredNorm()
    return e


t0 = time.time()
# step 1 (first step of the re-load): every pair closer than gamma (Ra + Rb) becomes a
# cohesive interaction; then the detection range goes back to contact
O.step()
bonds = intact()
bo1.aabbEnlargeFactor = 1.0
ig2.interactionDetectionFactor = 1.0
if O.engines[1].boundDispatcher.functors[0].aabbEnlargeFactor != 1.0 or \
        O.engines[2].geomDispatcher.functors[0].interactionDetectionFactor != 1.0:
    raise SystemExit("detection range not reset")
O.run(int(par["niso"]) - 1, True)
t_iso = time.time() - t0
s_iso = stress()
bt0, bs0 = law.nbTensCracks, law.nbShearCracks
intact_iso = intact()

# axial loading: constant true strain rate on z (per-step factor exp(-erate dtl), as
# fix deform trate), press/berendsen on x and y
O.dt = par["dtl"]
O.engines[-1].damping = par["dampl"]
servo["axes"] = (0, 1)
servo["pdamp"] = par["pdamp"]
servo["gzz"] = (math.exp(-par["erate"] * par["dtl"]) - 1.0) / par["dtl"]
lz0 = O.cell.hSize[2, 2]
L_axial0 = [O.cell.hSize[i, i] for i in range(3)]
nout = int(par["nout"])
rec = open(out + ".txt", "w")
rec.write("# step lx ly lz sxx syy szz ke broken_tensile broken_shear intact\n")
qpk = epk = 0.0
step = 0
t1 = time.time()
while True:
    O.run(nout, True)
    step += nout
    h = O.cell.hSize
    s = stress()
    nbt, nbs = law.nbTensCracks - bt0, law.nbShearCracks - bs0
    rec.write("%d %.17g %.17g %.17g %.10e %.10e %.10e %.4e %d %d %d\n" % (
        step, h[0, 0], h[1, 1], h[2, 2], s[0], s[1], s[2], kinetic(), nbt, nbs,
        bonds - (law.nbTensCracks + law.nbShearCracks)))
    rec.flush()
    e1 = (lz0 - h[2, 2]) / lz0
    q = s[2] - 0.5 * (s[0] + s[1])
    if q > qpk:
        qpk, epk = q, e1
    if e1 >= par["emax"] or (par["postpk"] > 0 and q < par["postpk"] * qpk
                             and e1 > epk + par["pastpk"]):
        break
rec.close()
res = {"atoms": len(O.bodies), "bonds_created": bonds, "ids_first_last": [ids[0], ids[-1]],
       "niso": int(par["niso"]), "stress_after_iso": s_iso, "cell_after_iso": L_axial0, "iso_tensile": bt0,
       "iso_shear": bs0, "intact_after_iso": intact_iso, "intact_end_counted": intact(),
       "intact_end_formula": bonds - law.nbTensCracks - law.nbShearCracks,
       "load_steps": step, "wall_iso": t_iso, "wall_load": time.time() - t1,
       "detection_factors_end": [O.engines[1].boundDispatcher.functors[0].aabbEnlargeFactor,
                                 O.engines[2].geomDispatcher.functors[0].interactionDetectionFactor],
       "yade_version": yade.config.version}
with open(out + ".json.tmp", "w") as f:
    json.dump(res, f, indent=1)
os.rename(out + ".json.tmp", out + ".json")
