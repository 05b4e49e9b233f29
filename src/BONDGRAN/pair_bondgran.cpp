/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   pair_style bondgran: the plumbing around the contact/bond law of
   bondgran_law.h (neighbours, history, forces, torques, tallies).
------------------------------------------------------------------------- */

#include "pair_bondgran.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>

using namespace LAMMPS_NS;
using namespace BondGran;

static constexpr double DEG2RAD = BondGran::PI / 180.0;
// critical-step estimate (doc/pair_bondgran.rst, "Time step"): the smaller of
// the normal mode sqrt(m_eff/kn) and the shear-rotation mode sqrt(m_t/ks) of
// every bonded or touching pair (normal_mode_dt2(), shear_mode_dt2() of the
// law). Warn when the time step exceeds DT_SAFE_FRACTION of it: a bonded block
// becomes unstable near the estimate itself (measured by bench/stability, see
// bench/results/ and doc/pair_bondgran.rst), so this keeps a margin of about 2
// below that limit, with the decks' time steps under it
static constexpr double DT_SAFE_FRACTION = 0.6;
// ks/kn accepted by pair_coeff: beyond 1 the shear springs are stiffer than
// the normal ones and the packing's Poisson ratio (1 - a)/(4 + a) is negative
static constexpr double RATIO_MAX = 1.0;

/* ---------------------------------------------------------------------- */

PairBondgran::PairBondgran(LAMMPS *lmp) : Pair(lmp)
{
  single_enable = 1;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  restartinfo = 1;
  writedata = 1;
  beyond_contact = 1;                 // bonded pairs act beyond contact
  nondefault_history_transfer = 1;    // only the shear force flips sign
  single_extra = 6;
  svector = new double[single_extra];
  comm_reverse = 1;

  fix_history = nullptr;
  record_events = 0;
  allocated_types = 0;
  material = nullptr;
  bondcut = nullptr;
  maxrad = onerad = nullptr;
  create_gamma = 0.0;
  dt_report_pending = 0;
  dtcrit_local = 0.0;
  nbond_last = -1;
  nbreak_local = 0;
  nbond_atom = nullptr;
  nmax_atom = 0;

  // placeholder keeps the history fix at this position in the fix list
  // (replaced by it in init_style)
  modify->add_fix("NEIGH_HISTORY_BG_DUMMY" + std::to_string(instance_me) + " all DUMMY");
}

/* ---------------------------------------------------------------------- */

PairBondgran::~PairBondgran()
{
  if (copymode) return;
  delete[] svector;
  if (!fix_history)
    modify->delete_fix("NEIGH_HISTORY_BG_DUMMY" + std::to_string(instance_me));
  else
    modify->delete_fix("NEIGH_HISTORY_BG" + std::to_string(instance_me));
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(bondcut);
    for (int i = 0; i <= allocated_types; i++) delete[] material[i];
    delete[] material;
    delete[] maxrad;
    delete[] onerad;
  }
  memory->destroy(nbond_atom);
}

/* ---------------------------------------------------------------------- */

void PairBondgran::allocate()
{
  allocated = 1;
  int n = atom->ntypes;
  allocated_types = n;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(bondcut, n + 1, n + 1, "pair:bondcut");
  material = new Material *[n + 1];
  for (int i = 0; i <= n; i++) material[i] = new Material[n + 1];
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      setflag[i][j] = 0;
      bondcut[i][j] = 0.0;
    }
  constants.assign((size_t) (n + 1) * (n + 1), PairConstants());
  maxrad = new double[n + 1];
  onerad = new double[n + 1];
  for (int i = 0; i <= n; i++) maxrad[i] = onerad[i] = 0.0;
}

/* ---------------------------------------------------------------------- */

void PairBondgran::settings(int narg, char **arg)
{
  if (narg != 0)
    error->all(FLERR, "Illegal pair_style bondgran command: takes no arguments (got '{}')", arg[0]);
  // as a sub-style of pair_style hybrid (force->pair is the hybrid style while
  // it sets up its sub-styles, this one not yet counted): at most once, since
  // bondgran/create, the fixes and the restart files address one instance
  if (force->pair && force->pair != this && force->pair_match("bondgran", 1) != nullptr)
    error->all(FLERR,
               "Illegal pair_style {} command: bondgran may appear only once in it (got it "
               "twice); use one bondgran sub-style and set each type pair's material with "
               "pair_coeff",
               force->pair_style);
}

/* ---------------------------------------------------------------------- */

Material PairBondgran::parse_material(int narg, char **arg) const
{
  // E ratio tensile cohesion friction residual [softening zeta]
  static const char *names[] = {"E", "ratio", "tensile", "cohesion", "friction", "residual"};
  double v[6];
  for (int k = 0; k < 6; k++) {
    v[k] = utils::numeric(FLERR, arg[k], false, lmp);
    if (!std::isfinite(v[k]))
      error->all(FLERR, "Pair_coeff bondgran: {} must be finite (got '{}')", names[k], arg[k]);
  }
  if (v[0] <= 0.0) error->all(FLERR, "Pair_coeff bondgran: E must be > 0 (got {})", arg[0]);
  if (v[1] < 0.0 || v[1] > RATIO_MAX)
    error->all(FLERR, "Pair_coeff bondgran: ratio (ks/kn) must be >= 0 and <= {} (got {})",
               RATIO_MAX, arg[1]);
  if (v[2] < 0.0) error->all(FLERR, "Pair_coeff bondgran: tensile must be >= 0 (got {})", arg[2]);
  if (v[3] < 0.0) error->all(FLERR, "Pair_coeff bondgran: cohesion must be >= 0 (got {})", arg[3]);
  if (v[4] < 0.0 || v[4] >= 90.0)
    error->all(FLERR, "Pair_coeff bondgran: friction must be in [0, 90) degrees (got {})", arg[4]);
  if (v[5] < 0.0 || v[5] >= 90.0)
    error->all(FLERR, "Pair_coeff bondgran: residual must be in [0, 90) degrees (got {})", arg[5]);

  Material m;
  m.E = v[0];
  m.ratio = v[1];
  m.tensile = v[2];
  m.cohesion = v[3];
  m.tan_phib = std::tan(v[4] * DEG2RAD);
  m.tan_phir = std::tan(v[5] * DEG2RAD);
  m.zeta = 0.0;

  int iarg = 6;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "softening") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Pair_coeff bondgran: keyword softening needs a value");
      m.zeta = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!std::isfinite(m.zeta) || m.zeta < 0.0)
        error->all(FLERR, "Pair_coeff bondgran: softening zeta must be >= 0 (got {})",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Pair_coeff bondgran: unknown keyword '{}'", arg[iarg]);
    }
  }
  return m;
}

