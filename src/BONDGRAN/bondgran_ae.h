/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   Acoustic emission from bond ruptures, plain C++ (no LAMMPS types), used by
   fix bondgran/fracture (keyword events) and unit-tested on its own
   (tests/unit/test_ae.cpp):

   - clustering of ruptures into events: an event is open for one window from
     its first rupture (the time a rupture front needs to cross the event's
     radius); a rupture joins an open event when it lies within the radius of
     one of the event's ruptures; a rupture that links several open events
     merges them (the merged event keeps the earliest start); an event closes
     once its window has passed. (A window counted from the latest rupture
     instead lets a growing shear band chain thousands of ruptures into one
     event lasting the whole post-peak.)
   - the moment tensor of an event after Hazzard & Young (2002): the change of
     the contact forces around its ruptures times the arm from the event
     centroid to the contact point, M_ij = sum dF_i R_j, symmetrised, tracked
     over the event and retained at its largest scalar moment.
   - scalar moment M0 = sqrt(sum_ij M_ij^2 / 2), moment magnitude
     Mw = (2/3) log10(M0 [N m]) - 6.07 and the decomposition of a moment tensor
     into isotropic, double-couple and CLVD parts (Vavrycuk 2001, 2015).

   Conventions (doc/fix_bondgran_fracture.rst, "Acoustic emission"):
   - the particles of an event are the two particles of each of its ruptured
     bonds; its contacts are the contacts of those particles with particles
     outside the event (contacts between two particles of one event carry equal
     and opposite forces at one point and cancel in the sum of H&Y; they are
     left out, which also keeps the sum free of their unequal baselines);
   - dF is the change of the force that the event's particle exerts on the
     outside particle through the contact, since the contact became part of the
     event (the step at which its particle joined; a contact that forms later
     starts from zero); so a tensile crack, pushing its surroundings apart, has
     a positive isotropic part (the seismological sign of an explosion);
   - a contact that disappears during the event (separation) counts with zero
     force at its last contact point.
------------------------------------------------------------------------- */

#ifndef LMP_BONDGRAN_AE_H
#define LMP_BONDGRAN_AE_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

namespace BondGranAE {

using Tag = std::int64_t;

// A symmetric 3x3 tensor as its full matrix (row major).
struct Tensor {
  double m[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
};

// ------------------------------------------------------------------ geometry
// An orthogonal box, periodic or not along each axis: differences of positions
// by the minimum-image convention along the periodic axes.
struct Box {
  double len[3] = {0, 0, 0};
  bool periodic[3] = {false, false, false};

  void minimum_image(double *d) const
  {
    for (int k = 0; k < 3; k++)
      if (periodic[k] && len[k] > 0.0) d[k] -= len[k] * std::round(d[k] / len[k]);
  }
  // a - b, minimum image
  void delta(const double *a, const double *b, double *d) const
  {
    for (int k = 0; k < 3; k++) d[k] = a[k] - b[k];
    minimum_image(d);
  }
  double distance2(const double *a, const double *b) const
  {
    double d[3];
    delta(a, b, d);
    return d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  }
};

// -------------------------------------------------------------- tensor algebra
// Scalar moment of a moment tensor, M0 = sqrt(sum_ij M_ij^2 / 2) (Silver &
// Jordan 1982): the moment of a pure double couple with eigenvalues (m, 0, -m)
// is m.
inline double scalar_moment(const Tensor &t)
{
  double s = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) s += t.m[i][j] * t.m[i][j];
  return std::sqrt(0.5 * s);
}

// Moment magnitude of a scalar moment in N m (Hanks & Kanamori 1979 in SI
// units); -inf for M0 = 0.
inline double moment_magnitude(double m0_newton_metre)
{
  if (!(m0_newton_metre > 0.0)) return -HUGE_VAL;
  return 2.0 / 3.0 * std::log10(m0_newton_metre) - 6.07;
}

// Eigenvalues of a symmetric tensor, descending (cyclic Jacobi rotations;
// converges to machine precision in a few sweeps for 3x3).
inline void eigenvalues(const Tensor &t, double *ev)
{
  double a[3][3];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) a[i][j] = 0.5 * (t.m[i][j] + t.m[j][i]);
  for (int sweep = 0; sweep < 50; sweep++) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    const double diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
    if (off <= 1e-32 * diag || off == 0.0) break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double tt =
            (theta >= 0.0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(tt * tt + 1.0), s = tt * c;
        for (int k = 0; k < 3; k++) {
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) {
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
      }
  }
  ev[0] = a[0][0];
  ev[1] = a[1][1];
  ev[2] = a[2][2];
  std::sort(ev, ev + 3, [](double x, double y) {
    return x > y;
  });
}

