// Shape and scenario arithmetic behind the editors: presets, the pose and its inverse, the CSV
// format of shape points, and the pure scenario edits the actuator panel and the scene make.
#include "core/mesh.h"
#include "core/scenario.h"
#include "ui/scenario_edits.h"
#include "ui/shape_csv.h"
#include "ui/shape_presets.h"

#include <QtTest>
#include <cmath>

using namespace rheo;
using namespace rheo::ui;

class ShapeToolsTest : public QObject {
  Q_OBJECT

private slots:
  void squarePresetIsThePapersSquare() {
    const ShapeSpec square = convertToPreset(paperCircle(), ShapePreset::Square);
    QCOMPARE(presetOf(square), ShapePreset::Square);
    QCOMPARE(squareHalfDiagonal(square), 0.05);
    QCOMPARE(int(square.kind), int(ShapeKind::BSpline));
    QCOMPARE(square.degree, 1);
    // The paper's area 2 a^2 = 0.005 m^2.
    QVERIFY(std::abs(areaOf(square) - 0.005) < 1e-12);
    // A cubic through the same points is a B-spline, not the square.
    ShapeSpec cubic = square;
    cubic.degree = 3;
    QCOMPARE(presetOf(cubic), ShapePreset::BSpline);
  }

  void convertingKeepsThePose() {
    ShapeSpec ellipse = paperEllipse();
    ellipse.center = Vec2(0.01, -0.02);
    ellipse.rotation = 0.3;
    ellipse.scale = 1.1;
    for (ShapePreset preset : kAllShapePresets) {
      const ShapeSpec converted = convertToPreset(ellipse, preset);
      QCOMPARE(presetOf(converted), preset);
      QCOMPARE(converted.center, ellipse.center);
      QCOMPARE(converted.rotation, ellipse.rotation);
      QCOMPARE(converted.scale, ellipse.scale);
      QVERIFY2(std::isfinite(areaOf(converted)), qPrintable(presetName(preset)));
    }
    // A polygon made from the ellipse samples its outline: 12 points on the (unposed) ellipse.
    const ShapeSpec polygon = convertToPreset(ellipse, ShapePreset::Polygon);
    QCOMPARE(polygon.points.size(), std::size_t(12));
    for (const Vec2& p : polygon.points)
      QVERIFY(std::abs(std::pow(p.x() / 0.05, 2) + std::pow(p.y() / 0.032, 2) - 1.0) < 1e-9);
  }

  void poseInverts() {
    ShapeSpec spec = paperSquare();
    spec.center = Vec2(0.02, 0.01);
    spec.rotation = M_PI / 2.0;
    spec.scale = 2.0;
    // (0.05, 0) scaled to (0.1, 0), rotated a quarter turn to (0, 0.1), moved to (0.02, 0.11).
    QVERIFY((posedPoint(spec, Vec2(0.05, 0.0)) - Vec2(0.02, 0.11)).norm() < 1e-15);
    const Vec2 w(0.031, -0.047);
    QVERIFY((posedPoint(spec, unposedPoint(spec, w)) - w).norm() < 1e-15);
    // The posed curve is what the engine draws: its area scales with scale^2.
    QVERIFY(std::abs(areaOf(spec) - 4.0 * 0.005) < 1e-12);
  }

  void controlPointMoveWritesTheDefinitionPoint() {
    ShapeSpec spec = paperSquare();
    spec.center = Vec2(0.01, 0.0);
    spec.scale = 2.0;
    const ShapeSpec moved = withControlPointMoved(spec, 0, Vec2(0.13, 0.02));
    QVERIFY((moved.points[0] - Vec2(0.06, 0.01)).norm() < 1e-15);
    QVERIFY((posedControlPoints(moved)[0] - Vec2(0.13, 0.02)).norm() < 1e-15);
    QCOMPARE(moved.points[1], spec.points[1]);
    QCOMPARE(withControlPointMoved(spec, 7, Vec2(1, 1)).points, spec.points);  // out of range: unchanged
  }

  void csvRoundTripsExactly() {
    const std::vector<Vec2> points = {
        {0.1, 0.0}, {1.0 / 3.0, 0.2}, {-0.05, 1e-17}, {0.0, -0.123456789012345678}};
    const std::string csv = shapePointsToCsv(points);
    QVERIFY(csv.rfind("x_m,y_m\n", 0) == 0);
    QCOMPARE(parseShapePointsCsv(csv), points);
    // The shortest text that reads back the same, as the scenario and result files write numbers.
    QCOMPARE(shapePointsToCsv({{0.05, 0.0}, {-0.05, 1e-17}}), std::string("x_m,y_m\n0.05,0\n-0.05,1e-17\n"));
  }

