// BONDGRAN - reference versions of the law for its unit tests (not used by the
// pair style): the pair parameters computed straight from the two sides'
// Materials (the pair style takes them from its per-type-pair PairConstants),
// and the law without its fast paths (bond_law for every intact bond), which
// evaluate_pair() must reproduce bit for bit.
// SPDX-License-Identifier: GPL-2.0-only
#ifndef BONDGRAN_LAW_ORACLES_H
#define BONDGRAN_LAW_ORACLES_H

#include "bondgran_law.h"

namespace BondGran {

// kn and ks from the two sides' materials: the harmonic means of E R (and ratio E R)
inline void set_stiffness(PairParams &p, const Material &ma, double Ra, const Material &mb,
                          double Rb)
{
  p.kn = harmonic2(ma.E * Ra, mb.E * Rb);
  // one ratio on both sides: ks = ratio kn exactly
  p.ks = (ma.ratio == mb.ratio) ? ma.ratio * p.kn
                                : harmonic2(ma.ratio * ma.E * Ra, mb.ratio * mb.E * Rb);
}

// The pair parameters from the two sides' materials, each with its own radius.
// For one material on both sides kn = 2 E Ra Rb/(Ra+Rb), ks = ratio kn.
// Strengths and angles: the minimum of the two sides.
inline PairParams make_params(const Material &ma, double Ra, const Material &mb, double Rb)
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
  compute_limits(p);
  p.can_bond = (t > 0.0 || c > 0.0);
  return p;
}

// The geometry the law's pieces need, from the flat arguments of the tests.
inline ContactGeometry geometry(double dist, double radsum, const double *n, const double *dus,
                                double twist)
{
  ContactGeometry g{};
  g.dist = dist;
  g.radsum = radsum;
  for (int k = 0; k < 3; k++) {
    g.n[k] = n[k];
    g.dus[k] = dus[k];
  }
  g.twist = twist;
  return g;
}

// Unbonded pair (never bonded or broken): a frictional contact while closer
// than its reference distance; beyond it, separated.
inline Result evaluate_unbonded(const PairParams &p, double *h, double dist, double radsum,
                                const double *n, const double *dus, bool update, double twist = 0.0)
{
  Result r;
  const double dref = unbonded_reference(h, radsum);
  if (dist >= dref) {
    if (update) separate(h, dist, radsum);
    return r;
  }
  double fs[3];
  r.fn =
      contact(p.kn, p.ks, p.tan_phir, h, dref, geometry(dist, radsum, n, dus, twist), update, fs);
  set_result_shear(r, fs);
  return r;
}

// The law without fast paths: one pair with history h at centre distance dist
// (radsum = Ra + Rb), unit normal n from b to a, tangential increment dus and
// twist (shear_kinematics()); the history advanced only with update. The branch
// vector slots (H_DPREV) are the caller's.
inline Result evaluate(const PairParams &p, double *h, double dist, double radsum, const double *n,
                       const double *dus, bool update, double twist = 0.0)
{
  if (h[H_FLAG] == FLAG_BONDED)
    return bond_law(p, h, geometry(dist, radsum, n, dus, twist), update);
  return evaluate_unbonded(p, h, dist, radsum, n, dus, update, twist);
}

}    // namespace BondGran

#endif
