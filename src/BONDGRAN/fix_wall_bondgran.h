/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
FixStyle(wall / bondgran, FixWallBondgran);
#else

#ifndef LMP_FIX_WALL_BONDGRAN_H
#define LMP_FIX_WALL_BONDGRAN_H

#include "fix.h"

#include "bondgran_wall_law.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixWallBondgran : public Fix {
 public:
  FixWallBondgran(class LAMMPS *, int, char **);
  ~FixWallBondgran() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_neighbor() override;
  void post_force(int) override;
  double compute_vector(int) override;

  double memory_usage() override;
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

  static constexpr int MAXFACE = 6;
  static constexpr int NVALUES = 4;    // per face in the global vector

 protected:
  struct Face {
    int axis;           // 0, 1, 2 = x, y, z
    double sign;        // +1 lower wall (normal +axis), -1 upper wall
    double coord;       // current position
    std::string var;    // equal-style variable giving the position ("" = fixed)
    int ivar;
    BondGran::WallParams law;
    int hslot;    // first history column, -1 = frictionless
  };
  Face face[MAXFACE];
  int nface;
  int nhist;    // history values per atom (3 per frictional face)

  double **hist;    // per-atom tangential displacements
  int *touch;       // per-atom bit f set: face f's history is non-zero

  // per-face sums of this rank's last force evaluation, and the global values
  double local[MAXFACE][3];    // normal force, contacts, deepest overlap
  double global[MAXFACE][3];
  bigint reduced_step;
  std::vector<int> ext;    // storage behind extlist

  // Per face, the local atoms that can touch it before the next neighbour
  // build: those within R + skin of it at the build. Between builds no atom
  // moves more than skin/2 (the neighbour trigger) and the list is rebuilt when
  // the face has moved more than skin/2, so the others cannot reach it. Used
  // only when the neighbour settings guarantee the trigger (every 1 delay 0
  // check yes) and no fix changes radii; otherwise every atom is visited.
  bool use_lists;
  double margin;
  std::vector<int> reach[MAXFACE];
  double coord_listed[MAXFACE];

  void update_positions();
  void list_face(int k);
  void evaluate(bool update_history);
  template <bool LISTED> void evaluate_face(int k, bool update_history);
  void set_touch(int i);
  std::string frictional_faces() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