  void csvParsingIsForgivingButNotSilent() {
    const auto parsed =
        parseShapePointsCsv("# exported by hand\r\nx,y\r\n0.05;0\r\n\r\n0,0.05\r\n-0.05, 0\r\n");
    QCOMPARE(parsed.size(), std::size_t(3));
    QCOMPARE(parsed[2], Vec2(-0.05, 0.0));
    try {
      parseShapePointsCsv("x_m,y_m\n0,0\n1,zero\n2,2\n");
      QFAIL("a bad number must be reported");
    } catch (const std::runtime_error& e) {
      QVERIFY2(std::string(e.what()).find("line 3") != std::string::npos, e.what());
    }
    QVERIFY_THROWS_EXCEPTION(std::runtime_error, parseShapePointsCsv("x_m,y_m\n0,0\n1,1\n"));
    QVERIFY_THROWS_EXCEPTION(std::runtime_error, parseShapePointsCsv("0 0\n1 1\n2 2\n"));
  }

  void importedPointsBecomeACounterClockwiseShape() {
    std::vector<Vec2> clockwise = {{0.05, 0.0}, {0.0, -0.05}, {-0.05, 0.0}, {0.0, 0.05}};
    const ShapeSpec spec = shapeFromImportedPoints(clockwise, false);
    QCOMPARE(int(spec.kind), int(ShapeKind::Polygon));
    QVERIFY(polygonArea(spec.points) > 0.0);
    QVERIFY(std::abs(areaOf(spec) - 0.005) < 1e-12);
    QCOMPARE(int(shapeFromImportedPoints(clockwise, true).kind), int(ShapeKind::BSpline));
    // Export then import gives back the posed control points of a polygon.
    ShapeSpec posed = spec;
    posed.center = Vec2(0.01, 0.02);
    const ShapeSpec back =
        shapeFromImportedPoints(parseShapePointsCsv(shapePointsToCsv(exportPointsOf(posed))), false);
    QVERIFY(std::abs(areaOf(back) - areaOf(posed)) < 1e-15);
    QVERIFY((back.points[0] - posedPoint(posed, posed.points[0])).norm() < 1e-15);
    // A smooth shape exports 72 points on its curve.
    QCOMPARE(exportPointsOf(paperEllipse()).size(), std::size_t(72));
  }

  void actuatorCountResetsPlacement() {
    Scenario s;
    s.actuators.nodes = {0, 10, 20};
    s.actuators.bases = {Vec2(1, 0), Vec2(0, 1), Vec2(-1, 0)};
    const Scenario n = withActuatorCount(s, 12);
    QCOMPARE(n.actuators.count, 12);
    QVERIFY(n.actuators.nodes.empty());
    QVERIFY(n.actuators.bases.empty());
    QVERIFY(withAutomaticBases(s).actuators.bases.empty());
    QCOMPARE(withAutomaticBases(s).actuators.nodes, s.actuators.nodes);
  }

  void movingAnActuatorWritesBoundaryPositions() {
    Scenario s = withActuatorCount(Scenario{}, 12);
    const Simulation sim(s, SetupMode::Preview);
    const Mesh& mesh = sim.mesh();
    const auto& contacts = sim.contacts();
    // Contact 3 moves two boundary nodes further on.
    const int from = actuatorNodeEntry(mesh, contacts[3].node);
    QVERIFY(from >= 0);
    const int toNode = mesh.boundary[static_cast<std::size_t>(from + 2)];
    const Scenario moved = withActuatorMoved(s, mesh, contacts, 3, toNode);
    QCOMPARE(moved.actuators.nodes.size(), std::size_t(12));
    QCOMPARE(moved.actuators.nodes[3], from + 2);
    for (int c : {0, 1, 2, 4, 11})
      QCOMPARE(moved.actuators.nodes[c], actuatorNodeEntry(mesh, contacts[c].node));
    const Simulation after(moved, SetupMode::Preview);
    QCOMPARE(after.contacts()[3].node, toNode);
    QCOMPARE(after.contacts()[4].node, contacts[4].node);
    // An interior node is not a place for an actuator: nothing changes.
    QCOMPARE(withActuatorMoved(s, mesh, contacts, 3, 0).actuators.nodes.size(), std::size_t(0));
    // The nearest boundary node to a point just outside node b is b.
    const Vec2 outside = 1.05 * mesh.nodes[static_cast<std::size_t>(toNode)];
    QCOMPARE(nearestBoundaryNode(mesh, mesh.nodes, outside), toNode);
  }

  void movingABaseWritesEveryBase() {
    Scenario s = withActuatorCount(Scenario{}, 12);
    const Simulation sim(s, SetupMode::Preview);
    const Scenario moved = withBaseMoved(s, sim.contacts(), 5, Vec2(0.0, 0.13));
    QCOMPARE(moved.actuators.bases.size(), std::size_t(12));
    QCOMPARE(moved.actuators.bases[5], Vec2(0.0, 0.13));
    QCOMPARE(moved.actuators.bases[6], sim.contacts()[6].base);
    const Simulation after(moved, SetupMode::Preview);
    QCOMPARE(after.contacts()[5].base, Vec2(0.0, 0.13));
  }
};

QTEST_APPLESS_MAIN(ShapeToolsTest)
#include "tst_shape_tools.moc"
