// SPDX-License-Identifier: GPL-2.0-only
#include "faults/fault_scan.h"

#include "core/statistics.h"
#include "io/strain_dumps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace bga {

namespace {

  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double kPi = 3.14159265358979323846;

  // The raster: cell means of the shear increment, smoothed, with the top of
  // the material per column.
  struct Raster {
    double x0 = 0, z0 = 0, h = 1;
    int nx = 0, nz = 0;
    std::vector<double> mean;        // nz x nx, NaN = empty
    std::vector<double> filtered;    // 3 x 3 median of mean
    std::vector<double> smooth;      // smoothed over the non-empty cells, NaN = empty
    std::vector<double> top;    // per column: top of the highest occupied cell [m], NaN = empty

    double at(const std::vector<double> &g, double x, double z) const
    {
      int ix = static_cast<int>(std::floor((x - x0) / h));
      int iz = static_cast<int>(std::floor((z - z0) / h));
      if (iz < 0 && iz > -3) iz = 0;    // just below the lowest centre: the floor row
      if (ix < 0 || ix >= nx || iz < 0 || iz >= nz) return kNaN;
      return g[static_cast<size_t>(iz) * nx + ix];
    }
    int column(double x) const { return static_cast<int>(std::floor((x - x0) / h)); }
  };

