/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   lmp_bondgran: stock LAMMPS (all of lmp's command-line flags) with the
   BONDGRAN styles registered before the input is read.
------------------------------------------------------------------------- */

#include "bondgran_register.h"

#include "input.h"
#include "lammps.h"

#include <cstdio>
#include <exception>
#include <mpi.h>

using namespace LAMMPS_NS;

int main(int argc, char **argv)
{
  MPI_Init(&argc, &argv);
  MPI_Comm world = MPI_COMM_WORLD;
  int status = 0;
#ifdef LAMMPS_EXCEPTIONS
  try {
#endif
    auto *lammps = new LAMMPS(argc, argv, world);
    bondgran_register(lammps);
    lammps->input->file();
    delete lammps;
#ifdef LAMMPS_EXCEPTIONS
  } catch (LAMMPSAbortException &ae) {
    MPI_Abort(ae.universe, 1);
  } catch (LAMMPSException &) {
    status = 1;
  }
#endif
  MPI_Barrier(world);
  MPI_Finalize();
  return status;
}