void PairBondgran::coeff(int narg, char **arg)
{
  if (narg < 8)
    error->all(FLERR,
               "Incorrect args for pair coefficients: pair_coeff I J E ratio tensile cohesion "
               "friction residual [softening zeta] (got {} arguments)",
               narg);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  Material m = parse_material(narg - 2, &arg[2]);

  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      material[i][j] = material[j][i] = m;
      setflag[i][j] = 1;
      count++;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients: no type pair selected");
}

/* ---------------------------------------------------------------------- */

void PairBondgran::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "Pair style bondgran requires atom style sphere (per-atom radius, rmass, omega "
               "and torque)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "Pair style bondgran requires ghost atoms to store velocity: use comm_modify vel "
               "yes");

  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR,
               "Pair style bondgran does not support run_style respa (the bond forces and "
               "their history are advanced once per step): use run_style verlet");

  check_integrators();

  // a plain (cutoff-based) half list: every pair within the largest bond length
  // plus skin is listed, so intact bonds longer than the contact range are never
  // dropped; unbonded far pairs are skipped cheaply in compute()
#if LAMMPS_VERSION_NUMBER >= 20220324
  neighbor->add_request(this, NeighConst::REQ_HISTORY);
#else
  int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->history = 1;
#endif

  if (fix_history == nullptr) {
    auto cmd =
        fmt::format("NEIGH_HISTORY_BG{} all NEIGH_HISTORY/BONDGRAN {}", instance_me, (int) H_SIZE);
    fix_history = dynamic_cast<FixNeighHistory *>(
        modify->replace_fix("NEIGH_HISTORY_BG_DUMMY" + std::to_string(instance_me), cmd, 1));
    fix_history->pair = this;
  }
#if LAMMPS_VERSION_NUMBER >= 20220915
  fix_history = dynamic_cast<FixNeighHistory *>(
      modify->get_fix_by_id("NEIGH_HISTORY_BG" + std::to_string(instance_me)));
  if (!fix_history) error->all(FLERR, "Could not find pair bondgran neighbour history fix");
#else
  int ifix = modify->find_fix("NEIGH_HISTORY_BG" + std::to_string(instance_me));
  if (ifix < 0) error->all(FLERR, "Could not find pair bondgran neighbour history fix");
  fix_history = dynamic_cast<FixNeighHistory *>(modify->fix[ifix]);
#endif

  // largest radius per type (for the contact range)
  int ntypes = atom->ntypes;
  for (int i = 1; i <= ntypes; i++) onerad[i] = 0.0;
  double *radius = atom->radius;
  int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) onerad[type[i]] = MAX(onerad[type[i]], radius[i]);
  MPI_Allreduce(&onerad[1], &maxrad[1], ntypes, MPI_DOUBLE, MPI_MAX, world);

  dt_report_pending = 1;
  dtcrit_local = 0.0;
  dt2_normal_local = dt2_shear_local = 1.0e300;
  // nbond_last and nbreak_local carry over from the previous run, so that bonds
  // lost between runs are reported at the next setup
}

/* ----------------------------------------------------------------------
   the bonds' shear forces act through torques: an integrator that moves the
   atoms without turning them (fix nve instead of fix nve/sphere) makes the
   spheres behave as if clamped against rotation. Warn once per fix.
------------------------------------------------------------------------- */

void PairBondgran::check_integrators()
{
  if (comm->me != 0) return;
  static const char *const translation_only[] = {"nve", "nve/limit", "nve/noforce", "nvt",
                                                 "npt", "nph",       "nvk"};
  for (int k = 0; k < modify->nfix; k++) {
    const Fix *fix = modify->fix[k];
    for (const char *style : translation_only)
      if (strcmp(fix->style, style) == 0) {
        const std::string key = std::string(fix->id) + " " + fix->style + ";";
        if (warned_integrators.find(key) == std::string::npos) {
          warned_integrators += key;
          error->warning(FLERR,
                         "Pair bondgran: fix {} ({}) integrates the translation only: its "
                         "spheres never rotate, so the bonds' shear forces act on spheres "
                         "clamped against rotation; use fix nve/sphere",
                         fix->id, fix->style);
        }
      }
  }
}

/* ---------------------------------------------------------------------- */

double PairBondgran::init_one(int i, int j)
{
  if (!allocated) allocate();
  if (setflag[i][j] == 0) {
    if (setflag[i][i] == 0 || setflag[j][j] == 0)
      error->all(FLERR, "All pair coeffs are not set (pair_style bondgran, types {} {})", i, j);
    // mixing: each side keeps its own material; kn, ks are combined per pair
    material[i][j] = material[i][i];
    material[j][i] = material[j][j];
  }
  const int nt = allocated_types + 1;
  constants[(size_t) i * nt + j] = pair_constants(material[i][j], material[j][i]);
  constants[(size_t) j * nt + i] = pair_constants(material[j][i], material[i][j]);
  double cut = maxrad[i] + maxrad[j];
  cut = MAX(cut, bondcut[i][j]);
  cut = MAX(cut, bondcut[j][i]);
  if (create_gamma > 0.0) cut = MAX(cut, create_gamma * (maxrad[i] + maxrad[j]));
  bondcut[j][i] = bondcut[i][j] = MAX(bondcut[i][j], bondcut[j][i]);
  return cut;
}

/* ---------------------------------------------------------------------- */

BondGran::PairParams PairBondgran::params(int i, int j) const
{
  // the pair loop's own table (filled in init_one), so that the bond creation
  // and the lost-bond check use the loop's constants (kn here with 1/(Ra + Rb)
  // itself, the loop's from 1/(r^2 (Ra + Rb)): the same to rounding)
  const double Ra = atom->radius[i], Rb = atom->radius[j];
  return make_params(type_pair(atom->type[i], atom->type[j]), Ra, Rb, 1.0 / (Ra + Rb));
}

bool PairBondgran::type_pair_can_bond(int itype, int jtype) const
{
  return type_pair(itype, jtype).can_bond;
}

void PairBondgran::note_bond_range(int itype, int jtype, double dmax)
{
  bondcut[itype][jtype] = MAX(bondcut[itype][jtype], dmax);
  bondcut[jtype][itype] = bondcut[itype][jtype];
}

