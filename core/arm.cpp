// Kinematics and rigid-body dynamics of the planar two-link arm (textbook form, e.g. Spong, Hutchinson &
// Vidyasagar, "Robot Modeling and Control", Sec. 6.4). The arm lies in the horizontal plane, so there is
// no gravity vector.
#include "core/arm.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rheo {

namespace {

// Relative slack on the reach annulus, so that points placed exactly on the boundary (a fully
// stretched or fully folded arm) are not rejected by one rounding error.
constexpr double kReachMargin = 1e-12;

void requireArmParameterPositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("TwoLinkArm: ") + name + " must be finite and positive, got " +
                                std::to_string(value));
  }
}

void requireCentreOfMassOnLink(double lc, double l, const char* name) {
  if (!std::isfinite(lc) || lc < 0.0 || lc > l) {
    throw std::invalid_argument(std::string("TwoLinkArm: ") + name +
                                " must lie on its link, in [0, link length], got " + std::to_string(lc));
  }
}

}  // namespace

TwoLinkArm::TwoLinkArm(const ArmParameters& params, const Vec2& base, int elbowSign)
    : params_(params), base_(base), elbowSign_(elbowSign) {
  requireArmParameterPositive(params.l1, "l1");
  requireArmParameterPositive(params.l2, "l2");
  requireArmParameterPositive(params.m1, "m1");
  requireArmParameterPositive(params.m2, "m2");
  requireArmParameterPositive(params.I1, "I1");
  requireArmParameterPositive(params.I2, "I2");
  requireCentreOfMassOnLink(params.lc1, params.l1, "lc1");
  requireCentreOfMassOnLink(params.lc2, params.l2, "lc2");
  if (!base.allFinite()) {
    throw std::invalid_argument("TwoLinkArm: base must be finite");
  }
  if (elbowSign != 1 && elbowSign != -1) {
    throw std::invalid_argument("TwoLinkArm: elbowSign must be +1 or -1, got " + std::to_string(elbowSign));
  }
}

TwoLinkArm::Vec2 TwoLinkArm::elbow(const Vec2& q) const {
  return base_ + params_.l1 * Vec2(std::cos(q(0)), std::sin(q(0)));
}

TwoLinkArm::Vec2 TwoLinkArm::endEffector(const Vec2& q) const {
  const double q12 = q(0) + q(1);
  return elbow(q) + params_.l2 * Vec2(std::cos(q12), std::sin(q12));
}

// J, M and C from the terms the dynamics use (terms(q)), so that the tests of these check that code.
TwoLinkArm::Mat2 TwoLinkArm::jacobian(const Vec2& q) const { return terms(q).J; }

TwoLinkArm::Mat2 TwoLinkArm::jacobianDot(const Vec2& q, const Vec2& qd) const {
  const double l1 = params_.l1;
  const double l2 = params_.l2;
  const double c1 = std::cos(q(0));
  const double s1 = std::sin(q(0));
  const double c12 = std::cos(q(0) + q(1));
  const double s12 = std::sin(q(0) + q(1));
  const double w1 = qd(0);           // rad/s, angular velocity of link 1
  const double w12 = qd(0) + qd(1);  // rad/s, angular velocity of link 2 in the world
  Mat2 Jd;
  Jd << -l1 * c1 * w1 - l2 * c12 * w12, -l2 * c12 * w12, -l1 * s1 * w1 - l2 * s12 * w12, -l2 * s12 * w12;
  return Jd;
}

TwoLinkArm::Mat2 TwoLinkArm::massMatrix(const Vec2& q) const { return terms(q).M; }

TwoLinkArm::Mat2 TwoLinkArm::coriolis(const Vec2& q, const Vec2& qd) const {
  // Christoffel-symbol form: the one choice of C for which Mdot - 2C is skew-symmetric, which is what
  // the passivity-based arguments of the controllers rely on.
  const double h = terms(q).h;
  Mat2 C;
  C << h * qd(1), h * (qd(0) + qd(1)), -h * qd(0), 0.0;
  return C;
}

double TwoLinkArm::kineticEnergy(const Vec2& q, const Vec2& qd) const {
  return 0.5 * qd.dot(massMatrix(q) * qd);
}

TwoLinkArm::Vec2 TwoLinkArm::forwardDynamics(const Vec2& q, const Vec2& qd, const Vec2& tau,
                                             const Vec2& tipForce) const {
  const Vec2 rhs = tau - coriolis(q, qd) * qd - jacobian(q).transpose() * tipForce;
  // M is symmetric positive definite for every q (det M >= (m1 lc1^2 + I1)(m2 lc2^2 + I2) > 0).
  return massMatrix(q).llt().solve(rhs);
}

