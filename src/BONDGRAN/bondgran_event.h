/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   One bond rupture as pair bondgran records it for fix bondgran/fracture:
   the record, its construction from the law's Result, and the time of the
   current step.
------------------------------------------------------------------------- */

#ifndef LMP_BONDGRAN_EVENT_H
#define LMP_BONDGRAN_EVENT_H

#include "bondgran_law.h"
#include "lmptype.h"
#include "update.h"

namespace LAMMPS_NS {

// One bond rupture, as seen by the rank that evaluated the pair (gathered
// across the ranks as bytes by fix bondgran/fracture).
struct BondgranEvent {
  bigint step;
  double time;
  tagint id1, id2;         // id1 < id2
  BondGran::Break mode;    // TENSILE or SHEAR
  int mask1, mask2;        // group masks of the two atoms
  double x[3];             // contact point
  double n[3];             // unit normal from id2 to id1
  double fn, fs;           // force magnitudes just before rupture
  double d0;               // bond reference distance
  double energy;           // elastic energy released
};

// Simulated time of the current step (update->atime is that of update->atimestep).
inline double step_time(const Update *update)
{
  return update->atime + (double) (update->ntimestep - update->atimestep) * update->dt;
}

// The record of the rupture r (evaluate_pair(), lose_bond()) of the pair of atoms
// a and b at the current step: xa the position of a, ra its lever arm and n the
// unit normal from b to a (the contact point is xa - ra n); the atoms in the
// order id1 < id2.
inline BondgranEvent make_event(const Update *update, tagint tag_a, int mask_a, tagint tag_b,
                                int mask_b, const double *xa, double ra, const double *n,
                                const BondGran::Result &r)
{
  BondgranEvent e;
  e.step = update->ntimestep;
  e.time = step_time(update);
  const bool a_first = tag_a < tag_b;
  e.id1 = a_first ? tag_a : tag_b;
  e.id2 = a_first ? tag_b : tag_a;
  e.mask1 = a_first ? mask_a : mask_b;
  e.mask2 = a_first ? mask_b : mask_a;
  e.mode = r.broke;
  for (int k = 0; k < 3; k++) {
    e.n[k] = a_first ? n[k] : -n[k];
    e.x[k] = xa[k] - ra * n[k];
  }
  e.fn = r.fn_pre;
  e.fs = r.fs_pre;
  e.d0 = r.d0_pre;
  e.energy = r.energy_released;
  return e;
}

}    // namespace LAMMPS_NS

#endif
