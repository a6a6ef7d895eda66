#include "core/coupled_dynamics.h"

#include "core/controller.h"
#include "core/element.h"
#include "core/smallest_eigenvalue.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace rheo {
namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

Vec2 at(const double* a, int node) { return Vec2(a[2 * node], a[2 * node + 1]); }

// Direction of element e as seen from node n: +1 when n is its first node (force +T e on n).
int sideOf(const std::array<int, 2>& element, int node) { return element[0] == node ? +1 : -1; }

// A smooth |x| >= |x| for the robust bound: a kink in rho is amplified by the boundary layer's high
// gain rho^2 / lambda into a kink of the held node's acceleration, which stalls the BDF step control.
// The rate's scale is above the speeds of the final approach: at 1e-6 m/s the element rates of Task 2's
// final approach (about 1e-6 m/s) sat inside the bend each time they crossed zero, and its robust runs
// were erratic (docs/paper-reproduction.md, Task 2).
constexpr double kRateSmoothing = 1e-5;     // m/s
constexpr double kStretchSmoothing = 1e-9;  // m
double smoothAbs(double x, double eps) { return std::sqrt(x * x + eps * eps); }
double smoothSign(double x, double eps) { return x / std::sqrt(x * x + eps * eps); }

// The mass part of rho's bounds (see rhoBound), shared by the right-hand side and the Jacobian:
//   denom  = lambda_min(Lambda) + (1 - eps_m) m_hat, kg;  delta2 = eps_m m_hat / denom.
struct MassBound {
  double denom;
  double delta2;
};
MassBound massBound(const Mat2& lambdaCart, double modelNodeMass, double massUncertainty) {
  const double denom = smallestEigenvalue(lambdaCart) + (1.0 - massUncertainty) * modelNodeMass;
  return {denom, massUncertainty * modelNodeMass / denom};
}

}  // namespace

CoupledDynamics::CoupledDynamics(DynamicsModel model) : m_(std::move(model)) {
  N_ = m_.mesh.nodeCount();
  NE_ = m_.mesh.elementCount();
  heldOfNode_.assign(N_, -1);
  for (size_t c = 0; c < m_.held.size(); ++c) {
    HeldNode& h = m_.held[c];
    heldOfNode_[h.node] = static_cast<int>(c);
    h.elements.clear();
    for (int e = 0; e < NE_; ++e)
      if (m_.mesh.elements[e][0] == h.node || m_.mesh.elements[e][1] == h.node) h.elements.push_back(e);
  }
  observerOfElement_.assign(NE_, -1);
  if (m_.hasObserver()) {
    for (const HeldNode& h : m_.held)
      for (int e : h.elements)
        if (observerOfElement_[e] < 0) {
          observerOfElement_[e] = static_cast<int>(observedElement_.size());
          observedElement_.push_back(e);
        }
  }
  NO_ = static_cast<int>(observedElement_.size());
  size_ = 4 * N_ + NE_ + NO_;
  const LyapunovBlock P = solveLyapunovBlock(m_.kp, m_.kd, m_.robust.qPosition, m_.robust.qVelocity);
  p12_ = P.p12;
  p22_ = P.p22;
  force_.assign(2 * N_, 0.0);
}

Eigen::VectorXd CoupledDynamics::restState() const {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(size_);
  for (int n = 0; n < N_; ++n) y.segment<2>(2 * n) = m_.mesh.nodes[n];
  return y;
}

std::vector<double> CoupledDynamics::tensions(const double* y) const {
  std::vector<double> T(NE_);
  for (int e = 0; e < NE_; ++e) {
    const auto [i, j] = m_.mesh.elements[e];
    const auto k = elementKinematics(at(y, i), at(y, j), at(y + 2 * N_, i), at(y + 2 * N_, j));
    T[e] = elementTension(m_.plant, k.rate, y[4 * N_ + e]);
  }
  return T;
}

