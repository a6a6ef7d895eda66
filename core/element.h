#pragma once
// One three-element rheological element between nodes i and j (paper eq. 7-8, worked out in
// shared/notes/model.md). Internal state: the Voigt stretch s = R1 - L1 (m). With L = |z_j - z_i|,
// e = (z_j - z_i)/L and Ldot = e . (v_j - v_i):
//   ds/dt = (c2 Ldot - k1 s) / (c1 + c2)
//   T     = (c1 c2 Ldot + c2 k1 s) / (c1 + c2)        tension, N, > 0 when stretched
// A stretched element pulls i towards j: force +T e on i, -T e on j. Where the junction sits
// (the split L1 + L2 of the rest length) does not enter the dynamics, so only s is stored.
#include "core/material.h"

#include <Eigen/Core>
#include <cmath>

namespace rheo {

/// Geometry and rates of one element at a given state.
struct ElementKinematics {
  Eigen::Vector2d e;    // unit vector i -> j
  double length = 0.0;  // m
  double rate = 0.0;    // m/s, dL/dt
  Eigen::Vector2d w;    // m/s, v_j - v_i
};

inline ElementKinematics elementKinematics(const Eigen::Vector2d& zi, const Eigen::Vector2d& zj,
                                           const Eigen::Vector2d& vi, const Eigen::Vector2d& vj) {
  ElementKinematics k;
  const Eigen::Vector2d d = zj - zi;
  k.length = d.norm();
  k.e = d / k.length;
  k.w = vj - vi;
  k.rate = k.e.dot(k.w);
  return k;
}

/// Tension T, N, from the material's viscous() and elastic() coefficients (N s/m, N/m), the stretch rate
/// (m/s) and the internal stretch s (m). Loops over elements take the coefficients once: each is a division.
inline double elementTension(double viscous, double elastic, double rate, double s) {
  return viscous * rate + elastic * s;
}
inline double elementTension(const Material& m, double rate, double s) {
  return elementTension(m.viscous(), m.elastic(), rate, s);
}

/// ds/dt, m/s.
inline double elementStretchRate(const Material& m, double rate, double s) {
  return (m.c2 * rate - m.k1 * s) / (m.c1 + m.c2);
}

/// Partial derivatives of the force on node i, f_i = T e, and of ds/dt with respect to
/// d = z_j - z_i, w = v_j - v_i and s (forces on j are the negatives; derivatives with respect to
/// z_i, v_i are the negatives of those with respect to d, w).
struct ElementJacobian {
  Eigen::Matrix2d dF_dd;     // N/m
  Eigen::Matrix2d dF_dw;     // N s/m
  Eigen::Vector2d dF_ds;     // N/m
  Eigen::RowVector2d dS_dd;  // 1/s
  Eigen::RowVector2d dS_dw;  // dimensionless
  double dS_ds = 0.0;        // 1/s
};

inline ElementJacobian elementJacobian(const Material& m, const ElementKinematics& k, double s) {
  ElementJacobian J;
  const double a = m.viscous();
  const double T = elementTension(m, k.rate, s);
  const Eigen::Matrix2d P = Eigen::Matrix2d::Identity() - k.e * k.e.transpose();  // projector normal to e
  const Eigen::RowVector2d dRate_dd = (P * k.w).transpose() / k.length;
  J.dF_dd = a * k.e * dRate_dd + (T / k.length) * P;
  J.dF_dw = a * k.e * k.e.transpose();
  J.dF_ds = m.elastic() * k.e;
  const double g = m.c2 / (m.c1 + m.c2);
  J.dS_dd = g * dRate_dd;
  J.dS_dw = g * k.e.transpose();
  J.dS_ds = -m.k1 / (m.c1 + m.c2);
  return J;
}

}  // namespace rheo
