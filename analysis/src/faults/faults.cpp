// SPDX-License-Identifier: GPL-2.0-only
#include "faults/faults.h"

#include "core/errors.h"
#include "core/format.h"
#include "core/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace bga {

namespace {
  const double NaN = std::numeric_limits<double>::quiet_NaN();
  const double kPi = 3.14159265358979323846;
  inline double deg(double rad)
  {
    return rad * 180.0 / kPi;
  }
  inline double rad(double d)
  {
    return d * kPi / 180.0;
  }
}    // namespace

// ------------------------------------------------------------------ geometry
double FaultLine::dip_deg() const
{
  return deg(std::atan2(std::abs(uz), std::abs(ux)));
}

int FaultLine::dip_dir() const
{
  if (ux > 0) return -1;
  if (ux < 0) return +1;
  return 0;
}

double FaultLine::distance(double x, double z) const
{
  // unit normal with non-negative z component: d > 0 above the line
  double s = ux >= 0 ? 1.0 : -1.0;
  double nx = -uz * s, nz = ux * s;
  if (ux == 0.0) {
    nx = -1.0;
    nz = 0.0;
  }
  return (x - x_floor) * nx + (z - z_floor) * nz;
}

double FaultLine::along(double x, double z) const
{
  return (x - x_floor) * ux + (z - z_floor) * uz;
}

FaultParams resolve_params(const FaultParams &p, double h)
{
  FaultParams r = p;
  r.cell = h;
  if (!(r.min_length > 0)) r.min_length = 5.0 * h;
  if (!(r.halfwidth > 0)) r.halfwidth = 2.0 * h;
  if (!(r.merge_gap > 0)) r.merge_gap = 4.0 * h;
  if (!(r.track_dx > 0)) r.track_dx = 5.0 * h;
  return r;
}

StrainGrid rasterise(const ParticleStrainXZ &f, double h, int64_t max_cells)
{
  if (!(h > 0)) throw UsageError("grid cell size must be positive");
  StrainGrid g;
  g.h = h;
  if (f.x.empty()) return g;
  double xmin = *std::min_element(f.x.begin(), f.x.end());
  double xmax = *std::max_element(f.x.begin(), f.x.end());
  double zmin = *std::min_element(f.z.begin(), f.z.end());
  double zmax = *std::max_element(f.z.begin(), f.z.end());
  g.x0 = xmin;
  g.z0 = zmin;
  g.x1 = xmax;
  g.z1 = zmax;
  double nxd = std::floor((xmax - xmin) / h) + 1, nzd = std::floor((zmax - zmin) / h) + 1;
  if (!(nxd * nzd <= static_cast<double>(max_cells)))
    throw InputError((f.where.empty() ? "step " + std::to_string(f.step) : f.where) +
                     ": the grid of cell " + csv_num(h) + " has " + csv_num(nxd) + " x " +
                     csv_num(nzd) + " cells, more than --max-cells " + std::to_string(max_cells) +
                     " (give a larger --cell, or raise --max-cells)");
  g.nx = static_cast<int>(nxd);
  g.nz = static_cast<int>(nzd);
  std::vector<double> sum(static_cast<size_t>(g.nx) * g.nz, 0.0);
  g.n.assign(sum.size(), 0);
  for (size_t i = 0; i < f.x.size(); ++i) {
    if (!f.valid.empty() && !f.valid[i]) continue;
    if (!std::isfinite(f.value[i])) continue;
    int ix = std::min(g.nx - 1, static_cast<int>((f.x[i] - g.x0) / h));
    int iz = std::min(g.nz - 1, static_cast<int>((f.z[i] - g.z0) / h));
    size_t c = static_cast<size_t>(iz) * g.nx + ix;
    sum[c] += f.value[i];
    ++g.n[c];
  }
  g.value.assign(sum.size(), NaN);
  for (size_t c = 0; c < sum.size(); ++c)
    if (g.n[c] > 0) g.value[c] = sum[c] / g.n[c];
  return g;
}

