// SPDX-License-Identifier: GPL-2.0-only
// Fractures against the detected faults: which fault a fracture belongs to, its
// distance from the fault plane, and fracture density against that distance
// (bins of a minimum area, Poisson intervals). Method:
// doc/analysis_fractures_faults.md, "Fractures and faults".
#pragma once

#include "faults/fault_scan.h"

#include <cstdint>
#include <vector>

namespace bga {

struct FractureEvent;
struct MaterialColumns;
struct FaultLine;

FaultLine trace_line(const Band &b);

// The band nearest to (x, z) among `bands`, if the point lies within `dmax` of
// its plane and along its trace (extended by dmax at both ends); -1 if none.
// `d` receives the signed distance (> 0 in the hanging wall).
int nearest_band(const std::vector<Band> &bands, double x, double z, double dmax, double &d);

// 95% two-sided Poisson interval for a count: exact (Garwood) up to 1000, Byar's
// approximation above.
void poisson_interval(double count, double &lo, double &hi);

// Fracture density against |distance| from the faults, pooled over frames:
// accumulate() adds one frame (its bands, its material and the fractures of its
// increment, each counted once for its nearest band); finish() merges adjacent
// bins until each holds at least min_area of section on the side considered.
class DensityProfile {
 public:
  DensityProfile(double bin, double dmax);
  void accumulate(const std::vector<Band> &bands, const MaterialColumns &m,
                  const std::vector<const FractureEvent *> &ev);
  struct Bin {
    double d_lo = 0, d_hi = 0, count = 0, area = 0;
    double density() const { return area > 0 ? count / area : 0.0; }
  };
  // side: +1 hanging wall, -1 footwall, 0 both
  std::vector<Bin> finish(int side, double min_area) const;
  // near/far rate ratio: density in [0, near] over density in [far0, far1], with
  // a 95% interval (conditional binomial, Wilson); NaN where undefined.
  void ratio(double near, double far0, double far1, double &r, double &lo, double &hi,
             double &n_near, double &n_far) const;

 private:
  double bin_, dmax_;
  std::vector<double> cnt_hw_, cnt_fw_, area_hw_, area_fw_;
};

}    // namespace bga
