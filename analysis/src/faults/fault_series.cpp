// SPDX-License-Identifier: GPL-2.0-only
// Faults over a series of frames. See fault_series.h.
#include "faults/fault_series.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "core/steps.h"

namespace bga {

double default_fault_cell(const ParticleStrainXZ &first)
{
  double h = 0;
  double d = median_diameter(first);
  if (std::isfinite(d) && d > 0)
    h = 2.0 * d;
  else {
    auto mm = std::minmax_element(first.x.begin(), first.x.end());
    h = (*mm.second - *mm.first) / 200.0;
  }
  if (!(h > 0)) throw InputError("cannot choose a grid cell size (give --cell)");
  return h;
}

std::vector<int64_t> increment_begins(const std::vector<ParticleStrainXZ> &frames)
{
  std::vector<int64_t> steps;
  for (const auto &f : frames) steps.push_back(f.step);
  const int64_t spacing = median_step_spacing(steps);
  std::vector<int64_t> begin(frames.size());
  for (size_t k = 0; k < frames.size(); ++k)
    begin[k] = k > 0
        ? frames[k - 1].step
        : (spacing > 0 ? sat_sub(frames[0].step, spacing) : std::numeric_limits<int64_t>::min());
  return begin;
}

FaultSeries detect_fault_series(const std::vector<ParticleStrainXZ> &frames, const FaultParams &p,
                                int64_t max_cells, const GridObserver &on_grid)
{
  FaultSeries s;
  s.frames.resize(frames.size());
  s.track.resize(frames.size());
  for (size_t k = 0; k < frames.size(); ++k) {
    const ParticleStrainXZ &f = frames[k];
    const double z_floor = *std::min_element(f.z.begin(), f.z.end());
    StrainGrid g = rasterise(f, p.cell, max_cells);
    s.frames[k] = detect_faults(g, z_floor, p);
    s.track[k] = match_tracks(s.tracks, s.frames[k].segments, f.step, p);
    if (on_grid) on_grid(f, g, s.frames[k]);
  }
  return s;
}

std::vector<std::vector<FaultActivity>> fault_activity(const FaultSeries &s,
                                                       const std::vector<ParticleStrainXZ> &frames,
                                                       const std::vector<FractureEvent> &ev,
                                                       const std::vector<int64_t> &begin,
                                                       const FaultParams &p)
{
  const double h = p.cell;
  // geometry of track t in frame k: detected there, else the nearest frame
  // in which it was detected (earlier preferred on ties)
  const size_t nt = s.tracks.size();
  std::vector<std::vector<int>> seg_of(frames.size(), std::vector<int>(nt, -1));
  for (size_t k = 0; k < frames.size(); ++k)
    for (size_t j = 0; j < s.track[k].size(); ++j)
      seg_of[k][static_cast<size_t>(s.track[k][j] - 1)] = static_cast<int>(j);
  auto geometry = [&](size_t k, size_t t, bool &detected) -> FaultLine {
    detected = seg_of[k][t] >= 0;
    for (size_t dk = 0; dk < frames.size(); ++dk) {
      if (k >= dk && seg_of[k - dk][t] >= 0)
        return s.frames[k - dk].segments[static_cast<size_t>(seg_of[k - dk][t])].line;
      if (k + dk < frames.size() && seg_of[k + dk][t] >= 0)
        return s.frames[k + dk].segments[static_cast<size_t>(seg_of[k + dk][t])].line;
    }
    return s.tracks[t].line;
  };

  std::vector<std::vector<FaultActivity>> rows(frames.size(), std::vector<FaultActivity>(nt));
  for (size_t k = 0; k < frames.size(); ++k) {
    double best = -1;
    size_t bt = 0;
    // events of the increment (begin, end]; ev is sorted by step
    auto by_step = [](const FractureEvent &e, int64_t step) {
      return e.step <= step;
    };
    const size_t ev_lo =
        static_cast<size_t>(std::lower_bound(ev.begin(), ev.end(), begin[k], by_step) - ev.begin());
    const size_t ev_hi = static_cast<size_t>(
        std::lower_bound(ev.begin(), ev.end(), frames[k].step, by_step) - ev.begin());
    for (size_t t = 0; t < nt; ++t) {
      FaultActivity &r = rows[k][t];
      r.line = geometry(k, t, r.detected);
      r.share = strip_share(frames[k], r.line, p.halfwidth, 0.5 * h);
      r.concentration = r.share.vol_share > 0 ? r.share.share / r.share.vol_share : std::nan("");
      r.active = r.concentration >= p.active_ratio;
      if (r.share.share > best) {
        best = r.share.share;
        bt = t;
      }
      for (size_t j = ev_lo; j < ev_hi; ++j) {
        const FractureEvent &e = ev[j];
        double d = r.line.distance(e.x, e.z), a = r.line.along(e.x, e.z);
        if (std::abs(d) <= p.halfwidth && a >= r.line.tmin - 0.5 * h && a <= r.line.tmax + 0.5 * h)
          ++r.fractures;
      }
    }
    if (nt > 0 && best > 0) rows[k][bt].dominant = true;
  }
  return rows;
}

std::vector<size_t> reference_frames(const std::vector<std::vector<FaultActivity>> &activity,
                                     size_t ntracks)
{
  std::vector<size_t> ref(ntracks, 0);
  for (size_t t = 0; t < ntracks; ++t) {
    double bs = -1;
    for (size_t k = 0; k < activity.size(); ++k)
      if (activity[k][t].share.share > bs) {
        bs = activity[k][t].share.share;
        ref[t] = k;
      }
  }
  return ref;
}

std::vector<std::vector<DensityBin>>
fault_density_profiles(const std::vector<ParticleStrainXZ> &frames,
                       const std::vector<std::vector<FaultActivity>> &activity,
                       const std::vector<size_t> &ref, const std::vector<FractureEvent> &ev,
                       double bin, double dmax, const FaultParams &p, int64_t max_cells)
{
  std::vector<std::vector<DensityBin>> out(ref.size());
  for (size_t t = 0; t < ref.size(); ++t) {
    const size_t k = ref[t];
    MaterialColumns m = material_columns(frames[k], p.cell, max_cells);
    out[t] = density_profile(activity[k][t].line, ev, bin, dmax, m);
  }
  return out;
}

}    // namespace bga