bool fit_line(const std::vector<double> &x, const std::vector<double> &z,
              const std::vector<double> &w, bool x_on_z, double z_floor, FaultLine &out)
{
  const size_t n = x.size();
  double sw = 0, mx = 0, mz = 0;
  for (size_t i = 0; i < n; ++i) {
    sw += w[i];
    mx += w[i] * x[i];
    mz += w[i] * z[i];
  }
  if (n < 2 || !(sw > 0)) return false;
  mx /= sw;
  mz /= sw;
  double sxx = 0, szz = 0, sxz = 0;
  for (size_t i = 0; i < n; ++i) {
    double dx = x[i] - mx, dz = z[i] - mz;
    sxx += w[i] * dx * dx;
    szz += w[i] * dz * dz;
    sxz += w[i] * dx * dz;
  }
  double ux, uz;
  if (x_on_z) {
    if (!(szz > 0)) return false;
    double b = sxz / szz;    // dx/dz
    double nrm = std::sqrt(1 + b * b);
    ux = b / nrm;
    uz = 1 / nrm;
  } else {
    if (!(sxx > 0)) return false;
    double b = sxz / sxx;    // dz/dx
    double nrm = std::sqrt(1 + b * b);
    ux = 1 / nrm;
    uz = b / nrm;
    if (uz < 0) {
      ux = -ux;
      uz = -uz;
    }
    if (uz < 1e-9) return false;    // horizontal: no floor intersection
  }
  out.ux = ux;
  out.uz = uz;
  out.z_floor = z_floor;
  // point (mx, mz) on the line; move along u to z = z_floor
  double t = (z_floor - mz) / uz;
  out.x_floor = mx + t * ux;
  return true;
}

namespace {

  // Best strip of width 2 hw (max summed weight) over directions; returns the
  // normal angle and strip centre offset rho (relative to (cx, cz)).
  void hough_strip(const std::vector<double> &x, const std::vector<double> &z,
                   const std::vector<double> &w, double hw, double &theta_best, double &rho_best)
  {
    const size_t n = x.size();
    double best = -1;
    std::vector<std::pair<double, double>> rw(n);
    for (int a = 0; a < 360; ++a) {
      double th = rad(0.5 * a);
      double c = std::cos(th), s = std::sin(th);
      for (size_t i = 0; i < n; ++i) rw[i] = {x[i] * c + z[i] * s, w[i]};
      std::sort(rw.begin(), rw.end());
      double sum = 0;
      size_t lo = 0;
      for (size_t j = 0; j < n; ++j) {
        sum += rw[j].second;
        while (rw[j].first - rw[lo].first > 2 * hw) sum -= rw[lo++].second;
        if (sum > best) {
          best = sum;
          theta_best = th;
          rho_best = 0.5 * (rw[j].first + rw[lo].first);
        }
      }
    }
  }

  struct CellPts {
    std::vector<double> x, z, w;
  };

  CellPts cell_points(const StrainGrid &g, const std::vector<int> &cells, double base)
  {
    CellPts p;
    for (int c : cells) {
      p.x.push_back(g.cx(c % g.nx));
      p.z.push_back(g.cz(c / g.nx));
      p.w.push_back(std::max(g.value[static_cast<size_t>(c)] - base, 1e-300));
    }
    return p;
  }

  const double kSteepDip = 20.0;    // regress x on z at or above this dip

  // Extent of line L over `cells`: the cells' range in z (steep lines) or x
  // (flat lines), cell edges included, clipped to the particle centres' range,
  // mapped onto the line. (The projection of the cells on the line would
  // overshoot each end by about half the band width times cot(dip).)
  void set_extent(const StrainGrid &g, const std::vector<int> &cells, FaultLine &L)
  {
    const bool steep = L.dip_deg() >= kSteepDip;
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (int c : cells) {
      double v = steep ? g.cz(c / g.nx) : g.cx(c % g.nx);
      lo = std::min(lo, v - 0.5 * g.h);
      hi = std::max(hi, v + 0.5 * g.h);
    }
    if (steep) {
      lo = std::max(lo, g.z0);
      hi = std::min(hi, g.z1);
      L.tmin = (lo - L.z_floor) / L.uz;
      L.tmax = (hi - L.z_floor) / L.uz;
    } else {
      lo = std::max(lo, g.x0);
      hi = std::min(hi, g.x1);
      double t0 = (lo - L.x_floor) / L.ux, t1 = (hi - L.x_floor) / L.ux;
      L.tmin = std::min(t0, t1);
      L.tmax = std::max(t0, t1);
    }
  }

  // Fit a segment to cells: choose the regression by the current dip estimate.
  bool fit_cells(const StrainGrid &g, const std::vector<int> &cells, double base, double z_floor,
                 bool steep, FaultSegment &seg)
  {
    CellPts p = cell_points(g, cells, base);
    FaultLine L;
    if (!fit_line(p.x, p.z, p.w, steep, z_floor, L)) return false;
    set_extent(g, cells, L);
    seg.line = L;
    seg.cells = cells;
    seg.ncells = static_cast<int>(cells.size());
    seg.weight = std::accumulate(p.w.begin(), p.w.end(), 0.0);
    return true;
  }

