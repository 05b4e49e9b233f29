/* -*- c++ -*- ----------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only
------------------------------------------------------------------------- */

// The sphere-wall contact law of fix wall/bondgran, written as plain C++ with
// no LAMMPS types so it can be unit-tested against analytic answers.
//
// A wall is a plane whose normal is a coordinate axis. n is the unit normal
// pointing into the domain (axis a, sign s = +1 for a lower wall, -1 for an
// upper wall); d = s (x_a - wall position) is the signed distance of a sphere
// centre from the plane (positive on the domain side). A sphere of radius R
// touches the wall while d < R, with overlap delta = R - d:
//   normal:     Fn = kn delta along n (elastic, no cohesion, no viscosity)
//   tangential: a Hookean spring on the tangential displacement u_t of the
//               contact point, u_t += v_t dt with v_t the tangential velocity of
//               the contact point c = x - R n (v_c = v - R omega x n),
//               F_t = -kt u_t, limited to |F_t| <= mu Fn (Coulomb); while it
//               slides, u_t is scaled back so that |kt u_t| = mu Fn
//   torque:     (c - x) x F_t = -R n x F_t
// The walls only translate along their own normals, so a wall's velocity has
// no tangential part and does not enter v_t. With mu = 0 or kt = 0 the contact
// is frictionless and needs no history. This is the Hookean wall of LAMMPS's
// fix wall/gran hooke/history with zero damping (the same forces to round-off).

#ifndef BONDGRAN_WALL_LAW_H
#define BONDGRAN_WALL_LAW_H

#include <cmath>

namespace BondGran {

struct WallParams {
  double kn = 0.0;    // normal stiffness [force/distance]
  double kt = 0.0;    // tangential stiffness [force/distance]
  double mu = 0.0;    // friction coefficient
  bool frictional() const { return kt > 0.0 && mu > 0.0; }
};

// Normal force magnitude kn max(R - d, 0): zero when the sphere does not touch.
// Written without a branch for the frictionless faces, which in a thin slot
// touch about half of the spheres (a branch there is mispredicted).
inline double wall_normal_force(double kn, double R, double d)
{
  const double overlap = R - d;
  return kn * (overlap > 0.0 ? overlap : 0.0);
}

// Force and torque of one wall on one touching sphere (the caller checks
// d < R). axis 0..2 and sign +-1 give the wall normal n. v, omega: velocity and
// angular velocity of the sphere. u: the tangential displacement (3 values,
// the contact's history) for a frictional wall, nullptr for a frictionless one.
// update = false evaluates the force of the stored displacement without adding
// the increment (LAMMPS setup). f and t are incremented; returns Fn.
inline double wall_contact(const WallParams &p, int axis, double sign, double R, double d,
                           const double *v, const double *omega, double *u, double dt, bool update,
                           double *f, double *t)
{
  const double fn = wall_normal_force(p.kn, R, d);
  f[axis] += sign * fn;
  if (!u) return fn;

  // the two tangential axes b, c with (a, b, c) cyclic, n = sign e_a
  const int b = (axis + 1) % 3;
  const int c = (axis + 2) % 3;
  if (update) {
    // omega x n = sign (omega x e_a): its b component is sign omega_c,
    // its c component is -sign omega_b
    const double vtb = v[b] - R * sign * omega[c];
    const double vtc = v[c] + R * sign * omega[b];
    u[b] += vtb * dt;
    u[c] += vtc * dt;
    u[axis] = 0.0;
  }
  double ftb = -p.kt * u[b];
  double ftc = -p.kt * u[c];
  const double ft2 = ftb * ftb + ftc * ftc;
  const double ftmax = p.mu * fn;
  if (ft2 > ftmax * ftmax) {
    const double scale = ftmax / std::sqrt(ft2);
    u[b] *= scale;
    u[c] *= scale;
    ftb *= scale;
    ftc *= scale;
  }
  f[b] += ftb;
  f[c] += ftc;
  // t = -R n x F_t with n = sign e_a: (e_a x F_t)_b = -F_c, (e_a x F_t)_c = F_b
  t[b] += R * sign * ftc;
  t[c] -= R * sign * ftb;
  return fn;
}

}    // namespace BondGran

#endif
