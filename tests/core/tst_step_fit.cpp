// The fit of a long step's samples (core/step_fit.h): a polynomial of degree n <= 10 through n + 1
// Chebyshev-Lobatto points. It must reproduce polynomials up to degree n to rounding (and not those of
// degree n + 1), approximate smooth functions to rounding over a step much shorter than their scale, give
// the nodes' values exactly at the nodes, and show at its check points that it misses a function with a kink.
#include "core/step_fit.h"

#include <QtTest>
#include <array>
#include <cmath>
#include <functional>
#include <random>

using namespace rheo;

namespace {

// Fits f (two fields: f and 2 f) over [t0, t1] with the given degree; the worst error of the first field
// at n points.
double worstError(const std::function<double(double)>& f, double t0, double t1, int degree, int n,
                  StepFit& fit) {
  fit.reset(t0, t1, degree, 2);
  for (int j = 0; j < fit.points(); ++j) {
    fit.values(j)[0] = f(fit.node(j));
    fit.values(j)[1] = 2.0 * f(fit.node(j));
  }
  double worst = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double t = t0 + (t1 - t0) * k / n;
    double out[2];
    fit.evaluate(t, out);
    worst = std::max(worst, std::abs(out[0] - f(t)));
    if (out[1] != 2.0 * out[0] && std::abs(out[1] - 2.0 * out[0]) > 1e-15 * std::abs(out[1])) return 1e300;
  }
  return worst;
}

// The degrees the recorder uses: 2 q for CVODE's orders q = 1 ... 5 (Set 1's long steps: 3).
void fitDegrees() {
  QTest::addColumn<int>("degree");
  for (int degree = StepFit::kMaxDegree; degree >= 2; degree -= 2)
    QTest::newRow(qPrintable(QString("degree %1").arg(degree))) << degree;
}

}  // namespace

class TestStepFit : public QObject {
  Q_OBJECT
private slots:
  void nodesSpanTheStepAndTheChecksLieBetweenThem_data() {
    QTest::addColumn<int>("degree");
    QTest::addColumn<int>("check");  // the first check lies between nodes check and check + 1
    QTest::newRow("degree 10") << 10 << 3;
    QTest::newRow("degree 8") << 8 << 2;
    QTest::newRow("degree 6") << 6 << 1;
    QTest::newRow("degree 4") << 4 << 1;
    QTest::newRow("degree 2") << 2 << 0;
  }
  void nodesSpanTheStepAndTheChecksLieBetweenThem() {
    QFETCH(int, degree);
    QFETCH(int, check);
    StepFit fit;
    fit.reset(2.0, 2.5, degree, 1);
    QCOMPARE(fit.points(), degree + 1);
    QCOMPARE(fit.node(0), 2.5);
    QVERIFY(std::abs(fit.node(degree) - 2.0) < 1e-15);
    for (int j = 1; j <= degree; ++j) QVERIFY(fit.node(j) < fit.node(j - 1));
    // One check in each half, between two nodes, mirror images of each other.
    const int mirror = degree - 1 - check;
    QVERIFY(fit.checkPoint(0) < fit.node(check) && fit.checkPoint(0) > fit.node(check + 1));
    QVERIFY(fit.checkPoint(1) < fit.node(mirror) && fit.checkPoint(1) > fit.node(mirror + 1));
    QVERIFY(fit.checkPoint(0) > 2.25 && fit.checkPoint(1) < 2.25);
    QVERIFY(std::abs(fit.checkPoint(0) - 2.25 - (2.25 - fit.checkPoint(1))) < 1e-15);
  }