void PairBondgran::finish_bond_creation(bigint ncreated)
{
  // make the bond ranges global and forget the creation range
  int n = atom->ntypes;
  std::vector<double> loc, glob((size_t) (n + 1) * (n + 1));
  loc.reserve(glob.size());
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) loc.push_back(bondcut[i][j]);
  MPI_Allreduce(loc.data(), glob.data(), (int) loc.size(), MPI_DOUBLE, MPI_MAX, world);
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) bondcut[i][j] = glob[(size_t) i * (n + 1) + j];
  create_gamma = 0.0;
  if (nbond_last >= 0) nbond_last += ncreated;
}

/* ---------------------------------------------------------------------- */

void PairBondgran::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  // the setup pass at the start of a run re-evaluates forces from the stored
  // history without advancing it (as LAMMPS' granular styles do)
  const bool update_history = (update->setupflag == 0);
  if (!events.empty()) events.clear();
  if (!lost_events.empty()) {
    events.swap(lost_events);
    lost_events.clear();
  }

  if (neighbor->ago == 0) check_bond_count();

  // critical-step estimate over the pairs this step evaluates (a pass of its
  // own, once per run, so the pair loop does not carry it)
  const bool track_dt = dt_report_pending != 0;
  const double dtmin2 = track_dt ? min_dt2_evaluated_pairs() : 0.0;

  if (update_history) {
    if (evflag) {
      if (force->newton_pair)
        eval<1, 1, 1>(eflag);
      else
        eval<1, 1, 0>(eflag);
    } else {
      if (force->newton_pair)
        eval<1, 0, 1>(eflag);
      else
        eval<1, 0, 0>(eflag);
    }
  } else {
    if (evflag) {
      if (force->newton_pair)
        eval<0, 1, 1>(eflag);
      else
        eval<0, 1, 0>(eflag);
    } else {
      if (force->newton_pair)
        eval<0, 0, 1>(eflag);
      else
        eval<0, 0, 0>(eflag);
    }
  }

  if (track_dt) {
    dtcrit_local = (dtmin2 < 1.0e300) ? std::sqrt(dtmin2) : 0.0;
    report_dt();
  }
}

/* ----------------------------------------------------------------------
   the pair loop: for each pair, gather its positions, radii, spins and history,
   let the law evaluate it (evaluate_pair: geometry, kinematics, forces and the
   history update), and tally forces, torques and energy/virial.
   UPDATE: advance the history (not in setup passes), EVFLAG: energy/virial
   tallies requested, NEWTON_PAIR: newton on for pairs

   Neighbour flags (firstflag, "touch") of the history fix: 0 = no history
   (never bonded, shear force zero), 1 = history to keep, TOUCH_APART = a broken
   bond apart whose shear force has been cleared. The history fix only tests
   them for nonzero (and restores kept pairs as 1 after a rebuild), so far pairs
   flagged 0 or TOUCH_APART cost one distance check and no history access.
------------------------------------------------------------------------- */

static constexpr int TOUCH_APART = 2;
static constexpr int PREFETCH_AHEAD = 4;

// the pair loop's body is a lambda called from two loops (bond section, rest):
// it must be inlined into both
#if defined(__GNUC__)
#define BONDGRAN_LAMBDA_INLINE __attribute__((always_inline))
#else
#define BONDGRAN_LAMBDA_INLINE
#endif

// A pair at or beyond touching (rsq >= radsum^2) that is not known to be an
// intact bond: true when there is nothing to evaluate. Pairs without history
// cost one flag test; a contact that has just separated has its shear history
// cleared; a broken bond beyond its reference distance is cleared the same way
// and kept as broken. An intact bond beyond contact (in the rest of the list)
// and a broken bond made at a gap that is still closer than its reference are
// left to the law.
template <int UPDATE>
static BONDGRAN_INLINE bool nothing_to_evaluate(int &touch, double *h, double rsq, double radsum)
{
  if (touch == 0 || touch == TOUCH_APART) return true;
  const double flag = h[H_FLAG];
  if (flag == FLAG_NONE) {
    touch = 0;
    separate(h, radsum, radsum);
    return true;
  }
  if (flag != FLAG_BONDED && !(rsq < h[H_D0] * h[H_D0])) {
    if (UPDATE) {
      separate(h, radsum, radsum);
      touch = TOUCH_APART;
    }
    return true;
  }
  return false;
}

/* ----------------------------------------------------------------------
   a rupture found by the pair loop: counted once over all ranks (with newton
   off a pair with a ghost partner is evaluated on both ranks) and recorded for
   fix bondgran/fracture (inlined: the loop's result then stays in registers)
------------------------------------------------------------------------- */

BONDGRAN_INLINE void PairBondgran::record_rupture(int i, int j, const ContactGeometry &g,
                                                  const Result &res, bool newton_pair)
{
  const tagint *tag = atom->tag;
  if (!(newton_pair || j < atom->nlocal || tag[i] < tag[j])) return;
  nbreak_local++;
  if (record_events > 0)
    events.push_back(make_event(update, tag[i], atom->mask[i], tag[j], atom->mask[j], atom->x[i],
                                g.ra, g.n, res));
}

