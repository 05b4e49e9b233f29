/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(bondgran,PairBondgran);
// clang-format on
#else

#ifndef LMP_PAIR_BONDGRAN_H
#define LMP_PAIR_BONDGRAN_H

#include "bondgran_event.h"
#include "bondgran_law.h"
#include "bondgran_version.h"
#include "pair.h"

#include <string>
#include <vector>

// The pair loop compiled three times, for generic x86-64 (SSE2), x86-64-v3
// (AVX2: three-operand instructions, fewer register copies; most of the loop's
// instructions are scalar floating-point arithmetic and its moves) and
// x86-64-v4 (AVX-512: 32 registers, fewer spills); the version is chosen when
// the library is loaded, from the CPU it runs on. All compute the same
// operations in the same order: the build has no floating-point contraction
// (CMakeLists.txt: -ffp-contract=off unless BONDGRAN_NATIVE), so no fused
// multiply-add and the same bits on every CPU (bench/results/pair_issue20.md).
// A build for one CPU (BONDGRAN_NATIVE, -march=native) has one version.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__) && \
    defined(BONDGRAN_NO_FP_CONTRACT)
#define BONDGRAN_ISA_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define BONDGRAN_ISA_CLONES
#endif

namespace LAMMPS_NS {

class PairBondgran : public Pair {
 public:
  PairBondgran(class LAMMPS *);
  ~PairBondgran() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
#if LAMMPS_VERSION_NUMBER >= 20230328
  void transfer_history(double *, double *, int, int) override;
#else
  void transfer_history(double *, double *) override;
#endif
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // ---- interface for bondgran/create and the fixes of the package
  class FixNeighHistory *fix_history;
  // pair parameters for atoms i and j (local or ghost indices)
  BondGran::PairParams params(int i, int j) const;
  // whether a pair of atoms of these types may bond (a strength nonzero)
  bool type_pair_can_bond(int itype, int jtype) const;
  // range used by bondgran/create for the next init (0 = none)
  void set_create_range(double gamma)
  {
    create_gamma = gamma;
  }
  // register the largest distance a new bond of this type pair can reach
  void note_bond_range(int itype, int jtype, double dmax);
  void finish_bond_creation(bigint ncreated);
  // intact bonds, all ranks (collective)
  bigint count_intact_bonds();
  // intact bonds of each owned atom into out[0..nlocal) (collective)
  void count_bonds_per_atom(double *out);

  // intact bonds of owned atoms (per-atom partner arrays of the history fix)
  // that are beyond their rupture length after a list rebuild: broken in tension
  void break_lost_bonds(int nlocal, const int *npartner, tagint **partner, double **valuepartner);

  // drop unbonded pairs that cannot touch before the next list rebuild
  void prune_list(int **firstflag, double **firstvalue);

  // ---- acoustic emission (fix bondgran/fracture events): called by the fix
  // only, nothing in the pair loop
  // one contact of a flagged atom p with atom o: the force on p and the contact point
  struct ContactForce {
    tagint p, o;
    double f[3], c[3];
  };
  // the contacts (intact bonds, touching pairs) of the atoms i with flag[i] != 0
  // (local and ghost indices) with their forces of the last force evaluation,
  // appended to out: over all ranks each contact side once
  void contact_forces(const char *flag, std::vector<ContactForce> &out);
  // sum over this rank's intact bonds between atoms of groupbit (each once over
  // all ranks) of (2 kn + 3 ks) D0^2 (bondgran_ae.h, shear_wave_speed())
  double bond_shear_stiffness_local(int groupbit) const;

  // ruptures of the last force evaluation (and of the list rebuild before it);
  // filled only when record_events > 0
  std::vector<BondgranEvent> events;
  std::vector<BondgranEvent> lost_events;
  int record_events;

 protected:
  int allocated_types;
  // material[i][j]: the material of the type-i particle in a pair of types (i, j)
  // (pair_coeff i j sets both sides; mixing gives each side its own type's)
  BondGran::Material **material;
  // constants[i * (ntypes + 1) + j]: the law's constants of types (i, j), from
  // material[i][j] and material[j][i] (filled in init_one)
  std::vector<BondGran::PairConstants> constants;
  // intact bonds of the last list rebuild come first in each atom's list
  // (prune_list): bond_section[i] of them, valid for the list built at step
  // bond_section_build; scratch arrays of that reordering
  std::vector<int> bond_section;
  bigint bond_section_build = -1;
  std::vector<int> scratch_j, scratch_flag;
  std::vector<double> scratch_hist;
  double **bondcut;    // largest distance an intact bond of type pair i,j can reach
  double *maxrad, *onerad;
  double create_gamma;
  int dt_report_pending;
  double dtcrit_local;
  // squared normal-mode (m_eff/kn) and shear-rotation (m_t/ks) estimates of
  // this rank's pairs, from the last min_dt2_evaluated_pairs()
  mutable double dt2_normal_local = 1.0e300, dt2_shear_local = 1.0e300;
  bigint nbond_last;      // intact bonds at the last check (-1 = unknown)
  bigint nbreak_local;    // ruptures on this rank since the last check
  double *nbond_atom;     // per-atom scratch for count_bonds_per_atom
  int nmax_atom;

  // acoustic emission: where each atom (local or ghost) is the neighbour j of a
  // list entry (i, jj), for the list built at step ae_rev_build (CSR arrays)
  std::vector<int> ae_rev_start, ae_rev_i, ae_rev_jj, ae_rev_fill;
  bigint ae_rev_build = -1;
  bool ae_build_reverse_index();
  void ae_contact(int i, int jj, bool side_i, bool side_j, std::vector<ContactForce> &out) const;

  void allocate();
  const BondGran::PairConstants &type_pair(int itype, int jtype) const
  {
    return constants[(size_t) itype * (allocated_types + 1) + jtype];
  }
  template <int UPDATE, int EVFLAG, int NEWTON_PAIR> BONDGRAN_ISA_CLONES void eval(int eflag);
  void record_rupture(int i, int j, const BondGran::ContactGeometry &g, const BondGran::Result &res,
                      bool newton_pair);
  double min_dt2_evaluated_pairs() const;
  template <typename F> void for_each_bond(F f) const;
  bigint count_intact_local() const;
  void check_bond_count();
  void report_dt();
  void check_integrators();
  std::string warned_integrators;       // "ID style;" of the fixes already warned about
  void nonfinite_force_error(int i);    // ends in error->one
  BondGran::Material parse_material(int narg, char **arg) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
