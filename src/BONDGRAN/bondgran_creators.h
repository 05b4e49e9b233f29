/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   Style creators shared by the run-time registration (bondgran_register.cpp)
   and the LAMMPS plugin entry point (plugin/bondgranplugin.cpp).
------------------------------------------------------------------------- */

#ifndef BONDGRAN_CREATORS_H
#define BONDGRAN_CREATORS_H

#include "lammps.h"

namespace LAMMPS_NS {
class Pair;
class Fix;
class Command;

namespace BondgranCreators {
  template <typename T> Pair *pair_creator(LAMMPS *lmp)
  {
    return new T(lmp);
  }
  template <typename T> Fix *fix_creator(LAMMPS *lmp, int narg, char **arg)
  {
    return new T(lmp, narg, arg);
  }
  template <typename T> Command *command_creator(LAMMPS *lmp)
  {
    return new T(lmp);
  }
}    // namespace BondgranCreators
}    // namespace LAMMPS_NS

#endif
