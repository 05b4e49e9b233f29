/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(damping/cundall,FixDampingCundall);
// clang-format on
#else

#ifndef LMP_FIX_DAMPING_CUNDALL_H
#define LMP_FIX_DAMPING_CUNDALL_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

// Local non-viscous (Cundall) damping of the total force and torque of
// finite-size particles: per component, F_k *= 1 - gamma_l sign(F_k v_k),
// T_k *= 1 - gamma_a sign(T_k omega_k).
class FixDampingCundall : public Fix {
 public:
  FixDampingCundall(class LAMMPS *, int, char **);
  ~FixDampingCundall() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  double memory_usage() override;

  // the velocities seen at the last run step travel with the atoms and are
  // stored in restart files, so that the setup pass of the next run damps the
  // forces of that step exactly as the run did (restart exactness)
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  double gamma_lin, gamma_ang;       // coefficients as given
  std::vector<double> type_scale;    // per-type factor, index 1..ntypes
  bool have_type_scale;
  std::string varname;    // atom-style variable for the per-atom factor ("" = none)
  int ivar;
  double *var_scale;    // per-atom factor from the variable, grown with atom->nmax
  int maxatom;
  std::string warned_late;    // IDs of later post-force fixes already warned about
  // per atom: v and omega seen by the damping at step seen_step (NaN: none)
  double **vseen;
  bigint seen_step;
  // steps that can end a run: a wall-clock timeout (any step), fix halt (the
  // multiples of its interval); the end of the run and a restart step are known
  bool record_every_step;
  std::vector<int> halt_every;

  bool run_may_end_here() const;

  void check_later_fixes();
  template <int MODE> void apply();
  void evaluate_variable();
};

}    // namespace LAMMPS_NS

#endif
#endif
