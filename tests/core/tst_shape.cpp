// Tests of core/shape: areas and perimeters against closed forms, tangents against finite differences,
// arc-length resampling against independent arc-length integrals, B-spline identities, validation.
#include "core/shape.h"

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

ShapeSpec spec(ShapeKind kind) {
  ShapeSpec s;
  s.kind = kind;
  return s;
}
ShapeSpec superellipse(double exponent) {
  ShapeSpec s = spec(ShapeKind::Superellipse);
  s.exponent = exponent;
  return s;
}
ShapeSpec star(int lobes, double amplitude) {
  ShapeSpec s = spec(ShapeKind::Star);
  s.lobes = lobes;
  s.amplitude = amplitude;
  return s;
}
// An irregular convex-concave hexagon, counter-clockwise, m.
std::vector<Vec2> irregularPoints() {
  return {Vec2(0.05, 0.0),    Vec2(0.03, 0.04),    Vec2(-0.01, 0.02),
          Vec2(-0.04, 0.035), Vec2(-0.045, -0.02), Vec2(0.01, -0.05)};
}
ShapeSpec polygon(const std::vector<Vec2>& points) {
  ShapeSpec s = spec(ShapeKind::Polygon);
  s.points = points;
  return s;
}
ShapeSpec bspline(const std::vector<Vec2>& points, int degree) {
  ShapeSpec s = spec(ShapeKind::BSpline);
  s.points = points;
  s.degree = degree;
  return s;
}
ShapeSpec posed(ShapeSpec s, const Vec2& center, double rotation, double scale) {
  s.center = center;
  s.rotation = rotation;
  s.scale = scale;
  return s;
}

/// One row per kind (and a few variants): the curves most tests run over.
void addEveryKind() {
  QTest::addColumn<ShapeSpec>("shape");
  QTest::addColumn<int>(
      "pieces");  // the curve's pieces join at sigma = k/pieces (knots, corners, cusps); 0: one piece
  QTest::newRow("circle") << rheo::paperCircle() << 0;
  QTest::newRow("ellipse") << rheo::paperEllipse() << 0;
  QTest::newRow("ellipse posed") << posed(rheo::paperEllipse(), Vec2(0.3, -0.2), 0.7, 1.6) << 0;
  QTest::newRow("square") << rheo::paperSquare() << 4;
  QTest::newRow("superellipse n=4") << superellipse(4.0) << 4;
  QTest::newRow("superellipse n=1.5") << superellipse(1.5) << 4;
  QTest::newRow("superellipse n=0.7") << superellipse(0.7) << 4;
  QTest::newRow("star 5 lobes") << star(5, 0.2) << 0;
  QTest::newRow("star posed") << posed(star(3, 0.5), Vec2(-0.1, 0.05), -1.2, 0.8) << 0;
  QTest::newRow("polygon") << polygon(irregularPoints()) << 6;
  QTest::newRow("bspline degree 2") << bspline(irregularPoints(), 2) << 6;
  QTest::newRow("bspline degree 3") << bspline(irregularPoints(), 3) << 6;
  QTest::newRow("bspline degree 5 posed")
      << posed(bspline(irregularPoints(), 5), Vec2(1.0, 2.0), 2.0, 3.0) << 6;
}

double relativeError(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

/// Length of the curve between sigma0 and sigma1 by composite Simpson on |c'| (an independent integral).
double simpsonArc(const rheo::ClosedCurve& curve, double sigma0, double sigma1, int intervals) {
  const double h = (sigma1 - sigma0) / intervals;
  // The end is taken just inside: at a corner, tangent() belongs to the next edge.
  double sum = curve.tangent(sigma0).norm() + curve.tangent(sigma1 - 1e-9 * (sigma1 - sigma0)).norm();
  for (int k = 1; k < intervals; ++k) sum += (k % 2 ? 4.0 : 2.0) * curve.tangent(sigma0 + k * h).norm();
  return sum * h / 3.0;
}

/// Length of the curve between sigma0 and sigma1 as the sum of m chords, Richardson-extrapolated
/// from m and 2m (independent of tangent(); works where the speed is infinite, at cusps). The chords
/// crowd towards both ends (cosine spacing), where a cusp would be.
double chordArc(const rheo::ClosedCurve& curve, double sigma0, double sigma1, int m) {
  auto chords = [&](int count) {
    double sum = 0.0;
    Vec2 previous = curve.point(sigma0);
    for (int k = 1; k <= count; ++k) {
      const double u = 0.5 * (1.0 - std::cos(kPi * k / count));
      const Vec2 next = curve.point(k == count ? sigma1 : sigma0 + (sigma1 - sigma0) * u);
      sum += (next - previous).norm();
      previous = next;
    }
    return sum;
  };
  return (4.0 * chords(2 * m) - chords(m)) / 3.0;
}

/// Arc length of the ellipse (a cos t, b sin t) from t = 0 to t in [0, pi/2]: a (E(e) - E(pi/2 - t, e)).
double ellipseArc(double a, double b, double t) {
  const double e = std::sqrt(1.0 - b * b / (a * a));
  return a * (std::comp_ellint_2(e) - std::ellint_2(e, kPi / 2 - t));
}

}  // namespace

