/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

// The bonded-particle contact law of pair_style bondgran, written as plain C++
// with no LAMMPS types so it can be unit-tested against analytic answers.
//
// Particles a and b, centre distance dist, unit normal n pointing from b to a.
//   kn = 2 Ea Ra Eb Rb / (Ea Ra + Eb Rb)   (= 2 E Ra Rb / (Ra + Rb) for one material)
//   ks = the same with ratio*E,  A = pi min(Ra, Rb)^2
// Bonded pair (reference distance d0 = dist at bond creation):
//   un = d0 - dist (compression positive); Fn = kn un in compression and in tension
//   up to the opening d_el = t A / kn; with zeta > 0 the tensile force then falls
//   linearly to zero at d_r = d_el (1 + zeta); unloading/reloading in tension
//   follows the secant through the envelope point at the largest opening reached;
//   damage w = 1 - F_env(umax) / (t A) scales the cohesion. Opening beyond d_r
//   breaks the bond in tension.
//   Shear: Fs <- rot(Fs_old) - ks dUs; Fs_max = c A (1 - w) + Fn tan(phi_b);
//   |Fs| > Fs_max breaks the bond in shear.
// Broken bond (as YADE's JCFpm): the pair keeps the bond's reference distance:
//   while dist < d0 it pushes with Fn = kn (d0 - dist) (the same force as the
//   intact bond had: no jump at a shear rupture) and slides with
//   |Fs| <= Fn tan(phi_r); once it has separated beyond its reference
//   (dist >= d_ref) the force is zero, the shear force is cleared and the
//   reference becomes the distance reached, d_ref = min(dist, Ra + Rb), as for a
//   contact that forms again at that distance.
// Never-bonded contact: acts while dist < Ra + Rb with Fn = kn (Ra + Rb - dist),
//   |Fs| <= Fn tan(phi_r); shear cleared on separation.
// Kinematics (shear_kinematics()): the tangential increment dUs of a step is the
//   change of the branch vector d = xa - xb since the pair's last evaluation,
//   projected on the contact plane, minus the spins' part (ra wa + rb wb) x n dt;
//   the stored shear force is carried to the new contact plane and turned with the
//   mean spin of the two particles about the normal (twist). Whatever moves the
//   atoms (time integration, fix deform remap, barostat dilation, displace_atoms)
//   is seen by the shear spring as by the normal one.
//
// The header in the order of a pair's life (the pair style calls only the entry
// points marked [entry]):
//   state        the per-pair history (its layout is part of the restart format)
//   parameters   Material (one side, from pair_coeff) -> PairConstants (one pair of
//                types, pair_constants() [entry], once per run in init_one) ->
//                PairParams (one pair of particles, make_params() [entry])
//   pieces       envelope, shear rotation, kinematics, contact(), bond_law() and its
//                fast path bond_elastic()
//   one pair     contact_geometry() [entry] = pair_geometry() [entry], where the
//                pair is, + pair_kinematics() [entry], how it moved in this step;
//                evaluate_pair() [entry]: its forces and history, choosing its own
//                fast path
//   bonds        create_bond(), lose_bond(), bond_reach() [entries]
//   time step    the critical-step estimates of a pair [entries]
// The law without its fast paths, and the Material-based parameters it is checked
// against, are in tests/unit/law_oracles.h.

#ifndef BONDGRAN_LAW_H
#define BONDGRAN_LAW_H

#include <cmath>

#if defined(__GNUC__)
#define BONDGRAN_INLINE inline __attribute__((always_inline))
#else
#define BONDGRAN_INLINE inline
#endif