namespace {

// The elbow triangle for a tip at r from the base: cos q2 and sin q2 on the given elbow branch.
struct ElbowTriangle {
  double d2 = 0.0;  // m^2, |r|^2
  double cosQ2 = 1.0, sinQ2 = 0.0;
};

std::optional<ElbowTriangle> elbowTriangle(const ArmParameters& params, int elbowSign,
                                           const Eigen::Vector2d& r) {
  const double l1 = params.l1;
  const double l2 = params.l2;
  const double d = r.norm();
  const double outer = l1 + l2;
  const double inner = std::abs(l1 - l2);
  if (!std::isfinite(d) || d > outer * (1.0 + kReachMargin) || d < inner * (1.0 - kReachMargin)) {
    return std::nullopt;
  }
  ElbowTriangle t;
  t.d2 = d * d;
  // Law of cosines. sin q2 from the factored form ((l1+l2)^2 - d^2)(d^2 - (l1-l2)^2) rather than
  // sqrt(1 - cos^2), which loses half the digits next to the fully stretched and folded poses.
  t.cosQ2 = (t.d2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  const double sinQ2Squared4 = std::max(0.0, (outer * outer - t.d2)) * std::max(0.0, (t.d2 - inner * inner));
  t.sinQ2 = elbowSign * std::sqrt(sinQ2Squared4) / (2.0 * l1 * l2);
  return t;
}

}  // namespace

std::optional<TwoLinkArm::Vec2> TwoLinkArm::inverseKinematics(const Vec2& p) const {
  const Vec2 r = p - base_;
  const auto t = elbowTriangle(params_, elbowSign_, r);
  if (!t) return std::nullopt;
  const double l1 = params_.l1;
  const double l2 = params_.l2;
  const double q2 = std::atan2(t->sinQ2, t->cosQ2);
  const double q1 = std::atan2(r(1), r(0)) - std::atan2(l2 * t->sinQ2, l1 + l2 * t->cosQ2);
  return Vec2(q1, q2);
}

namespace {

// J, M and h from the sines and cosines already in t.
void completeTerms(const ArmParameters& p, ArmTerms& t) {
  t.J << -p.l1 * t.s1 - p.l2 * t.s12, -p.l2 * t.s12, p.l1 * t.c1 + p.l2 * t.c12, p.l2 * t.c12;
  const double m11 =
      p.m1 * p.lc1 * p.lc1 + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2.0 * p.l1 * p.lc2 * t.c2) + p.I1 + p.I2;
  const double m12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * t.c2) + p.I2;
  const double m22 = p.m2 * p.lc2 * p.lc2 + p.I2;
  t.M << m11, m12, m12, m22;
  t.h = -p.m2 * p.l1 * p.lc2 * t.s2;
}

}  // namespace

ArmTerms TwoLinkArm::terms(const Vec2& q) const {
  ArmTerms t;
  t.c1 = std::cos(q(0));
  t.s1 = std::sin(q(0));
  t.c12 = std::cos(q(0) + q(1));
  t.s12 = std::sin(q(0) + q(1));
  t.c2 = std::cos(q(1));
  t.s2 = std::sin(q(1));
  completeTerms(params_, t);
  return t;
}

std::optional<ArmTerms> TwoLinkArm::termsAt(const Vec2& p) const {
  const Vec2 r = p - base_;
  const auto e = elbowTriangle(params_, elbowSign_, r);
  if (!e) return std::nullopt;
  const double l1 = params_.l1;
  const double l2 = params_.l2;
  ArmTerms t;
  t.c2 = e->cosQ2;
  t.s2 = e->sinQ2;
  // q1 = angle(r) - angle(k) with k = (l1 + l2 c2, l2 s2), |k| = |r|: the cosine and sine of a
  // difference of angles. Then link 2 is what remains of r after link 1.
  const double kx = l1 + l2 * t.c2, ky = l2 * t.s2;
  t.c1 = (r.x() * kx + r.y() * ky) / e->d2;
  t.s1 = (r.y() * kx - r.x() * ky) / e->d2;
  t.c12 = (r.x() - l1 * t.c1) / l2;
  t.s12 = (r.y() - l1 * t.s1) / l2;
  completeTerms(params_, t);
  return t;
}

TwoLinkArm::Vec2 TwoLinkArm::jacobianDotTimes(const ArmTerms& t, const Vec2& qd) const {
  // Jdot qd: the centripetal accelerations of the two links, -l1 w1^2 (c1, s1) - l2 w12^2 (c12, s12).
  const double w1 = qd(0), w12 = qd(0) + qd(1);
  const double a1 = params_.l1 * w1 * w1, a2 = params_.l2 * w12 * w12;
  return Vec2(-a1 * t.c1 - a2 * t.c12, -a1 * t.s1 - a2 * t.s12);
}

TwoLinkArm::Vec2 TwoLinkArm::coriolisTimes(const ArmTerms& t, const Vec2& qd) {
  // C qd with C = [[h qd2, h (qd1 + qd2)], [-h qd1, 0]].
  return Vec2(t.h * qd(1) * qd(0) + t.h * (qd(0) + qd(1)) * qd(1), -t.h * qd(0) * qd(0));
}

double TwoLinkArm::manipulability(const Vec2& q) const { return std::abs(std::sin(q(1))); }

}  // namespace rheo