// Decomposition of a moment tensor (Vavrycuk 2015, J. Seismol. 19, eqs. 5-9;
// Vavrycuk 2001): eigenvalues M1 >= M2 >= M3, M_ISO = (M1 + M2 + M3)/3,
// deviatoric M_i* = M_i - M_ISO, M_CLVD = (2/3)(M1* + M3* - 2 M2*),
// M_DC = (1/2)(M1* - M3* - |M1* + M3* - 2 M2*|), shares
// C = M_part / (|M_ISO| + |M_CLVD| + M_DC), so |iso| + |clvd| + dc = 1;
// iso and clvd are signed (positive iso: expansion), dc >= 0.
struct Decomposition {
  double iso = 0.0, dc = 0.0, clvd = 0.0;
};

inline Decomposition decompose(const Tensor &t)
{
  double ev[3];
  eigenvalues(t, ev);
  const double miso = (ev[0] + ev[1] + ev[2]) / 3.0;
  const double d1 = ev[0] - miso, d2 = ev[1] - miso, d3 = ev[2] - miso;
  const double mclvd = 2.0 / 3.0 * (d1 + d3 - 2.0 * d2);
  const double mdc = 0.5 * (d1 - d3 - std::fabs(d1 + d3 - 2.0 * d2));
  const double norm = std::fabs(miso) + std::fabs(mclvd) + mdc;
  Decomposition out;
  if (norm > 0.0) {
    out.iso = miso / norm;
    out.clvd = mclvd / norm;
    out.dc = mdc / norm;
  }
  return out;
}

// --------------------------------------------------------------- the events
// One rupture as the clustering takes it.
struct Rupture {
  std::int64_t step = 0;
  double time = 0.0;
  Tag id1 = 0, id2 = 0;
  int mode = 1;    // 1 tensile, 2 shear
  double x[3] = {0, 0, 0};
};

// One contact of a particle of an event at one sample: the force on the
// event's particle p from the outside particle o, and the contact point.
struct ContactSample {
  Tag p = 0, o = 0;
  double f[3] = {0, 0, 0};
  double c[3] = {0, 0, 0};
};

// A contact of an event: its force at the start (on the event's particle), the
// force of the current sample (zero when the contact was not seen in it) and its
// last point.
struct ContactTrack {
  double base[3] = {0, 0, 0};
  double force[3] = {0, 0, 0};
  double point[3] = {0, 0, 0};
};

struct PairHash {
  size_t operator()(const std::pair<Tag, Tag> &k) const
  {
    return std::hash<Tag>()(k.first) ^ (std::hash<Tag>()(k.second) * 0x9E3779B97F4A7C15ULL);
  }
};

struct Event {
  std::int64_t serial = 0;    // order of creation (the catalogue's order is by closing)
  std::vector<Rupture> ruptures;
  // tag -> step at which it joined; (particle, outside particle) -> contact.
  // Hashed (the sums over them run in their iteration order, which depends only
  // on the sequence of operations: the same on every rank and decomposition when
  // the samples come in one order)
  std::unordered_map<Tag, std::int64_t> particles;
  std::unordered_map<std::pair<Tag, Tag>, ContactTrack, PairHash> contacts;
  double t_first = 0.0, t_last = 0.0;
  std::int64_t step_first = 0, step_last = 0;
  // the retained (largest) moment tensor and when it was reached
  Tensor m_max;
  double m0_max = 0.0;
  double t_max = 0.0;
  std::int64_t nsamples = 0;