  // Iterated fit: start from a line, take cells within hw, refit, repeat.
  bool refine(const StrainGrid &g, const std::vector<int> &pool, double base, double z_floor,
              double hw, FaultLine start, FaultSegment &seg)
  {
    FaultLine L = start;
    std::vector<int> in;
    for (int it = 0; it < 6; ++it) {
      std::vector<int> next;
      for (int c : pool)
        if (std::abs(L.distance(g.cx(c % g.nx), g.cz(c / g.nx))) <= hw) next.push_back(c);
      if (next.size() < 2) return false;
      bool same = (next == in);
      in = std::move(next);
      if (same && it > 0) break;
      FaultSegment s;
      if (!fit_cells(g, in, base, z_floor, L.dip_deg() >= kSteepDip, s)) return false;
      L = s.line;
      seg = s;
    }
    return true;
  }

  double median_or(const std::vector<double> &v)
  {
    return v.empty() ? NaN : median(v);
  }

}    // namespace

FrameFaults detect_faults(const StrainGrid &g, double z_floor, const FaultParams &p)
{
  FrameFaults out;
  out.z_floor = z_floor;
  std::vector<double> vals;
  for (double v : g.value)
    if (std::isfinite(v)) vals.push_back(v);
  if (vals.size() < 3) return out;
  out.median = median_or(vals);
  out.sigma = mad_sigma(vals);
  if (!(out.sigma > 0)) {
    double s = 0;
    for (double v : vals) s += std::abs(v - out.median);
    out.sigma = 1.2533 * s / static_cast<double>(vals.size());
  }
  out.threshold = out.median + p.k * out.sigma;
  const int nx = g.nx, nz = g.nz;
  std::vector<char> hot(g.value.size(), 0);
  for (size_t c = 0; c < hot.size(); ++c)
    if (std::isfinite(g.value[c]) && g.value[c] > out.threshold && out.sigma > 0) {
      hot[c] = 1;
      ++out.hot_cells;
    }
  // connected components, 8-connectivity
  std::vector<int> comp(hot.size(), -1);
  std::vector<std::vector<int>> comps;
  for (size_t c0 = 0; c0 < hot.size(); ++c0) {
    if (!hot[c0] || comp[c0] >= 0) continue;
    std::vector<int> cells{static_cast<int>(c0)}, stack{static_cast<int>(c0)};
    comp[c0] = static_cast<int>(comps.size());
    while (!stack.empty()) {
      int c = stack.back();
      stack.pop_back();
      int ix = c % nx, iz = c / nx;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dx = -1; dx <= 1; ++dx) {
          int jx = ix + dx, jz = iz + dz;
          if (jx < 0 || jz < 0 || jx >= nx || jz >= nz) continue;
          int j = jz * nx + jx;
          if (!hot[j] || comp[j] >= 0) continue;
          comp[j] = comp[c0];
          cells.push_back(j);
          stack.push_back(j);
        }
    }
    comps.push_back(std::move(cells));
  }
  out.components = static_cast<int>(comps.size());
  const double base = out.median;
  std::vector<FaultSegment> segs;
  for (size_t ci = 0; ci < comps.size(); ++ci) {
    const std::vector<int> &cells = comps[ci];
    if (static_cast<int>(cells.size()) < p.min_cells) continue;
    std::vector<int> pool = cells;
    for (int s = 0; s < p.max_segments && static_cast<int>(pool.size()) >= p.min_cells; ++s) {
      CellPts pts = cell_points(g, pool, base);
      double cx = 0, cz = 0;
      for (size_t i = 0; i < pts.x.size(); ++i) {
        cx += pts.x[i];
        cz += pts.z[i];
      }
      cx /= pts.x.size();
      cz /= pts.z.size();
      for (size_t i = 0; i < pts.x.size(); ++i) {
        pts.x[i] -= cx;
        pts.z[i] -= cz;
      }
      double th = 0, rho = 0;
      hough_strip(pts.x, pts.z, pts.w, p.halfwidth, th, rho);
      // line: normal (cos th, sin th), offset rho from (cx, cz)
      FaultLine start;
      double ux = -std::sin(th), uz = std::cos(th);
      if (uz < 0) {
        ux = -ux;
        uz = -uz;
      }
      double px = cx + rho * std::cos(th), pz = cz + rho * std::sin(th);
      FaultSegment seg;
      bool ok = false;
      if (uz > 1e-6) {
        start.ux = ux;
        start.uz = uz;
        start.z_floor = z_floor;
        start.x_floor = px + (z_floor - pz) / uz * ux;
        ok = refine(g, pool, base, z_floor, p.halfwidth, start, seg);
      }
      // Remove the strip's cells from the pool (the Hough strip if the fit
      // failed). After a fit, also the band's fringe: cells within 2 hw of
      // the line alongside the segment, so that a band wider than the strip
      // does not leave slivers that would be fitted as spurious faults.
      // (Not for flat segments: a detachment's fringe holds the feet of
      // its ramps.)
      std::vector<int> rest;
      if (ok) {
        const FaultLine &L = seg.line;
        const double fw = L.dip_deg() >= p.min_dip ? 2 * p.halfwidth : p.halfwidth;
        for (int c : pool) {
          double x = g.cx(c % g.nx), z = g.cz(c / g.nx), t = L.along(x, z);
          bool fringe = std::abs(L.distance(x, z)) <= fw && t >= L.tmin - p.halfwidth &&
              t <= L.tmax + p.halfwidth;
          if (!fringe) rest.push_back(c);
        }
        // the extent from all of the component's cells on the line (the
        // foot of a ramp may have been taken by a flat detachment strip)
        std::vector<int> on;
        for (int c : cells)
          if (std::abs(L.distance(g.cx(c % g.nx), g.cz(c / g.nx))) <= p.halfwidth) on.push_back(c);
        set_extent(g, on, seg.line);
      } else {
        for (size_t i = 0; i < pool.size(); ++i) {
          double r = pts.x[i] * std::cos(th) + pts.z[i] * std::sin(th);
          if (std::abs(r - rho) > p.halfwidth) rest.push_back(pool[i]);
        }
      }
      if (rest.size() == pool.size()) break;    // no progress
      pool = std::move(rest);
      if (!ok) {
        ++out.rejected_flat;
        continue;
      }
      if (seg.line.dip_deg() < p.min_dip) {
        ++out.rejected_flat;
        continue;
      }
      seg.component = static_cast<int>(ci);
      segs.push_back(std::move(seg));
    }
  }
  // merge collinear segments
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t a = 0; a < segs.size() && !merged; ++a)
      for (size_t b = a + 1; b < segs.size() && !merged; ++b) {
        const FaultLine &A = segs[a].line;
        const FaultLine &B = segs[b].line;
        if (A.dip_dir() != B.dip_dir()) continue;
        if (std::abs(A.dip_deg() - B.dip_deg()) > p.merge_dip) continue;
        auto mid = [](const FaultLine &L, double &x, double &z) {
          double t = 0.5 * (L.tmin + L.tmax);
          x = L.x_floor + t * L.ux;
          z = L.z_floor + t * L.uz;
        };
        double bx, bz, ax, az;
        mid(B, bx, bz);
        mid(A, ax, az);
        // parallel strips of one connected band may sit side by side
        // (band wider than a strip); separate components must be collinear
        double off = segs[a].component == segs[b].component ? 2 * p.halfwidth : p.halfwidth;
        if (std::abs(A.distance(bx, bz)) > off) continue;
        if (std::abs(B.distance(ax, az)) > off) continue;
        // along-line gap on A's axis
        double b0 = A.along(B.x_floor + B.tmin * B.ux, B.z_floor + B.tmin * B.uz);
        double b1 = A.along(B.x_floor + B.tmax * B.ux, B.z_floor + B.tmax * B.uz);
        if (b0 > b1) std::swap(b0, b1);
        double gap = std::max(b0 - A.tmax, A.tmin - b1);
        if (gap > p.merge_gap) continue;
        std::vector<int> cells = segs[a].cells;
        cells.insert(cells.end(), segs[b].cells.begin(), segs[b].cells.end());
        FaultSegment m;
        if (!fit_cells(g, cells, base, z_floor, A.dip_deg() >= kSteepDip, m)) continue;
        m.component = segs[a].component == segs[b].component ? segs[a].component : -1;
        segs[a] = std::move(m);
        segs.erase(segs.begin() + static_cast<long>(b));
        merged = true;
      }
  }
  // size filters after merging (pieces of one fault may be small)
  segs.erase(std::remove_if(segs.begin(), segs.end(),
                            [&](const FaultSegment &s) {
                              return s.ncells < p.min_cells || s.line.length() < p.min_length ||
                                  s.line.dip_deg() < p.min_dip;
                            }),
             segs.end());
  std::sort(segs.begin(), segs.end(), [](const FaultSegment &a, const FaultSegment &b) {
    return a.line.x_floor < b.line.x_floor;
  });
  out.segments = std::move(segs);
  return out;
}

