/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

// The bonded-particle contact law of pair_style bondgran, written as plain C++
// with no LAMMPS types so it can be unit-tested against analytic answers.
//
// Particles a and b, centre distance D, unit normal n pointing from b to a.
//   kn = 2 Ea Ra Eb Rb / (Ea Ra + Eb Rb)   (= 2 E Ra Rb / (Ra + Rb) for one material)
//   ks = the same with ratio*E,  A = pi min(Ra, Rb)^2
// Bonded pair (reference distance d0 = D at bond creation):
//   un = d0 - D (compression positive); Fn = kn un in compression and in tension
//   up to the opening d_el = t A / kn; with zeta > 0 the tensile force then falls
//   linearly to zero at d_r = d_el (1 + zeta); unloading/reloading in tension
//   follows the secant through the envelope point at the largest opening reached;
//   damage w = 1 - F_env(umax) / (t A) scales the cohesion. Opening beyond d_r
//   breaks the bond in tension.
//   Shear: Fs <- rot(Fs_old) - ks dUs; Fs_max = c A (1 - w) + Fn tan(phi_b);
//   |Fs| > Fs_max breaks the bond in shear.
// Broken bond (as YADE's JCFpm): the pair keeps the bond's reference distance:
//   while D < d0 it pushes with Fn = kn (d0 - D) (the same force as the intact
//   bond had: no jump at a shear rupture) and slides with |Fs| <= Fn tan(phi_r);
//   once it has separated beyond its reference (D >= d_ref) the force is zero,
//   the shear force is cleared and the reference becomes the distance reached,
//   d_ref = min(D, Ra + Rb), as for a contact that forms again at that distance.
// Never-bonded contact: acts while D < Ra + Rb with Fn = kn (Ra + Rb - D),
//   |Fs| <= Fn tan(phi_r); shear cleared on separation.
// Kinematics (shear_kinematics()): the tangential increment dUs of a step is the
//   change of the branch vector d = xa - xb since the pair's last evaluation,
//   projected on the contact plane, minus the spins' part (ra wa + rb wb) x n dt;
//   the stored shear force is carried to the new contact plane and turned with the
//   mean spin of the two particles about the normal (twist). Whatever moves the
//   atoms (time integration, fix deform remap, barostat dilation, displace_atoms)
//   is seen by the shear spring as by the normal one.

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
  H_FLAG = 0,    // NONE, BONDED or BROKEN (see below)
  H_D0 = 1,      // reference distance: of the bond; of a broken bond's normal force
  H_FS = 2,      // shear force on particle a (3 components: 2,3,4)
  H_UMAX = 5,    // largest tensile opening reached (softening bookkeeping)
  H_DPREV = 6,   // branch vector xa - xb at the last evaluation (3 components: 6,7,8);
                 // (0,0,0): none yet (a new pair), the first increment is zero
  H_SIZE = 9
};

constexpr double FLAG_NONE = 0.0;      // never bonded (or history cleared)
constexpr double FLAG_BONDED = 1.0;    // intact bond
constexpr double FLAG_BROKEN = 2.0;    // was bonded, bond broken

enum class Break : int { NONE = 0, TENSILE = 1, SHEAR = 2 };

// -------------------------------------------------------------- parameters
// Material of one particle side.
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
  double d_el = 0.0;            // elastic limit opening t*A/kn (< 0: not computed yet)
  double d_r = 0.0;             // rupture opening d_el*(1+zeta)
  double zeta = 0.0;            // softening factor
  bool can_bond = false;        // tensile or cohesion nonzero
};

constexpr double PI = 3.14159265358979323846;

inline double harmonic2(double a, double b) { return (a + b > 0.0) ? 2.0 * a * b / (a + b) : 0.0; }

// Pair parameters from the two sides' materials (each with its own radius).
// For one material on both sides this gives kn = 2 E Ra Rb/(Ra+Rb), ks = ratio kn.
// Strengths and angles: the minimum of the two sides.
inline void compute_limits(PairParams &p)
{
  p.d_el = (p.kn > 0.0) ? p.ft / p.kn : 0.0;
  p.d_r = p.d_el * (1.0 + p.zeta);
}