  int ntensile() const
  {
    int n = 0;
    for (const Rupture &r : ruptures) n += (r.mode == 1);
    return n;
  }
  // centroid of the rupture points (minimum image about the first)
  void centroid(const Box &box, double *xc) const
  {
    xc[0] = xc[1] = xc[2] = 0.0;
    if (ruptures.empty()) return;
    const double *x0 = ruptures[0].x;
    for (const Rupture &r : ruptures) {
      double d[3];
      box.delta(r.x, x0, d);
      for (int k = 0; k < 3; k++) xc[k] += d[k];
    }
    for (int k = 0; k < 3; k++) xc[k] = x0[k] + xc[k] / (double) ruptures.size();
  }
  bool has_particle(Tag t) const { return particles.count(t) != 0; }
};

// Contribution of one contact track to a moment tensor about centroid xc:
// M_ij += (dF_i R_j + dF_j R_i)/2, dF = -(force - base) (the force on the
// outside particle), R = point - xc (minimum image).
inline void add_moment(const ContactTrack &c, const Box &box, const double *xc, Tensor &t)
{
  double r[3];
  box.delta(c.point, xc, r);
  double df[3];
  for (int k = 0; k < 3; k++) df[k] = -(c.force[k] - c.base[k]);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t.m[i][j] += 0.5 * (df[i] * r[j] + df[j] * r[i]);
}

class Catalogue {
 public:
  Catalogue(double radius, double window) : radius_(radius), window_(window) {}

  double radius() const { return radius_; }
  double window() const { return window_; }
  void set_window(double w) { window_ = w; }
  const std::vector<Event> &open() const { return open_; }
  std::vector<Event> &open() { return open_; }

  // events whose window has passed at time t (t > t_first + window), removed
  // from the open ones and returned in the order of their first rupture
  std::vector<Event> close_before(double t)
  {
    std::vector<Event> out;
    std::vector<Event> keep;
    for (Event &e : open_)
      if (t > e.t_first + window_)
        out.push_back(std::move(e));
      else
        keep.push_back(std::move(e));
    open_.swap(keep);
    order(out);
    return out;
  }
  // every open event (end of the record)
  std::vector<Event> close_all()
  {
    std::vector<Event> out;
    out.swap(open_);
    order(out);
    return out;
  }

  // one rupture (in time order): joins the open events it is within the radius
  // of, merging them; otherwise starts an event. Returns the index of its event
  // in open().
  size_t add(const Rupture &r, const Box &box)
  {
    const double r2 = radius_ * radius_;
    std::vector<size_t> hits;
    for (size_t k = 0; k < open_.size(); k++) {
      const Event &e = open_[k];
      if (r.time > e.t_first + window_) continue;
      for (const Rupture &q : e.ruptures)
        if (box.distance2(r.x, q.x) <= r2) {
          hits.push_back(k);
          break;
        }
    }
    size_t target;
    if (hits.empty()) {
      Event e;
      e.serial = next_serial_++;
      e.t_first = r.time;
      e.step_first = r.step;
      open_.push_back(std::move(e));
      target = open_.size() - 1;
    } else {
      target = hits[0];
      // merge the others into the first (from the back, so indices stay valid)
      for (size_t h = hits.size(); h-- > 1;) {
        merge_into(open_[target], open_[hits[h]]);
        open_.erase(open_.begin() + (long) hits[h]);
      }
    }
    Event &e = open_[target];
    e.ruptures.push_back(r);
    e.t_last = std::max(e.t_last, r.time);
    e.step_last = std::max(e.step_last, r.step);
    for (Tag t : {r.id1, r.id2}) e.particles.emplace(t, r.step);
    // contacts that became internal are dropped at the next sample
    return target;
  }

