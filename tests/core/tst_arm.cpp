// Tests of the planar two-link arm: each quantity is checked against something computed another way
// (finite differences, link-by-link kinetic energy, Lagrange's equations, conservation laws), never
// against numbers copied from the implementation.
#include <QtTest>

#include <Eigen/LU>  // determinant()
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "core/arm.h"
#include "core/smallest_eigenvalue.h"

using rheo::ArmParameters;
using rheo::TwoLinkArm;
using Vec2 = TwoLinkArm::Vec2;
using Mat2 = TwoLinkArm::Mat2;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The paper's arm (header defaults) and a deliberately lopsided one, so that l1 != l2 opens an
// inner hole in the workspace and lc, I differ between the links.
ArmParameters paperArm() { return ArmParameters{}; }
ArmParameters lopsidedArm() {
  ArmParameters p;
  p.l1 = 0.07;
  p.l2 = 0.05;
  p.m1 = 0.8;
  p.m2 = 0.3;
  p.lc1 = 0.04;
  p.lc2 = 0.02;
  p.I1 = 3.0e-4;
  p.I2 = 0.7e-4;
  return p;
}
ArmParameters armByIndex(int index) { return index == 0 ? paperArm() : lopsidedArm(); }
const Vec2 kBase(0.12, -0.05);  // m, off the origin so that a forgotten base offset shows

// Kinetic energy summed link by link from centre-of-mass velocities and spin rates: independent of the
// closed-form mass matrix.
double linkByLinkKineticEnergy(const ArmParameters& p, const Vec2& q, const Vec2& qd) {
  const double s1 = std::sin(q(0)), c1 = std::cos(q(0));
  const double s12 = std::sin(q(0) + q(1)), c12 = std::cos(q(0) + q(1));
  const double w1 = qd(0), w12 = qd(0) + qd(1);
  const Vec2 vc1 = p.lc1 * w1 * Vec2(-s1, c1);
  const Vec2 vc2 = p.l1 * w1 * Vec2(-s1, c1) + p.lc2 * w12 * Vec2(-s12, c12);
  return 0.5 * p.m1 * vc1.squaredNorm() + 0.5 * p.I1 * w1 * w1 + 0.5 * p.m2 * vc2.squaredNorm() +
         0.5 * p.I2 * w12 * w12;
}

struct State {
  Vec2 q;
  Vec2 qd;
};

// One classical Runge-Kutta step of the free arm (tau = 0, F = 0).
State rk4Step(const TwoLinkArm& arm, const State& s, double dt) {
  const Vec2 zero = Vec2::Zero();
  auto acc = [&](const Vec2& q, const Vec2& qd) { return arm.forwardDynamics(q, qd, zero, zero); };
  const Vec2 k1q = s.qd;
  const Vec2 k1v = acc(s.q, s.qd);
  const Vec2 k2q = s.qd + 0.5 * dt * k1v;
  const Vec2 k2v = acc(s.q + 0.5 * dt * k1q, k2q);
  const Vec2 k3q = s.qd + 0.5 * dt * k2v;
  const Vec2 k3v = acc(s.q + 0.5 * dt * k2q, k3q);
  const Vec2 k4q = s.qd + dt * k3v;
  const Vec2 k4v = acc(s.q + dt * k3q, k4q);
  return {s.q + dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q),
          s.qd + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)};
}

double wrappedDifference(double a, double b) { return std::remainder(a - b, 2.0 * kPi); }

QByteArray describe(const Mat2& m) {
  return QByteArray::number(m(0, 0), 'g', 17) + " " + QByteArray::number(m(0, 1), 'g', 17) + "; " +
         QByteArray::number(m(1, 0), 'g', 17) + " " + QByteArray::number(m(1, 1), 'g', 17);
}

}  // namespace