std::vector<int> match_tracks(std::vector<TrackState> &tracks,
                              const std::vector<FaultSegment> &segs, int64_t step,
                              const FaultParams &p)
{
  struct Cand {
    double cost;
    size_t t, s;
  };
  std::vector<Cand> cand;
  for (size_t t = 0; t < tracks.size(); ++t)
    for (size_t s = 0; s < segs.size(); ++s) {
      const FaultLine &a = tracks[t].line;
      const FaultLine &b = segs[s].line;
      if (a.dip_dir() != b.dip_dir()) continue;
      double dx = std::abs(a.x_floor - b.x_floor) / p.track_dx;
      double dd = std::abs(a.dip_deg() - b.dip_deg()) / p.track_dip;
      if (dx > 1 || dd > 1) continue;
      cand.push_back({dx * dx + dd * dd, t, s});
    }
  std::stable_sort(cand.begin(), cand.end(), [](const Cand &a, const Cand &b) {
    return a.cost < b.cost;
  });
  std::vector<int> ids(segs.size(), 0);
  std::vector<char> tused(tracks.size(), 0);
  for (const auto &c : cand) {
    if (tused[c.t] || ids[c.s]) continue;
    tused[c.t] = 1;
    ids[c.s] = tracks[c.t].id;
    tracks[c.t].line = segs[c.s].line;
    tracks[c.t].last_step = step;
  }
  int next = 1;
  for (const auto &t : tracks) next = std::max(next, t.id + 1);
  for (size_t s = 0; s < segs.size(); ++s) {
    if (ids[s]) continue;
    TrackState t;
    t.id = next++;
    t.line = segs[s].line;
    t.first_step = t.last_step = step;
    tracks.push_back(t);
    ids[s] = t.id;
  }
  return ids;
}

