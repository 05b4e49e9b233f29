/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fix_bondgran_history.h"

#include "atom.h"
#include "comm.h"
#include "pair_bondgran.h"
#include "update.h"

using namespace LAMMPS_NS;

void FixBondgranHistory::write_restart(FILE *fp)
{
  // during a run (restart files written by the `restart` command) the list
  // is current: copy the per-pair history into the per-atom arrays first
  if (update->whichflag != 0) pre_exchange();
  if (comm->me == 0) {
    int size = 0;
    fwrite(&size, sizeof(int), 1, fp);
  }
}

void FixBondgranHistory::post_neighbor()
{
  FixNeighHistory::post_neighbor();
  auto *bp = dynamic_cast<PairBondgran *>(pair);
  if (!bp) return;
  bp->break_lost_bonds(atom->nlocal, npartner, partner, valuepartner);
  bp->prune_list(firstflag, firstvalue);
}
