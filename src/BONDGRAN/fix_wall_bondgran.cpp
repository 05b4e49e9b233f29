/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   fix ID group-ID wall/bondgran face coord kn kt mu [face coord kn kt mu ...]

   Plane walls normal to the coordinate axes for spheres: a Hookean normal
   spring, and on frictional faces a tangential spring with a Coulomb limit
   whose displacement is kept per atom (bondgran_wall_law.h). All faces are
   handled in one pass over the atoms; a face's position may be an
   equal-style variable (a moving wall). The global vector gives, per face,
   its position, the normal force it exerts, its contacts and the deepest
   overlap.
------------------------------------------------------------------------- */

#include "fix_wall_bondgran.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <cmath>
#include <cstdio>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
const char *const FACE_NAMES[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};

int face_index(const char *s)
{
  for (int k = 0; k < 6; k++)
    if (strcmp(s, FACE_NAMES[k]) == 0) return k;
  return -1;
}
}    // namespace

/* ---------------------------------------------------------------------- */

FixWallBondgran::FixWallBondgran(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), nface(0), nhist(0), hist(nullptr), touch(nullptr), reduced_step(-1),
    use_lists(false), margin(0.0)
{
  if (narg < 8)
    error->all(FLERR,
               "Illegal fix wall/bondgran command: expected at least one face: "
               "fix ID group wall/bondgran face coord kn kt mu ...");
  if (!atom->radius_flag) error->all(FLERR, "fix wall/bondgran requires atom attribute radius");

  int used[6] = {0, 0, 0, 0, 0, 0};
  int iarg = 3;
  while (iarg < narg) {
    const int k = face_index(arg[iarg]);
    if (k < 0)
      error->all(FLERR,
                 "Illegal fix wall/bondgran command: argument {} is '{}', expected a face "
                 "(xlo xhi ylo yhi zlo zhi)",
                 iarg + 1, arg[iarg]);
    if (used[k]) error->all(FLERR, "fix wall/bondgran: face {} is given twice", arg[iarg]);
    used[k] = 1;
    if (iarg + 5 > narg)
      error->all(FLERR, "Illegal fix wall/bondgran command: face {} needs coord kn kt mu",
                 arg[iarg]);
    Face &w = face[nface];
    w.axis = k / 2;
    w.sign = (k % 2 == 0) ? 1.0 : -1.0;
    if (w.axis == 2 && domain->dimension == 2)
      error->all(FLERR, "fix wall/bondgran: face {} in a 2d simulation", arg[iarg]);
    if (domain->periodicity[w.axis])
      error->all(FLERR, "fix wall/bondgran: face {} on a periodic dimension", arg[iarg]);

    const char *c = arg[iarg + 1];
    w.ivar = -1;
    if (strcmp(c, "EDGE") == 0) {
      w.coord = (k % 2 == 0) ? domain->boxlo[w.axis] : domain->boxhi[w.axis];
    } else if (strncmp(c, "v_", 2) == 0) {
      w.var = c + 2;
      if (w.var.empty())
        error->all(FLERR, "fix wall/bondgran: face {}: empty variable name", arg[iarg]);
      w.coord = 0.0;
    } else {
      w.coord = utils::numeric(FLERR, c, false, lmp);
      if (!std::isfinite(w.coord))
        error->all(FLERR, "fix wall/bondgran: face {}: position {} is not finite", arg[iarg], c);
    }
    const char *names[3] = {"kn", "kt", "mu"};
    double val[3];
    for (int m = 0; m < 3; m++) {
      val[m] = utils::numeric(FLERR, arg[iarg + 2 + m], false, lmp);
      if (!std::isfinite(val[m]) || val[m] < 0.0 || (m == 0 && val[m] == 0.0))
        error->all(FLERR, "fix wall/bondgran: face {}: {} = {} must be finite and {}", arg[iarg],
                   names[m], arg[iarg + 2 + m], m == 0 ? "> 0" : ">= 0");
    }
    w.law.kn = val[0];
    w.law.kt = val[1];
    w.law.mu = val[2];
    w.hslot = -1;
    if (w.law.frictional()) {
      w.hslot = nhist;
      nhist += 3;
    }
    nface++;
    iarg += 5;
  }

  // fixed faces of one axis must leave room between them
  for (int a = 0; a < nface; a++)
    for (int b = 0; b < nface; b++)
      if (face[a].axis == face[b].axis && face[a].sign > 0.0 && face[b].sign < 0.0 &&
          face[a].var.empty() && face[b].var.empty() && face[a].coord >= face[b].coord)
        error->all(FLERR, "fix wall/bondgran: the {}lo wall ({}) is not below the {}hi wall ({})",
                   "xyz"[face[a].axis], face[a].coord, "xyz"[face[a].axis], face[b].coord);

  if (nhist > 0 && (!atom->omega_flag || !atom->torque_flag))
    error->all(FLERR,
               "fix wall/bondgran with friction requires atom attributes omega and torque "
               "(atom_style sphere)");

  vector_flag = 1;
  size_vector = NVALUES * nface;
  global_freq = 1;
  extvector = -1;    // per element: extlist
  ext.assign(size_vector, 0);
  for (int f = 0; f < nface; f++) {
    ext[NVALUES * f + 1] = 1;    // normal force
    ext[NVALUES * f + 2] = 1;    // contacts
  }                              // position, deepest overlap: intensive
  extlist = ext.data();
  dynamic_group_allow = 1;
  for (int f = 0; f < MAXFACE; f++)
    for (int m = 0; m < 3; m++) local[f][m] = global[f][m] = 0.0;

  // tangential displacements migrate with the atoms and go into restart files
  if (nhist > 0) {
    restart_global = 1;    // which faces the per-atom values belong to
    restart_peratom = 1;
    maxexchange = nhist;
    grow_arrays(atom->nmax);
    atom->add_callback(Atom::GROW);
    atom->add_callback(Atom::RESTART);
    for (int i = 0; i < atom->nlocal; i++) set_arrays(i);
  }
}

