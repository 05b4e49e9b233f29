/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   fix damping/cundall: local non-viscous damping (Cundall 1987) of the
   force and torque on finite-size particles.

     fix ID group damping/cundall gamma_l gamma_a [scale type ratio]... | [scale v_name]

   Per Cartesian component k of every atom in the group, after all other
   forces of the step:
     F_k <- F_k (1 - g_l sign(F_k v_k)),   T_k <- T_k (1 - g_a sign(T_k w_k))
   with sign(0) = 0, g_l = gamma_l s_i, g_a = gamma_a s_i and s_i the
   per-type ratio or the value of the atom-style variable (default 1).
------------------------------------------------------------------------- */

#include "fix_damping_cundall.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "output.h"
#include "timer.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

// whole-string floating point conversion; false for junk, overflow or non-finite
bool parse_real(const char *s, double &out)
{
  if (s == nullptr || *s == '\0') return false;
  char *end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parse_int(const char *s, long &out)
{
  if (s == nullptr || *s == '\0') return false;
  char *end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno == ERANGE) return false;
  out = v;
  return true;
}

// per-atom record of the last run step: vx vy vz wx wy wz seen by the damping,
// fx fy fz tx ty tz before it
constexpr int NSEEN = 12;
// the setup pass takes the recorded force of an atom when the recomputed one
// agrees with it to this relative accuracy (round-off of another summation
// order: ~1e-16 of the bond forces); otherwise something changed between the
// runs and the recomputed force is damped
constexpr double SAME_FORCE = 1.0e-8;
constexpr double RESTART_LAYOUT = 1.0;
// apply(): damp with the current velocities; the same and record them; damp
// with the recorded ones
enum { APPLY_CURRENT = 0, APPLY_RECORD = 1, APPLY_SEEN = 2 };

// a and b equal to SAME_FORCE of the larger of their norms
inline bool same_vector(const double *a, const double *b)
{
  double na = 0.0, nb = 0.0, d = 0.0;
  for (int k = 0; k < 3; k++) {
    na += a[k] * a[k];
    nb += b[k] * b[k];
    d += (a[k] - b[k]) * (a[k] - b[k]);
  }
  const double scale = (na > nb) ? na : nb;
  return d <= SAME_FORCE * SAME_FORCE * scale;
}

// factor applied to a component: 1 - gamma sign(a*b), sign(0) = 0
inline double cundall_factor(double gamma, double a, double b)
{
  // 1 - gamma sign(a b), without branches (the signs are random: a branch would be
  // mispredicted half the time); sign(0) = sign(NaN) = 0 leaves the value as it is
  const double p = a * b;
  const double sgn = static_cast<double>((p > 0.0) - (p < 0.0));
  return 1.0 - gamma * sgn;
}

}    // namespace

/* ---------------------------------------------------------------------- */

