// The three-element element against closed-form results (shared/notes/model.md): stress-free rest,
// stress relaxation at fixed length, creep under constant tension, residual deformation after
// unloading, and its Jacobian against finite differences.
#include "core/element.h"

#include <QtTest>
#include <cmath>
#include <functional>

using rheo::Material;

namespace {

// Classical RK4 on a scalar-pair state (length L, stretch s) under a prescribed tension T(t):
// the element's length rate follows from T = a Ldot + b s.
struct LengthAndStretch {
  double L, s;
};

LengthAndStretch integrateUnderTension(const Material& m, LengthAndStretch y, double tEnd, double dt,
                                       const std::function<double(double)>& tension) {
  auto f = [&](double t, const LengthAndStretch& v) {
    const double rate = (tension(t) - m.elastic() * v.s) / m.viscous();
    return LengthAndStretch{rate, rheo::elementStretchRate(m, rate, v.s)};
  };
  const int steps = static_cast<int>(std::lround(tEnd / dt));
  double t = 0.0;
  for (int k = 0; k < steps; ++k) {
    const auto k1 = f(t, y);
    const auto k2 = f(t + dt / 2, {y.L + dt / 2 * k1.L, y.s + dt / 2 * k1.s});
    const auto k3 = f(t + dt / 2, {y.L + dt / 2 * k2.L, y.s + dt / 2 * k2.s});
    const auto k4 = f(t + dt, {y.L + dt * k3.L, y.s + dt * k3.s});
    y.L += dt / 6 * (k1.L + 2 * k2.L + 2 * k3.L + k4.L);
    y.s += dt / 6 * (k1.s + 2 * k2.s + 2 * k3.s + k4.s);
    t += dt;
  }
  return y;
}

}  // namespace

class TestElement : public QObject {
  Q_OBJECT
private slots:
  void paperNumbers() {
    const Material m;
    QCOMPARE(m.nodeMass, 0.006);
    QVERIFY(std::abs(m.viscous() - 1634.6667) < 1e-3);      // c1 c2 / (c1 + c2), N s/m
    QVERIFY(std::abs(m.relaxationTime() - 15.991) < 1e-3);  // (c1 + c2) / k1, s
    QVERIFY(std::abs(m.creepTime() - 5.3304) < 1e-3);       // c1 / k1, s
  }

  void stressFreeRest() {
    const Material m;
    QCOMPARE(rheo::elementTension(m, 0.0, 0.0), 0.0);
    QCOMPARE(rheo::elementStretchRate(m, 0.0, 0.0), 0.0);
    const auto k = rheo::elementKinematics({0, 0}, {0.01, 0}, {0, 0}, {0, 0});
    QCOMPARE(k.length, 0.01);
    QCOMPARE(k.rate, 0.0);
  }

  void relaxationAtFixedLength() {
    // Held at fixed length (Ldot = 0) the stretch, and so the tension, decays as exp(-t k1/(c1+c2)).
    const Material m;
    const double s0 = 1e-3, dt = 1e-3;
    double s = s0;
    for (int k = 0; k < 16000; ++k) {  // 16 s of RK4 on ds/dt = (c2*0 - k1 s)/(c1+c2)
      auto f = [&](double v) { return rheo::elementStretchRate(m, 0.0, v); };
      const double a = f(s), b = f(s + dt / 2 * a), c = f(s + dt / 2 * b), d = f(s + dt * c);
      s += dt / 6 * (a + 2 * b + 2 * c + d);
    }
    const double expected = s0 * std::exp(-16.0 / m.relaxationTime());
    QVERIFY2(std::abs(s - expected) < 1e-12, qPrintable(QString::number(s - expected)));
    // T / T0 after one relaxation time is 1/e.
    QVERIFY(std::abs(rheo::elementTension(m, 0.0, s) / rheo::elementTension(m, 0.0, s0) -
                     std::exp(-16.0 / m.relaxationTime())) < 1e-9);
  }