/* ---------------------------------------------------------------------- */

FixWallBondgran::~FixWallBondgran()
{
  if (copymode) return;
  if (nhist > 0 && atom) {
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
  }
  memory->destroy(hist);
  memory->destroy(touch);
}

/* ---------------------------------------------------------------------- */

int FixWallBondgran::setmask()
{
  return POST_FORCE | POST_NEIGHBOR;
}

/* ---------------------------------------------------------------------- */

void FixWallBondgran::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "fix wall/bondgran does not support run_style respa");
  for (int f = 0; f < nface; f++) {
    Face &w = face[f];
    if (w.var.empty()) continue;
    w.ivar = input->variable->find(w.var.c_str());
    if (w.ivar < 0)
      error->all(FLERR, "fix wall/bondgran: variable {} (face {}) does not exist", w.var,
                 FACE_NAMES[2 * w.axis + (w.sign > 0.0 ? 0 : 1)]);
    if (!input->variable->equalstyle(w.ivar))
      error->all(FLERR, "fix wall/bondgran: variable {} (face {}) is not equal-style", w.var,
                 FACE_NAMES[2 * w.axis + (w.sign > 0.0 ? 0 : 1)]);
  }
}

/* ---------------------------------------------------------------------- */

// setup: the force of the stored displacements, no increment (as wall/gran)
void FixWallBondgran::setup(int /*vflag*/)
{
  bool radii_change = false;
  for (int i = 0; i < modify->nfix; i++)
    if (utils::strmatch(modify->fix[i]->style, "^adapt")) radii_change = true;
  use_lists =
      neighbor->every == 1 && neighbor->delay == 0 && neighbor->dist_check == 1 && !radii_change;
  margin = neighbor->skin;
  // the setup pass follows a neighbour build: list the atoms here
  if (use_lists) {
    update_positions();
    for (int k = 0; k < nface; k++) list_face(k);
  }
  evaluate(false);
}

void FixWallBondgran::post_neighbor()
{
  if (!use_lists) return;
  update_positions();
  for (int k = 0; k < nface; k++) list_face(k);
}

// the atoms that can reach face k before the next neighbour build; a
// frictional face's stored displacement of any other atom is cleared (it is
// out of contact now)
void FixWallBondgran::list_face(int k)
{
  const Face &w = face[k];
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  std::vector<int> &list = reach[k];
  list.clear();
  for (int i = 0; i < nlocal; i++) {
    const double d = w.sign * (x[i][w.axis] - w.coord);
    if (d < radius[i] + margin) {
      list.push_back(i);
    } else if (w.hslot >= 0 && (mask[i] & groupbit) && (touch[i] & (1 << k))) {
      double *u = hist[i] + w.hslot;
      u[0] = u[1] = u[2] = 0.0;
      touch[i] &= ~(1 << k);
    }
  }
  coord_listed[k] = w.coord;
}