  Raster make_raster(const ParticleStrainXZ &f, double h, double sigma_cells)
  {
    Raster g;
    g.h = h;
    double xmin = 1e300, xmax = -1e300, zmin = 1e300, zmax = -1e300;
    for (size_t i = 0; i < f.x.size(); ++i) {
      xmin = std::min(xmin, f.x[i]);
      xmax = std::max(xmax, f.x[i]);
      zmin = std::min(zmin, f.z[i]);
      zmax = std::max(zmax, f.z[i]);
    }
    g.x0 = xmin;
    g.z0 = zmin;
    g.nx = static_cast<int>(std::floor((xmax - xmin) / h)) + 1;
    g.nz = static_cast<int>(std::floor((zmax - zmin) / h)) + 1;
    size_t nc = static_cast<size_t>(g.nx) * g.nz;
    std::vector<double> sum(nc, 0.0);
    std::vector<int> cnt(nc, 0), occupied(nc, 0);
    g.top.assign(g.nx, kNaN);
    for (size_t i = 0; i < f.x.size(); ++i) {
      int ix = static_cast<int>((f.x[i] - xmin) / h), iz = static_cast<int>((f.z[i] - zmin) / h);
      ix = std::min(ix, g.nx - 1);
      iz = std::min(iz, g.nz - 1);
      size_t c = static_cast<size_t>(iz) * g.nx + ix;
      occupied[c] = 1;
      if (!f.valid.empty() && !f.valid[i]) continue;
      if (!std::isfinite(f.value[i])) continue;
      sum[c] += f.value[i];
      cnt[c] += 1;
    }
    g.mean.assign(nc, kNaN);
    for (size_t c = 0; c < nc; ++c)
      if (cnt[c]) g.mean[c] = sum[c] / cnt[c];
    for (int ix = 0; ix < g.nx; ++ix)
      for (int iz = g.nz - 1; iz >= 0; --iz)
        if (occupied[static_cast<size_t>(iz) * g.nx + ix]) {
          g.top[ix] = g.z0 + (iz + 1) * h;
          break;
        }
    // 3 x 3 median over the non-empty cells: removes isolated high cells (single
    // particles) and keeps bands two cells wide or more
    {
      std::vector<double> med(nc, kNaN), win;
      for (int iz = 0; iz < g.nz; ++iz)
        for (int ix = 0; ix < g.nx; ++ix) {
          size_t c0 = static_cast<size_t>(iz) * g.nx + ix;
          if (!std::isfinite(g.mean[c0])) continue;
          win.clear();
          for (int a = -1; a <= 1; ++a)
            for (int b = -1; b <= 1; ++b) {
              int jz = iz + a, jx = ix + b;
              if (jz < 0 || jz >= g.nz || jx < 0 || jx >= g.nx) continue;
              double v = g.mean[static_cast<size_t>(jz) * g.nx + jx];
              if (std::isfinite(v)) win.push_back(v);
            }
          med[c0] = median(win);
        }
      g.filtered = std::move(med);
    }
    // then a separable Gaussian over the non-empty cells, normalised by the weight
    // of the non-empty cells it covers
    int r = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_cells)));
    std::vector<double> k(2 * r + 1);
    for (int j = -r; j <= r; ++j) k[j + r] = std::exp(-0.5 * (j / sigma_cells) * (j / sigma_cells));
    std::vector<double> v(nc), w(nc), tv(nc, 0.0), tw(nc, 0.0);
    for (size_t c = 0; c < nc; ++c) {
      bool ok = std::isfinite(g.filtered[c]);
      v[c] = ok ? g.filtered[c] : 0.0;
      w[c] = ok ? 1.0 : 0.0;
    }
    for (int iz = 0; iz < g.nz; ++iz)
      for (int ix = 0; ix < g.nx; ++ix) {
        double sv = 0, sw = 0;
        for (int j = -r; j <= r; ++j) {
          int jx = ix + j;
          if (jx < 0 || jx >= g.nx) continue;
          size_t c = static_cast<size_t>(iz) * g.nx + jx;
          sv += k[j + r] * v[c];
          sw += k[j + r] * w[c];
        }
        tv[static_cast<size_t>(iz) * g.nx + ix] = sv;
        tw[static_cast<size_t>(iz) * g.nx + ix] = sw;
      }
    g.smooth.assign(nc, kNaN);
    for (int iz = 0; iz < g.nz; ++iz)
      for (int ix = 0; ix < g.nx; ++ix) {
        size_t c0 = static_cast<size_t>(iz) * g.nx + ix;
        if (!std::isfinite(g.mean[c0])) continue;
        double sv = 0, sw = 0;
        for (int j = -r; j <= r; ++j) {
          int jz = iz + j;
          if (jz < 0 || jz >= g.nz) continue;
          size_t c = static_cast<size_t>(jz) * g.nx + ix;
          sv += k[j + r] * tv[c];
          sw += k[j + r] * tw[c];
        }
        g.smooth[c0] = sw > 0 ? sv / sw : kNaN;
      }
    return g;
  }

  struct Candidate {
    double score = 0, frac = 0;
    int polarity = 0;
    double dip = 0, xf = 0, ux = 0, uz = 0, tip = 0;
    std::vector<int> cells;        // raster cells of the samples up to the tip
    std::vector<char> flags;       // per sample: ridge test passed (scratch)
    std::vector<double> excess;    // per sample: excess over the flanks x ds (scratch)
  };

  // Walks the line from the floor point upward through the material and applies
  // the ridge test to every sample. Returns false if the line does not qualify.
  bool scan_line(const Raster &g, double xf, double zf, double ux, double uz, const BandParams &p,
                 double threshold, double sigma, Candidate &c)
  {
    const double h = g.h, ds = 0.5 * h;
    const double nxv = -uz, nzv = ux;    // unit normal, pointing up-left for ux > 0
    int n = 0;
    double top_max = -1e300;
    c.cells.clear();
    c.flags.clear();
    c.excess.clear();
    for (double t = ds;; t += ds, ++n) {
      double x = xf + ux * t, z = zf + uz * t;
      int ix = g.column(x);
      if (ix < 0 || ix >= g.nx) break;
      double top = g.top[ix];
      if (!std::isfinite(top) || z > top) break;
      top_max = std::max(top_max, top);
      double s0 = g.at(g.smooth, x, z), s1 = g.at(g.smooth, x + h * nxv, z + h * nzv),
             s2 = g.at(g.smooth, x - h * nxv, z - h * nzv);
      double cval = std::fmax(s0, std::fmax(s1, s2));
      double fa = g.at(g.smooth, x + p.flank * h * nxv, z + p.flank * h * nzv);
      double fb = g.at(g.smooth, x - p.flank * h * nxv, z - p.flank * h * nzv);
      bool ridge = std::isfinite(cval) && cval > threshold && std::isfinite(fa) &&
          std::isfinite(fb) && cval > p.contrast * std::max(fa, fb);
      c.excess.push_back(std::isfinite(cval) && std::isfinite(fa) && std::isfinite(fb)
                             ? std::max(0.0, cval - std::max(fa, fb)) * ds
                             : 0.0);
      int iz = std::max(0, static_cast<int>(std::floor((z - g.z0) / h)));
      c.cells.push_back(std::min(iz, g.nz - 1) * g.nx + ix);
      c.flags.push_back(ridge);
    }
    // a band is continuous: only runs of at least min_run ridge samples count
    // (a line through isolated high values has short runs)
    int ridges = 0, last = -1, ridges_to_last = 0;
    for (int i = 0; i < n;) {
      if (!c.flags[i]) {
        ++i;
        continue;
      }
      int j = i;
      while (j < n && c.flags[j]) ++j;
      if (j - i >= p.min_run) {
        ridges += j - i;
        last = j - 1;
        ridges_to_last = ridges;
      }
      i = j;
    }
    if (last < 3) return false;
    double excess_to_last = 0;
    for (int i = 0; i <= last; ++i) excess_to_last += c.excess[i];
    double tip = (last + 1) * ds;
    double thickness = top_max - zf;
    if (!(tip * uz >= p.min_height * thickness)) return false;
    double frac = static_cast<double>(ridges_to_last) / (last + 1);
    if (frac < p.min_fraction) return false;
    if (excess_to_last / tip < p.min_contrast * sigma) return false;
    c.cells.resize(last + 1);
    c.frac = frac;
    c.score = excess_to_last;
    c.tip = tip;
    return true;
  }

  // Height that best separates the lower layer from the upper one in `pts`
  // (z, upper), or NaN if the separation is poor.
  double interface_position(std::vector<std::pair<double, bool>> &pts)
  {
    int nup = 0, nlo = 0;
    for (auto &q : pts) (q.second ? nup : nlo)++;
    if (nup < 4 || nlo < 4) return kNaN;
    std::sort(pts.begin(), pts.end());
    // errors(i) = uppers before i + lowers from i on; split between i-1 and i
    int up_before = 0, lo_from = nlo, best = nlo, besti = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      if (up_before + lo_from < best) {
        best = up_before + lo_from;
        besti = static_cast<int>(i);
      }
      if (pts[i].second)
        ++up_before;
      else
        --lo_from;
    }
    if (up_before + lo_from < best) {
      best = up_before + lo_from;
      besti = static_cast<int>(pts.size());
    }
    if (best > 0.2 * (nup + nlo)) return kNaN;
    if (besti == 0 || besti == static_cast<int>(pts.size())) return kNaN;
    return 0.5 * (pts[besti - 1].first + pts[besti].first);
  }

}    // namespace

