/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(bondgran/fracture,FixBondgranFracture);
// clang-format on
#else

#ifndef LMP_FIX_BONDGRAN_FRACTURE_H
#define LMP_FIX_BONDGRAN_FRACTURE_H

#include "bondgran_ae.h"
#include "fix.h"
#include "pair_bondgran.h"

#include <memory>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixBondgranFracture : public Fix {
 public:
  FixBondgranFracture(class LAMMPS *, int, char **);
  ~FixBondgranFracture() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void end_of_step() override;
  void min_post_force(int) override;
  void post_run() override;

  void write_restart(FILE *) override;
  void restart(char *) override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  double compute_vector(int) override;
  double memory_usage() override;

 private:
  PairBondgran *pair;
  int sync_every;    // N: write/gather interval in steps
  std::string filename;
  FILE *fp;    // event file (rank 0 only)
  int append_flag, header_flag;

  std::vector<BondgranEvent> pending;     // this rank's events since the last sync
  std::vector<BondgranEvent> gathered;    // all ranks' events of one sync (scratch)
  std::vector<int> recvcounts, displs;    // Allgatherv scratch (bytes)
  std::string block;                      // formatted lines of one write (rank 0)

  // global counters (identical on all ranks), events synced so far
  bigint ntotal, ntensile, nshear;
  bigint ninterval, ninterval_shear;    // the last complete N-step interval
  bigint naccum, naccum_shear;          // synced in the current interval so far
  bigint last_sync_step;
  bigint run_start_total;

  bigint intact_step;    // step of the cached intact-bond count
  bigint intact_cached;

  double time_offset;     // added to event times after a restart
  double restart_time;    // elapsed time stored in the restart file
  int offset_pending;

  double **array;    // per-atom: intact, tensile, shear, damage
  std::vector<double> scratch;

  // ---- acoustic emission (keyword events; bondgran_ae.h)
  int ae_flag;
  double ae_radius, ae_window;    // as given (0 = default, set at the first setup)
  double ae_units_nm;             // force x distance of the run's units in N m
  std::string ae_filename;
  FILE *ae_fp;    // catalogue (rank 0 only)
  std::unique_ptr<BondGranAE::Catalogue> ae;
  size_t ae_mark;    // pending[ae_mark..] are this step's ruptures
  bigint ae_nevents;
  bigint ae_last_step;    // step of the last ae_step() (the destructor has no update)
  std::vector<BondGranAE::Rupture> ae_mine, ae_all;
  std::vector<PairBondgran::ContactForce> ae_cmine, ae_call;
  std::vector<BondGranAE::ContactSample> ae_samples;
  std::vector<char> ae_flags, ae_tagflag;
  std::string ae_block;
  void ae_setup();
  void ae_step();
  void ae_close(std::vector<BondGranAE::Event> &&closed, bigint closing_step);
  BondGranAE::Box ae_box() const;

  PairBondgran *find_pair() const;
  static bool same_file(const std::string &a, const std::string &b);
  void collect();
  void sync(bool interval_end);
  void write_block(const BondgranEvent *, size_t);
  void refresh_peratom();
  void truncate_file_after(const std::string &name, FILE *&f, bigint step, int column);
  double elapsed_time(double offset) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
