/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   Run-time registration of the BONDGRAN styles into a stock LAMMPS
   instance (Debian's LAMMPS has no PLUGIN package): creators are inserted
   into force->pair_map, modify->fix_map and input->command_map.
------------------------------------------------------------------------- */

#include "bondgran_register.h"

#include "comm.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "utils.h"

#include "BONDGRAN/bondgran_create.h"
#include "BONDGRAN/bondgran_creators.h"
#include "BONDGRAN/fix_bondgran_fracture.h"
#include "BONDGRAN/fix_bondgran_history.h"
#include "BONDGRAN/fix_damping_cundall.h"
#include "BONDGRAN/fix_wall_bondgran.h"
#include "BONDGRAN/pair_bondgran.h"

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::BondgranCreators;

extern "C" int bondgran_register(void *handle)
{
  if (!handle) return 1;
  auto *lmp = static_cast<LAMMPS *>(handle);
  int registered_damping = 0;

  (*lmp->force->pair_map)["bondgran"] = &pair_creator<PairBondgran>;
  (*lmp->modify->fix_map)["NEIGH_HISTORY/BONDGRAN"] = &fix_creator<FixBondgranHistory>;
  (*lmp->input->command_map)["bondgran/create"] = &command_creator<BondgranCreate>;
  (*lmp->modify->fix_map)["bondgran/fracture"] = &fix_creator<FixBondgranFracture>;
  (*lmp->modify->fix_map)["wall/bondgran"] = &fix_creator<FixWallBondgran>;
  // a newer LAMMPS ships its own damping/cundall (GRANULAR): keep the host's
  if (lmp->modify->fix_map->find("damping/cundall") == lmp->modify->fix_map->end()) {
    (*lmp->modify->fix_map)["damping/cundall"] = &fix_creator<FixDampingCundall>;
    registered_damping = 1;
  }
  if (lmp->comm->me == 0)
    utils::logmesg(lmp,
                   "BONDGRAN styles registered: pair bondgran, bondgran/create, "
                   "fix bondgran/fracture, fix wall/bondgran{}\n",
                   registered_damping ? ", fix damping/cundall"
                                      : " (damping/cundall: the host's own)");
  return 0;
}
