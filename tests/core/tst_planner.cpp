// Tests of core/planner (the paper's eq. 15-17): the planned sigma_i against a dense brute-force scan
// of eq. 15, analytic closest points on the ellipse and the square, the documented tie-break, weights.
#include "core/planner.h"

#include <QtTest>

#include <cmath>
#include <numbers>
#include <stdexcept>

using rheo::ShapeKind;
using rheo::ShapeSpec;
using rheo::Vec2;

Q_DECLARE_METATYPE(rheo::ShapeSpec)

namespace {

constexpr double kPi = std::numbers::pi;

/// n contacts equally spaced on a circle of the given radius, the first at angle0 (rad).
std::vector<Vec2> contactsOnCircle(int n, double radius, double angle0 = 0.0) {
  std::vector<Vec2> contacts;
  for (int k = 0; k < n; ++k) {
    const double t = angle0 + 2.0 * kPi * k / n;
    contacts.emplace_back(radius * std::cos(t), radius * std::sin(t));
  }
  return contacts;
}

double weightedEnergy(const rheo::ClosedCurve& curve, const Vec2& p, double sigma, const Vec2& w) {
  const Vec2 e = p - curve.point(sigma);
  return w.x() * e.x() * e.x() + w.y() * e.y() * e.y();
}

/// The reference: the best of `samples` equally spaced sigma (the first on a tie), then golden-section
/// refinement between its neighbours. Written here, independently of the planner.
double bruteForceSigma(const rheo::ClosedCurve& curve, const Vec2& p, const Vec2& w, int samples) {
  int best = 0;
  double least = weightedEnergy(curve, p, 0.0, w);
  for (int k = 1; k < samples; ++k) {
    const double e = weightedEnergy(curve, p, static_cast<double>(k) / samples, w);
    if (e < least) {
      least = e;
      best = k;
    }
  }
  double a = static_cast<double>(best - 1) / samples, b = static_cast<double>(best + 1) / samples;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = weightedEnergy(curve, p, x1, w), f2 = weightedEnergy(curve, p, x2, w);
  for (int it = 0; it < 100; ++it) {
    if (f1 <= f2) {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = weightedEnergy(curve, p, x1, w);
    } else {
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = weightedEnergy(curve, p, x2, w);
    }
  }
  const double s = 0.5 * (a + b);
  return s - std::floor(s);
}

/// |s - t| on the unit circle of parameters.
double periodicDistance(double s, double t) {
  const double d = std::abs(s - t);
  return std::min(d, 1.0 - d);
}

ShapeSpec star() {
  ShapeSpec s;
  s.kind = ShapeKind::Star;
  s.radius = 0.04;
  s.lobes = 5;
  s.amplitude = 0.25;
  return s;
}
ShapeSpec cubicSquare() {
  ShapeSpec s = rheo::paperSquare();
  s.degree = 3;
  return s;
}
ShapeSpec superellipse() {
  ShapeSpec s;
  s.kind = ShapeKind::Superellipse;
  s.exponent = 4.0;
  s.rotation = 0.3;
  return s;
}
ShapeSpec pentagon() {
  ShapeSpec s;
  s.kind = ShapeKind::Polygon;
  s.points = {Vec2(0.05, 0.0), Vec2(0.02, 0.045), Vec2(-0.04, 0.03), Vec2(-0.035, -0.03), Vec2(0.015, -0.05)};
  return s;
}

/// The paper's ellipse with a broken derivative: every NLopt gradient is NaN, so the planner has to
/// take its golden-section fallback. Defined here, outside core, as any user's curve could be.
class EllipseWithoutDerivative final : public rheo::ClosedCurve {
public:
  Vec2 point(double sigma) const override {
    const double t = 2.0 * kPi * sigma;
    return Vec2(0.05 * std::cos(t), 0.032 * std::sin(t));
  }
  Vec2 tangent(double) const override { return Vec2::Constant(std::numeric_limits<double>::quiet_NaN()); }
};

}  // namespace