class TestArm : public QObject {
  Q_OBJECT

private:
  // A shared table of joint states for the data-driven tests: stretched, folded, generic, negative
  // angles and fast motions.
  static void addStateRows() {
    QTest::addColumn<int>("armIndex");
    QTest::addColumn<double>("q1");
    QTest::addColumn<double>("q2");
    QTest::addColumn<double>("qd1");
    QTest::addColumn<double>("qd2");
    for (int armIndex = 0; armIndex < 2; ++armIndex) {
      const char* arm = armIndex == 0 ? "paper" : "lopsided";
      QTest::addRow("%s stretched", arm) << armIndex << 0.0 << 0.0 << 1.0 << -2.0;
      QTest::addRow("%s generic", arm) << armIndex << 0.3 << 1.1 << 2.5 << -1.7;
      QTest::addRow("%s negative elbow", arm) << armIndex << -2.2 << -0.8 << -3.0 << 4.0;
      QTest::addRow("%s nearly folded", arm) << armIndex << 1.9 << 3.0 << 0.4 << 0.9;
      QTest::addRow("%s right angle fast", arm) << armIndex << 4.0 << kPi / 2 << 8.0 << -6.0;
      QTest::addRow("%s only joint 2 moves", arm) << armIndex << 0.7 << 2.0 << 0.0 << 5.0;
    }
  }

private slots:
  void jacobianMatchesFiniteDifferencesOfEndEffector_data() { addStateRows(); }
  void jacobianMatchesFiniteDifferencesOfEndEffector() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    const TwoLinkArm arm(armByIndex(armIndex), kBase);
    const Vec2 q(q1, q2);
    const double h = 1e-6;  // rad: truncation ~ h^2 l / 6 ~ 1e-14, rounding ~ eps l / h ~ 1e-11
    Mat2 numeric;
    for (int j = 0; j < 2; ++j) {
      const Vec2 dq = h * Vec2::Unit(j);
      numeric.col(j) = (arm.endEffector(q + dq) - arm.endEffector(q - dq)) / (2.0 * h);
    }
    const double error = (arm.jacobian(q) - numeric).cwiseAbs().maxCoeff();
    QVERIFY2(error < 1e-9, QByteArray("max |J - J_fd| = ") + QByteArray::number(error) + " m/rad");
  }

  void jacobianDotMatchesFiniteDifferencesAlongTrajectory_data() { addStateRows(); }
  void jacobianDotMatchesFiniteDifferencesAlongTrajectory() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    QFETCH(double, qd1);
    QFETCH(double, qd2);
    const TwoLinkArm arm(armByIndex(armIndex), kBase);
    const Vec2 q(q1, q2), qd(qd1, qd2);
    const double h = 1e-6;  // s, along q(t) = q + t qd
    const Mat2 numeric = (arm.jacobian(q + h * qd) - arm.jacobian(q - h * qd)) / (2.0 * h);
    const double error = (arm.jacobianDot(q, qd) - numeric).cwiseAbs().maxCoeff();
    const double tolerance = 1e-9 * (1.0 + qd.norm());
    QVERIFY2(error < tolerance, QByteArray("max |Jdot - Jdot_fd| = ") + QByteArray::number(error));
  }

  void elbowLiesOnBothLinks_data() { addStateRows(); }
  void elbowLiesOnBothLinks() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    const ArmParameters p = armByIndex(armIndex);
    const TwoLinkArm arm(p, kBase);
    const Vec2 q(q1, q2);
    const Vec2 e = arm.elbow(q);
    QVERIFY(std::abs((e - kBase).norm() - p.l1) < 1e-15);
    QVERIFY(std::abs((arm.endEffector(q) - e).norm() - p.l2) < 1e-15);
    // Link 1 points along q1 from the base.
    QVERIFY(std::abs(wrappedDifference(std::atan2(e(1) - kBase(1), e(0) - kBase(0)), q1)) < 1e-12);
  }

  void massMatrixIsSymmetricPositiveDefiniteOverElbowAngles() {
    for (int armIndex = 0; armIndex < 2; ++armIndex) {
      const TwoLinkArm arm(armByIndex(armIndex), kBase);
      double smallest = std::numeric_limits<double>::infinity();
      for (int i = 0; i <= 72; ++i) {
        const double q2 = -kPi + i * (2.0 * kPi / 72);
        const Mat2 M = arm.massMatrix(Vec2(0.4, q2));
        QCOMPARE(M(0, 1), M(1, 0));
        QVERIFY2(M(0, 0) > 0.0 && M.determinant() > 0.0, describe(M).constData());  // Sylvester's criterion
        // For the report.
        smallest = std::min(smallest, rheo::smallestEigenvalue(M));
        // The mass matrix depends on the elbow angle only.
        QVERIFY((arm.massMatrix(Vec2(-1.3, q2)) - M).cwiseAbs().maxCoeff() == 0.0);
      }
      qInfo("arm %d: smallest eigenvalue of M over q2 = %.6g kg m^2", armIndex, smallest);
    }
  }

  void kineticEnergyMatchesLinkByLinkSum_data() { addStateRows(); }
  void kineticEnergyMatchesLinkByLinkSum() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    QFETCH(double, qd1);
    QFETCH(double, qd2);
    const ArmParameters p = armByIndex(armIndex);
    const TwoLinkArm arm(p, kBase);
    const Vec2 q(q1, q2), qd(qd1, qd2);
    const double reference = linkByLinkKineticEnergy(p, q, qd);
    QVERIFY(std::abs(arm.kineticEnergy(q, qd) - reference) <= 1e-14 * reference);
    // Polarisation recovers every entry of M from the link-by-link energy.
    const Mat2 M = arm.massMatrix(q);
    const double t1 = linkByLinkKineticEnergy(p, q, Vec2(1, 0));
    const double t2 = linkByLinkKineticEnergy(p, q, Vec2(0, 1));
    const double t12 = linkByLinkKineticEnergy(p, q, Vec2(1, 1));
    const double scale = M.cwiseAbs().maxCoeff();
    QVERIFY(std::abs(M(0, 0) - 2.0 * t1) < 1e-14 * scale);
    QVERIFY(std::abs(M(1, 1) - 2.0 * t2) < 1e-14 * scale);
    QVERIFY(std::abs(M(0, 1) - (t12 - t1 - t2)) < 1e-14 * scale);
  }

  void mDotMinusTwoCIsSkewSymmetric_data() { addStateRows(); }
  void mDotMinusTwoCIsSkewSymmetric() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    QFETCH(double, qd1);
    QFETCH(double, qd2);
    const TwoLinkArm arm(armByIndex(armIndex), kBase);
    const Vec2 q(q1, q2), qd(qd1, qd2);
    const double h = 1e-6;  // s
    const Mat2 mDot = (arm.massMatrix(q + h * qd) - arm.massMatrix(q - h * qd)) / (2.0 * h);
    const Mat2 S = mDot - 2.0 * arm.coriolis(q, qd);
    const double asymmetry = (S + S.transpose()).cwiseAbs().maxCoeff();
    const double scale = arm.massMatrix(q).cwiseAbs().maxCoeff() * (1.0 + qd.norm());
    QVERIFY2(asymmetry < 1e-9 * scale, (QByteArray("S + S^T: ") + describe(S + S.transpose())).constData());
  }

  // Lagrange: d/dt (M qd) - dT/dq = tau, so C qd = Mdot qd - (1/2) d/dq (qd^T M(q) qd). Checks the
  // Coriolis vector itself, which the skew test alone would not (C + any skew matrix also passes it).
  void coriolisVectorMatchesLagrangeEquations_data() { addStateRows(); }
  void coriolisVectorMatchesLagrangeEquations() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    QFETCH(double, qd1);
    QFETCH(double, qd2);
    const TwoLinkArm arm(armByIndex(armIndex), kBase);
    const Vec2 q(q1, q2), qd(qd1, qd2);
    const double h = 1e-6;
    const Mat2 mDot = (arm.massMatrix(q + h * qd) - arm.massMatrix(q - h * qd)) / (2.0 * h);
    Vec2 dTdq;
    for (int j = 0; j < 2; ++j) {
      const Vec2 dq = h * Vec2::Unit(j);
      dTdq(j) = (arm.kineticEnergy(q + dq, qd) - arm.kineticEnergy(q - dq, qd)) / (2.0 * h);
    }
    const Vec2 reference = mDot * qd - dTdq;
    const Vec2 cqd = arm.coriolis(q, qd) * qd;
    const double scale = arm.massMatrix(q).cwiseAbs().maxCoeff() * (1.0 + qd.squaredNorm());
    QVERIFY2((cqd - reference).cwiseAbs().maxCoeff() < 1e-9 * scale,
             (QByteArray("C qd = ") + QByteArray::number(cqd(0)) + ", " + QByteArray::number(cqd(1)) +
              " vs Lagrange " + QByteArray::number(reference(0)) + ", " + QByteArray::number(reference(1)))
                 .constData());
  }

  void inverseKinematicsRoundTrip_data() {
    QTest::addColumn<int>("armIndex");
    QTest::addColumn<int>("elbowSign");
    QTest::addColumn<double>("radiusFraction");  // 0 = inner rim |l1 - l2|, 1 = outer rim l1 + l2
    QTest::addColumn<double>("angle");           // rad, direction of the target seen from the base
    for (int armIndex = 0; armIndex < 2; ++armIndex) {
      for (int elbowSign : {+1, -1}) {
        const char* arm = armIndex == 0 ? "paper" : "lopsided";
        const char* branch = elbowSign > 0 ? "up" : "down";
        QTest::addRow("%s %s outer rim", arm, branch) << armIndex << elbowSign << 1.0 << 0.4;
        QTest::addRow("%s %s inner rim", arm, branch) << armIndex << elbowSign << 0.0 << -2.0;
        QTest::addRow("%s %s middle", arm, branch) << armIndex << elbowSign << 0.5 << 2.8;
        QTest::addRow("%s %s near outer", arm, branch) << armIndex << elbowSign << 0.999 << -0.9;
        QTest::addRow("%s %s near inner", arm, branch) << armIndex << elbowSign << 0.002 << 1.3;
        QTest::addRow("%s %s behind", arm, branch) << armIndex << elbowSign << 0.7 << kPi;
        QTest::addRow("%s %s just past outer, inside margin", arm, branch)
            << armIndex << elbowSign << 1.0 + 1e-13 << 0.1;
      }
    }
  }
  void inverseKinematicsRoundTrip() {
    QFETCH(int, armIndex);
    QFETCH(int, elbowSign);
    QFETCH(double, radiusFraction);
    QFETCH(double, angle);
    const ArmParameters p = armByIndex(armIndex);
    const TwoLinkArm arm(p, kBase, elbowSign);
    const double inner = std::abs(p.l1 - p.l2), outer = p.l1 + p.l2;
    const double radius =
        radiusFraction > 1.0 ? outer * radiusFraction : inner + radiusFraction * (outer - inner);
    const Vec2 target = kBase + radius * Vec2(std::cos(angle), std::sin(angle));
    const std::optional<Vec2> q = arm.inverseKinematics(target);
    QVERIFY(q.has_value());
    const double error = (arm.endEffector(*q) - target).norm();
    QVERIFY2(error <= 1e-12, QByteArray("|p(IK(p)) - p| = ") + QByteArray::number(error) + " m");
    // The elbow branch: q2 >= 0 for +1, q2 <= 0 for -1, and q2 a principal angle.
    QVERIFY2(elbowSign * (*q)(1) >= 0.0, QByteArray("q2 = ") + QByteArray::number((*q)(1)));
    QVERIFY(std::abs((*q)(1)) <= kPi);
  }

  // A generic pose on the arm's own branch must come back as itself (up to 2 pi in q1).
  void inverseKinematicsRecoversJointAngles_data() { addStateRows(); }
  void inverseKinematicsRecoversJointAngles() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    if (std::abs(std::sin(q2)) < 1e-3) {
      QSKIP("stretched or folded pose: both branches coincide, angles are not unique");
    }
    const int elbowSign = q2 > 0 ? +1 : -1;
    const TwoLinkArm arm(armByIndex(armIndex), kBase, elbowSign);
    const std::optional<Vec2> q = arm.inverseKinematics(arm.endEffector(Vec2(q1, q2)));
    QVERIFY(q.has_value());
    QVERIFY2(std::abs(wrappedDifference((*q)(0), q1)) < 1e-10, QByteArray::number((*q)(0)));
    QVERIFY2(std::abs((*q)(1) - std::remainder(q2, 2.0 * kPi)) < 1e-10, QByteArray::number((*q)(1)));
    // The other branch reaches the same point with the mirrored elbow.
    const TwoLinkArm mirrored(armByIndex(armIndex), kBase, -elbowSign);
    const std::optional<Vec2> qm = mirrored.inverseKinematics(arm.endEffector(Vec2(q1, q2)));
    QVERIFY(qm.has_value());
    QVERIFY(std::abs((*qm)(1) + (*q)(1)) < 1e-10);
  }

  // The shared terms are the matrices the separate accessors give, and termsAt(p) (no trigonometry)
  // agrees with the terms at the angles inverse kinematics finds for p.
  void termsMatchSeparateAccessors_data() { addStateRows(); }
  void termsMatchSeparateAccessors() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    QFETCH(double, qd1);
    QFETCH(double, qd2);
    const TwoLinkArm arm(armByIndex(armIndex), kBase, q2 >= 0 ? +1 : -1);
    const Vec2 q(q1, q2), qd(qd1, qd2);
    const rheo::ArmTerms t = arm.terms(q);
    const double l = arm.reach();
    QVERIFY((t.J - arm.jacobian(q)).cwiseAbs().maxCoeff() <= 4 * kEps * l);
    QVERIFY((t.M - arm.massMatrix(q)).cwiseAbs().maxCoeff() <= 4 * kEps * arm.massMatrix(q).norm());
    const double rates = 1.0 + qd.squaredNorm();
    QVERIFY((arm.jacobianDotTimes(t, qd) - arm.jacobianDot(q, qd) * qd).cwiseAbs().maxCoeff() <=
            16 * kEps * l * rates);
    QVERIFY((TwoLinkArm::coriolisTimes(t, qd) - arm.coriolis(q, qd) * qd).cwiseAbs().maxCoeff() <=
            16 * kEps * arm.massMatrix(q).norm() * rates);

    const Vec2 p = arm.endEffector(q);
    const std::optional<rheo::ArmTerms> at = arm.termsAt(p);
    const std::optional<Vec2> qIk = arm.inverseKinematics(p);
    QCOMPARE(at.has_value(), qIk.has_value());
    if (!at) return;
    const rheo::ArmTerms ref = arm.terms(*qIk);
    const double error =
        std::max({std::abs(at->c1 - ref.c1), std::abs(at->s1 - ref.s1), std::abs(at->c12 - ref.c12),
                  std::abs(at->s12 - ref.s12), std::abs(at->c2 - ref.c2), std::abs(at->s2 - ref.s2)});
    // Both forms share cos q2 and sin q2; the rest differ by the rounding of atan2, of q1 + q2 and of
    // the sines and cosines (1.5 eps at most on these rows).
    QVERIFY2(error <= 8 * kEps, QByteArray::number(error / kEps) + " eps");
  }

  void inverseKinematicsRejectsUnreachablePoints_data() {
    QTest::addColumn<int>("armIndex");
    QTest::addColumn<double>("radiusFactor");  // times the rim radius named by the row
    QTest::addColumn<bool>("outerRim");
    for (int armIndex = 0; armIndex < 2; ++armIndex) {
      const char* arm = armIndex == 0 ? "paper" : "lopsided";
      QTest::addRow("%s outside outer rim by 1e-9", arm) << armIndex << 1.0 + 1e-9 << true;
      QTest::addRow("%s far away", arm) << armIndex << 10.0 << true;
    }
    QTest::addRow("lopsided inside inner rim by 1e-9") << 1 << 1.0 - 1e-9 << false;
    QTest::addRow("lopsided at the base") << 1 << 0.0 << false;
  }
  void inverseKinematicsRejectsUnreachablePoints() {
    QFETCH(int, armIndex);
    QFETCH(double, radiusFactor);
    QFETCH(bool, outerRim);
    const ArmParameters p = armByIndex(armIndex);
    const double rim = outerRim ? p.l1 + p.l2 : std::abs(p.l1 - p.l2);
    for (int elbowSign : {+1, -1}) {
      const TwoLinkArm arm(p, kBase, elbowSign);
      const Vec2 target = kBase + radiusFactor * rim * Vec2(std::cos(0.7), std::sin(0.7));
      QVERIFY(!arm.inverseKinematics(target).has_value());
    }
  }

  void inverseKinematicsRejectsNonFiniteTarget() {
    const TwoLinkArm arm(paperArm(), kBase);
    QVERIFY(!arm.inverseKinematics(Vec2(std::numeric_limits<double>::quiet_NaN(), 0.0)).has_value());
    QVERIFY(!arm.inverseKinematics(Vec2(0.0, std::numeric_limits<double>::infinity())).has_value());
  }

  void manipulabilityVanishesAtSingularities() {
    const ArmParameters p = lopsidedArm();
    const TwoLinkArm arm(p, kBase);
    QCOMPARE(arm.manipulability(Vec2(0.8, 0.0)), 0.0);
    QVERIFY(arm.manipulability(Vec2(-0.3, kPi)) < 1e-15);
    QVERIFY(std::abs(arm.manipulability(Vec2(2.0, kPi / 2)) - 1.0) < 1e-15);
    QVERIFY(std::abs(arm.manipulability(Vec2(2.0, -kPi / 2)) - 1.0) < 1e-15);
    // Everywhere equal to |det J| / (l1 l2).
    for (int i = 0; i < 24; ++i) {
      const Vec2 q(0.37 * i, -kPi + 0.29 * i);
      const double fromJacobian = std::abs(arm.jacobian(q).determinant()) / (p.l1 * p.l2);
      QVERIFY(std::abs(arm.manipulability(q) - fromJacobian) < 1e-13);
    }
  }

  // With tau = 0 and F = 0 the arm is a conservative system: kinetic energy is constant, and so is the
  // momentum conjugate to q1 (M qd)_1, because q1 is cyclic (the base can push, not twist). Both need M
  // and C to agree with each other; a sign slip in h or a wrong C entry drifts by orders of magnitude.
  void freeArmConservesEnergyAndMomentum_data() { addStateRows(); }
  void freeArmConservesEnergyAndMomentum() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    QFETCH(double, qd1);
    QFETCH(double, qd2);
    const TwoLinkArm arm(armByIndex(armIndex), kBase);
    State s{Vec2(q1, q2), Vec2(qd1, qd2)};
    const double energy0 = arm.kineticEnergy(s.q, s.qd);
    const double momentum0 = (arm.massMatrix(s.q) * s.qd)(0);
    const double dt = 1e-4;   // s
    const int steps = 20000;  // 2 s
    double worstEnergy = 0.0, worstMomentum = 0.0;
    double q2Min = s.q(1), q2Max = s.q(1);
    for (int i = 0; i < steps; ++i) {
      s = rk4Step(arm, s, dt);
      worstEnergy = std::max(worstEnergy, std::abs(arm.kineticEnergy(s.q, s.qd) - energy0) / energy0);
      worstMomentum = std::max(worstMomentum, std::abs((arm.massMatrix(s.q) * s.qd)(0) - momentum0));
      q2Min = std::min(q2Min, s.q(1));
      q2Max = std::max(q2Max, s.q(1));
    }
    // Momentum scaled by sqrt(2 T M11): the size it would have if all the energy were in joint 1.
    const double momentumScale = std::sqrt(2.0 * energy0 * arm.massMatrix(Vec2::Zero())(0, 0));
    qInfo("relative energy drift %.3g, relative momentum drift %.3g, q2 swept [%.3f, %.3f] rad", worstEnergy,
          worstMomentum / momentumScale, q2Min, q2Max);
    QVERIFY2(worstEnergy < 1e-8, QByteArray::number(worstEnergy));
    QVERIFY2(worstMomentum < 1e-8 * momentumScale, QByteArray::number(worstMomentum / momentumScale));
    // The elbow really moved, so the configuration-dependent terms were exercised.
    QVERIFY(q2Max - q2Min > 0.05);
  }

  void tipForceIsBalancedByJacobianTransposeTorque_data() { addStateRows(); }
  void tipForceIsBalancedByJacobianTransposeTorque() {
    QFETCH(int, armIndex);
    QFETCH(double, q1);
    QFETCH(double, q2);
    QFETCH(double, qd1);
    QFETCH(double, qd2);
    const TwoLinkArm arm(armByIndex(armIndex), kBase);
    const Vec2 q(q1, q2), qd(qd1, qd2);
    const Vec2 force(1.5, -0.8);  // N, applied by the tip
    const Mat2 J = arm.jacobian(q);
    // Statics: at rest, tau = J^T F holds the arm still.
    const Vec2 atRest = arm.forwardDynamics(q, Vec2::Zero(), J.transpose() * force, force);
    // tau_scale / M_scale bounds the size of a qdd that should have been zero.
    const double qddScale = (J.transpose() * force).norm() / arm.massMatrix(q).cwiseAbs().maxCoeff();
    QVERIFY2(atRest.norm() < 1e-13 * qddScale, QByteArray::number(atRest.norm()));
    // In motion, adding C qd keeps qdd = 0 (steady rotation is held by exactly that torque).
    const Vec2 tau = J.transpose() * force + arm.coriolis(q, qd) * qd;
    QVERIFY(arm.forwardDynamics(q, qd, tau, force).norm() < 1e-12 * (qddScale + qd.squaredNorm()));
    // Unbalanced, the tip pushing on something accelerates the tip backwards: F . (J qdd) < 0,
    // unless F happens to be orthogonal to what the arm can move (a singular pose).
    const Vec2 recoil = arm.forwardDynamics(q, Vec2::Zero(), Vec2::Zero(), force);
    if (arm.manipulability(q) > 1e-6) {
      QVERIFY(force.dot(J * recoil) < 0.0);
    }
  }

  void constructorRejectsBadParameters_data() {
    QTest::addColumn<QString>("field");
    QTest::addColumn<double>("value");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const char* field : {"l1", "l2", "m1", "m2", "I1", "I2"}) {
      QTest::addRow("%s zero", field) << QString::fromLatin1(field) << 0.0;
      QTest::addRow("%s negative", field) << QString::fromLatin1(field) << -0.01;
      QTest::addRow("%s NaN", field) << QString::fromLatin1(field) << nan;
      QTest::addRow("%s infinite", field) << QString::fromLatin1(field) << inf;
    }
    for (const char* field : {"lc1", "lc2"}) {
      QTest::addRow("%s negative", field) << QString::fromLatin1(field) << -1e-6;
      QTest::addRow("%s beyond its link", field) << QString::fromLatin1(field) << 0.0601;
      QTest::addRow("%s NaN", field) << QString::fromLatin1(field) << nan;
    }
    QTest::addRow("elbowSign 0") << QStringLiteral("elbowSign") << 0.0;
    QTest::addRow("elbowSign 2") << QStringLiteral("elbowSign") << 2.0;
    QTest::addRow("base NaN") << QStringLiteral("base") << nan;
  }
  void constructorRejectsBadParameters() {
    QFETCH(QString, field);
    QFETCH(double, value);
    ArmParameters p = paperArm();  // l = 0.06 m for both links
    Vec2 base = kBase;
    int elbowSign = +1;
    const std::map<QString, double*> fields{{QStringLiteral("l1"), &p.l1},   {QStringLiteral("l2"), &p.l2},
                                            {QStringLiteral("m1"), &p.m1},   {QStringLiteral("m2"), &p.m2},
                                            {QStringLiteral("lc1"), &p.lc1}, {QStringLiteral("lc2"), &p.lc2},
                                            {QStringLiteral("I1"), &p.I1},   {QStringLiteral("I2"), &p.I2}};
    if (field == QStringLiteral("elbowSign")) {
      elbowSign = static_cast<int>(value);
    } else if (field == QStringLiteral("base")) {
      base(0) = value;
    } else {
      *fields.at(field) = value;
    }
    try {
      const TwoLinkArm arm(p, base, elbowSign);
      QFAIL("no exception");
    } catch (const std::invalid_argument& e) {
      const QString message = QString::fromUtf8(e.what());
      QVERIFY2(message.contains(field), e.what());
    }
  }

  void constructorAcceptsEdgeValues() {
    ArmParameters p = paperArm();
    p.lc1 = 0.0;   // centre of mass on the base axis
    p.lc2 = p.l2;  // point mass at the tip
    const TwoLinkArm up(p, kBase, +1);
    const TwoLinkArm down(p, kBase, -1);
    QCOMPARE(up.elbowSign(), 1);
    QCOMPARE(down.elbowSign(), -1);
    QCOMPARE(up.reach(), p.l1 + p.l2);
    QVERIFY(up.base() == kBase);
    QCOMPARE(up.params().lc2, p.l2);
  }
};

QTEST_APPLESS_MAIN(TestArm)
#include "tst_arm.moc"
