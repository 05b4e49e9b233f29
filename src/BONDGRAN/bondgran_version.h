/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   LAMMPS_VERSION_NUMBER (yyyymmdd) for the version guards of the package.

   - Standalone and plugin builds (BONDGRAN's CMakeLists.txt) define it
     from the version.h of the LAMMPS headers used
     (cmake/LammpsVersion.cmake, the build's one parser of the version).
   - In-tree builds (the package copied into <lammps>/src, built by LAMMPS's
     own CMake or make) have no such macro. The preprocessor cannot take
     apart the string LAMMPS_VERSION ("4 Feb 2025"), so the number is then
     derived from core headers that first appeared in a given release: it is
     the release that introduced the newest such header found, i.e. a lower
     bound of the real version, exact enough for every API boundary the
     sources branch on. That guess is checked at compile time against
     LAMMPS_VERSION itself (parsed by a constexpr function): for each API
     boundary listed below, the macro and version.h must fall on the same
     side, else the build stops with a message (then pass
     -DLAMMPS_VERSION_NUMBER=yyyymmdd).

   API boundaries used by the sources (release that changed the API):
     20220324  Neighbor::add_request(this, NeighConst::REQ_...) replaces
               neighbor->request() + requests[i]->history (members now
               protected); Comm::reverse_comm(Pair *) etc. replace
               reverse_comm_pair() and friends
     20220915  Modify::get_fix_by_id() (first documented use; the older
               find_fix() + fix[] are still present in 20250204)
     20230328  Pair::transfer_history(double *, double *, int, int) (granular
               refactor; the two-argument form no longer exists)
------------------------------------------------------------------------- */

#ifndef LMP_BONDGRAN_VERSION_H
#define LMP_BONDGRAN_VERSION_H

#include "version.h"

#ifndef LAMMPS_VERSION_NUMBER
// clang-format off
#if __has_include("fix_store_atom.h")          // fix STORE/ATOM: 28Mar2023
#define LAMMPS_VERSION_NUMBER 20230328
#elif __has_include("fix_store_global.h")      // fix STORE split: 15Sep2022
#define LAMMPS_VERSION_NUMBER 20220915
#elif __has_include("fix_bond_history.h")      // BPM and fix BOND_HISTORY: 4May2022
#define LAMMPS_VERSION_NUMBER 20220504
#else                                          // oldest version supported
#define LAMMPS_VERSION_NUMBER 20210929
#endif
// clang-format on
#define BONDGRAN_VERSION_FROM_HEADERS 1
#endif

#ifdef BONDGRAN_VERSION_FROM_HEADERS
namespace BondGranVersion {

// "4 Feb 2025" -> 20250204 (0 if the string is not of that form)
constexpr long parse(const char *s)
{
  const char *months = "JanFebMarAprMayJunJulAugSepOctNovDec";
  int i = 0;
  long day = 0, month = 0, year = 0;
  while (s[i] == ' ') ++i;
  while (s[i] >= '0' && s[i] <= '9') day = 10 * day + (s[i++] - '0');
  while (s[i] == ' ') ++i;
  for (int k = 0; k < 12; ++k)
    if (s[i] == months[3 * k] && s[i + 1] == months[3 * k + 1] && s[i + 2] == months[3 * k + 2])
      month = k + 1;
  if (month == 0) return 0;
  i += 3;
  while (s[i] == ' ') ++i;
  while (s[i] >= '0' && s[i] <= '9') year = 10 * year + (s[i++] - '0');
  return 10000 * year + 100 * month + day;
}

constexpr long from_header = parse(LAMMPS_VERSION);
constexpr long boundaries[] = {20220324, 20220915, 20230328};

constexpr bool consistent(long macro, long header)
{
  for (long b : boundaries)
    if ((macro >= b) != (header >= b)) return false;
  return true;
}

static_assert(from_header > 0, "BONDGRAN: cannot parse LAMMPS_VERSION from version.h");
static_assert(consistent(LAMMPS_VERSION_NUMBER, from_header),
              "BONDGRAN: LAMMPS_VERSION_NUMBER does not match LAMMPS_VERSION of version.h for "
              "an API change the sources depend on; compile with "
              "-DLAMMPS_VERSION_NUMBER=yyyymmdd of the LAMMPS version used");

}    // namespace BondGranVersion
#endif

#endif