// With limits = false the tensile openings d_el, d_r are left for evaluate()
// to compute when a bond is actually in tension (saves a division per pair).
// kn and ks of a pair (what both bonds and contacts need)
inline void set_stiffness(PairParams &p, const Material &ma, double Ra, const Material &mb,
                          double Rb)
{
  p.kn = harmonic2(ma.E * Ra, mb.E * Rb);
  // one ratio on both sides (the usual case): ks = ratio kn exactly, no division
  p.ks = (ma.ratio == mb.ratio) ? ma.ratio * p.kn
                                : harmonic2(ma.ratio * ma.E * Ra, mb.ratio * mb.E * Rb);
}

inline PairParams make_params(const Material &ma, double Ra, const Material &mb, double Rb,
                              bool limits = true)
{
  PairParams p;
  set_stiffness(p, ma, Ra, mb, Rb);
  const double r = (Ra < Rb) ? Ra : Rb;
  p.A = PI * r * r;
  const double t = (ma.tensile < mb.tensile) ? ma.tensile : mb.tensile;
  const double c = (ma.cohesion < mb.cohesion) ? ma.cohesion : mb.cohesion;
  p.ft = t * p.A;
  p.fc = c * p.A;
  p.tan_phib = (ma.tan_phib < mb.tan_phib) ? ma.tan_phib : mb.tan_phib;
  p.tan_phir = (ma.tan_phir < mb.tan_phir) ? ma.tan_phir : mb.tan_phir;
  p.zeta = (ma.zeta < mb.zeta) ? ma.zeta : mb.zeta;
  if (limits)
    compute_limits(p);
  else
    p.d_el = -1.0;
  p.can_bond = (t > 0.0 || c > 0.0);
  return p;
}

// The radius-independent part of make_params for one pair of materials,
// combined once per pair of types (the pair style keeps a table of them), so
// that the per-pair parameters cost a few multiplications: no minima, and no
// division when both sides have the same modulus (kn = 2 E Ra Rb / (Ra + Rb)
// with the caller's 1/(Ra + Rb)).
struct PairMix {
  double Ea = 0.0, Eb = 0.0;             // moduli of side a and side b
  double ratio_a = 0.0, ratio_b = 0.0;   // ks/kn of each side
  double pi_t = 0.0, pi_c = 0.0;         // pi * min tensile, pi * min cohesion
  double tan_phib = 0.0, tan_phir = 0.0;
  double zeta = 0.0;
  double kcoef = 0.0, kscoef = 0.0;    // 2 E and 2 E ratio (when simple)
  bool one_E = false;        // Ea == Eb
  bool one_ratio = false;    // ratio_a == ratio_b
  bool simple = false;       // both: kn = 2 E Ra Rb/(Ra+Rb), ks = ratio kn
  bool can_bond = false;
};

inline PairMix mix_materials(const Material &ma, const Material &mb)
{
  PairMix m;
  m.Ea = ma.E;
  m.Eb = mb.E;
  m.ratio_a = ma.ratio;
  m.ratio_b = mb.ratio;
  const double t = (ma.tensile < mb.tensile) ? ma.tensile : mb.tensile;
  const double c = (ma.cohesion < mb.cohesion) ? ma.cohesion : mb.cohesion;
  m.pi_t = PI * t;
  m.pi_c = PI * c;
  m.tan_phib = (ma.tan_phib < mb.tan_phib) ? ma.tan_phib : mb.tan_phib;
  m.tan_phir = (ma.tan_phir < mb.tan_phir) ? ma.tan_phir : mb.tan_phir;
  m.zeta = (ma.zeta < mb.zeta) ? ma.zeta : mb.zeta;
  m.one_E = (ma.E == mb.E);
  m.one_ratio = (ma.ratio == mb.ratio);
  m.simple = m.one_E && m.one_ratio;
  m.kcoef = 2.0 * ma.E;
  m.kscoef = 2.0 * ma.E * ma.ratio;
  m.can_bond = (t > 0.0 || c > 0.0);
  return m;
}