double Band::distance(double x, double z) const
{
  // unit normal (-uz, ux) for ux > 0 points up toward -x; flip so it points up
  double nxv = -uz, nzv = ux;
  if (nzv < 0) {
    nxv = -nxv;
    nzv = -nzv;
  }
  return (x - x_floor) * nxv + (z - z_floor) * nzv;
}

double Band::along(double x, double z) const
{
  return (x - x_floor) * ux + (z - z_floor) * uz;
}

double band_cell(const ParticleStrainXZ &f, const BandParams &p)
{
  return p.cell > 0 ? p.cell : 1.25 * median_diameter(f);
}

BandFrame detect_bands(const ParticleStrainXZ &f, const BandParams &p)
{
  const std::vector<int> &type = f.type;
  BandFrame out;
  out.step = f.step;
  if (f.x.size() < 10) return out;
  double h = band_cell(f, p);
  {
    if (!(h > 0)) {
      double xmin = *std::min_element(f.x.begin(), f.x.end());
      double xmax = *std::max_element(f.x.begin(), f.x.end());
      h = (xmax - xmin) / 200.0;
    }
  }
  out.cell = h;
  Raster g = make_raster(f, h, p.smooth);
  std::vector<double> vals;
  for (double v : g.mean)
    if (std::isfinite(v)) vals.push_back(v);
  if (vals.size() < 10) return out;
  double med = median(vals);
  std::vector<double> dev(vals.size());
  for (size_t i = 0; i < vals.size(); ++i) dev[i] = std::abs(vals[i] - med);
  double sigma = 1.4826 * median(dev);
  double thr = med + p.k_sigma * sigma;
  out.median = med;
  out.sigma = sigma;
  out.threshold = thr;
  double zf = 1e300;
  for (size_t i = 0; i < f.z.size(); ++i) zf = std::min(zf, f.z[i] - (f.r.empty() ? 0.0 : f.r[i]));
  out.z_floor = zf;

  // 1. scan every line from the detachment
  std::vector<Candidate> cands;
  Candidate c;
  double xend = g.x0 + g.nx * h;
  for (int pol : {+1, -1})
    for (double dip = p.min_dip; dip <= p.max_dip + 1e-9; dip += p.dip_step) {
      double a = dip * kPi / 180.0;
      double ux = pol > 0 ? std::cos(a) : -std::cos(a), uz = std::sin(a);
      for (double xf = g.x0; xf <= xend; xf += 0.5 * h) {
        if (!scan_line(g, xf, zf, ux, uz, p, thr, sigma, c)) continue;
        c.polarity = pol;
        c.dip = dip;
        c.xf = xf;
        c.ux = ux;
        c.uz = uz;
        cands.push_back(c);
        cands.back().flags = {};
        cands.back().excess = {};
      }
    }
  out.candidates = static_cast<int>(cands.size());
  std::sort(cands.begin(), cands.end(), [](const Candidate &l, const Candidate &r) {
    return l.score > r.score;
  });

  // 2. suppression: a band must have its own cells, and be apart from the
  // same-polarity bands already accepted
  std::vector<char> claimed(static_cast<size_t>(g.nx) * g.nz, 0);
  double total = 0;
  std::vector<double> wgt(f.x.size(), 1.0);
  for (size_t i = 0; i < f.x.size(); ++i) {
    if (!f.r.empty()) wgt[i] = f.r[i] * f.r[i] * f.r[i];
    bool ok = (f.valid.empty() || f.valid[i]) && std::isfinite(f.value[i]);
    if (ok) total += wgt[i] * f.value[i];
  }
  std::vector<int> layers(type);
  std::sort(layers.begin(), layers.end());
  layers.erase(std::unique(layers.begin(), layers.end()), layers.end());

  for (const Candidate &k : cands) {
    size_t own = 0;
    for (int cell : k.cells) own += !claimed[cell];
    if (own < 0.6 * k.cells.size()) continue;
    bool dup = false;
    for (const Band &b : out.bands) {
      if (b.polarity != k.polarity) continue;
      std::vector<double> d;
      for (int j = 0; j <= 10; ++j) {
        double t = k.tip * j / 10.0;
        d.push_back(std::abs(b.distance(k.xf + k.ux * t, zf + k.uz * t)));
      }
      if (median(d) < p.separation * h) {
        dup = true;
        break;
      }
    }
    if (dup) continue;
    Band b;
    b.polarity = k.polarity;
    b.x_floor = k.xf;
    b.z_floor = zf;
    b.ux = k.ux;
    b.uz = k.uz;
    b.length = k.tip;
    b.ridge_fraction = k.frac;
    b.score = k.score;
    b.contrast = sigma > 0 ? k.score / k.tip / sigma : 0.0;
    // 3. refinement: principal axis of the excess-weighted particles of the strip
    const double hw = p.halfwidth * h;
    for (int it = 0; it < 3; ++it) {
      double sw = 0, mx = 0, mz = 0;
      std::vector<size_t> sel;
      for (size_t i = 0; i < f.x.size(); ++i) {
        if (!(f.valid.empty() || f.valid[i]) || !(f.value[i] > thr)) continue;
        double t = b.along(f.x[i], f.z[i]);
        if (t < 0 || t > b.length || std::abs(b.distance(f.x[i], f.z[i])) > hw) continue;
        sel.push_back(i);
        double w = f.value[i] - med;
        sw += w;
        mx += w * f.x[i];
        mz += w * f.z[i];
      }
      if (sel.size() < 5 || !(sw > 0)) break;
      mx /= sw;
      mz /= sw;
      double cxx = 0, cxz = 0, czz = 0;
      for (size_t i : sel) {
        double w = f.value[i] - med, dx = f.x[i] - mx, dz = f.z[i] - mz;
        cxx += w * dx * dx;
        cxz += w * dx * dz;
        czz += w * dz * dz;
      }
      // major axis of [[cxx cxz][cxz czz]]
      double th = 0.5 * std::atan2(2.0 * cxz, cxx - czz);
      double ux = std::cos(th), uz = std::sin(th);
      if (uz < 0) {
        ux = -ux;
        uz = -uz;
      }
      if (uz < 1e-6 || (ux > 0) != (b.polarity > 0))
        break;    // flipped or flat: keep the scan's line
      b.ux = ux;
      b.uz = uz;
      b.x_floor = mx - (mz - zf) * ux / uz;
      // the tip: the farthest selected particle, not beyond the material
      double tmax = 0;
      for (size_t i : sel) tmax = std::max(tmax, b.along(f.x[i], f.z[i]));
      double t = 0, ds = 0.5 * h;
      for (;; t += ds) {
        double x = b.x_floor + ux * (t + ds), z = zf + uz * (t + ds);
        int ix = g.column(x);
        if (ix < 0 || ix >= g.nx || !std::isfinite(g.top[ix]) || z > g.top[ix]) break;
      }
      b.length = std::max(ds, std::min(tmax, t));
    }
    b.dip = std::atan2(b.uz, std::abs(b.ux)) * 180.0 / kPi;
    b.x_tip = b.x_floor + b.ux * b.length;
    b.z_tip = zf + b.uz * b.length;
    // 4. activity: the strip's share of the frame's shear
    double s = 0;
    for (size_t i = 0; i < f.x.size(); ++i) {
      if (!(f.valid.empty() || f.valid[i]) || !std::isfinite(f.value[i])) continue;
      double t = b.along(f.x[i], f.z[i]);
      if (t < 0 || t > b.length || std::abs(b.distance(f.x[i], f.z[i])) > hw) continue;
      s += wgt[i] * f.value[i];
    }
    b.activity = total > 0 ? s / total : 0.0;
    if (!(b.activity > 0)) continue;    // the refined trace holds no strain: no band
    // 5. offset of the layer interfaces across the trace (hanging wall minus
    // footwall, along the trace), measured in strips beside the band
    if (!type.empty() && layers.size() > 1) {
      std::vector<double> offsets;
      std::vector<std::pair<double, bool>> hwp, fwp;
      for (size_t li = 0; li + 1 < layers.size(); ++li) {
        hwp.clear();
        fwp.clear();
        for (size_t i = 0; i < f.x.size(); ++i) {
          double t = b.along(f.x[i], f.z[i]);
          if (t < -hw || t > b.length + hw) continue;
          double d = b.distance(f.x[i], f.z[i]);
          bool upper = type[i] > layers[li];
          if (type[i] < layers[li] || type[i] > layers[li + 1]) continue;
          if (d >= hw && d <= 3 * hw) hwp.emplace_back(f.z[i], upper);
          if (d <= -hw && d >= -3 * hw) fwp.emplace_back(f.z[i], upper);
        }
        double zh = interface_position(hwp), zw = interface_position(fwp);
        if (std::isfinite(zh) && std::isfinite(zw)) offsets.push_back(zh - zw);
      }
      if (!offsets.empty()) {
        b.throw_v = median(offsets);
        b.dip_slip = b.throw_v / b.uz;
        b.interfaces = static_cast<int>(offsets.size());
      }
    }
    out.bands.push_back(b);
    // claim the cells around the accepted trace
    int nclaim = static_cast<int>(std::ceil(b.length / (0.5 * h)));
    for (int j = 0; j <= nclaim; ++j) {
      double t = j * 0.5 * h, x = b.x_floor + b.ux * t, z = zf + b.uz * t;
      int ix = g.column(x), iz = std::max(0, static_cast<int>(std::floor((z - g.z0) / h)));
      for (int a = -2; a <= 2; ++a)
        for (int bb = -2; bb <= 2; ++bb) {
          int jx = ix + bb, jz = iz + a;
          if (jx >= 0 && jx < g.nx && jz >= 0 && jz < g.nz)
            claimed[static_cast<size_t>(jz) * g.nx + jx] = 1;
        }
    }
    // the claims of the accepted trace also cover the candidate's own cells
    for (int cell : k.cells) claimed[cell] = 1;
  }
  return out;
}