FixDampingCundall::FixDampingCundall(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), gamma_lin(0.0), gamma_ang(0.0), have_type_scale(false), ivar(-1),
    var_scale(nullptr), maxatom(0), vseen(nullptr), seen_step(-1), record_every_step(true)
{
  dynamic_group_allow = 1;

  if (narg < 5)
    error->all(FLERR,
               "Illegal fix damping/cundall command: fix ID group damping/cundall gamma_l "
               "gamma_a [scale type ratio | scale v_name] (got {} arguments)",
               narg);

  if (!atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "Fix damping/cundall requires an atom style with omega and torque (e.g. atom_style "
               "sphere); atom style '{}' has none",
               atom->atom_style);

  const char *names[2] = {"gamma_l", "gamma_a"};
  double gamma[2];
  for (int k = 0; k < 2; k++) {
    if (!parse_real(arg[3 + k], gamma[k]))
      error->all(FLERR, "Fix damping/cundall: {} must be a number (got '{}')", names[k],
                 arg[3 + k]);
    if (gamma[k] < 0.0 || gamma[k] >= 1.0)
      error->all(FLERR, "Fix damping/cundall: {} must be in [0, 1) (got {})", names[k], arg[3 + k]);
  }
  gamma_lin = gamma[0];
  gamma_ang = gamma[1];
  const double gmax = MAX(gamma_lin, gamma_ang);

  type_scale.assign(atom->ntypes + 1, 1.0);

  int iarg = 5;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "scale") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Fix damping/cundall: keyword scale needs 'type ratio' or 'v_name'");
      if (utils::strmatch(arg[iarg + 1], "^v_")) {
        if (!varname.empty())
          error->all(FLERR, "Fix damping/cundall: scale v_name may be given only once (got '{}')",
                     arg[iarg + 1]);
        if (have_type_scale)
          error->all(FLERR,
                     "Fix damping/cundall: scale '{}' cannot be combined with per-type scale "
                     "factors",
                     arg[iarg + 1]);
        varname = arg[iarg + 1] + 2;
        if (varname.empty())
          error->all(FLERR, "Fix damping/cundall: scale '{}' names no variable", arg[iarg + 1]);
        iarg += 2;
      } else {
        if (iarg + 3 > narg)
          error->all(FLERR, "Fix damping/cundall: keyword scale needs 'type ratio' (got '{}' only)",
                     arg[iarg + 1]);
        if (!varname.empty())
          error->all(FLERR,
                     "Fix damping/cundall: per-type scale cannot be combined with scale v_{}",
                     varname);
        long itype = 0;
        if (!parse_int(arg[iarg + 1], itype) || itype < 1 || itype > atom->ntypes)
          error->all(FLERR,
                     "Fix damping/cundall: scale type must be an integer in 1..{} (got '{}')",
                     atom->ntypes, arg[iarg + 1]);
        double ratio = 0.0;
        if (!parse_real(arg[iarg + 2], ratio))
          error->all(FLERR, "Fix damping/cundall: scale ratio must be a number (got '{}')",
                     arg[iarg + 2]);
        if (ratio < 0.0)
          error->all(FLERR, "Fix damping/cundall: scale ratio must be >= 0 (got {})",
                     arg[iarg + 2]);
        if (gmax * ratio >= 1.0)
          error->all(FLERR,
                     "Fix damping/cundall: scale ratio {} for type {} makes a damping "
                     "coefficient {} >= 1",
                     arg[iarg + 2], itype, gmax * ratio);
        type_scale[itype] = ratio;
        have_type_scale = true;
        iarg += 3;
      }
    } else {
      error->all(FLERR, "Fix damping/cundall: unknown keyword '{}'", arg[iarg]);
    }
  }

  restart_global = 1;
  restart_peratom = 1;
  maxexchange = NSEEN;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
}

/* ---------------------------------------------------------------------- */

FixDampingCundall::~FixDampingCundall()
{
  if (copymode) return;
  if (atom) {
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
  }
  memory->destroy(vseen);
  memory->destroy(var_scale);
}

/* ---------------------------------------------------------------------- */

int FixDampingCundall::setmask()
{
  int mask = 0;
  mask |= POST_FORCE;
  mask |= MIN_POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixDampingCundall::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR,
               "Fix damping/cundall does not support run_style respa (it needs the total force)");

  if (!varname.empty()) {
    ivar = input->variable->find(varname.c_str());
    if (ivar < 0)
      error->all(FLERR, "Fix damping/cundall: variable '{}' for scale does not exist", varname);
    if (!input->variable->atomstyle(ivar))
      error->all(FLERR, "Fix damping/cundall: variable '{}' for scale is not atom-style", varname);
  }

  check_later_fixes();
}

/* ----------------------------------------------------------------------
   forces added by fixes after this one in the fix list bypass the damping
------------------------------------------------------------------------- */