// kn and ks from a type-pair mix; inv_radsum = 1/(Ra + Rb)
BONDGRAN_INLINE void stiffness(const PairMix &m, double Ra, double Rb, double inv_radsum,
                               double &kn, double &ks)
{
  if (m.simple) {
    const double rr = Ra * Rb * inv_radsum;
    kn = m.kcoef * rr;
    ks = m.kscoef * rr;
    return;
  }
  kn = m.one_E ? m.kcoef * Ra * Rb * inv_radsum : harmonic2(m.Ea * Ra, m.Eb * Rb);
  ks = m.one_ratio ? m.ratio_a * kn : harmonic2(m.ratio_a * m.Ea * Ra, m.ratio_b * m.Eb * Rb);
}

// make_params from a type-pair mix: the same values as make_params(ma, Ra, mb, Rb)
// up to the rounding of kn (the unit tests compare them).
BONDGRAN_INLINE PairParams make_params(const PairMix &m, double Ra, double Rb, double inv_radsum,
                                       bool limits = true)
{
  PairParams p;
  stiffness(m, Ra, Rb, inv_radsum, p.kn, p.ks);
  const double r = (Ra < Rb) ? Ra : Rb;
  const double r2 = r * r;
  p.A = PI * r2;
  p.ft = m.pi_t * r2;
  p.fc = m.pi_c * r2;
  p.tan_phib = m.tan_phib;
  p.tan_phir = m.tan_phir;
  p.zeta = m.zeta;
  if (limits)
    compute_limits(p);
  else
    p.d_el = -1.0;
  p.can_bond = m.can_bond;
  return p;
}

BONDGRAN_INLINE PairParams make_contact_params(const PairMix &m, double Ra, double Rb,
                                               double inv_radsum)
{
  PairParams p;
  stiffness(m, Ra, Rb, inv_radsum, p.kn, p.ks);
  p.tan_phir = m.tan_phir;
  return p;
}

// Only what an unbonded contact needs: kn, ks and tan_phir, the same values as
// make_params gives (the other fields stay zero). Saves the bond fields per contact.
inline PairParams make_contact_params(const Material &ma, double Ra, const Material &mb, double Rb)
{
  PairParams p;
  set_stiffness(p, ma, Ra, mb, Rb);
  p.tan_phir = (ma.tan_phir < mb.tan_phir) ? ma.tan_phir : mb.tan_phir;
  return p;
}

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

// -------------------------------------------------------------- evaluation
struct Result {
  double fn = 0.0;          // normal force on a along n (positive = repulsive)
  double fs[3] = {0, 0, 0}; // tangential force on a
  Break broke = Break::NONE;
  // values just before rupture (set when broke != NONE)
  double fn_pre = 0.0;      // normal force magnitude
  double fs_pre = 0.0;      // tangential force magnitude
  double energy_pre = 0.0;  // elastic energy Fn^2/(2kn) + Fs^2/(2ks)
  double energy_released = 0.0;  // energy_pre minus the elastic energy the pair keeps
  bool active = false;      // pair carries a history worth keeping
};

