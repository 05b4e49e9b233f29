/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(NEIGH_HISTORY/BONDGRAN,FixBondgranHistory);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_HISTORY_H
#define LMP_FIX_BONDGRAN_HISTORY_H

#include "fix_neigh_history.h"

namespace LAMMPS_NS {

// Neighbour history of pair bondgran. Identical to FixNeighHistory except when
// a restart file is written between runs: write_restart has by then migrated
// atoms and rebuilt ghosts, so the last neighbour list no longer matches the
// atom indices; the per-atom partner arrays are already current (post_run or
// bondgran/create filled them) and are written as they are.
class FixBondgranHistory : public FixNeighHistory {
 public:
  FixBondgranHistory(class LAMMPS *lmp, int narg, char **arg) : FixNeighHistory(lmp, narg, arg) {}
  void write_restart(FILE *) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
