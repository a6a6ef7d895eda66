// The fit of a long step's samples (core/step_fit.h): a polynomial of degree 10 through Chebyshev-Lobatto
// points. It must reproduce polynomials up to degree 10 to rounding, approximate smooth functions to
// rounding over a step much shorter than their scale, give the nodes' values exactly at the nodes, and
// show at its check points that it misses a function with a kink.
#include "core/step_fit.h"

#include <QtTest>
#include <array>
#include <cmath>
#include <functional>
#include <random>

using namespace rheo;

namespace {

// Fits f (two fields: f and 2 f) over [t0, t1]; the worst error of the first field at n points.
double worstError(const std::function<double(double)>& f, double t0, double t1, int n, StepFit& fit) {
  fit.reset(t0, t1, 2);
  for (int j = 0; j < StepFit::kPoints; ++j) {
    fit.values(j)[0] = f(fit.node(j));
    fit.values(j)[1] = 2.0 * f(fit.node(j));
  }
  fit.finish();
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

}  // namespace

class TestStepFit : public QObject {
  Q_OBJECT
private slots:
  void nodesSpanTheStepAndTheChecksLieBetweenThem() {
    StepFit fit;
    fit.reset(2.0, 2.5, 1);
    QCOMPARE(fit.node(0), 2.5);
    QVERIFY(std::abs(fit.node(StepFit::kDegree) - 2.0) < 1e-15);
    for (int j = 1; j <= StepFit::kDegree; ++j) QVERIFY(fit.node(j) < fit.node(j - 1));
    // One check in each half, between two nodes.
    QVERIFY(fit.checkPoint(0) < fit.node(3) && fit.checkPoint(0) > fit.node(4) && fit.checkPoint(0) > 2.25);
    QVERIFY(fit.checkPoint(1) < fit.node(6) && fit.checkPoint(1) > fit.node(7) && fit.checkPoint(1) < 2.25);
  }

  void reproducesPolynomialsUpToDegreeTen() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    StepFit fit;
    for (int degree = 0; degree <= StepFit::kDegree; ++degree) {
      std::vector<double> c(static_cast<size_t>(degree + 1));
      for (double& x : c) x = u(rng);
      const double t0 = 7.3, t1 = 7.8;
      const auto p = [&c, t0](double t) {  // in (t - t0) / 0.5, so that every term matters
        const double x = (t - t0) / 0.5;
        double v = 0.0;
        for (size_t k = c.size(); k-- > 0;) v = v * x + c[k];
        return v;
      };
      const double error = worstError(p, t0, t1, 97, fit);
      QVERIFY2(error < 1e-13, qPrintable(QString("degree %1: %2").arg(degree).arg(error)));
    }
  }

  // What the recorder relies on: positions moving as polynomials of CVODE's highest order, 5, give an
  // area and a squared distance to a segment's line of degree 10, which the fit must reproduce.
  void reproducesAreaAndSquaredDistanceOfOrderFiveMotion() {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double t0 = 20.0, t1 = 20.5;
    std::vector<std::array<double, 6>> cx(5), cy(5);  // five vertices, Taylor coefficients in (t - t0) / 0.5
    for (int v = 0; v < 5; ++v)
      for (int k = 0; k < 6; ++k) {
        cx[v][k] = k == 0 ? 0.04 * std::cos(1.2566 * v) : 0.004 * u(rng);
        cy[v][k] = k == 0 ? 0.04 * std::sin(1.2566 * v) : 0.004 * u(rng);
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
    const double areaError = worstError(area, t0, t1, 101, fit);
    QVERIFY2(areaError < 1e-16, qPrintable(QString::number(areaError)));  // of 4e-3 m^2: rounding
    const double distanceError = worstError(squaredLineDistance, t0, t1, 101, fit);
    QVERIFY2(distanceError < 1e-17, qPrintable(QString::number(distanceError)));  // of ~1e-4 m^2
  }

  void approximatesASmoothFunctionToRounding() {
    // A relaxation with the dough's 16 s time constant over a 0.5 s step, and a force-like ratio.
    StepFit fit;
    const double relax = worstError([](double t) { return 3.0 * std::exp(-t / 16.0); }, 10.0, 10.5, 101, fit);
    QVERIFY2(relax < 1e-15, qPrintable(QString::number(relax)));
    const double ratio =
        worstError([](double t) { return 1.0 / std::hypot(0.007 + 1e-4 * t, 0.003); }, 4.0, 4.5, 101, fit);
    QVERIFY2(ratio < 1e-12, qPrintable(QString::number(ratio)));
  }

  void valuesAtTheNodesAreExact() {
    StepFit fit;
    fit.reset(0.0, 1.0, 1);
    for (int j = 0; j < StepFit::kPoints; ++j) fit.values(j)[0] = std::sin(3.0 * j) + 0.1 * j;
    fit.finish();
    for (int j = 0; j < StepFit::kPoints; ++j) {
      double out = 0.0;
      fit.evaluate(fit.node(j), &out);
      QCOMPARE(out, std::sin(3.0 * j) + 0.1 * j);
    }
  }

  void checkPointsSeeAKink() {
    // |t - c| inside the step: the interpolant misses it by far more than rounding at its check points,
    // which is how the recorder refuses such a fit.
    StepFit fit;
    const auto kink = [](double t) { return std::abs(t - 1.2345); };
    fit.reset(1.0, 1.5, 1);
    for (int j = 0; j < StepFit::kPoints; ++j) fit.values(j)[0] = kink(fit.node(j));
    fit.finish();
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