inline double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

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
inline void rotate_shear(double *fs, const double *n)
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
inline void twist_shear(double *fs, const double *n, double twist)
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
inline void shear_increment(double *fs, const double *n, double ks, const double *dus,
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
inline void store_branch(double *h, const double *d)
{
  h[H_DPREV] = d[0];
  h[H_DPREV + 1] = d[1];
  h[H_DPREV + 2] = d[2];
}

// History of a new bond at centre distance D0 with branch vector d (zero force).
inline void make_bond(double *h, const double *d, double d0)
{
  h[H_FLAG] = FLAG_BONDED;
  h[H_D0] = d0;
  h[H_FS] = h[H_FS + 1] = h[H_FS + 2] = 0.0;
  h[H_UMAX] = 0.0;
  store_branch(h, d);
}

// A pair that has separated beyond its reference: no force, the shear force and
// the branch vector cleared (its next contact starts anew); a broken bond takes
// the distance reached, at most Ra + Rb, as its reference.
inline void separate(double *h, double D, double radsum)
{
  h[H_FS] = h[H_FS + 1] = h[H_FS + 2] = 0.0;
  h[H_DPREV] = h[H_DPREV + 1] = h[H_DPREV + 2] = 0.0;
  if (h[H_FLAG] == FLAG_BROKEN) h[H_D0] = (D < radsum) ? D : radsum;
  else h[H_FLAG] = FLAG_NONE;
}

// Reference distance of an unbonded pair's normal force: that of the broken
// bond, Ra + Rb for a pair never bonded.
inline double unbonded_reference(const double *h, double radsum)
{
  return (h[H_FLAG] == FLAG_BROKEN) ? h[H_D0] : radsum;
}

inline void store_shear(double *h, const double *fs)
{
  h[H_FS] = fs[0];
  h[H_FS + 1] = fs[1];
  h[H_FS + 2] = fs[2];
}

inline void set_result_shear(Result &r, const double *fs)
{
  r.fs[0] = fs[0];
  r.fs[1] = fs[1];
  r.fs[2] = fs[2];
}

// Cap the shear force at magnitude fmax (fmax <= 0 clears it).
inline void cap_shear(double *fs, double fmax)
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

// Unbonded pair closer than its reference distance dref (unbonded_reference(),
// D < dref): Fn = kn (dref - D) along n, the shear force of the history rotated,
// incremented and capped at Fn tan(phi_r). Returns Fn; the shear force on a goes
// to fs. Only p.kn, p.ks and p.tan_phir are used (make_contact_params).
BONDGRAN_INLINE double contact(const PairParams &p, double *h, double D, double dref,
                               const double *n, const double *dus, double twist, bool update,
                               double *fs)
{
  fs[0] = h[H_FS];
  fs[1] = h[H_FS + 1];
  fs[2] = h[H_FS + 2];
  const double fn = p.kn * (dref - D);
  shear_increment(fs, n, p.ks, dus, twist);
  cap_shear(fs, fn * p.tan_phir);
  if (update) store_shear(h, fs);
  return fn;
}

// Intact bond with p's tensile limits computed wherever they are needed (in
// tension, or after a tensile excursion: umax > 0); see evaluate_bond().
BONDGRAN_INLINE Result bond_law(const PairParams &p, double *h, double D, double radsum,
                                const double *n, const double *dus, double twist, bool update)
{
  Result r;
  double fs[3] = {h[H_FS], h[H_FS + 1], h[H_FS + 2]};

  const double un = h[H_D0] - D;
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

  shear_increment(fs, n, p.ks, dus, twist);

  if (tensile_break) {
    r.broke = Break::TENSILE;
    r.fn_pre = std::fabs(fn);
    r.fs_pre = std::sqrt(dot3(fs, fs));
    r.energy_pre = elastic_energy(p, fn, fs);
    r.energy_released = r.energy_pre;
    if (update) {
      // forces reset to zero: the pair is beyond its reference (opening beyond
      // rupture), which becomes the distance reached
      h[H_FLAG] = FLAG_BROKEN;
      h[H_UMAX] = 0.0;
      separate(h, D, radsum);
    }
    r.active = true;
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
    r.active = true;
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
      if (closer) store_shear(h, fs);
      else separate(h, D, radsum);
    }
    return r;
  }

  r.fn = fn;
  set_result_shear(r, fs);
  r.active = true;
  if (update) {
    store_shear(h, fs);
    h[H_UMAX] = umax;
  }
  return r;
}

// The common case of an intact bond on its own, with the few parameters it
// needs: undamaged (umax = 0), in compression or in tension within the elastic
// range (kn u <= ft), not breaking in shear. Returns true with bond_law's
// normal force, shear force and history update (the same operations in the
// same order); returns false, with h unchanged, in every other case, which
// bond_law handles (the caller then evaluates it with the full parameters).
BONDGRAN_INLINE bool bond_elastic(double kn, double ks, double ft, double fc, double tan_phib,
                                  double *h, double D, const double *n, const double *dus,
                                  double twist, bool update, double &fn, double *fs)
{
  if (h[H_UMAX] > 0.0) return false;
  const double un = h[H_D0] - D;
  fn = kn * un;
  if (!(un >= 0.0 || -fn <= ft)) return false;    // beyond the elastic range (or NaN)
  fs[0] = h[H_FS];
  fs[1] = h[H_FS + 1];
  fs[2] = h[H_FS + 2];
  shear_increment(fs, n, ks, dus, twist);
  const double fsmax = fc + fn * tan_phib;
  if (fsmax < 0.0 || dot3(fs, fs) > fsmax * fsmax) return false;    // may break in shear
  if (update) store_shear(h, fs);
  return true;
}

