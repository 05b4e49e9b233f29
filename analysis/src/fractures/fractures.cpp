// SPDX-License-Identifier: GPL-2.0-only
// Fracture statistics: intervals, counts, peaks, cell correlation. See fractures.h.
#include "fractures/fractures.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <string>

#include "core/errors.h"
#include "core/format.h"
#include "core/statistics.h"
#include "core/steps.h"

namespace bga {

namespace {
  const double NaN = std::numeric_limits<double>::quiet_NaN();
}    // namespace

int64_t IntervalGrid::index(int64_t step) const
{
  if (count <= 0) return -1;
  if (step == origin) return 0;
  if (step < origin) return -1;
  // (origin + k I, origin + (k+1) I]; step - origin < 2^64 always fits unsigned
  uint64_t d = static_cast<uint64_t>(step) - static_cast<uint64_t>(origin);
  uint64_t k = (d - 1) / static_cast<uint64_t>(interval);
  return k < static_cast<uint64_t>(count) ? static_cast<int64_t>(k) : -1;
}

int64_t nice_interval(double raw)
{
  if (!(raw > 1.0)) return 1;
  double e = std::floor(std::log10(raw));
  double p = std::pow(10.0, e);
  const double m[] = {1.0, 2.0, 2.5, 5.0, 10.0};
  double best = m[0] * p;
  for (double c : m)
    if (std::abs(std::log(c * p / raw)) < std::abs(std::log(best / raw))) best = c * p;
  return std::max<int64_t>(1, static_cast<int64_t>(std::llround(best)));
}

void check_interval_grid(const IntervalGrid &g, int64_t max_count)
{
  using i128 = __int128;
  const i128 end = static_cast<i128>(g.origin) + static_cast<i128>(g.count) * g.interval;
  if (g.count > max_count)
    throw InputError(std::to_string(g.count) + " intervals of " + std::to_string(g.interval) +
                     " steps from step " + std::to_string(g.origin) +
                     ": more than --max-intervals " + std::to_string(max_count) +
                     " (give a larger --interval, or raise --max-intervals)");
  if (end > INT64_MAX)
    throw InputError("the intervals of " + std::to_string(g.interval) + " steps from step " +
                     std::to_string(g.origin) + " would end after the largest step " +
                     std::to_string(INT64_MAX) + " (give a smaller --interval)");
}

IntervalGrid make_interval_grid(int64_t first, int64_t last, int64_t interval, int64_t max_count)
{
  using i128 = __int128;
  IntervalGrid g;
  g.interval = std::max<int64_t>(1, interval);
  int64_t q = first / g.interval;
  if (first % g.interval != 0 && first < 0) --q;    // floor division
  const i128 origin = static_cast<i128>(q) * g.interval;
  if (origin < INT64_MIN)
    throw InputError("the intervals of " + std::to_string(g.interval) +
                     " steps would begin before step " + std::to_string(INT64_MIN) +
                     " (give a smaller --interval)");
  g.origin = static_cast<int64_t>(origin);
  i128 count = 1;
  if (last > g.origin) count = (static_cast<i128>(last) - origin + g.interval - 1) / g.interval;
  if (count > max_count) {
    // report the count (it may not fit int64 in a message otherwise)
    g.count = count > INT64_MAX ? INT64_MAX : static_cast<int64_t>(count);
    throw InputError((count > INT64_MAX ? std::string("more than 2^63") : std::to_string(g.count)) +
                     " intervals of " + std::to_string(g.interval) + " steps over steps " +
                     std::to_string(first) + ".." + std::to_string(last) +
                     ": more than --max-intervals " + std::to_string(max_count) +
                     " (give a larger --interval, or raise --max-intervals)");
  }
  g.count = static_cast<int64_t>(count);
  check_interval_grid(g, max_count);
  return g;
}

namespace {
  void add_event(IntervalCount &c, const FractureEvent &e)
  {
    ++c.total;
    if (e.mode == 2)
      ++c.shear;
    else
      ++c.tensile;
    c.energy += e.energy;
  }
  void finish(std::vector<IntervalCount> &v)
  {
    for (auto &c : v)
      c.shear_share = c.total > 0 ? static_cast<double>(c.shear) / static_cast<double>(c.total)
                                  : NaN;
  }
}    // namespace

std::vector<IntervalCount> count_per_interval(const std::vector<FractureEvent> &ev,
                                              const IntervalGrid &grid)
{
  std::vector<IntervalCount> out(static_cast<size_t>(std::max<int64_t>(0, grid.count)));
  for (size_t k = 0; k < out.size(); ++k) {
    out[k].step_begin = grid.origin + static_cast<int64_t>(k) * grid.interval;
    out[k].step_end = out[k].step_begin + grid.interval;
  }
  for (const auto &e : ev) {
    int64_t k = grid.index(e.step);
    if (k >= 0) add_event(out[static_cast<size_t>(k)], e);
  }
  finish(out);
  return out;
}

std::vector<IntervalCount> count_per_interval(const std::vector<FractureEvent> &ev,
                                              const std::vector<std::pair<int64_t, int64_t>> &iv)
{
  std::vector<IntervalCount> out(iv.size());
  std::vector<int64_t> ends(iv.size());
  for (size_t k = 0; k < iv.size(); ++k) {
    out[k].step_begin = iv[k].first;
    out[k].step_end = iv[k].second;
    ends[k] = iv[k].second;
  }
  for (const auto &e : ev) {
    // first interval whose end >= step
    auto it = std::lower_bound(ends.begin(), ends.end(), e.step);
    if (it == ends.end()) continue;
    size_t k = static_cast<size_t>(it - ends.begin());
    bool inside = e.step > iv[k].first || (k == 0 && e.step == iv[k].first);
    if (inside) add_event(out[k], e);
  }
  finish(out);
  return out;
}
CellCorrelation correlate_cells(const ParticleStrainXZ &f, const std::vector<FractureEvent> &ev,
                                double cell, double x0, double z0, int64_t max_cells)
{
  CellCorrelation c;
  if (!(cell > 0.0)) throw UsageError("cell size must be positive");
  struct Acc {
    double sum = 0;
    int64_t n = 0;
    int64_t frac = 0;
  };
  std::map<std::pair<int64_t, int64_t>, Acc> cells;
  // grid extent: the particles must span at most max_cells cells (so the cell
  // indices also fit int64)
  double nx = 1, nz = 1;
  for (size_t i = 0; i < f.x.size(); ++i) {
    nx = std::max(nx, std::floor((f.x[i] - x0) / cell) + 1);
    nz = std::max(nz, std::floor((f.z[i] - z0) / cell) + 1);
  }
  if (!(nx * nz <= static_cast<double>(max_cells)))
    throw InputError((f.where.empty() ? "step " + std::to_string(f.step) : f.where) +
                     ": the correlation grid of cell " + csv_num(cell) + " has " +
                     csv_num(nx * nz) + " cells over the particles, more than --max-cells " +
                     std::to_string(max_cells) + " (give a larger --cell, or raise --max-cells)");
  auto key = [&](double x, double z) {
    return std::make_pair(static_cast<int64_t>(std::floor((x - x0) / cell)),
                          static_cast<int64_t>(std::floor((z - z0) / cell)));
  };
  auto inside = [&](double x, double z) {
    double a = std::floor((x - x0) / cell), b = std::floor((z - z0) / cell);
    return a >= 0 && a < nx && b >= 0 && b < nz;
  };
  for (size_t i = 0; i < f.x.size(); ++i) {
    if (!f.valid.empty() && !f.valid[i]) continue;
    if (!std::isfinite(f.value[i])) continue;
    Acc &a = cells[key(f.x[i], f.z[i])];
    a.sum += f.value[i];
    ++a.n;
  }
  for (const auto &e : ev) {
    if (!inside(e.x, e.z)) continue;    // (not in a used cell; also keeps the key in range)
    auto it = cells.find(key(e.x, e.z));
    if (it != cells.end()) ++it->second.frac;
  }
  for (const auto &kv : cells) {
    c.counts.push_back(static_cast<double>(kv.second.frac));
    c.mean_strain.push_back(kv.second.sum / static_cast<double>(kv.second.n));
    c.n_fractures += kv.second.frac;
  }
  c.n_cells = static_cast<int64_t>(c.counts.size());
  c.pearson = pearson(c.counts, c.mean_strain);
  c.spearman = spearman(c.counts, c.mean_strain);
  return c;
}

IntervalChoice choose_intervals(const std::vector<FractureEvent> &ev,
                                const std::vector<int64_t> &dsteps, int64_t interval,
                                int64_t max_intervals)
{
  const int64_t spacing = median_step_spacing(dsteps);
  IntervalGrid grid;
  std::string interval_source;
  int64_t first = ev.empty() ? 0 : ev.front().step, last = ev.empty() ? 0 : ev.back().step;
  if (interval > 0) {
    interval_source = "given";
  } else if (spacing > 0) {
    interval = spacing;
    interval_source = "strain dump spacing";
  } else {
    int64_t lo = first, hi = last;
    if (!dsteps.empty()) {
      lo = std::min(lo, dsteps.front());
      hi = std::max(hi, dsteps.back());
    }
    interval = nice_interval(step_diff(hi, lo) / 50.0);
    interval_source = "1/50 of the step range";
  }
  if (interval_source == "strain dump spacing") {
    // intervals end at the dump steps (128-bit arithmetic: no overflow)
    using i128 = __int128;
    grid.interval = interval;
    i128 origin = static_cast<i128>(dsteps.front()) - interval;
    if (!ev.empty() && first < origin)
      origin -= interval * ((origin - first + interval - 1) / interval);
    if (origin < INT64_MIN)
      throw InputError("the intervals of " + std::to_string(interval) +
                       " steps ending at the strain dump "
                       "steps would begin before step " +
                       std::to_string(INT64_MIN));
    grid.origin = static_cast<int64_t>(origin);
    int64_t hi = std::max(last, dsteps.back());
    i128 count = std::max<i128>(1, (static_cast<i128>(hi) - origin + interval - 1) / interval);
    if (count > INT64_MAX)
      throw InputError("more than 2^63 intervals of " + std::to_string(interval) +
                       " steps: more than --max-intervals " + std::to_string(max_intervals));
    grid.count = static_cast<int64_t>(count);
    check_interval_grid(grid, max_intervals);
  } else {
    int64_t lo = first, hi = last;
    if (!dsteps.empty()) {
      lo = std::min(lo, sat_sub(dsteps.front(), interval));
      hi = std::max(hi, dsteps.back());
    }
    grid = make_interval_grid(lo, hi, interval, max_intervals);
  }
  return {grid, interval_source};
}

StrainCorrelation correlate_increments(const std::vector<ParticleStrainXZ> &fields,
                                       const std::vector<FractureEvent> &ev, int64_t interval,
                                       double cell, int64_t max_cells)
{
  StrainCorrelation r;
  r.pearson = r.spearman = NaN;
  if (fields.empty()) return r;
  double x0 = std::numeric_limits<double>::max(), z0 = x0, xmax = -x0;
  for (const auto &f : fields)
    for (size_t i = 0; i < f.x.size(); ++i) {
      x0 = std::min(x0, f.x[i]);
      xmax = std::max(xmax, f.x[i]);
      z0 = std::min(z0, f.z[i]);
    }
  if (!(cell > 0)) {
    double d = median_diameter(fields.front());
    cell = std::isfinite(d) && d > 0 ? 4.0 * d : (xmax - x0) / 100.0;
    if (!(cell > 0)) cell = 1.0;
  }
  r.cell = cell;
  std::vector<double> all_c, all_s;
  for (size_t k = 0; k < fields.size(); ++k) {
    int64_t end = fields[k].step;
    int64_t begin = k > 0 ? fields[k - 1].step : sat_sub(end, interval);
    std::vector<FractureEvent> sel;
    for (const auto &e : ev)
      if (e.step > begin && e.step <= end) sel.push_back(e);
    IncrementCorrelation inc;
    inc.begin = begin;
    inc.end = end;
    inc.cells = correlate_cells(fields[k], sel, cell, x0, z0, max_cells);
    all_c.insert(all_c.end(), inc.cells.counts.begin(), inc.cells.counts.end());
    all_s.insert(all_s.end(), inc.cells.mean_strain.begin(), inc.cells.mean_strain.end());
    r.increments.push_back(std::move(inc));
  }
  r.pearson = pearson(all_c, all_s);
  r.spearman = spearman(all_c, all_s);
  return r;
}

}    // namespace bga
