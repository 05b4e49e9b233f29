// SPDX-License-Identifier: GPL-2.0-only
// Per-cell and per-particle strain from a Delaunay tessellation of the reference frame.
//
// For a cell with reference vertices X0..Xd and displacements u_i = x_i - X_i:
//   H = [u1-u0 ... ud-u0] [X1-X0 ... Xd-X0]^-1     displacement gradient (F = I + H)
//   eps = (H + H^T)/2                               small strain
//   E   = (H + H^T + H^T H)/2 = (F^T F - I)/2       Green-Lagrange strain
//   evol = tr(eps) (the study's definition; OVITO reports tr(E)/3)
//   dev  = eps - evol/3 I,  J2 = dev:dev/2,  shear = sqrt(J2)
// In 2D (x-z plane, plane strain) eps_yy = eps_xy = eps_yz = 0 and J2 includes dev_yy.
// Symmetric tensors are stored as 6 doubles: xx yy zz xy xz yz (tensor components,
// not engineering shear strains).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "strain/tessellation.h"

namespace bga {

enum CellFlag : uint8_t {
  CELL_VALID = 0,
  CELL_OPEN = 1,          // spans empty space: circumradius > alpha * mean vertex radius
  CELL_DEGENERATE = 2,    // flat: shape quality below min_quality
  CELL_TYPE = 3,          // touches an excluded atom type (walls, pistons)
};

struct StrainParams {
  double alpha = 3.0;           // <= 0 disables the alpha criterion
  double min_quality = 1e-3;    // 1 for a regular tetrahedron/triangle, 0 for a flat one
  std::vector<int> exclude_types;
  bool keep_cell_green_lagrange = true;    // false: DelaunayStrain::gl stays empty (saves memory)
  int threads = 0;    // threads of the cell loops (0: hardware concurrency); the
                      // result does not depend on it
};

// Strain of one pair of frames on the Delaunay cells of the reference frame: per cell
// (flag, reference volume, small and Green-Lagrange strain) and per particle (averages
// of its valid cells). The result of compute_strain. (Not bga::ParticleStrainXZ of
// io/strain_dumps.h, one strain measure per particle read back from a strain dump.)
struct DelaunayStrain {
  int dim = 3;
  const Tessellation *tess = nullptr;
  std::vector<uint8_t> flag;          // per cell
  std::vector<double> volume;         // per cell, reference volume (area in 2D)
  std::vector<double> eps;            // 6 per cell; zero for invalid cells
  std::vector<double> gl;             // 6 per cell; zero for invalid cells (empty if not kept)
  size_t count[4] = {0, 0, 0, 0};     // cells per CellFlag
  double length_scale = 0;            // radius used by the alpha criterion when no radii
  std::vector<double> p_eps, p_gl;    // 6 per particle: volume-weighted average of valid cells
  std::vector<uint8_t> p_valid;       // 1 if the particle has at least one valid cell
  size_t particles_valid = 0;
  size_t ncells() const { return flag.size(); }
};

// ref, cur: 3 doubles per particle (same rows). radius and type may be null. In 2D
// (tess.dim == 2) only the x and z components are used.
DelaunayStrain compute_strain(const Tessellation &tess, const double *ref, const double *cur,
                              size_t n, const double *radius, const int32_t *type,
                              const StrainParams &opt);

inline double sym_trace(const double *t)
{
  return t[0] + t[1] + t[2];
}
inline double sym_j2(const double *t)
{
  double m = sym_trace(t) / 3.0;
  double d0 = t[0] - m, d1 = t[1] - m, d2 = t[2] - m;
  return 0.5 * (d0 * d0 + d1 * d1 + d2 * d2) + t[3] * t[3] + t[4] * t[4] + t[5] * t[5];
}

// Sums over the valid cells of volume, volume x evol and volume x shear: the
// volume-weighted means of strain_summary.csv are evol / volume and shear / volume.
struct ValidCellSums {
  double volume = 0, evol = 0, shear = 0;
};
ValidCellSums valid_cell_sums(const DelaunayStrain &s);

// Mean distance from each particle to its nearest tessellation neighbour.
double mean_nearest_neighbour_distance(const Tessellation &tess, const double *xyz, size_t n);

}    // namespace bga