double CoupledDynamics::rhoBound(const double* y, int c, const Mat2& lambdaCart, const Vec2& p,
                                 const Vec2& pd) const {
  const Vec2 e = p - m_.held[c].target;
  const Vec2& edot = pd;
  // rho of eq. 36 from bounds the controller can evaluate with its model alone:
  //   delta2 = |(Lambda + m)^-1 (m_hat - m)| <= eps_m m_hat / (lambda_min(Lambda) + (1 - eps_m) m_hat)
  //   delta1 = delta2 |[Kp Kd]|
  //   delta3 = |(Lambda + m)^-1 dF_int| <= floor + eps_T sum_e (|a_hat Ldot| + |b_hat s_hat|) / (same
  //   denominator)
  const RobustSpec& r = m_.robust;
  const auto [denom, delta2] = massBound(lambdaCart, m_.model.nodeMass, r.massUncertainty);
  const double delta1 = delta2 * std::hypot(m_.kp, m_.kd);
  double tensionBound = 0.0;
  const double* s = y + 4 * N_;
  const double* sh = y + 4 * N_ + NE_;
  const int held = m_.held[c].node;
  for (int el : m_.held[c].elements) {
    const auto [i, j] = m_.mesh.elements[el];
    const auto k = elementKinematics(i == held ? p : at(y, i), j == held ? p : at(y, j),
                                     i == held ? pd : at(y + 2 * N_, i), j == held ? pd : at(y + 2 * N_, j));
    const double sHat = NO_ > 0 ? sh[observerOfElement_[el]] : s[el];
    tensionBound += m_.model.viscous() * smoothAbs(k.rate, kRateSmoothing) +
                    m_.model.elastic() * smoothAbs(sHat, kStretchSmoothing);
  }
  const double delta3 = r.disturbanceFloor + r.tensionUncertainty * tensionBound / denom;
  // |e~| made smooth at 0 too (1e-6, in m and m/s): it raises rho by at most delta1 1e-6 / (1 - delta2),
  // below 4e-4 m/s^2 at kp = 500 1/s^2, kd = 50 1/s and a mass uncertainty of 30 %.
  constexpr double kErrorSmoothing = 1e-6;
  const double errorNorm =
      std::sqrt(e.squaredNorm() + edot.squaredNorm() + kErrorSmoothing * kErrorSmoothing);
  return (delta1 * errorNorm + delta3) / (1.0 - delta2);
}

int CoupledDynamics::rhs(const double* y, double* ydot, std::vector<ContactReading>* readings) const {
  const double* x = y;
  const double* v = y + 2 * N_;
  const double* s = y + 4 * N_;
  const double* sh = y + 4 * N_ + NE_;
  double* vdot = ydot + 2 * N_;
  double* sdot = ydot + 4 * N_;
  double* shdot = ydot + 4 * N_ + NE_;

  std::fill(force_.begin(), force_.end(), 0.0);
  // elementTension()'s coefficients once: the stores into force_ (which might alias the material, for all
  // the compiler knows) would otherwise make the loop divide for them at every element.
  const double viscous = m_.plant.viscous(), elastic = m_.plant.elastic();
  for (int e = 0; e < NE_; ++e) {
    const auto [i, j] = m_.mesh.elements[e];
    const auto k = elementKinematics(at(x, i), at(x, j), at(v, i), at(v, j));
    if (!(k.length > 0.0) || !std::isfinite(k.rate)) return -1;  // collapsed or non-finite: unrecoverable
    const double T = elementTension(viscous, elastic, k.rate, s[e]);
    sdot[e] = elementStretchRate(m_.plant, k.rate, s[e]);
    force_[2 * i] += T * k.e.x();
    force_[2 * i + 1] += T * k.e.y();
    force_[2 * j] -= T * k.e.x();
    force_[2 * j + 1] -= T * k.e.y();
  }
  for (int o = 0; o < NO_; ++o) {
    const auto [i, j] = m_.mesh.elements[observedElement_[o]];
    const auto k = elementKinematics(at(x, i), at(x, j), at(v, i), at(v, j));
    shdot[o] = elementStretchRate(m_.model, k.rate, sh[o]);
  }
  for (int n = 0; n < 2 * N_; ++n) ydot[n] = v[n];
  const double invMass = 1.0 / m_.plant.nodeMass;
  for (int n = 0; n < N_; ++n) {
    if (heldOfNode_[n] >= 0) continue;
    vdot[2 * n] = force_[2 * n] * invMass;
    vdot[2 * n + 1] = force_[2 * n + 1] * invMass;
  }
  if (readings) readings->resize(m_.held.size());

  for (size_t c = 0; c < m_.held.size(); ++c) {
    const int node = m_.held[c].node;
    Vec2 pdd;
    if (!heldAcceleration(y, static_cast<int>(c), at(x, node), at(v, node), &pdd,
                          readings ? &(*readings)[c] : nullptr)) {
      lastFailedContact_ = static_cast<int>(c);
      return 1;
    }
    vdot[2 * node] = pdd.x();
    vdot[2 * node + 1] = pdd.y();
  }
  return 0;
}

