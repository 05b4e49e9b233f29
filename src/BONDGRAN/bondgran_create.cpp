/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   bondgran/create group-ID [gamma value]
   Bonds every pair of atoms of the group closer than gamma*(Ra+Rb) whose
   type pair can bond and which is not bonded (or a broken bond) already.
------------------------------------------------------------------------- */

#include "bondgran_create.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "group.h"
#include "lammps.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_bondgran.h"
#include "utils.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace BondGran;

void BondgranCreate::command(int narg, char **arg)
{
  if (narg < 1)
    error->all(FLERR, "Illegal bondgran/create command: bondgran/create group-ID [gamma value]");
  if (domain->box_exist == 0)
    error->all(FLERR, "bondgran/create command before simulation box is defined");

  const int igroup = group->find(arg[0]);
  if (igroup == -1) error->all(FLERR, "bondgran/create: could not find group ID '{}'", arg[0]);
  const int groupbit = group->bitmask[igroup];

  double gamma = 1.0;
  int iarg = 1;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "gamma") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "bondgran/create: keyword gamma needs a value");
      gamma = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(gamma >= 1.0 && gamma <= 1.5))
        error->all(FLERR, "bondgran/create: gamma must be in [1.0, 1.5] (got {})", arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "bondgran/create: unknown keyword '{}'", arg[iarg]);
    }
  }

  auto *pair = dynamic_cast<PairBondgran *>(force->pair_match("bondgran", 1));
  if (pair == nullptr)
    error->all(FLERR, "bondgran/create requires pair_style bondgran to be defined first");

  // init with the creation range included in the neighbour cutoff, then
  // acquire ghosts and build the pair's neighbour list with its history
  pair->set_create_range(gamma);
  lmp->init();

  if (domain->triclinic) domain->x2lamda(atom->nlocal);
  domain->pbc();
  domain->reset_box();
  comm->setup();
  if (neighbor->style) neighbor->setup_bins();
  comm->exchange();
  comm->borders();
  if (domain->triclinic) domain->lamda2x(atom->nlocal + atom->nghost);
  neighbor->build(1);

  FixNeighHistory *fh = pair->fix_history;
  if (fh == nullptr) error->all(FLERR, "bondgran/create: pair bondgran has no history fix");
  fh->post_neighbor();

  NeighList *list = pair->list;
  double **x = atom->x;
  double *radius = atom->radius;
  int *mask = atom->mask;
  int *type = atom->type;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  bigint ncreated = 0;
  bigint nlong = 0;    // bonds that can open by more than their radius sum
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const int *jlist = list->firstneigh[i];
    int *touch = fh->firstflag[i];
    double *allhist = fh->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      double *h = &allhist[H_SIZE * jj];
      if (!can_create_bond(h)) continue;
      if (!pair->type_pair_can_bond(type[i], type[j])) continue;
      const double branch[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = dot3(branch, branch);
      const double radsum = radius[i] + radius[j];
      const double rlim = gamma * radsum;
      if (rsq >= rlim * rlim) continue;
      const BondReach reach = create_bond(pair->params(i, j), h, branch, std::sqrt(rsq), radsum);
      touch[jj] = 1;
      pair->note_bond_range(type[i], type[j], reach.listed);
      if (reach.capped()) nlong++;
      if (newton_pair || j < nlocal || tag[i] < tag[j]) ncreated++;
    }
  }

  // store the new bonds in the per-atom partner arrays (they persist across
  // runs, migrate with atoms and go to restart files)
  fh->pre_exchange();

  bigint nall = 0, nlong_all = 0;
  MPI_Allreduce(&ncreated, &nall, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  MPI_Allreduce(&nlong, &nlong_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (nlong_all > 0 && comm->me == 0)
    error->warning(FLERR,
                   "bondgran/create: {} bonds can open by more than their radius sum before "
                   "breaking (tensile*A/kn*(1+zeta) > Ra+Rb: check the units of E and tensile); "
                   "the neighbour list covers openings up to the radius sum and a bond stretched "
                   "further stops the run with an error",
                   nlong_all);
  pair->finish_bond_creation(nall);

  const bigint ngroup = group->count(igroup);
  const bigint nintact = pair->count_intact_bonds();
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "bondgran/create: {} bonds created in group {} (gamma {}), {:.4g} new bonds "
                   "per group atom; {} intact bonds in all, {:.4g} per atom\n",
                   nall, arg[0], gamma, ngroup > 0 ? 2.0 * (double) nall / (double) ngroup : 0.0,
                   nintact,
                   atom->natoms > 0 ? 2.0 * (double) nintact / (double) atom->natoms : 0.0);
}
