/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   Entry point of bondgranplugin.so for LAMMPS built with the PLUGIN
   package:   plugin load bondgranplugin.so
   registers the styles of BONDGRAN/bondgran_styles.h; a style the host
   LAMMPS ships itself (fix damping/cundall in the GRANULAR package of newer
   versions) is left to the host.
------------------------------------------------------------------------- */

#include "lammpsplugin.h"

#include "comm.h"
#include "lammps.h"
#include "utils.h"
#include "version.h"

#include "bondgran_styles.h"

using namespace LAMMPS_NS;

extern "C" void lammpsplugin_init(void *ptr, void *handle, void *regfunc_ptr)
{
  auto *lmp = static_cast<LAMMPS *>(ptr);
  auto regfunc = reinterpret_cast<lammpsplugin_regfunc>(regfunc_ptr);

  for (const BondgranStyles::Style &style : BondgranStyles::STYLES) {
    if (style.host_may_have && BondgranStyles::host_has(lmp, style)) {
      if (lmp->comm->me == 0)
        utils::logmesg(lmp,
                       "BONDGRAN plugin: {} is provided by this LAMMPS; using it instead of "
                       "BONDGRAN's\n",
                       BondgranStyles::label(style));
      continue;
    }
    lammpsplugin_t plugin;
    plugin.version = LAMMPS_VERSION;
    plugin.name = style.name;
    plugin.info = style.info;
    plugin.author = "BONDGRAN developers";
    plugin.handle = handle;
    if (style.kind == BondgranStyles::Kind::PAIR) {
      plugin.style = "pair";
      plugin.creator.v1 = reinterpret_cast<lammpsplugin_factory1 *>(style.pair);
    } else if (style.kind == BondgranStyles::Kind::COMMAND) {
      plugin.style = "command";
      plugin.creator.v1 = reinterpret_cast<lammpsplugin_factory1 *>(style.command);
    } else {
      plugin.style = "fix";
      plugin.creator.v2 = reinterpret_cast<lammpsplugin_factory2 *>(style.fix);
    }
    (*regfunc)(&plugin, lmp);
  }
}