template <class State>
Vec2 CoupledDynamics::heldInternalForceOf(const State& state, int c) const {
  const HeldNode& h = m_.held[c];
  const double viscous = m_.plant.viscous(), elastic = m_.plant.elastic();  // elementTension()'s terms
  Vec2 force = Vec2::Zero();
  for (int el : h.elements) {
    const auto [i, j] = m_.mesh.elements[el];
    const auto k =
        elementKinematics(state.position(i), state.position(j), state.velocity(i), state.velocity(j));
    const double T = elementTension(viscous, elastic, k.rate, state.stretch(el));
    force += (i == h.node ? 1.0 : -1.0) * T * k.e;
  }
  return force;
}

namespace {

// The state as one array in the layout of coupled_dynamics.h.
struct StateArray {
  const double* y;
  int N;
  Vec2 position(int n) const { return at(y, n); }
  Vec2 velocity(int n) const { return at(y + 2 * N, n); }
  double stretch(int e) const { return y[4 * N + e]; }
};

// Some of its components in another order: component i at values[row[i]], y next to x.
struct StateRows {
  const double* values;
  const int* row;
  int N;
  Vec2 position(int n) const { return Eigen::Map<const Vec2>(values + row[2 * n]); }
  Vec2 velocity(int n) const { return Eigen::Map<const Vec2>(values + row[2 * N + 2 * n]); }
  double stretch(int e) const { return values[row[4 * N + e]]; }
};

}  // namespace

Vec2 CoupledDynamics::heldInternalForce(const double* y, int c) const {
  return heldInternalForceOf(StateArray{y, N_}, c);
}

Vec2 CoupledDynamics::heldInternalForce(const double* values, const int* row, int c) const {
  return heldInternalForceOf(StateRows{values, row, N_}, c);
}

std::vector<int> CoupledDynamics::heldInternalForceInputs() const {
  std::vector<int> inputs;
  for (const HeldNode& h : m_.held)
    for (int el : h.elements) {
      for (int node : m_.mesh.elements[el])
        for (int offset : {0, 2 * N_})
          inputs.insert(inputs.end(), {offset + 2 * node, offset + 2 * node + 1});
      inputs.push_back(4 * N_ + el);
    }
  std::sort(inputs.begin(), inputs.end());
  inputs.erase(std::unique(inputs.begin(), inputs.end()), inputs.end());
  return inputs;
}

bool CoupledDynamics::contactReadings(const double* y, std::vector<ContactReading>& readings) const {
  readings.resize(m_.held.size());
  for (size_t c = 0; c < m_.held.size(); ++c) {
    const int node = m_.held[c].node;
    Vec2 pdd;
    if (!heldAcceleration(y, static_cast<int>(c), at(y, node), at(y + 2 * N_, node), &pdd, &readings[c]))
      return false;
  }
  return true;
}