class TestShape : public QObject {
  Q_OBJECT

private slots:
  // A non-finite sigma gives a non-finite point, never undefined behaviour (fuzz_shape
  // found a NaN cast to int in the B-spline's span lookup; the sanitizer build runs this).
  void nonFiniteSigmaGivesNonFinitePoints() {
    const std::vector<ShapeSpec> shapes = {rheo::paperCircle(),
                                           rheo::paperEllipse(),
                                           rheo::paperSquare(),
                                           superellipse(4.0),
                                           star(5, 0.2),
                                           polygon({Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)}),
                                           bspline({Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)}, 3)};
    for (const ShapeSpec& spec : shapes) {
      const auto curve = makeCurve(spec);
      for (double sigma : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()}) {
        QVERIFY(!curve->point(sigma).allFinite());
        (void)curve->tangent(sigma);  // may stay finite (a polygon's edge direction); must not be UB
      }
      QVERIFY(curve->point(0.25).allFinite());
    }
  }

  // ---- areas
  void areaMatchesClosedForm_data() {
    QTest::addColumn<ShapeSpec>("shape");
    QTest::addColumn<double>("expected");  // m^2
    QTest::newRow("paper circle pi r^2") << rheo::paperCircle() << kPi * 0.04 * 0.04;
    QTest::newRow("paper ellipse pi a b") << rheo::paperEllipse() << kPi * 0.05 * 0.032;
    QTest::newRow("paper square 2 a^2") << rheo::paperSquare() << 2.0 * 0.05 * 0.05;
    QTest::newRow("superellipse n=2 is the ellipse") << superellipse(2.0) << kPi * 0.05 * 0.032;
    QTest::newRow("superellipse n=1 is a rhombus") << superellipse(1.0) << 2.0 * 0.05 * 0.032;
    QTest::newRow("triangle") << polygon({Vec2(0, 0), Vec2(0.1, 0), Vec2(0.02, 0.05)}) << 0.5 * 0.1 * 0.05;
    QTest::newRow("ellipse scaled 1.5")
        << posed(rheo::paperEllipse(), Vec2(2, 3), 0.4, 1.5) << kPi * 0.05 * 0.032 * 2.25;
    QTest::newRow("square rotated and moved")
        << posed(rheo::paperSquare(), Vec2(-1, 0.5), 0.3, 2.0) << 2.0 * 0.05 * 0.05 * 4.0;
  }
  void areaMatchesClosedForm() {
    QFETCH(ShapeSpec, shape);
    QFETCH(double, expected);
    const auto curve = rheo::makeCurve(shape);
    QVERIFY2(
        relativeError(curve->area(), expected) < 1e-14,
        qPrintable(QString::number(curve->area(), 'g', 17) + " vs " + QString::number(expected, 'g', 17)));
  }

  void paperAreasAreThePapersNumbers() {
    // The paper: the ellipse (a = 0.05, b = 0.032) has 5.03e-3 m^2, the square 0.005 m^2.
    QVERIFY(std::abs(rheo::makeCurve(rheo::paperEllipse())->area() - 5.03e-3) < 5e-6);
    QVERIFY(std::abs(rheo::makeCurve(rheo::paperSquare())->area() - 0.005) < 1e-17);
    // A cubic through the same control points rounds the corners off: integrating the uniform cubic
    // basis polynomials exactly (rational arithmetic, done once by hand) gives 61 a^2 / 45.
    ShapeSpec cubic = rheo::paperSquare();
    cubic.degree = 3;
    const double cubicArea = rheo::makeCurve(cubic)->area();
    qInfo("cubic B-spline through the square's vertices: %.6g m^2", cubicArea);
    QVERIFY(relativeError(cubicArea, 61.0 * 0.05 * 0.05 / 45.0) < 1e-14);
  }

  void areaMatchesDensePolygon_data() { addEveryKind(); }
  void areaMatchesDensePolygon() {
    // The exact formulas (and Green's theorem for B-splines) against an independent shoelace of a
    // dense sampling, Richardson-extrapolated from N and 2N points (the inscribed polygon's error
    // is O(1/N^2)).
    QFETCH(ShapeSpec, shape);
    const auto curve = rheo::makeCurve(shape);
    const double coarse = rheo::polygonArea(curve->sample(200000));
    const double fine = rheo::polygonArea(curve->sample(400000));
    const double dense = (4.0 * fine - coarse) / 3.0;
    QVERIFY2(relativeError(curve->area(), dense) < 1e-8,
             qPrintable(QString::number(curve->area(), 'g', 15) + " vs " + QString::number(dense, 'g', 15)));
  }

  void cubicBSplineAreaMatchesDensePolygon() {
    ShapeSpec cubic = rheo::paperSquare();
    cubic.degree = 3;
    const auto curve = rheo::makeCurve(cubic);
    const double dense = rheo::polygonArea(curve->sample(200000));
    QVERIFY(relativeError(curve->area(), dense) < 1e-9);
  }

  // ---- tangents
  void tangentMatchesCentralDifference_data() { addEveryKind(); }
  void tangentMatchesCentralDifference() {
    QFETCH(ShapeSpec, shape);
    QFETCH(int, pieces);
    const auto curve = rheo::makeCurve(shape);
    const double h = 1e-6;
    int checked = 0;
    double worst = 0.0;
    for (int j = 0; j < 97; ++j) {
      const double sigma = (j + 0.3183) / 97.0;
      if (pieces > 0) {
        const double u = sigma * pieces;
        if (std::abs(u - std::round(u)) < 1e-3) continue;  // the differences would straddle a corner
      }
      const Vec2 fd = (curve->point(sigma + h) - curve->point(sigma - h)) / (2.0 * h);
      const Vec2 t = curve->tangent(sigma);
      worst = std::max(worst, (fd - t).norm() / t.norm());
      ++checked;
    }
    QVERIFY(checked > 90);
    QVERIFY2(worst < 1e-6, qPrintable(QString("worst relative difference %1").arg(worst)));
  }

  void degreeOneTangentIsOneSidedFromAbove() {
    const auto square = rheo::makeCurve(rheo::paperSquare());
    // At sigma = 0.25 (vertex (0, a)) the tangent is that of the edge that starts there, times n = 4.
    const Vec2 t = square->tangent(0.25);
    QCOMPARE(t.x(), 4.0 * -0.05);
    QCOMPARE(t.y(), 4.0 * -0.05);
  }

  // ---- perimeter and arc length
  void perimeterMatchesClosedForm_data() {
    QTest::addColumn<ShapeSpec>("shape");
    QTest::addColumn<double>("expected");  // m
    const double e = std::sqrt(1.0 - 0.032 * 0.032 / (0.05 * 0.05));
    QTest::newRow("circle 2 pi r") << rheo::paperCircle() << 2.0 * kPi * 0.04;
    QTest::newRow("circle scaled") << posed(rheo::paperCircle(), Vec2(0.1, 0), 0.7, 2.5)
                                   << 2.0 * kPi * 0.04 * 2.5;
    QTest::newRow("square 4 a sqrt 2") << rheo::paperSquare() << 4.0 * 0.05 * std::sqrt(2.0);
    QTest::newRow("ellipse 4 a E(e)") << rheo::paperEllipse() << 4.0 * 0.05 * std::comp_ellint_2(e);
    QTest::newRow("ellipse scaled") << posed(rheo::paperEllipse(), Vec2(5, 5), 1.0, 0.5)
                                    << 0.5 * 4.0 * 0.05 * std::comp_ellint_2(e);
    QTest::newRow("superellipse n=1 rhombus") << superellipse(1.0) << 4.0 * std::hypot(0.05, 0.032);
  }
  void perimeterMatchesClosedForm() {
    QFETCH(ShapeSpec, shape);
    QFETCH(double, expected);
    const auto curve = rheo::makeCurve(shape);
    // The curve's own answer (the circle's 2 pi r) and the general one, from the arc-length table.
    for (const double perimeter : {curve->perimeter(), curve->ClosedCurve::perimeter()})
      QVERIFY2(relativeError(perimeter, expected) < 1e-13,
               qPrintable(QString::number(perimeter, 'g', 17) + " vs " + QString::number(expected, 'g', 17)));
  }

  void circleArcLengthParametersAreUniform() {
    const auto circle = rheo::makeCurve(posed(rheo::paperCircle(), Vec2(0.1, 0), 0.7, 2.5));
    // The circle's own answer (k / n) and the general one, from the arc-length table.
    for (const std::vector<double>& sigma :
         {circle->arcLengthParameters(37), circle->ClosedCurve::arcLengthParameters(37)}) {
      QCOMPARE(sigma.size(), std::size_t(37));
      QCOMPARE(sigma[0], 0.0);
      for (int k = 0; k < 37; ++k) QVERIFY(std::abs(sigma[static_cast<std::size_t>(k)] - k / 37.0) < 1e-13);
    }
    QVERIFY(relativeError(circle->ClosedCurve::perimeter(), circle->perimeter()) < 1e-14);
    // Equal arcs on a circle are equal chords.
    const std::vector<Vec2> p = circle->resampleArcLength(37);
    const double chord = 2.0 * 0.04 * 2.5 * std::sin(kPi / 37.0);  // posed: scaled by 2.5
    for (std::size_t k = 0; k < p.size(); ++k)
      QVERIFY(relativeError((p[(k + 1) % p.size()] - p[k]).norm(), chord) < 1e-12);
  }

  void ellipseArcLengthParametersMatchEllipticIntegrals() {
    // s(sigma_k) = k L / n to 1e-10 of L, with s from the incomplete elliptic integral (first quadrant).
    const double a = 0.05, b = 0.032;
    const auto ellipse = rheo::makeCurve(rheo::paperEllipse(a, b));
    const double perimeter = ellipse->perimeter();
    const int n = 200;
    const std::vector<double> sigma = ellipse->arcLengthParameters(n);
    double worst = 0.0;
    for (int k = 0; k <= n / 4; ++k) {
      const double s = ellipseArc(a, b, 2.0 * kPi * sigma[static_cast<std::size_t>(k)]);
      worst = std::max(worst, std::abs(s - perimeter * k / n) / perimeter);
    }
    qInfo("ellipse arc-length parameters: worst error %.3g of the perimeter", worst);
    QVERIFY(worst < 1e-10);
  }

  void resampledArcsAreEqual_data() { addEveryKind(); }
  void resampledArcsAreEqual() {
    // The arcs between consecutive resampled points, by an independent Simpson integral, are L/n.
    QFETCH(ShapeSpec, shape);
    QFETCH(int, pieces);
    // At a superellipse's cusps (n < 1) the speed is infinite: Simpson on |c'| cannot be used there,
    // a sum of chords can.
    const bool cusps = shape.kind == ShapeKind::Superellipse && shape.exponent < 1.0;
    auto arcBetween = [&](const rheo::ClosedCurve& c, double from, double to) {
      return cusps ? chordArc(c, from, to, 4000) : simpsonArc(c, from, to, 2000);
    };
    const auto curve = rheo::makeCurve(shape);
    const int n = 40;
    const std::vector<double> sigma = curve->arcLengthParameters(n);
    const double length = curve->perimeter();
    double worst = 0.0;
    for (int k = 0; k < n; ++k) {
      const double s0 = sigma[static_cast<std::size_t>(k)];
      const double s1 = k + 1 < n ? sigma[static_cast<std::size_t>(k) + 1] : 1.0;
      QVERIFY(s1 > s0);
      // Split the reference integral where the curve's pieces join.
      double arc = 0.0, from = s0;
      if (pieces > 0) {
        for (int c = 1; c <= pieces; ++c) {
          const double corner = static_cast<double>(c) / pieces;
          if (corner > from && corner < s1) {
            arc += arcBetween(*curve, from, corner);
            from = corner;
          }
        }
      }
      arc += arcBetween(*curve, from, s1);
      worst = std::max(worst, std::abs(arc - length / n) / (length / n));
    }
    qInfo("worst relative arc error %.3g", worst);
    QVERIFY2(worst < 1e-8, qPrintable(QString("worst relative arc error %1").arg(worst)));
  }

  void squareResamplesToEqualChordsAndExactCorners() {
    const double a = 0.05;
    const auto square = rheo::makeCurve(rheo::paperSquare(a));
    const std::vector<Vec2> p = square->resampleArcLength(36);  // 9 points per edge
    const double chord = a * std::sqrt(2.0) / 9.0;
    for (std::size_t k = 0; k < p.size(); ++k)
      QVERIFY(relativeError((p[(k + 1) % p.size()] - p[k]).norm(), chord) < 1e-13);
    QCOMPARE(p[9], Vec2(0.0, a));
    QCOMPARE(p[18], Vec2(-a, 0.0));
    QCOMPARE(p[27], Vec2(0.0, -a));
  }

  void polygonArcLengthParametersAreCornerExact() {
    // Unequal edges: s(sigma) on edge j is the length of the edges before it plus t |edge j|.
    const std::vector<Vec2> pts = irregularPoints();
    const auto curve = rheo::makeCurve(polygon(pts));
    const std::size_t m = pts.size();
    std::vector<double> before(m + 1, 0.0);
    for (std::size_t j = 0; j < m; ++j) before[j + 1] = before[j] + (pts[(j + 1) % m] - pts[j]).norm();
    QVERIFY(relativeError(curve->perimeter(), before[m]) < 1e-14);
    const int n = 50;
    const std::vector<double> sigma = curve->arcLengthParameters(n);
    for (int k = 0; k < n; ++k) {
      const double u = sigma[static_cast<std::size_t>(k)] * static_cast<double>(m);
      const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(u), m - 1);
      const double s = before[j] + (u - static_cast<double>(j)) * (before[j + 1] - before[j]);
      QVERIFY(std::abs(s - before[m] * k / n) < 1e-14 * before[m]);
    }
  }

  // ---- B-splines
  void degreeOneBSplineIsThePolygon() {
    const auto poly = rheo::makeCurve(polygon(irregularPoints()));
    const auto spline = rheo::makeCurve(bspline(irregularPoints(), 1));
    for (int j = 0; j < 1000; ++j) {
      const double sigma = j / 1000.0;
      QCOMPARE(spline->point(sigma), poly->point(sigma));
      QCOMPARE(spline->tangent(sigma), poly->tangent(sigma));
    }
    QCOMPARE(spline->area(), poly->area());
    QCOMPARE(spline->area(), rheo::polygonArea(irregularPoints()));
    QCOMPARE(spline->perimeter(), poly->perimeter());
  }

  void degreeOneLandsOnControlPoints() {
    // 49 points: (1/49) * 49 is not 1 in floating point, the case the span look-up must snap.
    std::vector<Vec2> pts;
    for (int k = 0; k < 49; ++k) {
      const double t = 2.0 * kPi * k / 49.0;
      pts.emplace_back(0.05 * std::cos(t) * (1.0 + 0.1 * (k % 3)), 0.03 * std::sin(t));
    }
    const auto curve = rheo::makeCurve(bspline(pts, 1));
    for (int k = 0; k < 49; ++k)
      QCOMPARE(curve->point(static_cast<double>(k) / 49.0), pts[static_cast<std::size_t>(k)]);
  }

  void uniformBSplineKnotValues() {
    // Independent closed forms of the uniform B-spline at a knot: degree 3 gives
    // (P_(k-1) + 4 P_k + P_(k+1)) / 6, degree 2 gives (P_(k-1) + P_k) / 2.
    const std::vector<Vec2> p = irregularPoints();
    const std::size_t n = p.size();
    const auto cubic = rheo::makeCurve(bspline(p, 3));
    const auto quadratic = rheo::makeCurve(bspline(p, 2));
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2& prev = p[(k + n - 1) % n];
      const Vec2 cubicKnot = (prev + 4.0 * p[k] + p[(k + 1) % n]) / 6.0;
      const Vec2 quadraticKnot = 0.5 * (prev + p[k]);
      const double sigma = static_cast<double>(k) / static_cast<double>(n);
      QVERIFY((cubic->point(sigma) - cubicKnot).norm() < 1e-16);
      QVERIFY((quadratic->point(sigma) - quadraticKnot).norm() < 1e-16);
    }
  }

  // ---- periodicity, pose, centroid
  void sigmaIsTakenModuloOne() {
    const auto curve = rheo::makeCurve(star(5, 0.2));
    QVERIFY((curve->point(1.3) - curve->point(0.3)).norm() < 1e-15);
    QVERIFY((curve->point(-0.25) - curve->point(0.75)).norm() < 1e-15);
    QVERIFY((curve->tangent(-0.25) - curve->tangent(0.75)).norm() < 1e-13);
  }

  void poseScalesRotatesThenTranslates() {
    const Vec2 center(0.3, -0.1);
    const double rotation = kPi / 2;
    const auto curve = rheo::makeCurve(posed(rheo::paperEllipse(), center, rotation, 2.0));
    // (a, 0) scaled by 2 then turned a quarter: (0, 2a), then moved.
    QVERIFY((curve->point(0.0) - (center + Vec2(0.0, 0.1))).norm() < 1e-15);
    QVERIFY((curve->point(0.25) - (center + Vec2(-0.064, 0.0))).norm() < 1e-15);
  }

  void centroidMatchesClosedForm_data() {
    QTest::addColumn<ShapeSpec>("shape");
    QTest::addColumn<Vec2>("expected");
    QTest::newRow("ellipse moved") << posed(rheo::paperEllipse(), Vec2(0.3, -0.2), 0.5, 1.2)
                                   << Vec2(0.3, -0.2);
    QTest::newRow("star moved") << posed(star(5, 0.3), Vec2(-0.05, 0.02), 0.1, 1.0) << Vec2(-0.05, 0.02);
    QTest::newRow("star, 2 lobes, moved")
        << posed(star(2, 0.8), Vec2(0.01, 0.03), 0.7, 2.0) << Vec2(0.01, 0.03);
    QTest::newRow("superellipse n=4 moved")
        << posed(superellipse(4.0), Vec2(-0.2, 0.1), -1.2, 0.5) << Vec2(-0.2, 0.1);
    QTest::newRow("triangle: mean of the vertices")
        << polygon({Vec2(0, 0), Vec2(0.1, 0), Vec2(0.02, 0.05)}) << Vec2(0.04, 0.05 / 3.0);
    // An L of a 2x1 and a 1x1 rectangle (units of 0.01 m): centroid by composition.
    QTest::newRow("L shape") << polygon({Vec2(0, 0), Vec2(0.02, 0), Vec2(0.02, 0.01), Vec2(0.01, 0.01),
                                         Vec2(0.01, 0.02), Vec2(0, 0.02)})
                             << Vec2((2 * 0.01 + 1 * 0.005) / 3.0, (2 * 0.005 + 1 * 0.015) / 3.0);
  }
  void centroidMatchesClosedForm() {
    QFETCH(ShapeSpec, shape);
    QFETCH(Vec2, expected);
    const auto curve = rheo::makeCurve(shape);
    // The curve's own answer (the centre, for the symmetric ones) and the general one, by Green's theorem.
    for (const Vec2& c : {curve->centroid(), curve->ClosedCurve::centroid()})
      QVERIFY2((c - expected).norm() < 1e-14,
               qPrintable(QString("(%1, %2)").arg(c.x(), 0, 'g', 17).arg(c.y(), 0, 'g', 17)));
  }

  // ---- self-intersection and polygon helpers
  void selfIntersection_data() {
    QTest::addColumn<ShapeSpec>("shape");
    QTest::addColumn<bool>("crosses");
    QTest::newRow("circle") << rheo::paperCircle() << false;
    QTest::newRow("ellipse") << rheo::paperEllipse() << false;
    QTest::newRow("square") << rheo::paperSquare() << false;
    QTest::newRow("star, deep lobes") << star(7, 0.9) << false;
    QTest::newRow("superellipse n=0.7") << superellipse(0.7) << false;
    QTest::newRow("concave polygon") << polygon(irregularPoints()) << false;
    // A figure eight: a counter-clockwise lobe of area 4 and a clockwise one of 1 (net +3), crossing at 0.
    const std::vector<Vec2> eight = {Vec2(2, -2), Vec2(2, 2), Vec2(-1, -1), Vec2(-1, 1)};
    QTest::newRow("figure-eight polygon") << polygon(eight) << true;
    QTest::newRow("figure-eight cubic")
        << bspline({Vec2(2, -2), Vec2(3, 0), Vec2(2, 2), Vec2(-1, -1), Vec2(-1.5, 0), Vec2(-1, 1)}, 3)
        << true;
  }
  void selfIntersection() {
    QFETCH(ShapeSpec, shape);
    QFETCH(bool, crosses);
    QCOMPARE(rheo::makeCurve(shape)->selfIntersects(), crosses);
  }
  // The ellipse, superellipse and star answer "simple" without a polygon: their dense polygons agree,
  // also at the extremes of their parameters.
  void curvesSimpleByConstructionAreSimple_data() {
    QTest::addColumn<ShapeSpec>("shape");
    QTest::newRow("ellipse 1:50, posed") << posed(rheo::paperEllipse(0.05, 0.001), Vec2(0.2, -0.1), 1.1, 3.0);
    QTest::newRow("superellipse n=0.3") << superellipse(0.3);
    QTest::newRow("superellipse n=40, posed") << posed(superellipse(40.0), Vec2(-1, 2), -0.4, 0.2);
    QTest::newRow("star, 12 lobes, A=0.99") << star(12, 0.99);
    QTest::newRow("star, 3 lobes, A=0.999, posed") << posed(star(3, 0.999), Vec2(0, 5), 2.0, 7.0);
  }
  void curvesSimpleByConstructionAreSimple() {
    QFETCH(ShapeSpec, shape);
    const auto curve = rheo::makeCurve(shape);
    QVERIFY(!curve->selfIntersects());
    QVERIFY(!rheo::polygonSelfIntersects(curve->sample(8192)));
  }

  void polygonHelpers() {
    const std::vector<Vec2> bowTie = {Vec2(0, 0), Vec2(1, 1), Vec2(1, 0), Vec2(0, 1)};
    QVERIFY(rheo::polygonSelfIntersects(bowTie));
    QCOMPARE(rheo::polygonArea(bowTie), 0.0);
    const std::vector<Vec2> unit = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
    QVERIFY(!rheo::polygonSelfIntersects(unit));
    QCOMPARE(rheo::polygonArea(unit), 1.0);
    std::vector<Vec2> clockwise(unit.rbegin(), unit.rend());
    QCOMPARE(rheo::polygonArea(clockwise), -1.0);
    // A vertex touching a non-adjacent edge counts as an intersection.
    QVERIFY(rheo::polygonSelfIntersects({Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(1, 0), Vec2(0, 2)}));
    // A spike that folds back along its own edge.
    QVERIFY(rheo::polygonSelfIntersects({Vec2(0, 0), Vec2(2, 0), Vec2(1, 0), Vec2(1, 1)}));
    QCOMPARE(rheo::distanceToPolygon(Vec2(0.5, 0.25), unit), 0.25);
    QCOMPARE(rheo::distanceToPolygon(Vec2(2.0, 0.5), unit), 1.0);
    QCOMPARE(rheo::distanceToPolygon(Vec2(4.0, 5.0), unit), 5.0);  // nearest is the corner (1, 1)
  }

  // ---- names, paper specs, validation
  void kindNamesRoundTrip() {
    const QStringList names = {"circle", "ellipse", "superellipse", "star", "polygon", "bspline"};
    for (const QString& name : names) {
      ShapeKind kind = ShapeKind::Circle;
      QVERIFY(rheo::shapeKindFromString(name.toStdString(), &kind));
      QCOMPARE(QString::fromStdString(rheo::toString(kind)), name);
    }
    ShapeKind untouched = ShapeKind::Star;
    QVERIFY(!rheo::shapeKindFromString("square", &untouched));
    QVERIFY(!rheo::shapeKindFromString("Circle", &untouched));
    QVERIFY(untouched == ShapeKind::Star);
  }

  void paperSpecs() {
    const ShapeSpec square = rheo::paperSquare();
    QVERIFY(square.kind == ShapeKind::BSpline);
    QCOMPARE(square.degree, 1);
    QCOMPARE(square.points.size(), std::size_t(4));
    QCOMPARE(square.points[0], Vec2(0.05, 0.0));
    QCOMPARE(square.points[1], Vec2(0.0, 0.05));
    const auto curve = rheo::makeCurve(square);
    QCOMPARE(curve->point(0.0), Vec2(0.05, 0.0));  // sigma = 0 is the vertex (a, 0)
    QCOMPARE(curve->point(0.5), Vec2(-0.05, 0.0));
    const auto circle = rheo::makeCurve(rheo::paperCircle());
    QCOMPARE(circle->point(0.0), Vec2(0.04, 0.0));  // the default ShapeSpec is this circle
    QCOMPARE(ShapeSpec().radius, 0.04);
    const ShapeSpec ellipse = rheo::paperEllipse();
    QCOMPARE(ellipse.a, 0.05);
    QCOMPARE(ellipse.b, 0.032);
  }

  void badParametersThrowWithTheirName_data() {
    QTest::addColumn<ShapeSpec>("shape");
    QTest::addColumn<QString>("prefix");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    ShapeSpec s;
    s = rheo::paperCircle(-1.0);
    QTest::newRow("negative radius") << s << "radius: must be > 0, got -1";
    s = rheo::paperCircle(nan);
    QTest::newRow("nan radius") << s << "radius: must be finite";
    s = rheo::paperEllipse(0.0, 0.03);
    QTest::newRow("zero a") << s << "a: must be > 0, got 0";
    s = rheo::paperEllipse(0.05, -0.5);
    QTest::newRow("negative b") << s << "b: must be > 0, got -0.5";
    s = superellipse(0.0);
    QTest::newRow("zero exponent") << s << "exponent: must be > 0";
    s = star(5, 1.0);
    QTest::newRow("amplitude 1") << s << "amplitude: must be in [0, 1), got 1";
    s = star(5, -0.1);
    QTest::newRow("negative amplitude") << s << "amplitude:";
    s = star(1, 0.2);
    QTest::newRow("one lobe") << s << "lobes: must be in [2, 64], got 1";
    s = star(65, 0.2);
    QTest::newRow("65 lobes") << s << "lobes: must be in [2, 64], got 65";
    s = superellipse(0.05);
    QTest::newRow("superellipse n=0.05") << s << "exponent: must be in [0.1, 100], got 0.05";
    s = polygon({Vec2(0, 0), Vec2(1, 0)});
    QTest::newRow("two points") << s << "points: need at least 3, got 2";
    s = polygon({Vec2(0, 0), Vec2(1, 0), Vec2(nan, 1)});
    QTest::newRow("nan point") << s << "points[2]: must be finite";
    s = polygon({Vec2(0, 0), Vec2(1, 0), Vec2(2, 0)});
    QTest::newRow("collinear points") << s << "points: enclose zero area";
    s = polygon({Vec2(0, 0), Vec2(0, 1), Vec2(1, 1), Vec2(1, 0)});
    QTest::newRow("clockwise polygon") << s << "points: are clockwise";
    s = polygon({Vec2(0, 0), Vec2(1, 0), Vec2(1, 0), Vec2(0, 1)});
    QTest::newRow("repeated vertex") << s << "points[2]: coincides with points[1]";
    s = bspline({Vec2(0, 0), Vec2(0, 1), Vec2(1, 1), Vec2(1, 0)}, 2);
    QTest::newRow("clockwise bspline") << s << "points: are clockwise";
    s = bspline(irregularPoints(), 0);
    QTest::newRow("degree 0") << s << "degree: must be in [1, 11], got 0";
    s = bspline(rheo::paperSquare().points, 4);
    QTest::newRow("degree = point count") << s << "degree: must be < the number of points (4), got 4";
    s = posed(rheo::paperCircle(), Vec2(0, 0), 0.0, 0.0);
    QTest::newRow("zero scale") << s << "scale: must be > 0, got 0";
    s = posed(rheo::paperCircle(), Vec2(inf, 0), 0.0, 1.0);
    QTest::newRow("infinite center") << s << "center: must be finite";
    s = posed(rheo::paperCircle(), Vec2(0, 0), nan, 1.0);
    QTest::newRow("nan rotation") << s << "rotation: must be finite";
  }
  void badParametersThrowWithTheirName() {
    QFETCH(ShapeSpec, shape);
    QFETCH(QString, prefix);
    try {
      (void)rheo::makeCurve(shape);
      QFAIL("makeCurve accepted a bad spec");
    } catch (const std::invalid_argument& e) {
      QVERIFY2(QString::fromUtf8(e.what()).startsWith(prefix), e.what());
    }
  }
};

QTEST_APPLESS_MAIN(TestShape)
#include "tst_shape.moc"
