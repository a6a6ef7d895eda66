#pragma once
// The shape controller of one contact (paper eq. 18-19, 21-36), in the consistent computed-torque
// reading of shared/notes/model.md. Every contact runs its own copy with no knowledge of the others.
//   a_ref   = pdd_d - Kp e - Kd edot + dv                 (Cartesian reference acceleration, m/s^2)
//   qdd_ref = J^-1 (a_ref - Jdot qd)
//   tau     = M(q) qdd_ref + C(q, qd) qd + J^T (m_hat a_ref - F_int_hat)
// F_int_hat is the internal force of the object on the held node as the controller's MODEL predicts
// it from the measured node motion. With an exact model this yields e'' + Kd e' + Kp e = 0 (eq. 20).
#include "core/arm.h"

#include <Eigen/Core>

namespace rheo {

/// The solution P_s of (A - BK)^T P_s + P_s (A - BK) = -Q_s (eq. 32) for one axis, where
/// A - BK = [[0, 1], [-kp, -kd]] and Q_s = diag(qPosition, qVelocity). Every axis of every contact
/// has the same gains, so one 2x2 block serves all. B^T P_s e~ = p12 e + p22 edot.
struct LyapunovBlock {
  double p11 = 0.0, p12 = 0.0, p22 = 0.0;
};
LyapunovBlock solveLyapunovBlock(double kp, double kd, double qPosition, double qVelocity);

/// The robust correction of eq. 33, dv = -rho^2 w / (rho |w|_s + lambda) (m/s^2) with w = B^T P_s e~ (m).
/// Continuous for lambda > 0: the denominator is never below lambda. |w|_s is robustCorrectionNorm(w).
Eigen::Vector2d robustCorrection(const Eigen::Vector2d& w, double rho, double lambda);
/// |w|_s = sqrt(|w|^2 + eps^2), eps = 3e-7 m: the norm made smooth at 0. With |w| itself, dv is C^1 at
/// w = 0 but its second derivative jumps there by about 2 rho^3 / lambda^2; near convergence w passes
/// close to 0 again and again, and those jumps made CVODE's steps erratic (Task 2's robust runs diverged
/// or took 10^5-10^6 steps at some tolerances). Its effect on dv is that of raising lambda by at most
/// rho eps, and only while |w| is within a few eps of 0.
double robustCorrectionNorm(const Eigen::Vector2d& w);

/// The joint torques of the computed-torque law for reference acceleration aRef.
/// modelNodeMass (kg) and modelInternalForce (N) are the controller's model of the held node.
Eigen::Vector2d computedTorque(const TwoLinkArm& arm, const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
                               const Eigen::Vector2d& aRef, double modelNodeMass,
                               const Eigen::Vector2d& modelInternalForce);

/// The plant: the arm with the node it holds (eq. 10-11 with the contact force eliminated, eq. 13),
/// integrated with the TRUE node mass and internal force. Returns the tip acceleration pdd (m/s^2).
Eigen::Vector2d heldNodeAcceleration(const TwoLinkArm& arm, const Eigen::Vector2d& q,
                                     const Eigen::Vector2d& qd, const Eigen::Vector2d& tau, double nodeMass,
                                     const Eigen::Vector2d& internalForce);

/// The arm's Cartesian inertia J^-T M J^-1 at q, kg.
Eigen::Matrix2d cartesianInertia(const TwoLinkArm& arm, const Eigen::Vector2d& q);

/// The same three from the arm's terms at the pose (TwoLinkArm::terms, termsAt), which one evaluation
/// of the dynamics forms once. The 2x2 systems are solved in closed form.
Eigen::Vector2d computedTorque(const TwoLinkArm& arm, const ArmTerms& terms, const Eigen::Vector2d& qd,
                               const Eigen::Vector2d& aRef, double modelNodeMass,
                               const Eigen::Vector2d& modelInternalForce);
Eigen::Vector2d heldNodeAcceleration(const TwoLinkArm& arm, const ArmTerms& terms, const Eigen::Vector2d& qd,
                                     const Eigen::Vector2d& tau, double nodeMass,
                                     const Eigen::Vector2d& internalForce);
Eigen::Matrix2d cartesianInertia(const ArmTerms& terms);

}  // namespace rheo