// (the pair loop: three versions, see BONDGRAN_ISA_CLONES in pair_bondgran.h)
template <int UPDATE, int EVFLAG, int NEWTON_PAIR> void PairBondgran::eval(int eflag)
{
  double **x = atom->x;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const double dt = update->dt;
  const int nt = allocated_types + 1;

  const int inum = list->inum;
  if (inum == 0) return;
  // the per-atom arrays are contiguous (x[j] = x[0] + 3 j): indexing them
  // flat saves the load of the row pointer per neighbour
  const double *xx = x[0], *ww = omega[0];
  double *ff = f[0], *tt = torque[0];
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthist = fix_history->firstvalue;
  // the bond sections are those of the current list only
  const bool bond_section_ok =
      (bond_section_build == neighbor->lastcall) && ((int) bond_section.size() >= atom->nlocal);

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const double wi[3] = {omega[i][0], omega[i][1], omega[i][2]};
    // forces and torques on i, summed here and added once after its pairs
    double fxi = 0.0, fyi = 0.0, fzi = 0.0, txi = 0.0, tyi = 0.0, tzi = 0.0;
    const double radi = radius[i];
    const PairConstants *constants_i = constants.data() + (size_t) type[i] * nt;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *touch = firsttouch[i];
    double *allhist = firsthist[i];

    // the list holds the intact bonds of the last rebuild first (prune_list):
    // [0, nbond_first) bond section, [nbond_first, jnum) everything else
    // (every entry is handled correctly in either section: the section only
    // lets intact bonds skip the distance test, so a stale count is harmless)
    const int nbond_first = bond_section_ok ? MIN(bond_section[i], jnum) : 0;

    // gather: the pair's branch vector, radii and spins
    auto gather = [&](const int jj, PairInput &in) BONDGRAN_LAMBDA_INLINE {
      const int j = jlist[jj] & NEIGHMASK;
#if defined(__GNUC__)
      // the positions of a later neighbour, whose load otherwise stalls the loop
      if (jj + PREFETCH_AHEAD < jnum)
        __builtin_prefetch(xx + 3 * (jlist[jj + PREFETCH_AHEAD] & NEIGHMASK));
#endif
      in.d[0] = xi - xx[3 * j + 0];
      in.d[1] = yi - xx[3 * j + 1];
      in.d[2] = zi - xx[3 * j + 2];
      in.rsq = in.d[0] * in.d[0] + in.d[1] * in.d[1] + in.d[2] * in.d[2];
      in.Ra = radi;
      in.Rb = radius[j];
      in.wa = wi;
      in.wb = ww + 3 * j;
      return j;
    };

    // the law (kinematics, then forces and history) of a pair to evaluate,
    // whose geometry g is known, and the tally of its forces
    auto law_and_tally = [&](const int jj, const int j, const PairInput &in, ContactGeometry &g,
                             double *h) BONDGRAN_LAMBDA_INLINE {
      pair_kinematics(in, dt, h, UPDATE, g);
      const PairResult res = evaluate_pair(constants_i[type[j]], g, h, UPDATE);
      if (UPDATE && res.broke != Break::NONE) record_rupture(i, j, g, res, NEWTON_PAIR);
      // intact bonds and contacts carry a history worth keeping
      touch[jj] = 1;

      // tally
      const double fn = res.fn, *fs = res.fs, *n = g.n;
      if (fn == 0.0 && fs[0] == 0.0 && fs[1] == 0.0 && fs[2] == 0.0) return;
      const double fx = fn * n[0] + fs[0];
      const double fy = fn * n[1] + fs[1];
      const double fz = fn * n[2] + fs[2];
      // n x fs
      const double cx = n[1] * fs[2] - n[2] * fs[1];
      const double cy = n[2] * fs[0] - n[0] * fs[2];
      const double cz = n[0] * fs[1] - n[1] * fs[0];
      const double ra = g.ra, rb = g.rb;

      fxi += fx;
      fyi += fy;
      fzi += fz;
      txi -= ra * cx;
      tyi -= ra * cy;
      tzi -= ra * cz;
      if (NEWTON_PAIR || j < nlocal) {
        ff[3 * j + 0] -= fx;
        ff[3 * j + 1] -= fy;
        ff[3 * j + 2] -= fz;
        tt[3 * j + 0] -= rb * cx;
        tt[3 * j + 1] -= rb * cy;
        tt[3 * j + 2] -= rb * cz;
      }

      if (EVFLAG) {
        const double evdwl = eflag ? elastic_energy(res.kn, res.ks, fn, fs) : 0.0;
        ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, evdwl, 0.0, fx, fy, fz, in.d[0], in.d[1], in.d[2]);
      }
    };

    // one pair: gather, the distance test, geometry, law and tally. In the
    // bond section an intact bond is evaluated whatever its distance: no
    // distance branch (which is unpredictable for bonds near contact)
    auto one_pair = [&](const int jj, auto section) BONDGRAN_LAMBDA_INLINE {
      PairInput in;
      const int j = gather(jj, in);
      const double radsum = in.Ra + in.Rb;
      double *h = &allhist[H_SIZE * jj];
      const bool intact_bond = decltype(section)::value && h[H_FLAG] == FLAG_BONDED;
      if (!intact_bond && in.rsq >= radsum * radsum &&
          nothing_to_evaluate<UPDATE>(touch[jj], h, in.rsq, radsum))
        return;
      // NaN positions (every comparison false) and coincident atoms (r = 0) come
      // here too; they give a non-finite force, caught after the loop
      ContactGeometry g;
      pair_geometry(in, g);
      law_and_tally(jj, j, in, g, h);
    };
    int jj = 0;
    for (; jj < nbond_first; jj++) one_pair(jj, std::true_type());
    for (; jj < jnum; jj++) one_pair(jj, std::false_type());
    f[i][0] += fxi;
    f[i][1] += fyi;
    f[i][2] += fzi;
    torque[i][0] += txi;
    torque[i][1] += tyi;
    torque[i][2] += tzi;
  }

  // every pair force went into f[i] of its list owner i: one finiteness check
  // per atom instead of per pair (the sum is non-finite if any term is)
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!std::isfinite(f[i][0] + f[i][1] + f[i][2] + torque[i][0] + torque[i][1] + torque[i][2]))
      nonfinite_force_error(i);
  }
}

/* ----------------------------------------------------------------------
   min over the pairs the pair loop evaluates (intact bonds, touching pairs) of
   m_eff/kn, the square of the critical-step estimate (1e300 if none)
------------------------------------------------------------------------- */

double PairBondgran::min_dt2_evaluated_pairs() const
{
  double **x = atom->x;
  const double *radius = atom->radius, *rmass = atom->rmass;
  const int *type = atom->type;
  double dtn2 = 1.0e300, dts2 = 1.0e300;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int *touch = fix_history->firstflag[i];
    const double *allhist = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double radsum = radius[i] + radius[j];
      const bool bonded = touch[jj] != 0 && touch[jj] != TOUCH_APART &&
          allhist[H_SIZE * jj + H_FLAG] == FLAG_BONDED;
      if (!(rsq < radsum * radsum) && !bonded) continue;
      double kn, ks;
      stiffness(type_pair(type[i], type[j]), radius[i], radius[j], 1.0 / radsum, kn, ks);
      const double mi = rmass[i], mj = rmass[j];
      if (kn > 0.0) {
        const double t2 = normal_mode_dt2(kn, mi, mj);
        if (t2 < dtn2) dtn2 = t2;
      }
      if (ks > 0.0) {
        const double r = std::sqrt(rsq);
        const double ra = r * radius[i] / radsum, rb = r * radius[j] / radsum;
        const double t2 = shear_mode_dt2(ks, mi, radius[i], ra, mj, radius[j], rb);
        if (t2 < dts2) dts2 = t2;
      }
    }
  }
  // the two modes apart for the message of report_dt()
  dt2_normal_local = dtn2;
  dt2_shear_local = dts2;
  return MIN(dtn2, dts2);
}

