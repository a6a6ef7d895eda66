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

  // Later calls walk from the last closest segment. Near a convex boundary, as the engine's boundary
  // nodes are near the paper's desired shapes, that finds the closest segment as the points drift. (Near
  // a concave part a point can switch to a far segment; the walk then stays at a local minimum.)
  void driftingPointsNearAConvexBoundary_data() {
    QTest::addColumn<int>("vertices");
    QTest::newRow("4096-gon circle") << 4096;
    QTest::newRow("square") << 4;
    QTest::newRow("100-gon") << 100;
  }
  void driftingPointsNearAConvexBoundary() {
    QFETCH(int, vertices);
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