  void creepUnderConstantTension() {
    // Voigt part creeps to T/k1 with time c1/k1; the series damper flows at T/c2 forever:
    // L(t) = L0 + (T/k1)(1 - exp(-t k1/c1)) + T t / c2.
    const Material m;
    const double T = 2.0, L0 = 0.01;
    for (double tEnd : {1.0, 5.0, 20.0}) {
      const auto y = integrateUnderTension(m, {L0, 0.0}, tEnd, 1e-3, [T](double) { return T; });
      const double expected = L0 + T / m.k1 * (1 - std::exp(-tEnd * m.k1 / m.c1)) + T * tEnd / m.c2;
      QVERIFY2(std::abs(y.L - expected) < 1e-12,
               qPrintable(QString("t=%1 err=%2").arg(tEnd).arg(y.L - expected)));
      QVERIFY(std::abs(y.s - T / m.k1 * (1 - std::exp(-tEnd * m.k1 / m.c1))) < 1e-12);
    }
  }

  void residualDeformationAfterUnloading() {
    // Load with T for t1, then release: the Voigt stretch recovers, the flow T t1 / c2 stays.
    const Material m;
    const double T = 2.0, L0 = 0.01, t1 = 5.0;
    auto load = [=](double t) { return t < t1 ? T : 0.0; };
    const auto y = integrateUnderTension(m, {L0, 0.0}, 80.0, 1e-3, load);
    const double residual = y.L - L0;
    QVERIFY2(std::abs(residual - T * t1 / m.c2) < 1e-6, qPrintable(QString::number(residual)));
    QVERIFY(residual > 0.5 * T * t1 / m.c2);  // the object keeps part of its deformation
    QVERIFY(std::abs(y.s) < 1e-7);            // the elastic part has recovered
  }

  void jacobianAgainstFiniteDifferences_data() {
    QTest::addColumn<double>("angle");
    QTest::addColumn<double>("stretch");
    QTest::newRow("stretched, moving") << 0.3 << 2e-4;
    QTest::newRow("compressed, oblique") << 2.1 << -5e-4;
  }
  void jacobianAgainstFiniteDifferences() {
    QFETCH(double, angle);
    QFETCH(double, stretch);
    const Material m;
    const Eigen::Vector2d zi(0.001, -0.002), vi(0.01, 0.02), vj(-0.03, 0.005);
    const Eigen::Vector2d zj = zi + 0.008 * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    auto force = [&](const Eigen::Vector2d& d, const Eigen::Vector2d& w, double s) {
      const auto k = rheo::elementKinematics(Eigen::Vector2d::Zero(), d, Eigen::Vector2d::Zero(), w);
      return Eigen::Vector3d((rheo::elementTension(m, k.rate, s) * k.e).x(),
                             (rheo::elementTension(m, k.rate, s) * k.e).y(),
                             rheo::elementStretchRate(m, k.rate, s));
    };
    const Eigen::Vector2d d = zj - zi, w = vj - vi;
    const auto J = rheo::elementJacobian(m, rheo::elementKinematics(zi, zj, vi, vj), stretch);
    for (int c = 0; c < 2; ++c) {
      const double hd = 1e-9, hw = 1e-7;
      Eigen::Vector2d ed = Eigen::Vector2d::Zero(), ew = Eigen::Vector2d::Zero();
      ed(c) = hd;
      ew(c) = hw;
      const Eigen::Vector3d fdD = (force(d + ed, w, stretch) - force(d - ed, w, stretch)) / (2 * hd);
      const Eigen::Vector3d fdW = (force(d, w + ew, stretch) - force(d, w - ew, stretch)) / (2 * hw);
      for (int r = 0; r < 2; ++r) {
        QVERIFY(std::abs(J.dF_dd(r, c) - fdD(r)) < 1e-5 * (1 + std::abs(fdD(r))));
        QVERIFY(std::abs(J.dF_dw(r, c) - fdW(r)) < 1e-6 * (1 + std::abs(fdW(r))));
      }
      QVERIFY(std::abs(J.dS_dd(c) - fdD(2)) < 1e-6 * (1 + std::abs(fdD(2))));
      QVERIFY(std::abs(J.dS_dw(c) - fdW(2)) < 1e-8);
    }
    const double hs = 1e-8;
    const Eigen::Vector3d fdS = (force(d, w, stretch + hs) - force(d, w, stretch - hs)) / (2 * hs);
    QVERIFY(std::abs(J.dF_ds.x() - fdS(0)) < 1e-5 && std::abs(J.dF_ds.y() - fdS(1)) < 1e-5);
    QVERIFY(std::abs(J.dS_ds - fdS(2)) < 1e-9);
  }
};

QTEST_APPLESS_MAIN(TestElement)
#include "tst_element.moc"
