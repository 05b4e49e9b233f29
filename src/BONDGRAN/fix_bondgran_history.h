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
// After each neighbour list build it also lets the pair style break, in
// tension, the intact bonds found beyond their rupture length (moved there
// between force evaluations: displace_atoms between runs, a minimiser's line
// search), which the new list no longer holds, and drops from the list the
// unbonded pairs too far apart to touch before the next rebuild.
class FixBondgranHistory : public FixNeighHistory {
 public:
  FixBondgranHistory(class LAMMPS *lmp, int narg, char **arg) : FixNeighHistory(lmp, narg, arg) {}
  void write_restart(FILE *) override;
  void post_neighbor() override;
};

}    // namespace LAMMPS_NS

#endif
#endif