void track_bands(std::vector<FaultTrack> &tracks, BandFrame &fr, int frame, const TrackParams &p)
{
  double dx = p.dx > 0 ? p.dx : 8.0 * fr.cell;
  struct Match {
    double cost;
    size_t band, track;
  };
  std::vector<Match> m;
  for (size_t b = 0; b < fr.bands.size(); ++b)
    for (size_t t = 0; t < tracks.size(); ++t) {
      const FaultTrack &tr = tracks[t];
      const Band &B = fr.bands[b];
      if (tr.polarity != B.polarity || frame - tr.death_frame > p.max_gap + 1 ||
          tr.death_frame >= frame)
        continue;
      double d = std::min(std::abs(B.x_floor - tr.last.x_floor),
                          std::abs(B.dist_wall - tr.last.dist_wall));
      double dd = std::abs(B.dip - tr.last.dip);
      if (d > dx || dd > p.ddip) continue;
      m.push_back({d / dx + dd / p.ddip, b, t});
    }
  std::sort(m.begin(), m.end(), [](const Match &a, const Match &b) {
    return a.cost < b.cost;
  });
  std::vector<char> bused(fr.bands.size(), 0), tused(tracks.size(), 0);
  for (const Match &x : m) {
    if (bused[x.band] || tused[x.track]) continue;
    bused[x.band] = tused[x.track] = 1;
    fr.bands[x.band].track = tracks[x.track].id;
  }
  for (size_t b = 0; b < fr.bands.size(); ++b) {
    Band &B = fr.bands[b];
    if (B.track < 0) {
      FaultTrack t;
      t.id = static_cast<int>(tracks.size());
      t.polarity = B.polarity;
      t.birth_frame = frame;
      t.birth_step = fr.step;
      t.peak_frame = frame;
      tracks.push_back(t);
      B.track = t.id;
    }
    FaultTrack &t = tracks[B.track];
    t.death_frame = frame;
    t.death_step = fr.step;
    t.frames += 1;
    t.last = B;
    if (B.activity > t.peak_activity) {
      t.peak_activity = B.activity;
      t.peak_frame = frame;
    }
    if (B.interfaces > 0) t.max_throw = std::max(t.max_throw, B.throw_v);
  }
}

}    // namespace bga
