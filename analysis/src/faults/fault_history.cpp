// SPDX-License-Identifier: GPL-2.0-only
#include "faults/fault_history.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/format.h"
#include "core/statistics.h"
#include "core/steps.h"
#include "faults/fault_geometry.h"

namespace bga {

FaultHistory fault_history(const std::vector<ParticleStrainXZ> &fields,
                           const std::vector<FractureEvent> &ev, const WallRecord &wall,
                           const BandParams &band, const TrackParams &track, double dist_max,
                           int64_t max_cells)
{
  FaultHistory H;
  const size_t nf = fields.size();
  H.begin.resize(nf);
  const int64_t spacing = nf > 1 ? fields[1].step - fields[0].step : 0;
  for (size_t k = 0; k < nf; ++k)
    H.begin[k] = k > 0 ? fields[k - 1].step : sat_sub(fields[0].step, spacing);
  H.frames.resize(nf);
  H.wall_x.resize(nf);
  for (size_t k = 0; k < nf; ++k) {
    const ParticleStrainXZ &f = fields[k];
    if (f.x.empty()) throw InputError(f.where + ": no particles");
    auto mx = std::minmax_element(f.x.begin(), f.x.end());
    auto mz = std::minmax_element(f.z.begin(), f.z.end());
    double h = band_cell(f, band);
    if (std::isfinite(h) && h > 0) {
      double cells = ((*mx.second - *mx.first) / h + 1) * ((*mz.second - *mz.first) / h + 1);
      if (!(cells <= static_cast<double>(max_cells)))
        throw InputError(f.where + ": the raster of cell " + csv_num(h) + " m has " +
                         csv_num(cells) + " cells, more than --max-cells " +
                         std::to_string(max_cells) +
                         " (give a larger --cell, or raise --max-cells)");
    }
    H.wall_x[k] = wall.empty() ? *mx.first : wall.wall_at(f.step);
    H.frames[k] = detect_bands(f, band);
    for (Band &b : H.frames[k].bands) b.dist_wall = b.x_floor - H.wall_x[k];
    track_bands(H.tracks, H.frames[k], static_cast<int>(k), track);
  }
  int nfore = 0, nback = 0;
  for (const FaultTrack &t : H.tracks)
    H.names.push_back(t.polarity > 0 ? "F" + std::to_string(++nfore)
                                     : "B" + std::to_string(++nback));
  H.cell = nf ? H.frames[0].cell : 1.0;
  H.halfwidth = band.halfwidth * H.cell;
  H.dist_max = dist_max > 0 ? dist_max : 15.0 * H.cell;
  if (ev.empty()) return H;

  // the fractures of each increment (begin, end] against that frame's bands
  H.density = DensityProfile(H.cell, H.dist_max);
  H.fractures.resize(nf);
  auto by_step = [](const FractureEvent &e, int64_t s) {
    return e.step <= s;
  };
  for (size_t k = 0; k < nf; ++k) {
    const std::vector<Band> &bands = H.frames[k].bands;
    H.fractures[k].assign(bands.size(), BandFractures());
    size_t lo = std::lower_bound(ev.begin(), ev.end(), H.begin[k], by_step) - ev.begin();
    size_t hi = std::lower_bound(ev.begin(), ev.end(), fields[k].step, by_step) - ev.begin();
    std::vector<std::vector<double>> dist(bands.size());
    std::vector<const FractureEvent *> increment;
    for (size_t j = lo; j < hi; ++j) {
      const FractureEvent &e = ev[j];
      increment.push_back(&e);
      double d = 0;
      int b = nearest_band(bands, e.x, e.z, H.dist_max, d);
      if (b < 0) continue;
      dist[b].push_back(std::abs(d));
      double t = bands[b].along(e.x, e.z);
      if (std::abs(d) <= H.halfwidth && t >= 0 && t <= bands[b].length) {
        BandFractures &bf = H.fractures[k][b];
        bf.near += 1;
        (e.mode == FractureEvent::kShear ? bf.near_shear : bf.near_tensile) += 1;
      }
    }
    for (size_t b = 0; b < bands.size(); ++b) {
      H.fractures[k][b].associated = static_cast<int64_t>(dist[b].size());
      H.fractures[k][b].median_distance = dist[b].empty() ? std::numeric_limits<double>::quiet_NaN()
                                                          : median(dist[b]);
    }
    if (!bands.empty())
      H.density.accumulate(bands, material_columns(fields[k], H.cell, max_cells), increment);
  }
  H.fracture_peak.assign(H.tracks.size(), -1);
  H.fracture_total.assign(H.tracks.size(), 0);
  std::vector<int64_t> most(H.tracks.size(), -1);
  for (size_t k = 0; k < nf; ++k)
    for (size_t i = 0; i < H.frames[k].bands.size(); ++i) {
      int t = H.frames[k].bands[i].track;
      H.fracture_total[t] += H.fractures[k][i].near;
      if (H.fractures[k][i].near > most[t]) {
        most[t] = H.fractures[k][i].near;
        H.fracture_peak[t] = static_cast<int>(k);
      }
    }
  return H;
}

}    // namespace bga