StripShare strip_share(const ParticleStrainXZ &f, const FaultLine &L, double halfwidth, double pad)
{
  double tot = 0, totv = 0, in = 0, inv = 0;
  for (size_t i = 0; i < f.x.size(); ++i) {
    if (!f.valid.empty() && !f.valid[i]) continue;
    if (!std::isfinite(f.value[i])) continue;
    double w = f.r.empty() ? 1.0 : f.r[i] * f.r[i] * f.r[i];
    tot += w * f.value[i];
    totv += w;
    double d = L.distance(f.x[i], f.z[i]), t = L.along(f.x[i], f.z[i]);
    if (std::abs(d) <= halfwidth && t >= L.tmin - pad && t <= L.tmax + pad) {
      in += w * f.value[i];
      inv += w;
    }
  }
  StripShare s;
  s.share = tot > 0 ? in / tot : NaN;
  s.vol_share = totv > 0 ? inv / totv : NaN;
  return s;
}

MaterialColumns material_columns(const ParticleStrainXZ &f, double h, int64_t max_cells)
{
  MaterialColumns m;
  m.h = h;
  if (f.x.empty()) return m;
  double xmin = std::numeric_limits<double>::max(), xmax = -xmin, zb = xmin;
  for (size_t i = 0; i < f.x.size(); ++i) {
    double r = f.r.empty() ? 0.0 : f.r[i];
    xmin = std::min(xmin, f.x[i] - r);
    xmax = std::max(xmax, f.x[i] + r);
    zb = std::min(zb, f.z[i] - r);
  }
  m.x0 = xmin;
  m.zbot = zb;
  const double ncd = std::floor((xmax - xmin) / h) + 1;
  if (!(ncd <= static_cast<double>(max_cells)))
    throw InputError((f.where.empty() ? "step " + std::to_string(f.step) : f.where) + ": " +
                     csv_num(ncd) + " material columns of width " + csv_num(h) +
                     ", more than --max-cells " + std::to_string(max_cells) +
                     " (give a larger --cell, or raise --max-cells)");
  size_t nc = static_cast<size_t>(ncd);
  m.top.assign(nc, NaN);
  for (size_t i = 0; i < f.x.size(); ++i) {
    double r = f.r.empty() ? 0.0 : f.r[i];
    // a particle covers the columns its diameter spans
    size_t c0 = static_cast<size_t>(std::max(0.0, std::floor((f.x[i] - r - xmin) / h)));
    size_t c1 = std::min(nc - 1, static_cast<size_t>(std::floor((f.x[i] + r - xmin) / h)));
    for (size_t c = c0; c <= c1; ++c) {
      double t = f.z[i] + r;
      if (!(m.top[c] >= t)) m.top[c] = t;
    }
  }
  return m;
}

