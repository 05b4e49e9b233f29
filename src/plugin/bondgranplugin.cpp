/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   Entry point of bondgranplugin.so for LAMMPS built with the PLUGIN
   package:   plugin load bondgranplugin.so
   registers pair bondgran, command bondgran/create, fix bondgran/fracture,
   fix wall/bondgran,
   fix damping/cundall (unless the host LAMMPS has its own, e.g. from the
   GRANULAR package of newer versions) and the internal history fix
   NEIGH_HISTORY/BONDGRAN.
------------------------------------------------------------------------- */

#include "lammpsplugin.h"

#include "comm.h"
#include "lammps.h"
#include "modify.h"
#include "utils.h"
#include "version.h"

#include "bondgran_create.h"
#include "fix_bondgran_fracture.h"
#include "fix_bondgran_history.h"
#include "fix_damping_cundall.h"
#include "fix_wall_bondgran.h"
#include "pair_bondgran.h"
#include "bondgran_creators.h"

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::BondgranCreators;

namespace {

const char *const AUTHOR = "BONDGRAN developers";

void add(lammpsplugin_regfunc regfunc, void *lmp, void *handle, const char *style,
         const char *name, const char *info, lammpsplugin_factory1 *v1,
         lammpsplugin_factory2 *v2)
{
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.style = style;
  plugin.name = name;
  plugin.info = info;
  plugin.author = AUTHOR;
  if (v1)
    plugin.creator.v1 = v1;
  else
    plugin.creator.v2 = v2;
  plugin.handle = handle;
  (*regfunc)(&plugin, lmp);
}
}    // namespace

extern "C" void lammpsplugin_init(void *ptr, void *handle, void *regfunc_ptr)
{
  auto *lmp = static_cast<LAMMPS *>(ptr);
  auto regfunc = reinterpret_cast<lammpsplugin_regfunc>(regfunc_ptr);

  add(regfunc, ptr, handle, "pair", "bondgran",
      "BONDGRAN pair style bondgran (bonded granular, Mohr-Coulomb bonds)",
      reinterpret_cast<lammpsplugin_factory1 *>(&pair_creator<PairBondgran>), nullptr);
  add(regfunc, ptr, handle, "command", "bondgran/create", "BONDGRAN command bondgran/create",
      reinterpret_cast<lammpsplugin_factory1 *>(&command_creator<BondgranCreate>), nullptr);
  add(regfunc, ptr, handle, "fix", "NEIGH_HISTORY/BONDGRAN",
      "BONDGRAN internal fix NEIGH_HISTORY/BONDGRAN (bond history of pair bondgran)", nullptr,
      reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixBondgranHistory>));
  add(regfunc, ptr, handle, "fix", "bondgran/fracture", "BONDGRAN fix bondgran/fracture",
      nullptr, reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixBondgranFracture>));
  add(regfunc, ptr, handle, "fix", "wall/bondgran", "BONDGRAN fix wall/bondgran",
      nullptr, reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixWallBondgran>));
  // newer LAMMPS ship their own fix damping/cundall (GRANULAR package, same syntax):
  // keep the host's and do not load ours
  if (lmp->modify->fix_map->find("damping/cundall") == lmp->modify->fix_map->end()) {
    add(regfunc, ptr, handle, "fix", "damping/cundall", "BONDGRAN fix damping/cundall", nullptr,
        reinterpret_cast<lammpsplugin_factory2 *>(&fix_creator<FixDampingCundall>));
  } else if (lmp->comm->me == 0) {
    utils::logmesg(lmp, "BONDGRAN plugin: fix damping/cundall is provided by this LAMMPS; "
                        "using it instead of BONDGRAN's\n");
  }
}