namespace BondGran {

// ------------------------------------------------------------------ state
// Per-pair history, stored as consecutive doubles in LAMMPS neighbour history.
// The order is part of the restart format.
enum HistoryIndex : int {
  H_FLAG = 0,     // NONE, BONDED or BROKEN (see below)
  H_D0 = 1,       // reference distance: of the bond; of a broken bond's normal force
  H_FS = 2,       // shear force on particle a (3 components: 2,3,4)
  H_UMAX = 5,     // largest tensile opening reached (softening bookkeeping)
  H_DPREV = 6,    // branch vector xa - xb at the last evaluation (3 components: 6,7,8);
                  // (0,0,0): none yet (a new pair), the first increment is zero
  H_SIZE = 9
};

constexpr double FLAG_NONE = 0.0;      // never bonded (or history cleared)
constexpr double FLAG_BONDED = 1.0;    // intact bond
constexpr double FLAG_BROKEN = 2.0;    // was bonded, bond broken

enum class Break : int { NONE = 0, TENSILE = 1, SHEAR = 2 };

// -------------------------------------------------------------- parameters
// Material of one particle side (pair_coeff; its layout is part of the restart
// format).
struct Material {
  double E = 0.0;           // equivalent Young's modulus
  double ratio = 0.0;       // ks/kn
  double tensile = 0.0;     // tensile strength t
  double cohesion = 0.0;    // cohesion c
  double tan_phib = 0.0;    // tan(intact friction angle)
  double tan_phir = 0.0;    // tan(residual friction angle)
  double zeta = 0.0;        // softening factor
};

// Everything the law needs for one pair of particles.
struct PairParams {
  double kn = 0.0, ks = 0.0;    // stiffnesses
  double A = 0.0;               // bond cross-section pi min(Ra,Rb)^2
  double ft = 0.0;              // tensile strength force t*A
  double fc = 0.0;              // cohesion force c*A
  double tan_phib = 0.0, tan_phir = 0.0;
  double d_el = 0.0;        // elastic limit opening t*A/kn
  double d_r = 0.0;         // rupture opening d_el*(1+zeta)
  double zeta = 0.0;        // softening factor
  bool can_bond = false;    // tensile or cohesion nonzero
};

constexpr double PI = 3.14159265358979323846;

inline double harmonic2(double a, double b)
{
  return (a + b > 0.0) ? 2.0 * a * b / (a + b) : 0.0;
}

// The radius-independent part of the parameters of a pair of particles of two
// types, combined once per pair of types from the two sides' materials
// (pair_constants(); side a is the first type's): strengths, angles and zeta are
// the minimum of the two sides, kn and ks the harmonic means of the sides' E R
// and ratio E R (stiffness()). Per pair they then cost a few multiplications: no
// minima, and no division when both sides have the same modulus (kn = 2 E Ra Rb
// / (Ra + Rb) with the caller's 1/(Ra + Rb)).
struct PairConstants {
  double Ea = 0.0, Eb = 0.0;              // moduli of side a and side b
  double ratio_a = 0.0, ratio_b = 0.0;    // ks/kn of each side
  double pi_t = 0.0, pi_c = 0.0;          // pi * min tensile, pi * min cohesion
  double tan_phib = 0.0, tan_phir = 0.0;
  double zeta = 0.0;
  double kcoef = 0.0, kscoef = 0.0;    // 2 E and 2 E ratio (when simple)
  bool one_E = false;                  // Ea == Eb
  bool one_ratio = false;              // ratio_a == ratio_b
  bool simple = false;                 // both: kn = 2 E Ra Rb/(Ra+Rb), ks = ratio kn
  bool can_bond = false;               // min tensile or min cohesion nonzero
};

inline PairConstants pair_constants(const Material &ma, const Material &mb)
{
  PairConstants c;
  c.Ea = ma.E;
  c.Eb = mb.E;
  c.ratio_a = ma.ratio;
  c.ratio_b = mb.ratio;
  const double t = (ma.tensile < mb.tensile) ? ma.tensile : mb.tensile;
  const double coh = (ma.cohesion < mb.cohesion) ? ma.cohesion : mb.cohesion;
  c.pi_t = PI * t;
  c.pi_c = PI * coh;
  c.tan_phib = (ma.tan_phib < mb.tan_phib) ? ma.tan_phib : mb.tan_phib;
  c.tan_phir = (ma.tan_phir < mb.tan_phir) ? ma.tan_phir : mb.tan_phir;
  c.zeta = (ma.zeta < mb.zeta) ? ma.zeta : mb.zeta;
  c.one_E = (ma.E == mb.E);
  c.one_ratio = (ma.ratio == mb.ratio);
  c.simple = c.one_E && c.one_ratio;
  c.kcoef = 2.0 * ma.E;
  c.kscoef = 2.0 * ma.E * ma.ratio;
  c.can_bond = (t > 0.0 || coh > 0.0);
  return c;
}

// kn and ks of a pair of radii Ra, Rb; inv_radsum = 1/(Ra + Rb)
BONDGRAN_INLINE void stiffness(const PairConstants &c, double Ra, double Rb, double inv_radsum,
                               double &kn, double &ks)
{
  if (c.simple) {
    const double rr = Ra * Rb * inv_radsum;
    kn = c.kcoef * rr;
    ks = c.kscoef * rr;
    return;
  }
  kn = c.one_E ? c.kcoef * Ra * Rb * inv_radsum : harmonic2(c.Ea * Ra, c.Eb * Rb);
  ks = c.one_ratio ? c.ratio_a * kn : harmonic2(c.ratio_a * c.Ea * Ra, c.ratio_b * c.Eb * Rb);
}

// The tensile openings d_el = ft/kn and d_r = d_el (1 + zeta) of p.
inline void compute_limits(PairParams &p)
{
  p.d_el = (p.kn > 0.0) ? p.ft / p.kn : 0.0;
  p.d_r = p.d_el * (1.0 + p.zeta);
}

// The parameters of a pair of particles of radii Ra, Rb (inv_radsum = 1/(Ra + Rb)).
BONDGRAN_INLINE PairParams make_params(const PairConstants &c, double Ra, double Rb,
                                       double inv_radsum)
{
  PairParams p;
  stiffness(c, Ra, Rb, inv_radsum, p.kn, p.ks);
  const double r = (Ra < Rb) ? Ra : Rb;
  const double r2 = r * r;
  p.A = PI * r2;
  p.ft = c.pi_t * r2;
  p.fc = c.pi_c * r2;
  p.tan_phib = c.tan_phib;
  p.tan_phir = c.tan_phir;
  p.zeta = c.zeta;
  compute_limits(p);
  p.can_bond = c.can_bond;
  return p;
}

// ----------------------------------------------------------------- pieces
// Tensile envelope force (magnitude) at opening u >= d_el on the softening branch.
inline double envelope(const PairParams &p, double u)
{
  if (u <= p.d_el) return p.kn * u;
  if (u >= p.d_r || p.d_r <= p.d_el) return 0.0;
  return p.ft * (p.d_r - u) / (p.d_r - p.d_el);
}

// Damage of a bond whose largest opening was umax.
inline double damage(const PairParams &p, double umax)
{
  if (umax <= p.d_el || p.ft <= 0.0) return 0.0;
  return 1.0 - envelope(p, umax) / p.ft;
}

// The forces of one evaluation on particle a (b gets the opposite) and any rupture.
struct Result {
  double fn = 0.0;             // normal force along n (positive = repulsive)
  double fs[3] = {0, 0, 0};    // tangential force
  Break broke = Break::NONE;
  // the bond just before its rupture (set when broke != NONE)
  double fn_pre = 0.0;             // normal force magnitude
  double fs_pre = 0.0;             // tangential force magnitude
  double energy_pre = 0.0;         // elastic energy Fn^2/(2kn) + Fs^2/(2ks)
  double energy_released = 0.0;    // energy_pre minus the elastic energy the pair keeps
  double d0_pre = 0.0;             // reference distance of the bond
};

BONDGRAN_INLINE double dot3(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

inline double elastic_energy(double kn, double ks, double fn, const double *fs)
{
  double e = 0.0;
  if (kn > 0.0) e += 0.5 * fn * fn / kn;
  if (ks > 0.0) e += 0.5 * dot3(fs, fs) / ks;
  return e;
}

inline double elastic_energy(const PairParams &p, double fn, const double *fs)
{
  return elastic_energy(p.kn, p.ks, fn, fs);
}

// Rotate the stored shear force onto the plane normal to n, keeping its magnitude.
BONDGRAN_INLINE void rotate_shear(double *fs, const double *n)
{
  const double mag2 = dot3(fs, fs);
  if (mag2 == 0.0) return;
  const double fn = dot3(fs, n);
  // already in the plane to round-off (|fs.n| < 1e-15 |fs|: a setup pass on the
  // geometry of the last step, whose stored force is the one that step used):
  // left as it is, so that a setup pass reproduces the last step's forces exactly
  if (fn * fn <= 1.0e-30 * mag2) return;
  fs[0] -= fn * n[0];
  fs[1] -= fn * n[1];
  fs[2] -= fn * n[2];
  // the rescale factor sqrt(mag2/(mag2 - fn^2)) rounds to exactly 1 when
  // fn^2 < eps*mag2 (the usual tiny rotation per step): skip its sqrt and division
  const double fn2 = fn * fn;
  double s;
  if (fn2 < 1.0e-4 * mag2) {
    // the small rotation of one step: s = sqrt(mag2/new2) = sqrt(1 + y) with
    // new2 = |fs - fn n|^2 = mag2 - fn^2 (no cancellation at this size) and
    // y = fn^2/new2 < 1.0001e-4; its series to y^3 (error 5y^4/128 < 4e-18,
    // below the rounding of a sqrt) replaces the sqrt and the dot product
    // (and rounds to s = 1 exactly for y < 1.1e-16)
    const double y = fn2 / (mag2 - fn2);
    s = 1.0 + y * (0.5 + y * (-0.125 + y * 0.0625));
  } else {
    const double new2 = dot3(fs, fs);
    if (!(new2 > 0.0)) return;
    s = std::sqrt(mag2 / new2);
  }
  fs[0] *= s;
  fs[1] *= s;
  fs[2] *= s;
}

// Turn the shear force (in the plane normal to n) about n by the angle atan(twist),
// keeping its magnitude: the contact frame spins with the mean spin of the two
// particles about the normal, twist = dt (wa + wb).n / 2 (a first-order rotation
// rescaled to the old magnitude; the rescale factor 1/sqrt(1 + twist^2) by its
// series below twist^2 = 1e-4, where the series' error is below 1e-17)
BONDGRAN_INLINE void twist_shear(double *fs, const double *n, double twist)
{
  if (twist == 0.0) return;
  const double cx = n[1] * fs[2] - n[2] * fs[1];
  const double cy = n[2] * fs[0] - n[0] * fs[2];
  const double cz = n[0] * fs[1] - n[1] * fs[0];
  const double t2 = twist * twist;
  const double s = (t2 < 1.0e-4) ? 1.0 - t2 * (0.5 - 0.375 * t2) : 1.0 / std::sqrt(1.0 + t2);
  fs[0] = (fs[0] + twist * cx) * s;
  fs[1] = (fs[1] + twist * cy) * s;
  fs[2] = (fs[2] + twist * cz) * s;
}

// Incremental shear: stored force carried to the contact plane and twisted, minus ks dUs.
BONDGRAN_INLINE void shear_increment(double *fs, const double *n, double ks, const double *dus,
                                     double twist)
{
  rotate_shear(fs, n);
  twist_shear(fs, n, twist);
  fs[0] -= ks * dus[0];
  fs[1] -= ks * dus[1];
  fs[2] -= ks * dus[2];
}

// Tangential relative displacement increment of a w.r.t. b at the contact point
// over one step, and the twist of the contact frame, from the pair's geometry:
//   d      branch vector xa - xb now; n = d / |d|
//   dprev  branch vector at the pair's last evaluation ((0,0,0): none yet)
//   ra, rb lever arms (distances of the contact point from the centres)
//   wa, wb spins of a and b (mid-step values of the integrator), dt the step
// dus = (dd - (dd.n) n) - (ra wa + rb wb) x n dt with dd = d - dprev: the
// translational part comes from the positions, so any motion of the atoms (the
// integrator, an affine remap by fix deform or a barostat, displace_atoms, a
// periodic image that moves with the box) loads the shear spring as it loads
// the normal one. twist = dt (wa + wb).n / 2. A new pair (no dprev) starts with
// a zero increment. Returns false for a new pair.
BONDGRAN_INLINE bool shear_kinematics(const double *d, const double *dprev, const double *n,
                                      double ra, const double *wa, double rb, const double *wb,
                                      double dt, double *dus, double &twist)
{
  if (dprev[0] == 0.0 && dprev[1] == 0.0 && dprev[2] == 0.0) {
    dus[0] = dus[1] = dus[2] = 0.0;
    twist = 0.0;
    return false;
  }
  const double wx = (ra * wa[0] + rb * wb[0]) * dt;
  const double wy = (ra * wa[1] + rb * wb[1]) * dt;
  const double wz = (ra * wa[2] + rb * wb[2]) * dt;
  const double u[3] = {d[0] - dprev[0] - (wy * n[2] - wz * n[1]),
                       d[1] - dprev[1] - (wz * n[0] - wx * n[2]),
                       d[2] - dprev[2] - (wx * n[1] - wy * n[0])};
  const double un = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
  dus[0] = u[0] - un * n[0];
  dus[1] = u[1] - un * n[1];
  dus[2] = u[2] - un * n[2];
  twist = 0.5 * dt * ((wa[0] + wb[0]) * n[0] + (wa[1] + wb[1]) * n[1] + (wa[2] + wb[2]) * n[2]);
  return true;
}

// The branch vector of this evaluation, for the next step's increment.
BONDGRAN_INLINE void store_branch(double *h, const double *d)
{
  h[H_DPREV] = d[0];
  h[H_DPREV + 1] = d[1];
  h[H_DPREV + 2] = d[2];
}

// A pair that has separated beyond its reference: no force, the shear force and
// the branch vector cleared (its next contact starts anew); a broken bond takes
// the distance reached, at most Ra + Rb, as its reference.
BONDGRAN_INLINE void separate(double *h, double dist, double radsum)
{
  h[H_FS] = h[H_FS + 1] = h[H_FS + 2] = 0.0;
  h[H_DPREV] = h[H_DPREV + 1] = h[H_DPREV + 2] = 0.0;
  if (h[H_FLAG] == FLAG_BROKEN)
    h[H_D0] = (dist < radsum) ? dist : radsum;
  else
    h[H_FLAG] = FLAG_NONE;
}

// Reference distance of an unbonded pair's normal force: that of the broken
// bond, Ra + Rb for a pair never bonded.
BONDGRAN_INLINE double unbonded_reference(const double *h, double radsum)
{
  return (h[H_FLAG] == FLAG_BROKEN) ? h[H_D0] : radsum;
}

BONDGRAN_INLINE void store_shear(double *h, const double *fs)
{
  h[H_FS] = fs[0];
  h[H_FS + 1] = fs[1];
  h[H_FS + 2] = fs[2];
}

BONDGRAN_INLINE void set_result_shear(Result &r, const double *fs)
{
  r.fs[0] = fs[0];
  r.fs[1] = fs[1];
  r.fs[2] = fs[2];
}

// Cap the shear force at magnitude fmax (fmax <= 0 clears it).
BONDGRAN_INLINE void cap_shear(double *fs, double fmax)
{
  if (fmax <= 0.0) {
    fs[0] = fs[1] = fs[2] = 0.0;
    return;
  }
  const double m2 = dot3(fs, fs);
  if (m2 > fmax * fmax) {
    const double s = fmax / std::sqrt(m2);
    fs[0] *= s;
    fs[1] *= s;
    fs[2] *= s;
  }
}

// The geometry of a pair in one step, as the law's pieces take it
// (contact_geometry() fills every field; no initialisers, since the pieces'
// pointers into it would keep the compiler from dropping them).
struct ContactGeometry {
  double Ra, Rb;        // radii
  double dist;          // centre distance
  double radsum;        // Ra + Rb
  double inv_radsum;    // 1/(Ra + Rb)
  double n[3];          // unit normal from b to a
  double ra, rb;        // lever arms: the contact point is at xa - ra n = xb + rb n
  double dus[3];        // tangential increment of a w.r.t. b at the contact point
  double twist;         // turn of the contact frame about n (shear_kinematics())
};

// Unbonded pair closer than its reference distance dref (unbonded_reference(),
// dist < dref): Fn = kn (dref - dist) along n, the shear force of the history
// rotated, incremented and capped at Fn tan(phi_r). Returns Fn; the shear force
// on a goes to fs.
BONDGRAN_INLINE double contact(double kn, double ks, double tan_phir, double *h, double dref,
                               const ContactGeometry &g, bool update, double *fs)
{
  fs[0] = h[H_FS];
  fs[1] = h[H_FS + 1];
  fs[2] = h[H_FS + 2];
  const double fn = kn * (dref - g.dist);
  shear_increment(fs, g.n, ks, g.dus, g.twist);
  cap_shear(fs, fn * tan_phir);
  if (update) store_shear(h, fs);
  return fn;
}

// Intact bond (h[H_FLAG] == FLAG_BONDED), every case: elastic, softening,
// damaged, tensile and shear rupture.
BONDGRAN_INLINE Result bond_law(const PairParams &p, double *h, const ContactGeometry &g,
                                bool update)
{
  Result r;
  double fs[3] = {h[H_FS], h[H_FS + 1], h[H_FS + 2]};

  const double d0 = h[H_D0];
  const double un = d0 - g.dist;
  double umax = h[H_UMAX];
  double fn;
  bool tensile_break = false;
  if (un >= 0.0) {
    fn = p.kn * un;
  } else {
    const double u = -un;
    const double limit = (p.d_r > p.d_el) ? p.d_r : p.d_el;
    if (u > limit) {
      tensile_break = true;
      // force the bond would carry: the elastic trial force without softening,
      // the (vanishing) envelope force at the end of the softening branch
      fn = (p.d_r > p.d_el) ? 0.0 : -p.kn * u;
    } else if (u <= p.d_el && umax <= p.d_el) {
      fn = -p.kn * u;
    } else if (u >= umax) {
      umax = u;    // on the softening envelope
      fn = -envelope(p, u);
    } else {
      // secant unloading/reloading through the envelope point at umax
      fn = -envelope(p, umax) * u / umax;
    }
  }

  shear_increment(fs, g.n, p.ks, g.dus, g.twist);

  if (tensile_break) {
    r.broke = Break::TENSILE;
    r.fn_pre = std::fabs(fn);
    r.fs_pre = std::sqrt(dot3(fs, fs));
    r.energy_pre = elastic_energy(p, fn, fs);
    r.energy_released = r.energy_pre;
    r.d0_pre = d0;
    if (update) {
      // forces reset to zero: the pair is beyond its reference (opening beyond
      // rupture), which becomes the distance reached
      h[H_FLAG] = FLAG_BROKEN;
      h[H_UMAX] = 0.0;
      separate(h, g.dist, g.radsum);
    }
    return r;
  }

  const double w = (umax > 0.0) ? damage(p, umax) : 0.0;
  const double fsmax = p.fc * (1.0 - w) + fn * p.tan_phib;
  const double fsmag2 = dot3(fs, fs);
  if (fsmag2 > 0.0 && (fsmax < 0.0 || fsmag2 > fsmax * fsmax)) {
    r.broke = Break::SHEAR;
    r.fn_pre = std::fabs(fn);
    r.fs_pre = std::sqrt(fsmag2);
    r.energy_pre = elastic_energy(p, fn, fs);
    r.d0_pre = d0;
    const bool closer = (un > 0.0);
    if (closer) {
      // closer than the bond's reference: the same normal force, sliding with
      // the residual friction
      r.fn = fn;
      cap_shear(fs, fn * p.tan_phir);
    } else {
      r.fn = 0.0;
      fs[0] = fs[1] = fs[2] = 0.0;
    }
    set_result_shear(r, fs);
    r.energy_released = r.energy_pre - elastic_energy(p, r.fn, fs);
    if (update) {
      h[H_FLAG] = FLAG_BROKEN;
      h[H_UMAX] = 0.0;
      if (closer)
        store_shear(h, fs);
      else
        separate(h, g.dist, g.radsum);
    }
    return r;
  }

  r.fn = fn;
  set_result_shear(r, fs);
  if (update) {
    store_shear(h, fs);
    h[H_UMAX] = umax;
  }
  return r;
}

// The common case of an intact bond on its own, with the few parameters it
// needs (kn, ks, ft = t A, fc = c A, tan(phi_b)): undamaged (umax = 0), in
// compression or in tension within the elastic range (kn u <= ft), not breaking
// in shear. Returns true with bond_law's normal force, shear force and history
// update (the same operations in the same order); returns false, with h
// unchanged, in every other case, which bond_law handles.
BONDGRAN_INLINE bool bond_elastic(double kn, double ks, double ft, double fc, double tan_phib,
                                  double *h, const ContactGeometry &g, bool update, double &fn,
                                  double *fs)
{
  if (h[H_UMAX] > 0.0) return false;
  const double un = h[H_D0] - g.dist;
  fn = kn * un;
  if (!(un >= 0.0 || -fn <= ft)) return false;    // beyond the elastic range (or NaN)
  fs[0] = h[H_FS];
  fs[1] = h[H_FS + 1];
  fs[2] = h[H_FS + 2];
  shear_increment(fs, g.n, ks, g.dus, g.twist);
  const double fsmax = fc + fn * tan_phib;
  if (fsmax < 0.0 || dot3(fs, fs) > fsmax * fsmax) return false;    // may break in shear
  if (update) store_shear(h, fs);
  return true;
}

// --------------------------------------------------------------- one pair
// What the caller gathers for one pair (a, b).
struct PairInput {
  double d[3] = {0, 0, 0};                      // branch vector xa - xb
  double rsq = 0.0;                             // d.d
  double Ra = 0.0, Rb = 0.0;                    // radii
  const double *wa = nullptr, *wb = nullptr;    // spins (the integrator's mid-step values)
};

// Geometry of a pair: distance, normal, lever arms (everything of
// ContactGeometry but the increment and the twist). Pure: it reads and writes
// no history.
BONDGRAN_INLINE void pair_geometry(const PairInput &in, ContactGeometry &g)
{
  g.Ra = in.Ra;
  g.Rb = in.Rb;
  g.radsum = in.Ra + in.Rb;
  // one division, 1/(r^2 (Ra+Rb)), for 1/r, 1/(Ra+Rb) and the lever arms
  // r R/(Ra+Rb); it does not wait for the sqrt, so the two overlap
  const double inv_rsq_radsum = 1.0 / (in.rsq * g.radsum);
  g.dist = std::sqrt(in.rsq);
  g.inv_radsum = in.rsq * inv_rsq_radsum;
  const double rinv = g.dist * g.radsum * inv_rsq_radsum;
  g.n[0] = in.d[0] * rinv;
  g.n[1] = in.d[1] * rinv;
  g.n[2] = in.d[2] * rinv;
  // the contact point splits the centre line in the ratio of the radii
  g.ra = g.dist * in.Ra * g.inv_radsum;
  g.rb = g.dist * in.Rb * g.inv_radsum;
}

// Kinematics of a pair in one step (dt) with history h, given its geometry g
// (pair_geometry()): the increment and twist of g. With update, the tangential
// increment since the pair's last evaluation and the branch vector for the
// next; without (LAMMPS' setup passes re-evaluate without advancing the
// history), a zero increment, and a pair seen for the first time gets its
// branch vector (a zero first increment, as in a run).
BONDGRAN_INLINE void pair_kinematics(const PairInput &in, double dt, double *h, bool update,
                                     ContactGeometry &g)
{
  if (update) {
    shear_kinematics(in.d, &h[H_DPREV], g.n, g.ra, in.wa, g.rb, in.wb, dt, g.dus, g.twist);
    store_branch(h, in.d);
  } else {
    g.dus[0] = g.dus[1] = g.dus[2] = 0.0;
    g.twist = 0.0;
    if (h[H_DPREV] == 0.0 && h[H_DPREV + 1] == 0.0 && h[H_DPREV + 2] == 0.0) store_branch(h, in.d);
  }
}

// Geometry and kinematics of a pair in one step (pair_geometry(), then
// pair_kinematics()).
BONDGRAN_INLINE ContactGeometry contact_geometry(const PairInput &in, double dt, double *h,
                                                 bool update)
{
  ContactGeometry g;
  pair_geometry(in, g);
  pair_kinematics(in, dt, h, update, g);
  return g;
}

// What evaluate_pair() returns: the forces and any rupture (Result), and the
// pair's stiffnesses (for energy tallies).
struct PairResult : Result {
  double kn = 0.0, ks = 0.0;
};

// One pair in one step: its forces and history. c: the constants of the pair's
// types (a's first), g: its geometry in this step (contact_geometry()), h its
// history (H_SIZE doubles, from a's point of view), advanced only with update.
// An intact bond goes through its elastic fast path when it applies and through
// bond_law otherwise; an unbonded pair (never bonded or broken) is a frictional
// contact while closer than its reference distance and separates once it
// reaches it. The same forces, bit for bit, as the law without fast paths
// (tests/unit/law_oracles.h).
BONDGRAN_INLINE PairResult evaluate_pair(const PairConstants &c, const ContactGeometry &g,
                                         double *h, bool update)
{
  PairResult res;
  stiffness(c, g.Ra, g.Rb, g.inv_radsum, res.kn, res.ks);
  // (the pieces write the shear force through a pointer: a local array, so
  // that res itself can stay in registers)
  double fn, fs[3];
  if (h[H_FLAG] == FLAG_BONDED) {
    const double rmin = (g.Ra < g.Rb) ? g.Ra : g.Rb;
    const double r2 = rmin * rmin;
    if (!bond_elastic(res.kn, res.ks, c.pi_t * r2, c.pi_c * r2, c.tan_phib, h, g, update, fn, fs)) {
      // the rest (tension beyond the elastic range, damage, rupture): the full law
      static_cast<Result &>(res) = bond_law(make_params(c, g.Ra, g.Rb, g.inv_radsum), h, g, update);
      return res;
    }
  } else {
    const double dref = unbonded_reference(h, g.radsum);
    if (g.dist < dref) {
      fn = contact(res.kn, res.ks, c.tan_phir, h, dref, g, update, fs);
    } else {
      if (update) separate(h, g.dist, g.radsum);
      fn = fs[0] = fs[1] = fs[2] = 0.0;
    }
  }
  res.fn = fn;
  set_result_shear(res, fs);
  return res;
}

// ------------------------------------------------------------------ bonds
// Where a bond of reference distance d0 between particles of radius sum radsum
// reaches: it breaks in tension at d0 plus its rupture opening; the neighbour
// list keeps it up to that distance, but at most an opening of one radius sum
// (a bond that can stretch further is practically unbreakable; stretching it
// beyond the listed reach is reported as an error rather than given a cutoff
// that would make every pair a neighbour).
struct BondReach {
  double rupture = 0.0;    // distance of its tensile rupture
  double listed = 0.0;     // distance up to which the neighbour list keeps it
  bool capped() const { return listed < rupture; }
};

inline BondReach bond_reach(const PairParams &p, double d0, double radsum)
{
  const double open = (p.d_r > p.d_el) ? p.d_r : p.d_el;
  BondReach reach;
  reach.rupture = d0 + open;
  reach.listed = d0 + ((open < radsum) ? open : radsum);
  return reach;
}

// Whether a pair with history h may be bonded: never bonded (intact and broken
// bonds stay as they are).
inline bool can_create_bond(const double *h)
{
  return h[H_FLAG] == FLAG_NONE;
}

// A new bond at centre distance dist with branch vector d: its history (zero
// force; the reference distance is dist) and its reach.
inline BondReach create_bond(const PairParams &p, double *h, const double *d, double dist,
                             double radsum)
{
  h[H_FLAG] = FLAG_BONDED;
  h[H_D0] = dist;
  h[H_FS] = h[H_FS + 1] = h[H_FS + 2] = 0.0;
  h[H_UMAX] = 0.0;
  store_branch(h, d);
  return bond_reach(p, dist, radsum);
}

// An intact bond that has left the neighbour list (beyond its rupture opening
// between two evaluations) breaks in tension: h becomes a broken bond's, and the
// rupture record has no normal force and the shear force it last held, whose
// elastic energy is released.
inline Result lose_bond(const PairParams &p, double *h)
{
  Result r;
  r.broke = Break::TENSILE;
  const double *fs = &h[H_FS];
  r.fs_pre = std::sqrt(dot3(fs, fs));
  r.energy_pre = r.energy_released = elastic_energy(p, 0.0, fs);
  r.d0_pre = h[H_D0];
  h[H_FLAG] = FLAG_BROKEN;
  return r;
}

// -------------------------------------------------------------- time step
// Moment of inertia of a solid sphere, in units of m R^2 (fix nve/sphere).
constexpr double INERTIA_SPHERE = 0.4;

// Squares of the critical time step of a pair of masses ma, mb (doc/pair_bondgran.rst,
// "Time step"). Normal mode, the relative motion of the centres: m_eff/kn with
// m_eff = ma mb/(ma + mb).
inline double normal_mode_dt2(double kn, double ma, double mb)
{
  return ma * mb / (ma + mb) / kn;
}

// Shear-rotation mode: the tangential spring at the contact point moves both
// centres and turns both spheres (radii Ra, Rb) about their lever arms ra, rb:
// m_t/ks with 1/m_t = 1/ma + ra^2/Ia + 1/mb + rb^2/Ib.
inline double shear_mode_dt2(double ks, double ma, double Ra, double ra, double mb, double Rb,
                             double rb)
{
  const double inv_mt = 1.0 / ma + 1.0 / mb + ra * ra / (INERTIA_SPHERE * ma * Ra * Ra) +
      rb * rb / (INERTIA_SPHERE * mb * Rb * Rb);
  return 1.0 / (ks * inv_mt);
}

}    // namespace BondGran

#endif