void FixWallBondgran::post_force(int /*vflag*/)
{
  evaluate(true);
}

/* ---------------------------------------------------------------------- */

void FixWallBondgran::update_positions()
{
  bool any = false;
  for (int f = 0; f < nface; f++)
    if (face[f].ivar >= 0) any = true;
  if (!any) return;
  modify->clearstep_compute();
  for (int f = 0; f < nface; f++) {
    Face &w = face[f];
    if (w.ivar < 0) continue;
    w.coord = input->variable->compute_equal(w.ivar);
    if (!std::isfinite(w.coord))
      error->all(FLERR, "fix wall/bondgran: variable {} gives face {} the position {} on step {}",
                 w.var, FACE_NAMES[2 * w.axis + (w.sign > 0.0 ? 0 : 1)], w.coord,
                 update->ntimestep);
  }
  modify->addstep_compute(update->ntimestep + 1);
}

/* ---------------------------------------------------------------------- */

void FixWallBondgran::evaluate(bool update_history)
{
  update_positions();
  // faces in their order, atoms in index order within a face: the same sums,
  // in the same order, as one pass over the atoms visiting every face
  for (int k = 0; k < nface; k++) {
    if (use_lists) {
      if (std::fabs(face[k].coord - coord_listed[k]) > 0.5 * margin) list_face(k);
      evaluate_face<true>(k, update_history);
    } else {
      evaluate_face<false>(k, update_history);
    }
  }
  reduced_step = -1;
}

template <bool LISTED> void FixWallBondgran::evaluate_face(int k, bool update_history)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const double dt = update->dt;
  const Face &w = face[k];
  const int *list = LISTED ? reach[k].data() : nullptr;
  const int n = LISTED ? static_cast<int>(reach[k].size()) : atom->nlocal;

  double sum_fn = 0.0, count = 0.0, deepest = 0.0;
  for (int m = 0; m < n; m++) {
    const int i = LISTED ? list[m] : m;
    if (!(mask[i] & groupbit)) continue;
    const double r = radius[i];
    const double d = w.sign * (x[i][w.axis] - w.coord);
    if (w.hslot < 0) {
      // frictionless: the normal force only, without a branch on the contact
      const double fn = BondGran::wall_normal_force(w.law.kn, r, d);
      f[i][w.axis] += w.sign * fn;
      sum_fn += fn;
      count += (d < r) ? 1.0 : 0.0;
      deepest = (r - d > deepest) ? r - d : deepest;
      continue;
    }
    if (d < r) {
      double *u = hist[i] + w.hslot;
      touch[i] |= 1 << k;
      const double fn = BondGran::wall_contact(w.law, w.axis, w.sign, r, d, v[i], omega[i], u, dt,
                                               update_history, f[i], torque[i]);
      sum_fn += fn;
      count += 1.0;
      if (r - d > deepest) deepest = r - d;
    } else if (touch[i] & (1 << k)) {
      double *u = hist[i] + w.hslot;
      u[0] = u[1] = u[2] = 0.0;
      touch[i] &= ~(1 << k);
    }
  }
  local[k][0] = sum_fn;
  local[k][1] = count;
  local[k][2] = deepest;
}

/* ---------------------------------------------------------------------- */

// per face: position, normal force on the group, contacts, deepest overlap
double FixWallBondgran::compute_vector(int n)
{
  const int k = n / NVALUES;
  const int m = n % NVALUES;
  if (m == 0) return face[k].coord;
  if (reduced_step != update->ntimestep) {
    double sums[2 * MAXFACE], sumall[2 * MAXFACE], mx[MAXFACE], mxall[MAXFACE];
    for (int j = 0; j < nface; j++) {
      sums[2 * j] = local[j][0];
      sums[2 * j + 1] = local[j][1];
      mx[j] = local[j][2];
    }
    MPI_Allreduce(sums, sumall, 2 * nface, MPI_DOUBLE, MPI_SUM, world);
    MPI_Allreduce(mx, mxall, nface, MPI_DOUBLE, MPI_MAX, world);
    for (int j = 0; j < nface; j++) {
      global[j][0] = sumall[2 * j];
      global[j][1] = sumall[2 * j + 1];
      global[j][2] = mxall[j];
    }
    reduced_step = update->ntimestep;
  }
  return global[k][m - 1];
}