void FixDampingCundall::check_later_fixes()
{
  int bit = 0;
  if (update->whichflag == 1)
    bit = POST_FORCE;
  else if (update->whichflag == 2)
    bit = MIN_POST_FORCE;
  else
    return;    // init outside run/minimize (e.g. from another command)

  int me_index = -1;
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i] == this) me_index = i;
  if (me_index < 0) return;

  std::string late;
  for (int i = me_index + 1; i < modify->nfix; i++)
    if (modify->fmask[i] & bit) {
      if (!late.empty()) late += ", ";
      late += fmt::format("{} ({})", modify->fix[i]->id, modify->fix[i]->style);
    }

  if (!late.empty() && late != warned_late && comm->me == 0)
    error->warning(FLERR,
                   "Fix damping/cundall {}: fix(es) {} defined after it add forces that are not "
                   "damped; define fix damping/cundall last",
                   id, late);
  warned_late = late;
}

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The setup pass at the start of a run recomputes the forces of the current
   step, but the velocities are the full-step ones v(n), while the run damped
   the forces of step n with the half-step v(n-1/2) (fix nve/sphere's first
   half kick comes before the forces): damping with v(n) would give other
   forces for the first half kick of the next run than an uninterrupted run
   (`run N; run M` and restarts would depart from it). So every run step
   after which a run can start again (the last one, a step that writes a
   restart file, the steps fix halt checks, every step under a wall-clock
   timeout) records, per atom, the velocities it damps with and the forces
   before the damping, and a setup pass at that same step damps with those
   velocities (the other steps skip the record: 96 bytes per atom-step);
   where the recomputed force agrees with the recorded one to round-off it
   takes the recorded one (the pair's setup pass and a new summation order
   differ from the run's forces in the last bits), so the damped forces are
   the run's to the bit. Without a record (first run, atoms created since, the
   step changed) the setup pass damps the current forces with the current
   velocities.
------------------------------------------------------------------------- */

void FixDampingCundall::setup(int /*vflag*/)
{
  // the record is needed only at a step after which a run can start again:
  // without a wall-clock timeout and fix halt that is the last step of the run
  // or a step with a restart file; a timeout may end the run at any step
  record_every_step = timer->get_timeout_remain() != 0.0;
  halt_every.clear();
  for (int i = 0; i < modify->nfix; i++)
    if (utils::strmatch(modify->fix[i]->style, "^halt"))
      halt_every.push_back(modify->fix[i]->nevery);

  if (seen_step == update->ntimestep)
    apply<APPLY_SEEN>();
  else
    apply<APPLY_CURRENT>();
}

void FixDampingCundall::min_setup(int /*vflag*/)
{
  apply<APPLY_CURRENT>();
}

void FixDampingCundall::post_force(int /*vflag*/)
{
  if (run_may_end_here()) {
    apply<APPLY_RECORD>();
    seen_step = update->ntimestep;
  } else {
    apply<APPLY_CURRENT>();
  }
}

bool FixDampingCundall::run_may_end_here() const
{
  const bigint n = update->ntimestep;
  if (record_every_step || n == update->laststep) return true;
  if (output->restart_flag && n == output->next_restart) return true;
  for (int every : halt_every)
    if (every > 0 && n % every == 0) return true;
  return false;
}

void FixDampingCundall::min_post_force(int /*vflag*/)
{
  apply<APPLY_CURRENT>();
}

/* ---------------------------------------------------------------------- */

void FixDampingCundall::evaluate_variable()
{
  if (atom->nmax > maxatom) {
    maxatom = atom->nmax;
    memory->destroy(var_scale);
    memory->create(var_scale, maxatom, "damping/cundall:var_scale");
  }
  modify->clearstep_compute();
  input->variable->compute_atom(ivar, igroup, var_scale, 1, 0);
  modify->addstep_compute(update->ntimestep + 1);
}

/* ---------------------------------------------------------------------- */