class TestPlanner : public QObject {
  Q_OBJECT

private slots:
  void circleToEllipseMatchesBruteForce() {
    // The paper's Task 1: 36 contacts on the r = 0.04 m circle, the a = 0.05, b = 0.032 ellipse.
    const auto ellipse = rheo::makeCurve(rheo::paperEllipse());
    const std::vector<Vec2> contacts = contactsOnCircle(36, 0.04);
    const rheo::PlanResult plan = rheo::planTargets(contacts, *ellipse);
    QCOMPARE(plan.sigma.size(), contacts.size());
    double worst = 0.0;
    std::vector<double> reference;
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      reference.push_back(bruteForceSigma(*ellipse, contacts[i], Vec2(1, 1), 1000000));
      worst = std::max(worst, periodicDistance(plan.sigma[i], reference.back()));
    }
    qInfo("36 contacts, circle to ellipse: worst |sigma - brute force| = %.3g", worst);
    QVERIFY(worst < 1e-6);
    // The planner's optimum is at least as good as the reference's.
    QVERIFY(plan.energy <= rheo::planEnergy(contacts, *ellipse, reference, Vec2(1, 1)) * (1.0 + 1e-12));
  }

  void ellipseAxisContactsMapToQuarterParameters_data() {
    QTest::addColumn<double>("angleDeg");
    QTest::addColumn<double>("sigma");
    QTest::newRow("0 deg") << 0.0 << 0.0;
    QTest::newRow("90 deg") << 90.0 << 0.25;
    QTest::newRow("180 deg") << 180.0 << 0.5;
    QTest::newRow("270 deg") << 270.0 << 0.75;
  }
  void ellipseAxisContactsMapToQuarterParameters() {
    // By symmetry the closest point of the ellipse to a point on an axis is the vertex on that axis
    // (for (0.04, 0) because 0.04 is beyond the vertex's centre of curvature a - b^2/a = 0.0295).
    QFETCH(double, angleDeg);
    QFETCH(double, sigma);
    const auto ellipse = rheo::makeCurve(rheo::paperEllipse());
    const double t = angleDeg * kPi / 180.0;
    const std::vector<Vec2> contact = {Vec2(0.04 * std::cos(t), 0.04 * std::sin(t))};
    const rheo::PlanResult plan = rheo::planTargets(contact, *ellipse);
    QVERIFY2(periodicDistance(plan.sigma[0], sigma) < 1e-10,
             qPrintable(QString::number(plan.sigma[0], 'g', 17)));
    // The same contacts inside the 36-point plan.
    const rheo::PlanResult all = rheo::planTargets(contactsOnCircle(36, 0.04), *ellipse);
    QVERIFY(periodicDistance(all.sigma[static_cast<std::size_t>(std::lround(angleDeg / 10.0))], sigma) <
            1e-10);
  }

  void squareTargetsLieOnEdgesAwayFromCorners() {
    const double a = 0.05;
    const ShapeSpec spec = rheo::paperSquare(a);
    const auto square = rheo::makeCurve(spec);
    const std::vector<Vec2> contacts = contactsOnCircle(36, 0.04);
    const rheo::PlanResult plan = rheo::planTargets(contacts, *square);
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const Vec2& target = plan.targets[i];
      QVERIFY(rheo::distanceToPolygon(target, spec.points) < 1e-16);
      for (const Vec2& corner : spec.points) QVERIFY((target - corner).norm() > 1e-3);
      // The target is the closest point of the square: its distance is the polygon distance.
      const double d = (contacts[i] - target).norm();
      QVERIFY(std::abs(d - rheo::distanceToPolygon(contacts[i], spec.points)) < 1e-14);
    }
  }

  void squareTiesGoToTheSmallerSigma_data() {
    // A contact at (0.04, 0) is equally close to the edge (a,0)-(0,a) at t = (a - 0.04) / (2a) = 0.1,
    // i.e. sigma = 0.025, and to the edge (0,-a)-(a,0) at sigma = 0.975. planner.h: the smaller wins.
    QTest::addColumn<double>("angleDeg");
    QTest::addColumn<double>("sigma");
    QTest::newRow("0 deg") << 0.0 << 0.025;
    QTest::newRow("90 deg") << 90.0 << 0.225;
    QTest::newRow("180 deg") << 180.0 << 0.475;
    QTest::newRow("270 deg") << 270.0 << 0.725;
  }
  void squareTiesGoToTheSmallerSigma() {
    QFETCH(double, angleDeg);
    QFETCH(double, sigma);
    const auto square = rheo::makeCurve(rheo::paperSquare());
    const double t = angleDeg * kPi / 180.0;
    const std::vector<Vec2> contact = {Vec2(0.04 * std::cos(t), 0.04 * std::sin(t))};
    const rheo::PlanResult plan = rheo::planTargets(contact, *square);
    QVERIFY2(std::abs(plan.sigma[0] - sigma) < 1e-10, qPrintable(QString::number(plan.sigma[0], 'g', 17)));
    const rheo::PlanResult all = rheo::planTargets(contactsOnCircle(36, 0.04), *square);
    QVERIFY(std::abs(all.sigma[static_cast<std::size_t>(std::lround(angleDeg / 10.0))] - sigma) < 1e-10);
  }

  void squareCornerSeeds_data() {
    QTest::addColumn<Vec2>("contact");
    QTest::addColumn<int>("seedSamples");
    QTest::addColumn<double>("sigma");
    // Outside, in the corner's normal cone: the corner itself is the closest point.
    QTest::newRow("outside corner (a,0)") << Vec2(0.06, 0.001) << 720 << 0.0;
    QTest::newRow("outside corner (0,a), corner off the seed grid") << Vec2(0.001, 0.06) << 721 << 0.25;
    // Inside, next to the corner: the seed scan's best sample is the corner, the energy falls on both
    // edges; t = (a - 0.0499) / (2a) = 0.001 on either, and the smaller sigma, 0.00025, wins.
    QTest::newRow("inside next to corner (a,0)") << Vec2(0.0499, 0.0) << 720 << 0.00025;
  }
  void squareCornerSeeds() {
    QFETCH(Vec2, contact);
    QFETCH(int, seedSamples);
    QFETCH(double, sigma);
    const auto square = rheo::makeCurve(rheo::paperSquare());
    rheo::PlannerOptions options;
    options.seedSamples = seedSamples;
    const rheo::PlanResult plan = rheo::planTargets({contact}, *square, options);
    QVERIFY2(periodicDistance(plan.sigma[0], sigma) < 1e-9,
             qPrintable(QString::number(plan.sigma[0], 'g', 17)));
    const double d = (contact - plan.targets[0]).norm();
    QVERIFY(std::abs(d - rheo::distanceToPolygon(contact, rheo::paperSquare().points)) < 1e-12);
  }

  void weightsChangeTheResultAsTheWeightedDistanceSays() {
    const auto ellipse = rheo::makeCurve(rheo::paperEllipse());
    const std::vector<Vec2> contacts = contactsOnCircle(36, 0.04);
    rheo::PlannerOptions weighted;
    weighted.weight = Vec2(1.0, 4.0);  // an error in y costs four times one in x
    const rheo::PlanResult plain = rheo::planTargets(contacts, *ellipse);
    const rheo::PlanResult heavyY = rheo::planTargets(contacts, *ellipse, weighted);
    double worst = 0.0, largestShift = 0.0;
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const Vec2& p = contacts[i];
      worst = std::max(
          worst, periodicDistance(heavyY.sigma[i], bruteForceSigma(*ellipse, p, weighted.weight, 200000)));
      largestShift = std::max(largestShift, periodicDistance(heavyY.sigma[i], plain.sigma[i]));
      // Each is optimal for its own weighting and no better for the other's.
      QVERIFY(weightedEnergy(*ellipse, p, heavyY.sigma[i], weighted.weight) <=
              weightedEnergy(*ellipse, p, plain.sigma[i], weighted.weight) + 1e-18);
      QVERIFY(weightedEnergy(*ellipse, p, plain.sigma[i], Vec2(1, 1)) <=
              weightedEnergy(*ellipse, p, heavyY.sigma[i], Vec2(1, 1)) + 1e-18);
      // Off the axes the heavier y weight pulls the target's y towards the contact's.
      if (std::abs(p.x()) > 1e-3 && std::abs(p.y()) > 1e-3)
        QVERIFY(std::abs(heavyY.targets[i].y() - p.y()) < std::abs(plain.targets[i].y() - p.y()));
    }
    qInfo("weights (1, 4): worst |sigma - brute force| = %.3g, largest shift from W = I: %.3g", worst,
          largestShift);
    QVERIFY(worst < 1e-6);
    QVERIFY(largestShift > 1e-3);
  }

  void energyIsPlanEnergyAtTheReturnedSigma_data() {
    QTest::addColumn<ShapeSpec>("shape");
    QTest::newRow("ellipse") << rheo::paperEllipse();
    QTest::newRow("square") << rheo::paperSquare();
    QTest::newRow("star") << star();
  }
  void energyIsPlanEnergyAtTheReturnedSigma() {
    QFETCH(ShapeSpec, shape);
    const auto curve = rheo::makeCurve(shape);
    const std::vector<Vec2> contacts = contactsOnCircle(24, 0.04, 0.1);
    rheo::PlannerOptions options;
    options.weight = Vec2(2.0, 0.5);
    const rheo::PlanResult plan = rheo::planTargets(contacts, *curve, options);
    QCOMPARE(plan.energy, rheo::planEnergy(contacts, *curve, plan.sigma, options.weight));
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      QVERIFY(plan.sigma[i] >= 0.0 && plan.sigma[i] < 1.0);
      QCOMPARE(plan.targets[i], curve->point(plan.sigma[i]));
    }
    // Deterministic: the same input gives bit-identical output.
    const rheo::PlanResult again = rheo::planTargets(contacts, *curve, options);
    QCOMPARE(again.sigma, plan.sigma);
    QCOMPARE(again.energy, plan.energy);
  }

  void otherCurvesMatchBruteForce_data() {
    QTest::addColumn<ShapeSpec>("shape");
    QTest::newRow("star") << star();
    QTest::newRow("cubic B-spline") << cubicSquare();
    QTest::newRow("superellipse rotated") << superellipse();
    QTest::newRow("pentagon") << pentagon();
  }
  void otherCurvesMatchBruteForce() {
    QFETCH(ShapeSpec, shape);
    const auto curve = rheo::makeCurve(shape);
    const std::vector<Vec2> contacts = contactsOnCircle(12, 0.035, 0.12);
    const rheo::PlanResult plan = rheo::planTargets(contacts, *curve);
    double worst = 0.0;
    for (std::size_t i = 0; i < contacts.size(); ++i)
      worst = std::max(
          worst, periodicDistance(plan.sigma[i], bruteForceSigma(*curve, contacts[i], Vec2(1, 1), 1000000)));
    qInfo("worst |sigma - brute force| = %.3g", worst);
    QVERIFY(worst < 1e-6);
  }

  void brokenGradientFallsBackToGoldenSection() {
    const EllipseWithoutDerivative broken;
    const auto ellipse = rheo::makeCurve(rheo::paperEllipse());
    const std::vector<Vec2> contacts = contactsOnCircle(12, 0.04, 0.05);
    const rheo::PlanResult plan = rheo::planTargets(contacts, broken);
    double worst = 0.0;
    for (std::size_t i = 0; i < contacts.size(); ++i)
      worst = std::max(worst, periodicDistance(plan.sigma[i],
                                               bruteForceSigma(*ellipse, contacts[i], Vec2(1, 1), 1000000)));
    qInfo("golden-section fallback: worst |sigma - brute force| = %.3g", worst);
    QVERIFY(worst < 1e-6);
    QVERIFY(std::isfinite(plan.energy));
  }

  void noContactsIsAnEmptyPlan() {
    const auto ellipse = rheo::makeCurve(rheo::paperEllipse());
    const rheo::PlanResult plan = rheo::planTargets({}, *ellipse);
    QVERIFY(plan.sigma.empty());
    QVERIFY(plan.targets.empty());
    QCOMPARE(plan.energy, 0.0);
  }

  void badInputThrowsWithTheName_data() {
    QTest::addColumn<int>("which");
    QTest::addColumn<QString>("prefix");
    QTest::newRow("zero weight") << 0 << "weight:";
    QTest::newRow("too few seed samples") << 1 << "seedSamples: must be >= 3, got 2";
    QTest::newRow("zero tolerance") << 2 << "tolerance:";
    QTest::newRow("nan contact") << 3 << "contacts[1]: must be finite";
    QTest::newRow("sigma count") << 4 << "sigma: has 1 values for 2 contacts";
  }
  void badInputThrowsWithTheName() {
    QFETCH(int, which);
    QFETCH(QString, prefix);
    const auto ellipse = rheo::makeCurve(rheo::paperEllipse());
    std::vector<Vec2> contacts = {Vec2(0.04, 0.0), Vec2(0.0, 0.04)};
    rheo::PlannerOptions options;
    if (which == 0) options.weight = Vec2(0.0, 1.0);
    if (which == 1) options.seedSamples = 2;
    if (which == 2) options.tolerance = 0.0;
    if (which == 3) contacts[1].x() = std::numeric_limits<double>::quiet_NaN();
    try {
      if (which == 4)
        (void)rheo::planEnergy(contacts, *ellipse, {0.0}, Vec2(1, 1));
      else
        (void)rheo::planTargets(contacts, *ellipse, options);
      QFAIL("bad input was accepted");
    } catch (const std::invalid_argument& e) {
      QVERIFY2(QString::fromUtf8(e.what()).startsWith(prefix), e.what());
    }
  }
};

QTEST_APPLESS_MAIN(TestPlanner)
#include "tst_planner.moc"