  // one sample of the contacts of the open events' particles at step/time
  // (every contact of every event particle, in any order, each once): updates
  // the tracks (a particle that joined at this step sets the baseline of its
  // contacts) and each event's retained moment tensor
  void sample(std::int64_t step, double time, const std::vector<ContactSample> &cs, const Box &box)
  {
    owner_.clear();
    for (size_t k = 0; k < open_.size(); k++)
      for (const auto &p : open_[k].particles) owner_.emplace(p.first, k);
    const auto &owner = owner_;
    // (the forces of the tracks are zero here: reset after each sample)
    for (const ContactSample &s : cs) {
      auto it = owner.find(s.p);
      if (it == owner.end()) continue;
      Event &e = open_[it->second];
      if (e.has_particle(s.o)) continue;    // internal contact
      auto key = std::make_pair(s.p, s.o);
      auto ct = e.contacts.find(key);
      if (ct == e.contacts.end()) {
        ContactTrack c;
        if (e.particles.at(s.p) == step)
          for (int k = 0; k < 3; k++) c.base[k] = s.f[k];
        ct = e.contacts.emplace(key, c).first;
      }
      for (int k = 0; k < 3; k++) {
        ct->second.force[k] = s.f[k];
        ct->second.point[k] = s.c[k];
      }
    }
    for (Event &e : open_) {
      double xc[3];
      e.centroid(box, xc);
      Tensor t;
      for (auto it = e.contacts.begin(); it != e.contacts.end();) {
        if (e.has_particle(it->first.second)) {    // became internal
          it = e.contacts.erase(it);
          continue;
        }
        add_moment(it->second, box, xc, t);
        for (int k = 0; k < 3; k++) it->second.force[k] = 0.0;    // not seen yet
        ++it;
      }
      const double m0 = scalar_moment(t);
      e.nsamples++;
      if (m0 > e.m0_max || e.nsamples == 1) {
        e.m0_max = m0;
        e.m_max = t;
        e.t_max = time;
      }
    }
  }

  std::int64_t next_serial() const { return next_serial_; }
  void set_next_serial(std::int64_t s) { next_serial_ = s; }

 private:
  double radius_, window_;
  std::vector<Event> open_;
  std::int64_t next_serial_ = 0;
  std::unordered_map<Tag, size_t> owner_;    // scratch of sample()

  static void order(std::vector<Event> &v)
  {
    std::sort(v.begin(), v.end(), [](const Event &a, const Event &b) {
      if (a.step_first != b.step_first) return a.step_first < b.step_first;
      return a.serial < b.serial;
    });
  }
  // b into a: ruptures, particles (the earlier joining step), contacts (the
  // earlier baseline), the larger retained moment
  static void merge_into(Event &a, Event &b)
  {
    a.ruptures.insert(a.ruptures.end(), b.ruptures.begin(), b.ruptures.end());
    std::stable_sort(a.ruptures.begin(), a.ruptures.end(), [](const Rupture &x, const Rupture &y) {
      return x.step < y.step;
    });
    for (const auto &p : b.particles) {
      auto it = a.particles.find(p.first);
      if (it == a.particles.end())
        a.particles.insert(p);
      else
        it->second = std::min(it->second, p.second);
    }
    for (const auto &c : b.contacts) a.contacts.insert(c);    // a's track kept if both
    if (b.t_first < a.t_first || (b.t_first == a.t_first && b.serial < a.serial)) {
      a.t_first = b.t_first;
      a.step_first = b.step_first;
      a.serial = b.serial;
    }
    a.t_last = std::max(a.t_last, b.t_last);
    a.step_last = std::max(a.step_last, b.step_last);
    if (b.m0_max > a.m0_max) {
      a.m0_max = b.m0_max;
      a.m_max = b.m_max;
      a.t_max = b.t_max;
    }
    a.nsamples = std::max(a.nsamples, b.nsamples);
  }
};

// ------------------------------------------------------------- wave speed
// Shear-wave speed of a bonded assembly from its bonds (uniform-strain
// estimate of an isotropic packing): with N bonds of normal and shear
// stiffness kn, ks and length L in a volume V holding the mass M,
// G = (1/(30 V)) sum (2 kn + 3 ks) L^2 and rho = M/V, so
// Vs = sqrt(G/rho) = sqrt(sum (2 kn + 3 ks) L^2 / (30 M)), the volume
// cancelling. stiffness_sum = sum (2 kn + 3 ks) L^2, mass = M.
inline double shear_wave_speed(double stiffness_sum, double mass)
{
  if (!(stiffness_sum > 0.0) || !(mass > 0.0)) return 0.0;
  return std::sqrt(stiffness_sum / (30.0 * mass));
}

}    // namespace BondGranAE

#endif