template <int MODE> void FixDampingCundall::apply()
{
  // both coefficients zero: every factor would be 1; leave the forces untouched
  if (gamma_lin == 0.0 && gamma_ang == 0.0) return;

  const bool use_var = !varname.empty();

  if (use_var) evaluate_variable();

  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const double *tscale = type_scale.data();
  const double gmax = MAX(gamma_lin, gamma_ang);

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    double s;
    if (use_var) {
      s = var_scale[i];
      if (!(s >= 0.0) || !std::isfinite(s) || gmax * s >= 1.0)
        error->one(FLERR,
                   "Fix damping/cundall: variable {} gives atom {} the scale {}; it must be "
                   "finite, >= 0 and keep the damping coefficients below 1",
                   varname, tag[i], s);
    } else {
      s = tscale[type[i]];
    }
    const double gl = gamma_lin * s;
    const double ga = gamma_ang * s;
    double *fi = f[i], *ti = torque[i];
    const double *vi = v[i], *wi = omega[i];
    if (MODE == APPLY_RECORD) {
      double *rec = vseen[i];
      for (int k = 0; k < 3; k++) {
        rec[k] = vi[k];
        rec[3 + k] = wi[k];
        rec[6 + k] = fi[k];
        rec[9 + k] = ti[k];
      }
    } else if (MODE == APPLY_SEEN && !std::isnan(vseen[i][0])) {
      const double *rec = vseen[i];
      vi = rec;
      wi = rec + 3;
      if (same_vector(fi, rec + 6) && same_vector(ti, rec + 9))
        for (int k = 0; k < 3; k++) {
          fi[k] = rec[6 + k];
          ti[k] = rec[9 + k];
        }
    }
    for (int k = 0; k < 3; k++) {
      fi[k] *= cundall_factor(gl, fi[k], vi[k]);
      ti[k] *= cundall_factor(ga, ti[k], wi[k]);
    }
  }
}

/* ---------------------------------------------------------------------- */

double FixDampingCundall::memory_usage()
{
  return (double) maxatom * sizeof(double) + (double) atom->nmax * NSEEN * sizeof(double);
}

/* ----------------------------------------------------------------------
   per-atom record of the velocities seen (migrates, restart files)
------------------------------------------------------------------------- */

void FixDampingCundall::grow_arrays(int nmax)
{
  memory->grow(vseen, nmax, NSEEN, "damping/cundall:vseen");
}

void FixDampingCundall::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < NSEEN; k++) vseen[j][k] = vseen[i][k];
}

void FixDampingCundall::set_arrays(int i)
{
  for (int k = 0; k < NSEEN; k++) vseen[i][k] = std::numeric_limits<double>::quiet_NaN();
}

int FixDampingCundall::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < NSEEN; k++) buf[k] = vseen[i][k];
  return NSEEN;
}

int FixDampingCundall::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < NSEEN; k++) vseen[nlocal][k] = buf[k];
  return NSEEN;
}

int FixDampingCundall::pack_restart(int i, double *buf)
{
  buf[0] = NSEEN + 1;    // count first: other fixes skip past it
  for (int k = 0; k < NSEEN; k++) buf[k + 1] = vseen[i][k];
  return NSEEN + 1;
}

void FixDampingCundall::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < NSEEN; k++) vseen[nlocal][k] = extra[nlocal][m++];
}

int FixDampingCundall::size_restart(int /*nlocal*/)
{
  return NSEEN + 1;
}

int FixDampingCundall::maxsize_restart()
{
  return NSEEN + 1;
}

// global: the step of the record and a layout tag
void FixDampingCundall::write_restart(FILE *fp)
{
  if (comm->me == 0) {
    const double list[2] = {RESTART_LAYOUT, (double) seen_step};
    const int size = 2 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 2, fp);
  }
}

void FixDampingCundall::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  if (list[0] != RESTART_LAYOUT)
    error->all(FLERR, "Fix damping/cundall {}: restart data of an unknown layout", id);
  seen_step = (bigint) list[1];
}