bool CoupledDynamics::heldAcceleration(const double* y, int c, const Vec2& p, const Vec2& pd, Vec2* pdd,
                                       ContactReading* reading) const {
  const double* x = y;
  const double* v = y + 2 * N_;
  const double* s = y + 4 * N_;
  const double* sh = y + 4 * N_ + NE_;
  const HeldNode& h = m_.held[c];
  const TwoLinkArm& arm = m_.arms[c];
  // The arm's terms straight from the tip position (no angles needed): J, M and C once for both the
  // controller and the plant.
  const auto terms = arm.termsAt(p);
  if (!terms || !(std::abs(terms->J.determinant()) >= 1e-12)) return false;  // NaN terms too
  const Mat2& J = terms->J;
  const Vec2 qd = J.inverse() * pd;

  // The model's internal force on the held node, and the plant-minus-model mismatch formed element
  // by element: with an exact model the mismatch is exactly zero, not a difference of two sums.
  Vec2 modelForce = Vec2::Zero();
  Vec2 mismatch = Vec2::Zero();
  for (int el : h.elements) {
    const auto& pair = m_.mesh.elements[el];
    const bool first = pair[0] == h.node;
    const Vec2 zi = first ? p : at(x, pair[0]), zj = first ? at(x, pair[1]) : p;
    const Vec2 vi = first ? pd : at(v, pair[0]), vj = first ? at(v, pair[1]) : pd;
    const auto k = elementKinematics(zi, zj, vi, vj);
    const double sHat = NO_ > 0 ? sh[observerOfElement_[el]] : s[el];
    const double Tmodel = elementTension(m_.model, k.rate, sHat);
    const double Tplant = elementTension(m_.plant, k.rate, s[el]);
    const double side = first ? 1.0 : -1.0;
    modelForce += side * Tmodel * k.e;
    mismatch += side * (Tplant - Tmodel) * k.e;
  }

  const Vec2 err = p - h.target;
  Vec2 aRef = -m_.kp * err - m_.kd * pd;  // pdd_d = pd_d = 0: the targets are fixed
  Vec2 dv = Vec2::Zero();
  if (m_.robust.enabled) {
    const Mat2 lambdaCart = cartesianInertia(*terms);
    const double rho = rhoBound(y, c, lambdaCart, p, pd);
    dv = robustCorrection(p12_ * err + p22_ * pd, rho, m_.robust.lambda);
    aRef += dv;
  }
  // tau = tau0 - J^T F_hat; the plant adds J^T F = J^T (F_hat + mismatch).
  const Vec2 tau0 = computedTorque(arm, *terms, qd, aRef, m_.model.nodeMass, Vec2::Zero());
  *pdd = heldNodeAcceleration(arm, *terms, qd, tau0, m_.plant.nodeMass, mismatch);
  if (reading) {
    reading->position = p;
    reading->force = m_.plant.nodeMass * *pdd - (modelForce + mismatch);
    const auto q = arm.inverseKinematics(p);  // reachable: termsAt() said so
    reading->q = q ? *q : Vec2::Zero();
    reading->qd = qd;
    reading->torque = tau0 - J.transpose() * modelForce;
    reading->robust = dv;
  }
  return true;
}