/* ----------------------------------------------------------------------
   error path of the finiteness check: name the pair that caused it
------------------------------------------------------------------------- */

static bool finite3(const double *a)
{
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

void PairBondgran::nonfinite_force_error(int iatom)
{
  double **x = atom->x, **v = atom->v, **omega = atom->omega;
  tagint *tag = atom->tag;
  const bigint step = update->ntimestep;
  const int inum = list->inum;
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const double *allhist = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (i != iatom && j != iatom) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (!(rsq > 0.0))
        error->one(FLERR,
                   "Pair bondgran: atoms {} and {} coincide or have non-finite positions at "
                   "step {}",
                   tag[i], tag[j], step);
      bool ok = finite3(v[i]) && finite3(v[j]) && finite3(omega[i]) && finite3(omega[j]);
      for (int k = 0; k < H_SIZE; k++) ok = ok && std::isfinite(allhist[H_SIZE * jj + k]);
      if (!ok)
        error->one(FLERR,
                   "Pair bondgran: non-finite force between atoms {} and {} at step {} (a "
                   "non-finite velocity, spin or history: the integration blew up, reduce the "
                   "timestep)",
                   tag[i], tag[j], step);
    }
  }
  error->one(FLERR,
             "Pair bondgran: non-finite force on atom {} at step {} (the integration blew up: "
             "reduce the timestep)",
             tag[iatom], step);
}

/* ----------------------------------------------------------------------
   bonds that moved beyond the list cutoff (so beyond their rupture length)
   between force evaluations break in tension at the list rebuild
------------------------------------------------------------------------- */

void PairBondgran::break_lost_bonds(int nlocal, const int *npartner, tagint **partner,
                                    double **valuepartner)
{
  if (atom->map_style == Atom::MAP_NONE) return;    // checked by the bond count instead
  double **x = atom->x;
  double *radius = atom->radius;
  tagint *tag = atom->tag;
  int *mask = atom->mask;
  for (int i = 0; i < nlocal; i++) {
    for (int m = 0; m < npartner[i]; m++) {
      double *v = &valuepartner[i][H_SIZE * m];
      if (v[H_FLAG] != FLAG_BONDED) continue;
      const tagint t = partner[i][m];
      int j = atom->map(t);
      // centre distance (-1: the partner is not on this rank) and unit normal
      double dist = -1.0, n[3] = {0.0, 0.0, 0.0};
      PairParams p;
      if (j >= 0) {
        j = domain->closest_image(i, j);
        const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
        const double rsq = dx * dx + dy * dy + dz * dz;
        // still listed (within the list cutoff): the force evaluation handles it
        if (rsq < neighbor->cutneighsq[atom->type[i]][atom->type[j]]) continue;
        dist = std::sqrt(rsq);
        p = params(i, j);
        if (dist > 0.0) {
          n[0] = dx / dist;
          n[1] = dy / dist;
          n[2] = dz / dist;
        }
      } else {
        p = params(i, i);    // partner far beyond the ghost cutoff
      }
      // beyond the list's reach but not beyond the rupture length: the bond is
      // intact and would be lost, which only a practically unbreakable bond
      // (opening > radius sum) stretched that far can cause
      const double rs = (j >= 0) ? radius[i] + radius[j] : 2.0 * radius[i];
      const BondReach reach = bond_reach(p, v[H_D0], rs);
      if (reach.capped() && (dist < 0.0 || dist <= reach.rupture))
        error->one(FLERR,
                   "Pair bondgran: intact bond between atoms {} and {} stretched beyond the "
                   "neighbour range (opening more than the radius sum {}); its rupture opening "
                   "is {} (check the units of E and tensile)",
                   tag[i], t, rs, reach.rupture - v[H_D0]);
      const Result lost = lose_bond(p, v);
      // both atoms hold the bond in their partner arrays: count it once
      if (tag[i] > t) continue;
      nbreak_local++;
      if (record_events <= 0) continue;
      const double ra = (j >= 0) ? dist * radius[i] / (radius[i] + radius[j]) : radius[i];
      lost_events.push_back(
          make_event(update, tag[i], mask[i], t, (j >= 0) ? mask[j] : 0, x[i], ra, n, lost));
    }
  }
}

/* ----------------------------------------------------------------------
   The list cutoff covers the longest possible bond of a type pair, so for
   most unbonded pairs it is far beyond contact. Right after each rebuild,
   drop the pairs without history that are farther apart than their radius
   sum plus the skin (they cannot touch before the next rebuild, since each
   atom moves less than skin/2), and those beyond the creation range when
   bondgran/create is building bonds. Lists, flags and history stay aligned.
------------------------------------------------------------------------- */

void PairBondgran::prune_list(int **firstflag, double **firstvalue)
{
  if (!list) return;
  double **x = atom->x;
  double *radius = atom->radius;
  const double skin = neighbor->skin;
  const double create_range = (create_gamma > 1.0) ? create_gamma : 1.0;
  const int inum = list->inum;
  if ((int) bond_section.size() < atom->nmax) bond_section.resize(atom->nmax);
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    int *jlist = list->firstneigh[i];
    int *flags = firstflag[i];
    double *hist = firstvalue[i];
    const int jnum = list->numneigh[i];
    // intact bonds move to the front in their order (k <= jj: a forward copy),
    // the other kept pairs wait in the scratch arrays and follow them
    int k = 0;
    int nrest = 0;
    if ((int) scratch_j.size() < jnum) {
      scratch_j.resize(jnum);
      scratch_flag.resize(jnum);
      scratch_hist.resize((size_t) jnum * H_SIZE);
    }
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double *h = &hist[H_SIZE * jj];
      if (h[H_FLAG] == FLAG_BONDED) {
        if (k != jj) {
          jlist[k] = jlist[jj];
          flags[k] = flags[jj];
          memcpy(&hist[H_SIZE * k], h, H_SIZE * sizeof(double));
        }
        k++;
        continue;
      }
      bool keep = (h[H_FLAG] != FLAG_NONE);
      if (!keep) {
        const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
        const double radsum = radius[i] + radius[j];
        const double reach = MAX(radsum + skin, create_range * radsum);
        keep = (dx * dx + dy * dy + dz * dz < reach * reach);
      }
      if (!keep) continue;
      scratch_j[nrest] = jlist[jj];
      scratch_flag[nrest] = flags[jj];
      memcpy(&scratch_hist[(size_t) H_SIZE * nrest], h, H_SIZE * sizeof(double));
      nrest++;
    }
    bond_section[i] = k;
    if (nrest > 0) {
      memcpy(&jlist[k], scratch_j.data(), nrest * sizeof(int));
      memcpy(&flags[k], scratch_flag.data(), nrest * sizeof(int));
      memcpy(&hist[H_SIZE * k], scratch_hist.data(), (size_t) H_SIZE * nrest * sizeof(double));
    }
    list->numneigh[i] = k + nrest;
  }
  bond_section_build = neighbor->lastcall;
}

