/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   The styles of the package, one table for the two run-time registrations:
   into a stock LAMMPS (bondgran_register.cpp) and through `plugin load`
   (plugin/bondgranplugin.cpp). In-tree builds register the styles through
   the PairStyle/FixStyle/CommandStyle lines of the style headers instead.
------------------------------------------------------------------------- */

#ifndef LMP_BONDGRAN_STYLES_H
#define LMP_BONDGRAN_STYLES_H

#include "bondgran_create.h"
#include "fix_bondgran_fracture.h"
#include "fix_bondgran_history.h"
#include "fix_damping_cundall.h"
#include "fix_wall_bondgran.h"
#include "pair_bondgran.h"

#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"

#include <string>

namespace LAMMPS_NS {
namespace BondgranStyles {

  enum class Kind { PAIR, FIX, COMMAND };

  struct Style {
    Kind kind;
    const char *name;
    const char *info;    // one line, for the plugin list
    Pair *(*pair)(LAMMPS *);
    Fix *(*fix)(LAMMPS *, int, char **);
    Command *(*command)(LAMMPS *);
    // a LAMMPS may ship a style of this name (the same style, class and file
    // names): the host's is kept and ours not registered. Install.sh (make
    // yes-bondgran) and scripts/bondgran-in-tree.sh leave out any file that
    // another package of the host has, which covers the same case in-tree.
    bool host_may_have;
    bool internal;    // not named in the registration message
  };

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

  template <typename T> constexpr Style pair(const char *name, const char *info)
  {
    return {Kind::PAIR, name, info, &pair_creator<T>, nullptr, nullptr, false, false};
  }
  template <typename T> constexpr Style command(const char *name, const char *info)
  {
    return {Kind::COMMAND, name, info, nullptr, nullptr, &command_creator<T>, false, false};
  }
  template <typename T>
  constexpr Style fix(const char *name, const char *info, bool host_may_have = false,
                      bool internal = false)
  {
    return {Kind::FIX, name, info, nullptr, &fix_creator<T>, nullptr, host_may_have, internal};
  }

  // clang-format off
  inline constexpr Style STYLES[] = {
    pair<PairBondgran>("bondgran",
                       "BONDGRAN pair style bondgran (bonded granular, Mohr-Coulomb bonds)"),
    command<BondgranCreate>("bondgran/create", "BONDGRAN command bondgran/create"),
    fix<FixBondgranHistory>("NEIGH_HISTORY/BONDGRAN",
                            "BONDGRAN internal fix NEIGH_HISTORY/BONDGRAN (bond history of pair "
                            "bondgran)", false, true),
    fix<FixBondgranFracture>("bondgran/fracture", "BONDGRAN fix bondgran/fracture"),
    fix<FixWallBondgran>("wall/bondgran", "BONDGRAN fix wall/bondgran"),
    // newer LAMMPS ship their own (GRANULAR package, same syntax)
    fix<FixDampingCundall>("damping/cundall", "BONDGRAN fix damping/cundall", true),
  };
  // clang-format on

  // "pair bondgran", "fix wall/bondgran", "bondgran/create"
  inline std::string label(const Style &s)
  {
    if (s.kind == Kind::PAIR) return std::string("pair ") + s.name;
    if (s.kind == Kind::FIX) return std::string("fix ") + s.name;
    return s.name;
  }

  // whether lmp already has a style of this kind and name
  inline bool host_has(LAMMPS *lmp, const Style &s)
  {
    if (s.kind == Kind::PAIR) return lmp->force->pair_map->count(s.name) != 0;
    if (s.kind == Kind::FIX) return lmp->modify->fix_map->count(s.name) != 0;
    return lmp->input->command_map->count(s.name) != 0;
  }

}    // namespace BondgranStyles
}    // namespace LAMMPS_NS

#endif