int CoupledDynamics::jacobian(const double* y, SparseMatrix& Jout) const {
  const double* x = y;
  const double* v = y + 2 * N_;
  const double* s = y + 4 * N_;
  const double* sh = y + 4 * N_ + NE_;
  const int vo = 2 * N_, so = 4 * N_, oo = 4 * N_ + NE_;
  std::vector<Eigen::Triplet<double, std::int64_t>>& t = jacobianEntries_;
  t.clear();
  auto block = [&t](int row, int col, const Mat2& B) {
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) t.emplace_back(row + a, col + b, B(a, b));
  };
  auto column = [&t](int row, int col, const Vec2& b) {
    t.emplace_back(row, col, b.x());
    t.emplace_back(row + 1, col, b.y());
  };
  auto rowVec = [&t](int row, int col, const Eigen::RowVector2d& r) {
    t.emplace_back(row, col, r.x());
    t.emplace_back(row, col + 1, r.y());
  };

  // The row of one internal state (plant s or observer s_hat) of the element between i and j.
  auto stretchRow = [&](int row, int i, int j, const ElementJacobian& je) {
    rowVec(row, 2 * i, -je.dS_dd);
    rowVec(row, 2 * j, je.dS_dd);
    rowVec(row, vo + 2 * i, -je.dS_dw);
    rowVec(row, vo + 2 * j, je.dS_dw);
    t.emplace_back(row, row, je.dS_ds);
  };

  for (int n = 0; n < 2 * N_; ++n) t.emplace_back(n, vo + n, 1.0);  // xdot = v
  // A stored (possibly zero) diagonal everywhere: CVODE forms I - gamma J in place, and a diagonal
  // missing from the pattern sends SUNMatScaleAddI_Sparse down a slow reallocating path every setup.
  for (int n = 0; n < size_; ++n) t.emplace_back(n, n, 0.0);

  const double invMass = 1.0 / m_.plant.nodeMass;
  for (int e = 0; e < NE_; ++e) {
    const auto [i, j] = m_.mesh.elements[e];
    const auto k = elementKinematics(at(x, i), at(x, j), at(v, i), at(v, j));
    const ElementJacobian je = elementJacobian(m_.plant, k, s[e]);
    stretchRow(so + e, i, j, je);
    for (int side = 0; side < 2; ++side) {
      const int n = side == 0 ? i : j;
      if (heldOfNode_[n] >= 0) continue;  // held nodes' rows are written below
      const double sign = (side == 0 ? 1.0 : -1.0) * invMass;
      const int row = vo + 2 * n;
      block(row, 2 * j, sign * je.dF_dd);
      block(row, 2 * i, -sign * je.dF_dd);
      block(row, vo + 2 * j, sign * je.dF_dw);
      block(row, vo + 2 * i, -sign * je.dF_dw);
      column(row, so + e, sign * je.dF_ds);
    }
  }
  for (int o = 0; o < NO_; ++o) {
    const int e = observedElement_[o];
    const auto [i, j] = m_.mesh.elements[e];
    const auto k = elementKinematics(at(x, i), at(x, j), at(v, i), at(v, j));
    const ElementJacobian je = elementJacobian(m_.model, k, sh[o]);
    stretchRow(oo + o, i, j, je);
  }

  // Held nodes: pdd = G^-1 [(Lambda + m_hat) a_ref + dF], G = Lambda + m (see controller.h). The
  // columns of the node's own position and velocity, through which the arm's inertia, the gains and
  // the robust term enter, are central differences of heldAcceleration(); the neighbours' columns
  // are analytic (they enter only through the mismatch force and the robust bound rho).
  for (size_t c = 0; c < m_.held.size(); ++c) {
    const HeldNode& h = m_.held[c];
    const TwoLinkArm& arm = m_.arms[c];
    const Vec2 p = at(x, h.node);
    const Vec2 pd = at(v, h.node);
    const auto terms = arm.termsAt(p);
    if (!terms) {
      lastFailedContact_ = static_cast<int>(c);
      return 1;
    }
    const int row = vo + 2 * h.node;
    Mat2 dP, dV;
    for (int k = 0; k < 2; ++k) {
      constexpr double hp = 1e-8, hv = 1e-6;  // m, m/s
      const Vec2 ep = hp * Vec2::Unit(k), ev = hv * Vec2::Unit(k);
      Vec2 ap, am, bp, bm;
      if (!heldAcceleration(y, static_cast<int>(c), p + ep, pd, &ap, nullptr) ||
          !heldAcceleration(y, static_cast<int>(c), p - ep, pd, &am, nullptr) ||
          !heldAcceleration(y, static_cast<int>(c), p, pd + ev, &bp, nullptr) ||
          !heldAcceleration(y, static_cast<int>(c), p, pd - ev, &bm, nullptr)) {
        lastFailedContact_ = static_cast<int>(c);
        return 1;
      }
      dP.col(k) = (ap - am) / (2 * hp);
      dV.col(k) = (bp - bm) / (2 * hv);
    }
    block(row, 2 * h.node, dP);
    block(row, vo + 2 * h.node, dV);

    const Mat2 lambdaCart = cartesianInertia(*terms);
    const Mat2 Ginv = (lambdaCart + m_.plant.nodeMass * Mat2::Identity()).inverse();
    const Mat2 gain = Ginv * (lambdaCart + m_.model.nodeMass * Mat2::Identity());
    // Robust loop: d pdd / d rho and the parts of d rho / d y that come from the neighbours.
    Vec2 dPdd_dRho = Vec2::Zero();
    double rhoScale = 0.0;  // d rho / d (a_hat |Ldot| + b_hat |s_hat|)
    if (m_.robust.enabled) {
      const Vec2 err = p - h.target;
      const double rho = rhoBound(y, static_cast<int>(c), lambdaCart, p, pd);
      const Vec2 w = p12_ * err + p22_ * pd;
      const double norm = robustCorrectionNorm(w);
      const double den = rho * norm + m_.robust.lambda;
      dPdd_dRho = gain * (-w * rho * (rho * norm + 2 * m_.robust.lambda) / (den * den));
      const auto [denom, delta2] = massBound(lambdaCart, m_.model.nodeMass, m_.robust.massUncertainty);
      rhoScale = m_.robust.tensionUncertainty / denom / (1.0 - delta2);
    }
    for (int el : h.elements) {
      const auto& pair = m_.mesh.elements[el];
      const auto [i, j] = pair;
      const int other = i == h.node ? j : i;
      const auto k = elementKinematics(at(x, i), at(x, j), at(v, i), at(v, j));
      const double sHat = NO_ > 0 ? sh[observerOfElement_[el]] : s[el];
      const ElementJacobian jp = elementJacobian(m_.plant, k, s[el]);
      const ElementJacobian jm = elementJacobian(m_.model, k, sHat);
      const double side = sideOf(pair, h.node);
      // The other node is j when the held node is i (side +1): d/dz_j = +d/dd; else d/dz_i = -d/dd.
      Mat2 dd = Ginv * (jp.dF_dd - jm.dF_dd);  // d(side*T*e)/dz_other = side*side*... = dd
      Mat2 dw = Ginv * (jp.dF_dw - jm.dF_dw);
      const int sHatCol = NO_ > 0 ? oo + observerOfElement_[el] : so + el;
      Vec2 dS = side * Ginv * jp.dF_ds;
      Vec2 dSHat = -side * Ginv * jm.dF_ds;
      if (m_.robust.enabled) {
        // rho grows with a_hat |Ldot| + b_hat |s_hat|; Ldot depends on the other node through
        // +-(w^T P / L) and +-e^T, with the sign of the other node's end.
        const double sgnRate = smoothSign(k.rate, kRateSmoothing);
        const double sgnS = smoothSign(sHat, kStretchSmoothing);
        const double otherSign = (other == j) ? 1.0 : -1.0;
        const Eigen::RowVector2d dRate_dd =
            ((Eigen::Matrix2d::Identity() - k.e * k.e.transpose()) * k.w).transpose() / k.length;
        dd += dPdd_dRho * (rhoScale * m_.model.viscous() * sgnRate * otherSign * dRate_dd);
        dw += dPdd_dRho * (rhoScale * m_.model.viscous() * sgnRate * otherSign * k.e.transpose());
        dSHat += dPdd_dRho * (rhoScale * m_.model.elastic() * sgnS);
      }
      block(row, 2 * other, dd);
      block(row, vo + 2 * other, dw);
      if (NO_ > 0) {
        column(row, so + el, dS);
        column(row, sHatCol, dSHat);
      } else {
        column(row, so + el, dS + dSHat);
      }
    }
  }
  // J still holds this object's pattern when it is the matrix of the previous call (StiffIntegrator's is).
  const bool samePattern = Jout.rows() == size_ && Jout.cols() == size_ && Jout.isCompressed() &&
                           Jout.nonZeros() == jacobianNonZeros_ && jacobianSlot_.size() == t.size();
  if (!samePattern) {
    Jout.resize(size_, size_);
    Jout.setFromTriplets(t.begin(), t.end());
    jacobianSlot_.resize(t.size());
    const std::int64_t* outer = Jout.outerIndexPtr();
    const std::int64_t* inner = Jout.innerIndexPtr();
    for (size_t k = 0; k < t.size(); ++k)
      jacobianSlot_[k] =
          std::lower_bound(inner + outer[t[k].col()], inner + outer[t[k].col() + 1], t[k].row()) - inner;
    jacobianNonZeros_ = Jout.nonZeros();
    return 0;
  }
  double* values = Jout.valuePtr();
  std::fill(values, values + Jout.nonZeros(), 0.0);
  for (size_t k = 0; k < t.size(); ++k) values[jacobianSlot_[k]] += t[k].value();
  return 0;
}

}  // namespace rheo