/* ----------------------------------------------------------------------
   print the critical time step estimate once per run (collective)
------------------------------------------------------------------------- */

void PairBondgran::report_dt()
{
  dt_report_pending = 0;
  double loc[2] = {
      (dtcrit_local > 0.0 && dt2_normal_local < 1.0e300) ? std::sqrt(dt2_normal_local) : 1.0e300,
      (dtcrit_local > 0.0 && dt2_shear_local < 1.0e300) ? std::sqrt(dt2_shear_local) : 1.0e300};
  double all[2];
  MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_MIN, world);
  const double normal = all[0], shear = all[1];
  const double glob = MIN(normal, shear);
  const char *which = (shear < normal) ? "shear-rotation" : "normal";
  // beyond the estimate a bonded packing blows up (bench/stability, results in
  // bench/results/), often without any non-finite number:
  // bonds break and the packing turns into a hot gas. Refuse it outright.
  if (glob < 1.0e300 && update->dt > glob)
    error->all(FLERR,
               "Pair bondgran: timestep {:.6g} exceeds the critical time step estimate "
               "min(sqrt(m_eff/kn), sqrt(m_t/ks)) = {:.6g} ({:.3g} of it; set by the {} mode): "
               "the integration is unstable; use at most {} of the estimate",
               update->dt, glob, update->dt / glob, which, DT_SAFE_FRACTION);
  if (comm->me != 0) return;
  if (glob >= 1.0e300) {
    utils::logmesg(lmp,
                   "Pair bondgran: no bonds or contacts yet, no critical time step estimate\n");
    return;
  }
  utils::logmesg(lmp,
                 "Pair bondgran: critical time step estimate min(sqrt(m_eff/kn), sqrt(m_t/ks)) = "
                 "{:.6g}; timestep = {:.6g} ({:.3g} of it); normal mode {:.6g}, shear-rotation "
                 "mode {}\n",
                 glob, update->dt, update->dt / glob, normal,
                 shear < 1.0e300 ? fmt::format("{:.6g}", shear) : std::string("none (ks = 0)"));
  if (update->dt > DT_SAFE_FRACTION * glob && update->dt <= glob)
    error->warning(FLERR,
                   "Pair bondgran: timestep {:.6g} exceeds {} x the critical estimate {:.6g} "
                   "(set by the {} mode); the integration may be unstable",
                   update->dt, DT_SAFE_FRACTION, glob, which);
}

/* ----------------------------------------------------------------------
   after a neighbour list rebuild, every intact bond must still be listed
------------------------------------------------------------------------- */

void PairBondgran::check_bond_count()
{
  bigint loc[2] = {count_intact_local(), nbreak_local}, glob[2];
  nbreak_local = 0;
  MPI_Allreduce(loc, glob, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (nbond_last >= 0 && update->setupflag != 0 && glob[0] < nbond_last - glob[1] && comm->me == 0)
    error->warning(FLERR,
                   "Pair bondgran: {} intact bonds were lost since the last run (atoms deleted, "
                   "or moved beyond the bond range with no atom map to detect it)",
                   nbond_last - glob[1] - glob[0]);
  if (nbond_last >= 0 && update->setupflag == 0) {
    const bigint expected = nbond_last - glob[1];
    if (glob[0] != expected)
      error->all(FLERR,
                 "Pair bondgran: {} intact bonds are missing from the neighbour list after "
                 "re-neighbouring at step {} (expected {}, found {}); this is a bug or the "
                 "neighbour cutoff was overridden",
                 expected - glob[0], update->ntimestep, expected, glob[0]);
  }
  nbond_last = glob[0];
}

/* ---------------------------------------------------------------------- */

// Call f(i, j) for every intact bond in the list (each pair of the list once).
template <typename F> void PairBondgran::for_each_bond(F f) const
{
  if (!list || !fix_history || !fix_history->firstvalue) return;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const double *allhist = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++)
      if (allhist[H_SIZE * jj + H_FLAG] == FLAG_BONDED) f(i, jlist[jj] & NEIGHMASK);
  }
}

// Intact bonds on this rank, each counted once over all ranks: with newton
// off a pair with a ghost partner is listed on both ranks.
bigint PairBondgran::count_intact_local() const
{
  bigint n = 0;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  for_each_bond([&](int i, int j) {
    if (newton_pair || j < nlocal || tag[i] < tag[j]) n++;
  });
  return n;
}

bigint PairBondgran::count_intact_bonds()
{
  bigint n = count_intact_local(), all = 0;
  MPI_Allreduce(&n, &all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  return all;
}

void PairBondgran::count_bonds_per_atom(double *out)
{
  const int nall = atom->nlocal + atom->nghost;
  if (nall > nmax_atom) {
    memory->destroy(nbond_atom);
    nmax_atom = atom->nmax;
    memory->create(nbond_atom, nmax_atom, "pair:nbond_atom");
  }
  for (int i = 0; i < nall; i++) nbond_atom[i] = 0.0;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  for_each_bond([&](int i, int j) {
    nbond_atom[i] += 1.0;
    if (newton_pair || j < nlocal) nbond_atom[j] += 1.0;
  });
#if LAMMPS_VERSION_NUMBER >= 20220324
  if (newton_pair) comm->reverse_comm(this);
#else
  if (newton_pair) comm->reverse_comm_pair(this);
#endif
  for (int i = 0; i < nlocal; i++) out[i] = nbond_atom[i];
}

int PairBondgran::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) buf[m++] = nbond_atom[i];
  return m;
}

void PairBondgran::unpack_reverse_comm(int n, int *list_, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) nbond_atom[list_[i]] += buf[m++];
}

/* ----------------------------------------------------------------------
   history of pair (j,i) from that of (i,j): the same bond, the shear force
   seen from the other particle
------------------------------------------------------------------------- */

