/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#ifndef BONDGRAN_REGISTER_H
#define BONDGRAN_REGISTER_H

#ifdef __cplusplus
extern "C" {
#endif

// Register all BONDGRAN styles into the LAMMPS instance `lmp` (a LAMMPS_NS::LAMMPS*,
// e.g. the handle of the C library interface or of Python's lammps.lmp).
// Returns 0 on success.
int bondgran_register(void *lmp);

#ifdef __cplusplus
}
#endif

#endif
