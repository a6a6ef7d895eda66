#include "core/controller.h"

#include <Eigen/LU>
#include <cmath>

namespace rheo {

LyapunovBlock solveLyapunovBlock(double kp, double kd, double qPosition, double qVelocity) {
  // Entries of (A-BK)^T P + P (A-BK) = -Q with A-BK = [[0,1],[-kp,-kd]], solved in closed form:
  //   (1,1): -2 kp p12 = -q_p;   (2,2): 2 (p12 - kd p22) = -q_v;   (1,2): p11 - kp p22 - kd p12 = 0.
  LyapunovBlock P;
  P.p12 = qPosition / (2.0 * kp);
  P.p22 = (P.p12 + 0.5 * qVelocity) / kd;
  P.p11 = kp * P.p22 + kd * P.p12;
  return P;
}

double robustCorrectionNorm(const Eigen::Vector2d& w) {
  constexpr double kSmoothing = 3e-7;  // m, as w
  return std::sqrt(w.squaredNorm() + kSmoothing * kSmoothing);
}

Eigen::Vector2d robustCorrection(const Eigen::Vector2d& w, double rho, double lambda) {
  const double denom = rho * robustCorrectionNorm(w) + lambda;  // >= lambda > 0
  return -(rho * rho / denom) * w;
}

Eigen::Vector2d computedTorque(const TwoLinkArm& arm, const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                               const Eigen::Vector2d& aRef, double modelNodeMass,
                               const Eigen::Vector2d& modelInternalForce) {
  return computedTorque(arm, arm.terms(q), qd, aRef, modelNodeMass, modelInternalForce);
}

Eigen::Vector2d heldNodeAcceleration(const TwoLinkArm& arm, const Eigen::Vector2d& q,
                                     const Eigen::Vector2d& qd, const Eigen::Vector2d& tau, double nodeMass,
                                     const Eigen::Vector2d& internalForce) {
  return heldNodeAcceleration(arm, arm.terms(q), qd, tau, nodeMass, internalForce);
}

Eigen::Matrix2d cartesianInertia(const TwoLinkArm& arm, const Eigen::Vector2d& q) {
  return cartesianInertia(arm.terms(q));
}

Eigen::Vector2d computedTorque(const TwoLinkArm& arm, const ArmTerms& t, const Eigen::Vector2d& qd,
                               const Eigen::Vector2d& aRef, double modelNodeMass,
                               const Eigen::Vector2d& modelInternalForce) {
  // 2x2 inverse by cofactors (Eigen's fixed-size closed form); J is regular away from the singular
  // poses, which the dynamics reject before they get here.
  const Eigen::Vector2d qddRef = t.J.inverse() * (aRef - arm.jacobianDotTimes(t, qd));
  const Eigen::Vector2d nodeForce = modelNodeMass * aRef - modelInternalForce;  // what the held node needs
  return t.M * qddRef + TwoLinkArm::coriolisTimes(t, qd) + t.J.transpose() * nodeForce;
}

Eigen::Vector2d heldNodeAcceleration(const TwoLinkArm& arm, const ArmTerms& t, const Eigen::Vector2d& qd,
                                     const Eigen::Vector2d& tau, double nodeMass,
                                     const Eigen::Vector2d& internalForce) {
  // (M + m J^T J) qdd + C qd + m J^T Jdot qd = tau + J^T F_int, then pdd = J qdd + Jdot qd.
  const Eigen::Vector2d jdotQd = arm.jacobianDotTimes(t, qd);
  const Eigen::Matrix2d A = t.M + nodeMass * t.J.transpose() * t.J;  // symmetric positive definite
  const Eigen::Vector2d rhs = tau - TwoLinkArm::coriolisTimes(t, qd) - nodeMass * t.J.transpose() * jdotQd +
                              t.J.transpose() * internalForce;
  return t.J * (A.inverse() * rhs) + jdotQd;
}

Eigen::Matrix2d cartesianInertia(const ArmTerms& t) {
  const Eigen::Matrix2d Jinv = t.J.inverse();
  return Jinv.transpose() * t.M * Jinv;
}

}  // namespace rheo