#if LAMMPS_VERSION_NUMBER >= 20230328
void PairBondgran::transfer_history(double *source, double *target, int /*itype*/, int /*jtype*/)
#else
void PairBondgran::transfer_history(double *source, double *target)
#endif
{
  for (int k = 0; k < H_SIZE; k++) target[k] = source[k];
  for (int k = 0; k < 3; k++) {
    target[H_FS + k] = -source[H_FS + k];
    target[H_DPREV + k] = -source[H_DPREV + k];
  }
}

/* ----------------------------------------------------------------------
   single(): forces from the stored history (no update), for compute pair/local
   svector: [0] bonded flag (0 none, 1 intact, 2 broken), [1] d0, [2] normal
   force, [3] shear force magnitude, [4] damage, [5] elastic energy
------------------------------------------------------------------------- */

double PairBondgran::single(int i, int j, int /*itype*/, int /*jtype*/, double rsq,
                            double /*factor_coul*/, double /*factor_lj*/, double &fforce)
{
  fforce = 0.0;
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  if (!list || !fix_history || !fix_history->firstvalue) return 0.0;

  // find the pair in the list of i (or, with a half list, of j)
  double hist[H_SIZE] = {0.0};
  bool found = false;
  double sign = 1.0;
  auto lookup = [&](int a, int b) {
    if (a >= atom->nlocal) return false;
    const int *jlist = list->firstneigh[a];
    for (int jj = 0; jj < list->numneigh[a]; jj++)
      if ((jlist[jj] & NEIGHMASK) == b) {
        memcpy(hist, &fix_history->firstvalue[a][H_SIZE * jj], sizeof(hist));
        return true;
      }
    return false;
  };
  found = lookup(i, j);
  if (!found && lookup(j, i)) {
    found = true;
    sign = -1.0;
  }
  if (!found) return 0.0;
  for (int k = 0; k < 3; k++) hist[H_FS + k] *= sign;

  if (!(rsq > 0.0)) return 0.0;
  // the loop's evaluation of the pair, without advancing its history (as a
  // setup pass)
  double **x = atom->x;
  const double zero[3] = {0.0, 0.0, 0.0};
  PairInput in;
  for (int k = 0; k < 3; k++) in.d[k] = x[i][k] - x[j][k];
  in.rsq = rsq;
  in.Ra = atom->radius[i];
  in.Rb = atom->radius[j];
  in.wa = in.wb = zero;
  const ContactGeometry g = contact_geometry(in, 0.0, hist, false);
  const PairResult res = evaluate_pair(type_pair(atom->type[i], atom->type[j]), g, hist, false);
  fforce = res.fn / g.dist;
  svector[0] = hist[H_FLAG];
  svector[1] = hist[H_D0];
  svector[2] = res.fn;
  svector[3] = std::sqrt(dot3(res.fs, res.fs));
  svector[4] = (hist[H_FLAG] == FLAG_BONDED) ? damage(params(i, j), hist[H_UMAX]) : 0.0;
  svector[5] = elastic_energy(res.kn, res.ks, res.fn, res.fs);
  return svector[5];
}

/* ---------------------------------------------------------------------- */

static void write_material(FILE *fp, const Material &m)
{
  fwrite(&m, sizeof(Material), 1, fp);
}

// First record of the pair's restart section: the layout of the per-pair
// history that the neighbour-history fix writes (BONDGRAN before 2026-12 wrote
// none and 6 history values per pair, no branch vector).
static constexpr int RESTART_MAGIC = 0x42470000 + BondGran::H_SIZE;

void PairBondgran::write_restart(FILE *fp)
{
  fwrite(&RESTART_MAGIC, sizeof(int), 1, fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = 1; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      write_material(fp, material[i][j]);
      fwrite(&bondcut[i][j], sizeof(double), 1, fp);
    }
}

void PairBondgran::read_restart(FILE *fp)
{
  allocate();
  const int me = comm->me;
  int magic = 0;
  if (me == 0) utils::sfread(FLERR, &magic, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&magic, 1, MPI_INT, 0, world);
  if (magic != RESTART_MAGIC)
    error->all(FLERR,
               "Pair bondgran: this restart file was written by an older BONDGRAN whose "
               "per-pair history has no branch vector (6 values per pair; this version "
               "stores {}); its bonds cannot be read. Re-create the bonded state with this "
               "version (bondgran/create), or read the particles from a data file",
               (int) BondGran::H_SIZE);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = 1; j <= atom->ntypes; j++) {
      if (me == 0) {
        utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
        utils::sfread(FLERR, &material[i][j], sizeof(Material), 1, fp, nullptr, error);
        utils::sfread(FLERR, &bondcut[i][j], sizeof(double), 1, fp, nullptr, error);
      }
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      MPI_Bcast(&material[i][j], sizeof(Material), MPI_CHAR, 0, world);
      MPI_Bcast(&bondcut[i][j], 1, MPI_DOUBLE, 0, world);
    }
  // bonds were made earlier: keep their count check off until the next rebuild
  nbond_last = -1;
}

static void print_material(FILE *fp, const Material &m)
{
  fmt::print(fp, "{:.16g} {:.16g} {:.16g} {:.16g} {:.16g} {:.16g}", m.E, m.ratio, m.tensile,
             m.cohesion, std::atan(m.tan_phib) / DEG2RAD, std::atan(m.tan_phir) / DEG2RAD);
  if (m.zeta > 0.0) fmt::print(fp, " softening {:.16g}", m.zeta);
}

void PairBondgran::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    fprintf(fp, "%d ", i);
    print_material(fp, material[i][i]);
    fprintf(fp, "\n");
  }
}

void PairBondgran::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (i != j && !setflag[i][j]) continue;    // mixed: reproduced by mixing
      fprintf(fp, "%d %d ", i, j);
      print_material(fp, material[i][j]);
      fprintf(fp, "\n");
    }
}

/* ---------------------------------------------------------------------- */

double PairBondgran::memory_usage()
{
  double bytes = Pair::memory_usage();
  bytes += (double) nmax_atom * sizeof(double);
  bytes += (double) (ae_rev_start.capacity() + ae_rev_i.capacity() + ae_rev_jj.capacity() +
                     ae_rev_fill.capacity()) *
      sizeof(int);
  return bytes;
}