  void degreeOutsideTheRangeIsRefused() {
    StepFit fit;
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, fit.reset(0.0, 1.0, 1, 1));
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, fit.reset(0.0, 1.0, StepFit::kMaxDegree + 1, 1));
  }

  // Every polynomial up to the fit's degree to rounding; one of the next degree far from it.
  void reproducesPolynomialsUpToItsDegree() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    StepFit fit;
    for (int fitDegree = 2; fitDegree <= StepFit::kMaxDegree; fitDegree += 2)
      for (int degree = 0; degree <= fitDegree + 1; ++degree) {
        std::vector<double> c(static_cast<size_t>(degree + 1));
        for (double& x : c) x = u(rng);
        c.back() = 1.0;  // the leading term counts
        const double t0 = 7.3, t1 = 7.8;
        const auto p = [&c, t0](double t) {  // in (t - t0) / 0.5, so that every term matters
          const double x = (t - t0) / 0.5;
          double v = 0.0;
          for (size_t k = c.size(); k-- > 0;) v = v * x + c[k];
          return v;
        };
        const double error = worstError(p, t0, t1, fitDegree, 97, fit);
        const QString what =
            QString("fit of degree %1, polynomial of degree %2: %3").arg(fitDegree).arg(degree).arg(error);
        if (degree <= fitDegree)
          QVERIFY2(error < 1e-13, qPrintable(what));
        else
          QVERIFY2(error > 1e-9, qPrintable(what));  // ~ 2 (1/4)^(n+1) here, far above rounding
      }
  }

  // What the recorder relies on: positions moving as polynomials of order q give an area and a squared
  // distance to a segment's line of degree 2 q, which the fit of degree 2 q must reproduce and one of
  // degree 2 q - 2 does not.
  void reproducesAreaAndSquaredDistanceOfOrderQMotion_data() {
    QTest::addColumn<int>("order");
    QTest::newRow("order 5, CVODE's highest") << 5;
    QTest::newRow("order 3") << 3;
    QTest::newRow("order 1") << 1;
  }
  void reproducesAreaAndSquaredDistanceOfOrderQMotion() {
    QFETCH(int, order);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double t0 = 20.0, t1 = 20.5;
    std::vector<std::array<double, 6>> cx(5), cy(5);  // five vertices, Taylor coefficients in (t - t0) / 0.5
    for (int v = 0; v < 5; ++v)
      for (int k = 0; k < 6; ++k) {
        const double dx = 0.004 * u(rng), dy = 0.004 * u(rng);
        cx[v][k] = k == 0 ? 0.04 * std::cos(1.2566 * v) : k <= order ? dx : 0.0;
        cy[v][k] = k == 0 ? 0.04 * std::sin(1.2566 * v) : k <= order ? dy : 0.0;
      }
    const auto at = [t0](const std::array<double, 6>& c, double t) {
      const double x = (t - t0) / 0.5;
      double v = 0.0;
      for (int k = 5; k >= 0; --k) v = v * x + c[k];
      return v;
    };
    const auto area = [&](double t) {
      double a = 0.0;
      for (int v = 0; v < 5; ++v) {
        const int w = (v + 1) % 5;
        a += at(cx[v], t) * at(cy[w], t) - at(cx[w], t) * at(cy[v], t);
      }
      return 0.5 * a;
    };
    const auto squaredLineDistance = [&](double t) {  // vertex 0 to the line through (0.05, 0), (0, 0.05)
      const double d = (at(cx[0], t) + at(cy[0], t) - 0.05) / std::sqrt(2.0);
      return d * d;
    };
    StepFit fit;
    const double areaError = worstError(area, t0, t1, 2 * order, 101, fit);
    QVERIFY2(areaError < 1e-16, qPrintable(QString::number(areaError)));  // of 4e-3 m^2: rounding
    const double distanceError = worstError(squaredLineDistance, t0, t1, 2 * order, 101, fit);
    QVERIFY2(distanceError < 1e-17, qPrintable(QString::number(distanceError)));  // of ~1e-4 m^2
    if (order == 1) return;                                                       // no lower fit degree
    const double lowerAreaError = worstError(area, t0, t1, 2 * order - 2, 101, fit);
    const double lowerDistanceError = worstError(squaredLineDistance, t0, t1, 2 * order - 2, 101, fit);
    QVERIFY2(lowerAreaError > 1e-12 && lowerDistanceError > 1e-12,
             qPrintable(QString("%1 %2").arg(lowerAreaError).arg(lowerDistanceError)));
  }

  // Degrees 6 to 10 (orders 3 to 5). Lower ones miss the relaxation by up to 4e-7 over 0.5 s: the
  // recorder's check of the forces decides there.
  void approximatesASmoothFunctionToRounding_data() {
    QTest::addColumn<int>("degree");
    QTest::newRow("degree 10") << 10;
    QTest::newRow("degree 8") << 8;
    QTest::newRow("degree 6") << 6;
  }
  void approximatesASmoothFunctionToRounding() {
    QFETCH(int, degree);
    // A relaxation with the dough's 16 s time constant over a 0.5 s step, and a force-like ratio.
    StepFit fit;
    const double relax =
        worstError([](double t) { return 3.0 * std::exp(-t / 16.0); }, 10.0, 10.5, degree, 101, fit);
    QVERIFY2(relax < 1e-15, qPrintable(QString::number(relax)));
    const double ratio = worstError([](double t) { return 1.0 / std::hypot(0.007 + 1e-4 * t, 0.003); }, 4.0,
                                    4.5, degree, 101, fit);
    QVERIFY2(ratio < 1e-12, qPrintable(QString::number(ratio)));
  }

  void valuesAtTheNodesAreExact_data() { fitDegrees(); }
  void valuesAtTheNodesAreExact() {
    QFETCH(int, degree);
    StepFit fit;
    fit.reset(0.0, 1.0, degree, 1);
    for (int j = 0; j < fit.points(); ++j) fit.values(j)[0] = std::sin(3.0 * j) + 0.1 * j;
    for (int j = 0; j < fit.points(); ++j) {
      double out = 0.0;
      fit.evaluate(fit.node(j), &out);
      QCOMPARE(out, std::sin(3.0 * j) + 0.1 * j);
    }
  }

  void checkPointsSeeAKink_data() { fitDegrees(); }
  void checkPointsSeeAKink() {
    QFETCH(int, degree);
    // |t - c| inside the step: the interpolant misses it by far more than rounding at its check points,
    // which is how the recorder refuses such a fit.
    StepFit fit;
    const auto kink = [](double t) { return std::abs(t - 1.2345); };
    fit.reset(1.0, 1.5, degree, 1);
    for (int j = 0; j < fit.points(); ++j) fit.values(j)[0] = kink(fit.node(j));
    double worst = 0.0;
    for (int k = 0; k < StepFit::kChecks; ++k) {
      double out = 0.0;
      fit.evaluate(fit.checkPoint(k), &out);
      worst = std::max(worst, std::abs(out - kink(fit.checkPoint(k))));
    }
    QVERIFY2(worst > 1e-4, qPrintable(QString::number(worst)));
  }
};

QTEST_APPLESS_MAIN(TestStepFit)
#include "tst_step_fit.moc"