// Whether bond_law needs the tensile limits for a bond at distance D: in
// tension, or after a tensile excursion.
BONDGRAN_INLINE bool bond_needs_limits(const double *h, double D)
{
  return D > h[H_D0] || h[H_UMAX] > 0.0;
}

// Intact bond (h[H_FLAG] == FLAG_BONDED): see evaluate(). A bond in compression
// that never opened (the usual case) needs no tensile limits; otherwise those
// that make_params(..., false) left out are computed here.
BONDGRAN_INLINE Result evaluate_bond(const PairParams &p, double *h, double D, double radsum,
                                     const double *n, const double *dus, bool update,
                                     double twist = 0.0)
{
  if (p.d_el < 0.0 && bond_needs_limits(h, D)) {
    PairParams pl = p;
    compute_limits(pl);
    return bond_law(pl, h, D, radsum, n, dus, twist, update);
  }
  return bond_law(p, h, D, radsum, n, dus, twist, update);
}

// Unbonded pair (never bonded or broken): see evaluate().
BONDGRAN_INLINE Result evaluate_unbonded(const PairParams &p, double *h, double D, double radsum,
                                         const double *n, const double *dus, bool update,
                                         double twist = 0.0)
{
  Result r;
  const double dref = unbonded_reference(h, radsum);
  // frictional contact while closer than the reference distance
  if (D >= dref) {
    // a broken pair is remembered while it stays in the neighbour list
    if (update) separate(h, D, radsum);
    r.active = (h[H_FLAG] == FLAG_BROKEN);
    return r;
  }
  double fs[3];
  r.fn = contact(p, h, D, dref, n, dus, twist, update, fs);
  set_result_shear(r, fs);
  r.active = true;
  return r;
}

// Evaluate one pair.
//   h      history (H_SIZE doubles) of the pair, from a's point of view; updated
//          only when update is true (LAMMPS' setup passes re-evaluate without
//          advancing the history)
//   D      centre distance, radsum = Ra + Rb
//   n      unit normal from b to a
//   dus    tangential relative displacement increment of a w.r.t. b at the
//          contact point during this step, in the contact plane, and twist the
//          turn of the contact frame about n (shear_kinematics())
// Returns forces on a (b gets the opposite) and any rupture. The branch vector
// slots (H_DPREV) are the caller's (shear_kinematics, store_branch).
BONDGRAN_INLINE Result evaluate(const PairParams &p, double *h, double D, double radsum,
                                const double *n, const double *dus, bool update,
                                double twist = 0.0)
{
  if (h[H_FLAG] == FLAG_BONDED) return evaluate_bond(p, h, D, radsum, n, dus, update, twist);
  return evaluate_unbonded(p, h, D, radsum, n, dus, update, twist);
}

// Largest distance at which an intact bond of reference distance d0 can exist.
// Distance up to which the neighbour list keeps a bond of reference distance
// d0 for particles of radius sum radsum: its rupture length, but at most an
// opening of one radius sum (a bond that can stretch further is practically
// unbreakable; stretching it beyond this reach is reported as an error rather
// than given a cutoff that would make every pair a neighbour).
inline double bond_reach(const PairParams &p, double d0, double radsum)
{
  const double open = (p.d_r > p.d_el) ? p.d_r : p.d_el;
  return d0 + ((open < radsum) ? open : radsum);
}

inline double max_bond_distance(const PairParams &p, double d0)
{
  return d0 + ((p.d_r > p.d_el) ? p.d_r : p.d_el);
}

// Elastic stiffness of the pair for time-step estimates.
inline double critical_dt(double kn, double ma, double mb)
{
  if (kn <= 0.0) return 0.0;
  const double meff = ma * mb / (ma + mb);
  return std::sqrt(meff / kn);
}

}    // namespace BondGran

#endif
