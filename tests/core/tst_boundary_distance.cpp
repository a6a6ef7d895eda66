// The boundary error's polygon distance (core/boundary_distance.h) searches from each point's last
// closest segment and skips blocks of segments on the first search: it must give what a plain scan
// over all segments gives, on the first call and as the points move.
#include "core/boundary_distance.h"

#include <Eigen/Geometry>
#include <QtTest>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

using namespace rheo;
using Vec2 = Eigen::Vector2d;

namespace {

double scanDistance(const std::vector<Vec2>& polygon, const Vec2& p) {
  double best = 1e300;
  for (size_t s = 0; s < polygon.size(); ++s) {
    const Vec2 a = polygon[s], ab = polygon[(s + 1) % polygon.size()] - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

double scanMean(const std::vector<Vec2>& polygon, const std::vector<Vec2>& points) {
  double sum = 0.0;
  for (const Vec2& p : points) sum += scanDistance(polygon, p);
  return sum / static_cast<double>(points.size());
}

// A star-like polygon: radius varying with the angle, so that distances have several local minima.
std::vector<Vec2> star(int vertices, double wobble) {
  std::vector<Vec2> polygon;
  for (int k = 0; k < vertices; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / vertices;
    const double r = 0.04 * (1.0 + wobble * std::cos(5.0 * phi));
    polygon.emplace_back(r * std::cos(phi), r * std::sin(phi));
  }
  return polygon;
}

}  // namespace

class TestBoundaryDistance : public QObject {
  Q_OBJECT
private slots:
  // The first call for a point searches every segment (skipping blocks that cannot hold the closest).
  void firstCallMatchesAPlainScan_data() {
    QTest::addColumn<int>("vertices");
    QTest::addColumn<double>("wobble");
    QTest::newRow("4096-gon circle") << 4096 << 0.0;  // the engine's desired polygon size
    QTest::newRow("4096-gon star") << 4096 << 0.3;
    QTest::newRow("63-gon star (one partial block)") << 63 << 0.3;
    QTest::newRow("130-gon star") << 130 << 0.5;
    QTest::newRow("triangle") << 3 << 0.0;
  }
  void firstCallMatchesAPlainScan() {
    QFETCH(int, vertices);
    QFETCH(double, wobble);
    const std::vector<Vec2> polygon = star(vertices, wobble);
    std::mt19937 rng(11);
    std::normal_distribution<double> g(0.0, 0.02);
    for (int k = 0; k < 200; ++k) {
      const std::vector<Vec2> point{Vec2(g(rng), g(rng))};
      BoundaryDistance distance(polygon);
      const double fast = distance.meanDistance(point), plain = scanMean(polygon, point);
      QVERIFY2(std::abs(fast - plain) <= 1e-15 + 1e-12 * plain,
               qPrintable(QString("%1 vs %2").arg(fast).arg(plain)));
    }
  }

  // Later calls walk from the last closest segment, trusted within the distance a certificate gives.
  // Near a convex boundary, as the engine's boundary nodes are near the paper's desired shapes, that finds
  // the closest segment as the points drift, and a point is rarely certified again.
  void driftingPointsNearAConvexBoundary_data() {
    QTest::addColumn<int>("vertices");
    QTest::addColumn<int>("maxCertificates");  // of the 21 600 calls
    // A point moves about 0.4 mm a call and is trusted for about half the reach (5 % of the polygon's
    // size: 2.8 mm) on a smooth boundary: about one call in seven certifies.
    QTest::newRow("4096-gon circle") << 4096 << 21600 / 5;
    // A basin ends where the polygon turns by 0.5 rad: at each vertex of the square, every 6 of the
    // 100-gon. Near a vertex the segment past it is as near as the vertex: certified at each call there.
    QTest::newRow("square") << 4 << 21600 / 3;
    QTest::newRow("100-gon") << 100 << 21600 / 3;
  }
  void driftingPointsNearAConvexBoundary() {
    QFETCH(int, vertices);
    QFETCH(int, maxCertificates);
    const std::vector<Vec2> polygon = star(vertices, 0.0);
    BoundaryDistance distance(polygon);
    std::mt19937 rng(11);
    std::normal_distribution<double> g(0.0, 0.002);
    std::vector<Vec2> points;
    for (int k = 0; k < 72; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 72;
      points.emplace_back(0.04 * std::cos(phi) + g(rng), 0.04 * std::sin(phi) + g(rng));
    }
    for (int round = 0; round < 300; ++round) {
      const double fast = distance.meanDistance(points), plain = scanMean(polygon, points);
      QVERIFY2(std::abs(fast - plain) <= 1e-15 + 1e-12 * plain,
               qPrintable(QString("round %1: %2 vs %3").arg(round).arg(fast).arg(plain)));
      for (Vec2& p : points) {
        p = Eigen::Rotation2Dd(0.01) * p;  // 0.4 mm along the boundary per call
        p += Vec2(0.1 * g(rng), 0.1 * g(rng));
      }
    }
    QVERIFY2(distance.certificates() < maxCertificates, qPrintable(QString::number(distance.certificates())));
  }

  // Inside a corner, or near a concave part, the distance along the polygon has a minimum on each side: a
  // walk alone stays on the side it started from when the other becomes closer. (Set 1's 12-point square
  // had four boundary nodes measured to the wrong side of a corner, 1.92 mm mean instead of 1.88 mm.)
  void driftingPointsInsideCornersAndNearConcaveParts_data() {
    QTest::addColumn<std::vector<Vec2>>("polygon");
    QTest::addColumn<double>("radius");  // m, where the points start, about the origin
    // The paper's square, vertices (a, 0), (0, a), (-a, 0), (0, -a), a = 0.05 m, 1 024 segments a side.
    std::vector<Vec2> square;
    const Vec2 corners[] = {Vec2(0.05, 0.0), Vec2(0.0, 0.05), Vec2(-0.05, 0.0), Vec2(0.0, -0.05)};
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k < 1024; ++k)
        square.push_back(corners[side] + (corners[(side + 1) % 4] - corners[side]) * (k / 1024.0));
    QTest::newRow("square, inside its corners") << square << 0.046;
    QTest::newRow("4096-gon star, wobble 0.3") << star(4096, 0.3) << 0.04;
    QTest::newRow("130-gon star, wobble 0.5") << star(130, 0.5) << 0.04;
  }
  void driftingPointsInsideCornersAndNearConcaveParts() {
    QFETCH(std::vector<Vec2>, polygon);
    QFETCH(double, radius);
    // Seeds 3 and 6 found basins through the square's corners (before basins ended at a turn).
    for (const unsigned seed : {5u, 3u, 6u}) {
      BoundaryDistance distance(polygon);
      std::mt19937 rng(seed);
      std::normal_distribution<double> g(0.0, 0.001);
      std::vector<Vec2> points;
      for (int k = 0; k < 72; ++k) {
        // Clustered about the four corner directions of the square (every 90 degrees), 0.5 mm apart.
        const double phi = std::numbers::pi / 2 * (k % 4) + 0.0125 * (k / 4 - 9);
        points.emplace_back(radius * std::cos(phi), radius * std::sin(phi));
      }
      for (int round = 0; round < 400; ++round) {
        const double fast = distance.meanDistance(points), plain = scanMean(polygon, points);
        QVERIFY2(
            std::abs(fast - plain) <= 1e-15 + 1e-12 * plain,
            qPrintable(QString("seed %1, round %2: %3 vs %4").arg(seed).arg(round).arg(fast).arg(plain)));
        for (Vec2& p : points) p += Vec2(0.1 * g(rng), 0.1 * g(rng));  // 0.1 mm a call
      }
    }
  }

  // A recorder's fit relies on it: while a point keeps its feature, its squared distance is that
  // feature's (a segment's line or one vertex), on an interior its distance is that line's (one side of it),
  // and the feature changes where the closest point or the side does.
  void featuresNameTheClosestSegmentInteriorOrVertex() {
    const std::vector<Vec2> square{Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0),
                                   Vec2(0, -1)};  // segment 0: (1,0)-(0,1)
    BoundaryDistance distance(square);
    std::vector<Vec2> point{Vec2(0.7, 0.7)};
    double squared = 0.0;
    int feature = -1;
    distance.squaredDistances(point, &squared, &feature);
    QCOMPARE(feature, int(BoundaryDistance::kInteriorRight));  // segment 0, outside the square
    QVERIFY(BoundaryDistance::onInterior(feature));
    QVERIFY(std::abs(squared - std::pow((0.7 + 0.7 - 1.0) / std::sqrt(2.0), 2)) < 1e-15);
    for (const double x : {0.75, 0.8, 0.9}) {  // along the segment, off its middle: still the interior
      point[0] = Vec2(x + 0.2, 1.2 - x);
      distance.squaredDistances(point, &squared, &feature);
      QCOMPARE(feature, int(BoundaryDistance::kInteriorRight));
      QVERIFY(std::abs(squared - std::pow(0.4 / std::sqrt(2.0), 2)) < 1e-15);
    }
    for (const Vec2& inside : {Vec2(0.6, 0.1), Vec2(0.5, 0.2), Vec2(0.5, 0.5)}) {  // the last on segment 0
      point[0] = inside;
      distance.squaredDistances(point, &squared, &feature);
      QCOMPARE(feature, int(BoundaryDistance::kInteriorLeft));
    }
    point[0] = Vec2(-0.3, 1.0);  // within segment 1's span, right of it: 4 + 3
    distance.squaredDistances(point, &squared, &feature);
    QCOMPARE(feature, 4 + int(BoundaryDistance::kInteriorRight));
    point[0] = Vec2(1.5, 0.1);  // beyond vertex (1, 0), outside both of its segments' spans
    distance.squaredDistances(point, &squared, &feature);
    QVERIFY2(feature == BoundaryDistance::kStart || feature == 4 * 3 + BoundaryDistance::kEnd,
             qPrintable(QString::number(feature)));  // the vertex
    QVERIFY(!BoundaryDistance::onInterior(feature));
    QVERIFY(std::abs(squared - (0.25 + 0.01)) < 1e-15);
  }

  void emptyPolygonAndNoPoints() {
    BoundaryDistance none({});
    QCOMPARE(none.meanDistance({Vec2(1.0, 2.0)}), 0.0);
    BoundaryDistance triangle(star(3, 0.0));
    QCOMPARE(triangle.meanDistance({}), 0.0);
  }
};

QTEST_APPLESS_MAIN(TestBoundaryDistance)
#include "tst_boundary_distance.moc"
