/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#include "fix_bondgran_history.h"

#include "comm.h"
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
