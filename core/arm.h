#pragma once
// A planar two-link manipulator (revolute-revolute) in the horizontal plane: no gravity term.
// Joint angles q = (q1, q2): q1 of link 1 from the world x axis about the base, q2 of link 2 relative
// to link 1. End effector p(q) = base + l1 (cos q1, sin q1) + l2 (cos(q1+q2), sin(q1+q2)).
// Dynamics: M(q) qdd + C(q, qd) qd = tau - J(q)^T F, F the force the end effector applies to what it holds.
#include <Eigen/Core>
#include <optional>
#include <string>

namespace rheo {

struct ArmParameters {
  double l1 = 0.06;    // m, link 1 length
  double l2 = 0.06;    // m, link 2 length
  double m1 = 0.5;     // kg, link 1 mass (centre of mass at lc1)
  double m2 = 0.5;     // kg, link 2 mass (centre of mass at lc2)
  double lc1 = 0.03;   // m, base to link-1 centre of mass
  double lc2 = 0.03;   // m, joint 2 to link-2 centre of mass
  double I1 = 1.5e-4;  // kg m^2, link-1 inertia about its centre of mass (m l^2 / 12)
  double I2 = 1.5e-4;  // kg m^2, link-2 inertia about its centre of mass
};

/// What the dynamics of the arm need at one pose, formed once (one sine and cosine per angle, or none
/// from the tip position) and shared by J, Jdot qd, M and C qd.
struct ArmTerms {
  double c1 = 1.0, s1 = 0.0;    // cos q1, sin q1
  double c12 = 1.0, s12 = 0.0;  // cos(q1 + q2), sin(q1 + q2)
  double c2 = 1.0, s2 = 0.0;    // cos q2, sin q2
  Eigen::Matrix2d J;            // dp/dq, m/rad
  Eigen::Matrix2d M;            // kg m^2
  double h = 0.0;               // kg m^2, -m2 l1 lc2 sin q2, the one entry of C
};

class TwoLinkArm {
public:
  using Vec2 = Eigen::Vector2d;
  using Mat2 = Eigen::Matrix2d;

  TwoLinkArm(const ArmParameters& params, const Vec2& base, int elbowSign = +1);

  const ArmParameters& params() const { return params_; }
  const Vec2& base() const { return base_; }
  /// +1: q2 >= 0 (elbow on the clockwise side of the base-to-tip line), -1: q2 <= 0.
  int elbowSign() const { return elbowSign_; }

  Vec2 endEffector(const Vec2& q) const;                      // m
  Vec2 elbow(const Vec2& q) const;                            // m, position of joint 2
  Mat2 jacobian(const Vec2& q) const;                         // dp/dq, m/rad
  Mat2 jacobianDot(const Vec2& q, const Vec2& qd) const;      // d/dt J, m/(rad s)
  Mat2 massMatrix(const Vec2& q) const;                       // kg m^2, symmetric positive definite
  Mat2 coriolis(const Vec2& q, const Vec2& qd) const;         // C(q, qd), kg m^2/s, with Mdot - 2C skew
  double kineticEnergy(const Vec2& q, const Vec2& qd) const;  // J
  /// The terms at q.
  ArmTerms terms(const Vec2& q) const;
  /// The terms at the pose inverseKinematics(p) finds, from p without trigonometry (equal to
  /// terms(*inverseKinematics(p)) up to rounding). Empty when p is out of reach.
  std::optional<ArmTerms> termsAt(const Vec2& p) const;
  /// Jdot qd (m/s^2) and C qd (N m) from the terms.
  Vec2 jacobianDotTimes(const ArmTerms& t, const Vec2& qd) const;
  static Vec2 coriolisTimes(const ArmTerms& t, const Vec2& qd);
  /// Joint accelerations of the free arm under torque tau and tip force F (applied BY the tip).
  Vec2 forwardDynamics(const Vec2& q, const Vec2& qd, const Vec2& tau, const Vec2& tipForce) const;

  /// Inverse kinematics on this arm's elbow branch. Empty when p is out of reach
  /// (|p - base| > l1 + l2 or < |l1 - l2|).
  std::optional<Vec2> inverseKinematics(const Vec2& p) const;
  /// |det J| / (l1 l2) = |sin q2|: 0 at a singularity, 1 at its best.
  double manipulability(const Vec2& q) const;
  double reach() const { return params_.l1 + params_.l2; }

private:
  ArmParameters params_;
  Vec2 base_;
  int elbowSign_;
};

}  // namespace rheo