/* ---------------------------------------------------------------------- */

void FixWallBondgran::set_touch(int i)
{
  int bits = 0;
  for (int k = 0; k < nface; k++) {
    if (face[k].hslot < 0) continue;
    const double *u = hist[i] + face[k].hslot;
    if (u[0] != 0.0 || u[1] != 0.0 || u[2] != 0.0) bits |= 1 << k;
  }
  touch[i] = bits;
}

void FixWallBondgran::grow_arrays(int nmax)
{
  memory->grow(hist, nmax, nhist, "wall/bondgran:hist");
  memory->grow(touch, nmax, "wall/bondgran:touch");
}

void FixWallBondgran::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int m = 0; m < nhist; m++) hist[j][m] = hist[i][m];
  touch[j] = touch[i];
}

void FixWallBondgran::set_arrays(int i)
{
  for (int m = 0; m < nhist; m++) hist[i][m] = 0.0;
  touch[i] = 0;
}

int FixWallBondgran::pack_exchange(int i, double *buf)
{
  for (int m = 0; m < nhist; m++) buf[m] = hist[i][m];
  return nhist;
}

int FixWallBondgran::unpack_exchange(int nlocal, double *buf)
{
  for (int m = 0; m < nhist; m++) hist[nlocal][m] = buf[m];
  set_touch(nlocal);
  return nhist;
}

int FixWallBondgran::pack_restart(int i, double *buf)
{
  buf[0] = nhist + 1;    // count first: other fixes skip past it
  for (int m = 0; m < nhist; m++) buf[m + 1] = hist[i][m];
  return nhist + 1;
}

void FixWallBondgran::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  const int stored = static_cast<int>(extra[nlocal][m]) - 1;
  if (stored != nhist)
    error->one(FLERR,
               "fix wall/bondgran {}: the restart file holds {} history values per atom, this "
               "fix has {} (3 per frictional face): define the same frictional faces, or use "
               "another fix ID",
               id, stored, nhist);
  m++;
  for (int k = 0; k < nhist; k++) hist[nlocal][k] = extra[nlocal][m++];
  set_touch(nlocal);
}

// global restart record: the frictional faces, in the order of their history
// columns (the per-atom values are meaningless for another set of faces)
std::string FixWallBondgran::frictional_faces() const
{
  std::string s;
  for (int k = 0; k < nface; k++)
    if (face[k].hslot >= 0) {
      if (!s.empty()) s += " ";
      s += FACE_NAMES[2 * face[k].axis + (face[k].sign > 0.0 ? 0 : 1)];
    }
  return s.empty() ? "none" : s;
}

void FixWallBondgran::write_restart(FILE *fp)
{
  if (comm->me != 0) return;
  double list[1 + MAXFACE];
  int n = 0;
  list[n++] = nhist / 3;
  for (int k = 0; k < nface; k++)
    if (face[k].hslot >= 0) list[n++] = 2 * face[k].axis + (face[k].sign > 0.0 ? 0 : 1);
  const int size = n * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), n, fp);
}

void FixWallBondgran::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  const int n = static_cast<int>(list[0]);
  std::string stored;
  for (int j = 0; j < n && j < MAXFACE; j++) {
    const int code = static_cast<int>(list[1 + j]);
    if (!stored.empty()) stored += " ";
    stored += (code >= 0 && code < 6) ? FACE_NAMES[code] : "?";
  }
  if (stored.empty()) stored = "none";
  const std::string mine = frictional_faces();
  if (stored != mine)
    error->all(FLERR,
               "fix wall/bondgran {}: the restart file's frictional faces are '{}', this fix "
               "has '{}': define the same frictional faces in the same order, or use another "
               "fix ID to start without the stored displacements",
               id, stored, mine);
}

int FixWallBondgran::size_restart(int /*nlocal*/)
{
  return nhist + 1;
}

int FixWallBondgran::maxsize_restart()
{
  return nhist + 1;
}

/* ---------------------------------------------------------------------- */

double FixWallBondgran::memory_usage()
{
  if (nhist == 0) return 0.0;
  return (double) atom->nmax * (nhist * sizeof(double) + sizeof(int));
}