/* ----------------------------------------------------------------------
   acoustic emission (fix bondgran/fracture events): the contact forces of
   flagged atoms, re-evaluated by the law from the stored history without
   advancing it (as a setup pass does), on a copy of the history so nothing
   changes; after a step these are the forces of that step (the positions have
   not moved since). The pairs the pair loop skips (nothing_to_evaluate()) are
   skipped here. With newton off a pair with a ghost partner is listed on both
   ranks: the ghost's side is taken by the rank that owns it.
   A flagged atom's pairs are its own list (as i) and the entries where it is
   the neighbour j, found through a reverse index of the list built once per
   list build, so a call costs the flagged atoms' pairs, not the whole list.
------------------------------------------------------------------------- */

bool PairBondgran::ae_build_reverse_index()
{
  if (!list) return false;
  const int nall = atom->nlocal + atom->nghost;
  ae_rev_start.assign((size_t) nall + 1, 0);
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (j < nall) ae_rev_start[j + 1]++;
    }
  }
  for (int a = 0; a < nall; a++) ae_rev_start[a + 1] += ae_rev_start[a];
  ae_rev_i.resize((size_t) ae_rev_start[nall]);
  ae_rev_jj.resize((size_t) ae_rev_start[nall]);
  std::vector<int> &fill = ae_rev_fill;
  fill.assign(ae_rev_start.begin(), ae_rev_start.end() - 1);
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (j >= nall) continue;
      ae_rev_i[(size_t) fill[j]] = i;
      ae_rev_jj[(size_t) fill[j]] = jj;
      fill[j]++;
    }
  }
  ae_rev_build = neighbor->lastcall;
  return true;
}

void PairBondgran::contact_forces(const char *flag, std::vector<ContactForce> &out)
{
  if (!list || !fix_history || !fix_history->firstvalue) return;
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const bool newton_pair = force->newton_pair != 0;
  if (ae_rev_build != neighbor->lastcall || (int) ae_rev_start.size() != nall + 1)
    ae_build_reverse_index();
  // the list may not have changed since the index was built: an entry that no
  // longer points back at its atom means it has, and the index is rebuilt
  for (int pass = 0; pass < 2; pass++) {
    bool stale = false;
    const size_t mark = out.size();
    for (int a = 0; a < nall && !stale; a++) {
      if (!flag[a]) continue;
      // a as i: its own list (local atoms), side a and, for a flagged
      // neighbour j, side j where this rank takes it (each pair evaluated once)
      if (a < nlocal)
        for (int jj = 0; jj < list->numneigh[a]; jj++) {
          const int j = list->firstneigh[a][jj] & NEIGHMASK;
          ae_contact(a, jj, true, flag[j] && (newton_pair || j < nlocal), out);
        }
      // a as j of an unflagged i: side a where this rank takes it
      if (!(newton_pair || a < nlocal)) continue;
      for (int e = ae_rev_start[a]; e < ae_rev_start[a + 1]; e++) {
        const int i = ae_rev_i[(size_t) e], jj = ae_rev_jj[(size_t) e];
        if (jj >= list->numneigh[i] || (list->firstneigh[i][jj] & NEIGHMASK) != a) {
          stale = true;
          break;
        }
        if (!flag[i]) ae_contact(i, jj, false, true, out);
      }
    }
    if (!stale) return;
    out.resize(mark);
    ae_build_reverse_index();
  }
}

// one list entry (i, jj): its force and contact point, recorded for the sides asked
void PairBondgran::ae_contact(int i, int jj, bool side_i, bool side_j,
                              std::vector<ContactForce> &out) const
{
  const double *const *x = atom->x;
  const double *const *omega = atom->omega;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int nt = allocated_types + 1;
  const int j = list->firstneigh[i][jj] & NEIGHMASK;
  PairInput in;
  for (int k = 0; k < 3; k++) in.d[k] = x[i][k] - x[j][k];
  in.rsq = in.d[0] * in.d[0] + in.d[1] * in.d[1] + in.d[2] * in.d[2];
  in.Ra = radius[i];
  in.Rb = radius[j];
  in.wa = omega[i];
  in.wb = omega[j];
  const double radsum = in.Ra + in.Rb;
  const double *h0 = &fix_history->firstvalue[i][H_SIZE * jj];
  if (!(in.rsq > 0.0)) return;
  if (h0[H_FLAG] != FLAG_BONDED && in.rsq >= radsum * radsum) {
    const int t = fix_history->firstflag[i][jj];
    if (t == 0 || t == TOUCH_APART || h0[H_FLAG] == FLAG_NONE || !(in.rsq < h0[H_D0] * h0[H_D0]))
      return;
  }
  double h[H_SIZE];
  for (int k = 0; k < H_SIZE; k++) h[k] = h0[k];
  const ContactGeometry g = contact_geometry(in, update->dt, h, false);
  const PairResult res = evaluate_pair(constants[(size_t) type[i] * nt + type[j]], g, h, false);
  ContactForce cf;
  for (int k = 0; k < 3; k++) {
    cf.f[k] = res.fn * g.n[k] + res.fs[k];
    cf.c[k] = x[i][k] - g.ra * g.n[k];
  }
  if (cf.f[0] == 0.0 && cf.f[1] == 0.0 && cf.f[2] == 0.0) return;
  if (side_i) {
    cf.p = tag[i];
    cf.o = tag[j];
    out.push_back(cf);
  }
  if (side_j) {
    cf.p = tag[j];
    cf.o = tag[i];
    for (int k = 0; k < 3; k++) cf.f[k] = -cf.f[k];
    out.push_back(cf);
  }
}

double PairBondgran::bond_shear_stiffness_local(int groupbit) const
{
  if (!list || !fix_history || !fix_history->firstvalue) return 0.0;
  const double *radius = atom->radius;
  const int *type = atom->type, *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const bool newton_pair = force->newton_pair != 0;
  double sum = 0.0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const double *allhist = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const double *h = &allhist[H_SIZE * jj];
      if (h[H_FLAG] != FLAG_BONDED) continue;
      const int j = jlist[jj] & NEIGHMASK;
      if (!(newton_pair || j < nlocal || tag[i] < tag[j])) continue;
      if (!((mask[i] & groupbit) && (mask[j] & groupbit))) continue;
      double kn, ks;
      stiffness(type_pair(type[i], type[j]), radius[i], radius[j], 1.0 / (radius[i] + radius[j]),
                kn, ks);
      sum += (2.0 * kn + 3.0 * ks) * h[H_D0] * h[H_D0];
    }
  }
  return sum;
}