namespace {
  using Poly = std::vector<std::pair<double, double>>;

  // Clip polygon by half-plane a*x + b*z <= c (Sutherland-Hodgman).
  Poly clip(const Poly &in, double a, double b, double c)
  {
    Poly out;
    const size_t n = in.size();
    for (size_t i = 0; i < n; ++i) {
      const auto &P = in[i];
      const auto &Q = in[(i + 1) % n];
      double fp = a * P.first + b * P.second - c, fq = a * Q.first + b * Q.second - c;
      if (fp <= 0) out.push_back(P);
      if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
        double s = fp / (fp - fq);
        out.push_back({P.first + s * (Q.first - P.first), P.second + s * (Q.second - P.second)});
      }
    }
    return out;
  }

  double poly_area(const Poly &p)
  {
    double a = 0;
    for (size_t i = 0; i < p.size(); ++i) {
      const auto &P = p[i];
      const auto &Q = p[(i + 1) % p.size()];
      a += P.first * Q.second - Q.first * P.second;
    }
    return 0.5 * std::abs(a);
  }
}    // namespace

double strip_area(const FaultLine &L, double d0, double d1, const MaterialColumns &m)
{
  double s = L.ux >= 0 ? 1.0 : -1.0;
  double nx = -L.uz * s, nz = L.ux * s;
  if (L.ux == 0.0) {
    nx = -1.0;
    nz = 0.0;
  }
  auto P = [&](double t, double d) {
    return std::make_pair(L.x_floor + t * L.ux + d * nx, L.z_floor + t * L.uz + d * nz);
  };
  Poly rect{P(L.tmin, d0), P(L.tmax, d0), P(L.tmax, d1), P(L.tmin, d1)};
  double pxmin = rect[0].first, pxmax = pxmin;
  for (const auto &q : rect) {
    pxmin = std::min(pxmin, q.first);
    pxmax = std::max(pxmax, q.first);
  }
  double area = 0;
  for (size_t c = 0; c < m.top.size(); ++c) {
    if (!std::isfinite(m.top[c])) continue;
    double xa = m.x0 + c * m.h, xb = xa + m.h;
    if (xb < pxmin || xa > pxmax) continue;
    Poly q = clip(rect, -1, 0, -xa);    // x >= xa
    q = clip(q, 1, 0, xb);              // x <= xb
    q = clip(q, 0, -1, -m.zbot);        // z >= zbot
    q = clip(q, 0, 1, m.top[c]);        // z <= top
    if (q.size() >= 3) area += poly_area(q);
  }
  return area;
}

double DensityBin::density() const
{
  return area > 0 ? count / area : NaN;
}
double DensityBin::density_hw() const
{
  return area_hw > 0 ? count_hw / area_hw : NaN;
}
double DensityBin::density_fw() const
{
  return area_fw > 0 ? count_fw / area_fw : NaN;
}

std::vector<DensityBin> density_profile(const FaultLine &L, const std::vector<FractureEvent> &ev,
                                        double bin, double dmax, const MaterialColumns &m)
{
  if (!(bin > 0) || !(dmax > 0)) throw UsageError("distance bin and maximum must be positive");
  size_t nb = static_cast<size_t>(std::ceil(dmax / bin - 1e-9));
  std::vector<DensityBin> out(nb);
  for (size_t k = 0; k < nb; ++k) {
    out[k].d_lo = k * bin;
    out[k].d_hi = (k + 1) * bin;
    out[k].area_hw = strip_area(L, out[k].d_lo, out[k].d_hi, m);
    out[k].area_fw = strip_area(L, -out[k].d_hi, -out[k].d_lo, m);
    out[k].area = out[k].area_hw + out[k].area_fw;
  }
  for (const auto &e : ev) {
    double t = L.along(e.x, e.z);
    if (t < L.tmin || t > L.tmax) continue;
    double d = L.distance(e.x, e.z);
    size_t k = static_cast<size_t>(std::floor(std::abs(d) / bin));
    if (k >= nb) continue;
    ++out[k].count;
    if (d >= 0)
      ++out[k].count_hw;
    else
      ++out[k].count_fw;
  }
  return out;
}

}    // namespace bga
