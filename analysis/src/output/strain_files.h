// SPDX-License-Identifier: GPL-2.0-only
// The files of `bondgran-analyze strain` (their schema, documented in analysis/README.md,
// section Output): per pair of frames DIR/particles.<step>.dump and DIR/strain.<step>.vtu,
// and over all pairs DIR/strain.pvd and DIR/strain_summary.csv.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/clock.h"
#include "core/file_ptr.h"
#include "strain/strain.h"
#include "strain/strain_frame.h"
#include "strain/tessellation.h"

namespace bga {

// The definitions of the strain measures, at the top of every .vtu and .pvd file.
extern const char *const kStrainDefinitions;

struct StrainFileOptions {
  std::string dir;                // output directory (exists)
  bool vtu = true;                // write strain.<step>.vtu
  bool all_cells = false;         // .vtu: the flagged cells too, with a `flag` array
  bool two_d = false;             // .vtu: points projected on the x-z plane (y = 0)
  bool green_lagrange = false;    // the full Green-Lagrange tensor too
  int threads = 1;                // threads formatting the particle dump
};

// Valid cells must have a finite volume and strain (they are written and averaged):
// InputError naming the cell's atoms otherwise.
void check_valid_cells(const DelaunayStrain &s, const Tessellation &tess, const StrainFrame &ref,
                       const StrainFrame &cur);

// Writes DIR/particles.<tag>.dump and (opt.vtu) DIR/strain.<tag>.vtu of the pair (ref,
// cur); the dump is written by a second thread while the .vtu is assembled. InputError
// (naming the atom and the column) if a value to write is not finite, also as a float.
void write_strain_files(const StrainFileOptions &opt, const StrainFrame &ref,
                        const StrainFrame &cur, const Tessellation &tess, const DelaunayStrain &s,
                        const std::string &tag);

// DIR/strain.<tag>.vtu (used by write_strain_files): cells, point and cell arrays.
// evol and shear: the per-particle values (n each). t: the BGA_PROFILE phase clock.
void write_strain_vtu(const StrainFileOptions &opt, const StrainFrame &ref, const StrainFrame &cur,
                      const Tessellation &tess, const DelaunayStrain &s, const double *evol,
                      const double *shear, const std::string &path, PhaseClock &t);

// DIR/strain.pvd, the ParaView collection of the .vtu files: rewritten after each pair.
class StrainCollection {
 public:
  explicit StrainCollection(std::string dir) : dir_(std::move(dir)) {}
  // Adds strain.<tag>.vtu at time `step` and rewrites the file.
  void add(int64_t step, const std::string &tag);
  // Writes the file if no pair was added.
  void finish();

 private:
  std::string dir_;
  std::vector<std::pair<double, std::string>> entries_;
};

// DIR/strain_summary.csv: one line per pair (counts of cells and particles, the
// volume-weighted means of evol and shear over the valid cells), flushed at once.
class StrainSummaryCsv {
 public:
  // Creates the file with its header line (InputError if it cannot be written).
  explicit StrainSummaryCsv(const std::string &dir);
  // InputError (naming the columns) if the means of the pair are not finite.
  void add(const Frame &cur, const Frame &ref, const DelaunayStrain &s);

 private:
  FilePtr file_;
};

}    // namespace bga
