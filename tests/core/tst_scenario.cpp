// Tests of the scenario file format (core/scenario.cpp) and of mesh files (core/mesh_io.cpp):
// the paper's defaults, exact round trips, every documented error with the JSON path it must name,
// and atomic saving that leaves the old file intact whatever fails.
#include <QtTest>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/mesh.h"
#include "core/scenario.h"

using namespace rheo;

namespace {

// A version-1 document with the given members after "format" and "version".
std::string doc(const std::string& members = {}) {
  return R"({"format": "rheoshape-scenario", "version": 1)" + (members.empty() ? "" : ", " + members) + "}";
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeAll(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// Files in a folder whose name marks them as a leftover temporary of writeFileAtomically.
int leftoverTemporaries(const QString& folder) {
  int count = 0;
  for (const QString& name : QDir(folder).entryList(QDir::Files | QDir::Hidden))
    if (name.contains(QLatin1String(".tmp-"))) ++count;
  return count;
}

// Every meaningful field of two shapes (the parameters of other kinds are not stored in a file).
void compareShapes(const ShapeSpec& a, const ShapeSpec& b) {
  QVERIFY(a.kind == b.kind);
  switch (a.kind) {
    case ShapeKind::Circle: QCOMPARE(a.radius, b.radius); break;
    case ShapeKind::Ellipse:
      QCOMPARE(a.a, b.a);
      QCOMPARE(a.b, b.b);
      break;
    case ShapeKind::Superellipse:
      QCOMPARE(a.a, b.a);
      QCOMPARE(a.b, b.b);
      QCOMPARE(a.exponent, b.exponent);
      break;
    case ShapeKind::Star:
      QCOMPARE(a.radius, b.radius);
      QCOMPARE(a.lobes, b.lobes);
      QCOMPARE(a.amplitude, b.amplitude);
      break;
    case ShapeKind::BSpline: QCOMPARE(a.degree, b.degree); [[fallthrough]];
    case ShapeKind::Polygon: QVERIFY(a.points == b.points); break;
  }
  QVERIFY(a.center == b.center);
  QVERIFY(a.rotation == b.rotation);  // exact, not fuzzy: QCOMPARE on doubles would forgive 1e-12
  QVERIFY(a.scale == b.scale);
}

// Exact equality of every field (QVERIFY with == so that no fuzzy double compare hides a lost digit).
void compareScenarios(const Scenario& a, const Scenario& b) {
  QCOMPARE(a.name, b.name);
  QVERIFY(a.type == b.type);
  compareShapes(a.initialShape, b.initialShape);
  if (QTest::currentTestFailed()) return;
  QCOMPARE(a.mesh.file, b.mesh.file);
  QCOMPARE(a.mesh.boundaryNodes, b.mesh.boundaryNodes);
  if (a.mesh.file.empty()) QVERIFY(a.mesh.ringNodes == b.mesh.ringNodes);
  QVERIFY(a.plant == b.plant);
  QVERIFY(a.model == b.model);
  compareShapes(a.target, b.target);
  if (QTest::currentTestFailed()) return;
  const ActuatorSpec &x = a.actuators, &y = b.actuators;
  QCOMPARE(x.count, y.count);
  QVERIFY(x.firstAngleDeg == y.firstAngleDeg);
  QVERIFY(x.nodes == y.nodes);
  QVERIFY(x.baseRadius == y.baseRadius);
  QVERIFY(x.bases == y.bases);
  QCOMPARE(x.elbowSign, y.elbowSign);
  QVERIFY(x.arm.l1 == y.arm.l1 && x.arm.l2 == y.arm.l2 && x.arm.m1 == y.arm.m1 && x.arm.m2 == y.arm.m2);
  QVERIFY(x.arm.lc1 == y.arm.lc1 && x.arm.lc2 == y.arm.lc2 && x.arm.I1 == y.arm.I1 && x.arm.I2 == y.arm.I2);
  const ControllerSpec &c = a.controller, &d = b.controller;
  QVERIFY(c.kp == d.kp && c.kd == d.kd);
  QCOMPARE(c.robust.enabled, d.robust.enabled);
  QVERIFY(c.robust.qPosition == d.robust.qPosition && c.robust.qVelocity == d.robust.qVelocity);
  QVERIFY(c.robust.lambda == d.robust.lambda);
  QVERIFY(c.robust.massUncertainty == d.robust.massUncertainty);
  QVERIFY(c.robust.tensionUncertainty == d.robust.tensionUncertainty);
  QVERIFY(c.robust.disturbanceFloor == d.robust.disturbanceFloor);
  QVERIFY(a.planner.weight == b.planner.weight);
  QCOMPARE(a.planner.seedSamples, b.planner.seedSamples);
  QVERIFY(a.planner.tolerance == b.planner.tolerance);
  const IntegratorSpec &i = a.integrator, &j = b.integrator;
  QVERIFY(i.tEnd == j.tEnd && i.samplePeriod == j.samplePeriod && i.framePeriod == j.framePeriod);
  QVERIFY(i.relTol == j.relTol && i.absTolPosition == j.absTolPosition && i.maxStep == j.maxStep);
  const GripperSpec &g = a.gripper, &h = b.gripper;
  QVERIFY(g.pad == h.pad);
  QVERIFY(g.frictionCoefficient == h.frictionCoefficient && g.gripForce == h.gripForce &&
          g.gravity == h.gravity);
  QVERIFY(g.fingertipRadius == h.fingertipRadius);
  QCOMPARE(g.shapeControl, h.shapeControl);
  QVERIFY(g.pickPosition == h.pickPosition && g.placePosition == h.placePosition);
  QVERIFY(g.duration == h.duration);
  QVERIFY(g.openRadius == h.openRadius);
  QVERIFY(g.waypoints == h.waypoints);
  QVERIFY(g.approachTime == h.approachTime && g.closeTime == h.closeTime && g.squeezeTime == h.squeezeTime);
  QVERIFY(g.liftTime == h.liftTime && g.carryTime == h.carryTime && g.lowerTime == h.lowerTime &&
          g.openTime == h.openTime);
  QVERIFY(g.walls == h.walls);
  QVERIFY(g.penetrationTolerance == h.penetrationTolerance);
  QVERIFY(g.shapeKp == h.shapeKp && g.shapeKd == h.shapeKd && g.stickStiffness == h.stickStiffness);
  QVERIFY(g.macroStep == h.macroStep);
}

// A scenario in which every field differs from the default, with values that need all 17 digits.
Scenario everyFieldChanged() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  Scenario s;
  s.name = "Every field \"changed\": \xc3\xbc, tab\t";
  s.type = ScenarioType::PickAndPlace;
  s.initialShape.kind = ShapeKind::Star;
  s.initialShape.radius = 0.05;
  s.initialShape.lobes = 4;
  s.initialShape.amplitude = 0.1 + 0.05;  // 0.15000000000000002
  s.initialShape.center = Vec2(0.01, -0.02);
  s.initialShape.rotation = 12.5 * kDeg;
  s.initialShape.scale = 1.1;
  s.mesh.boundaryNodes = 48;
  s.mesh.ringNodes = {6, 12, 24};
  s.plant = Material{0.0075, std::nextafter(460.0, 1e9) * 1.25, 3065.0, 9000.0};
  s.model = Material{0.006, 460.0, 2452.0, 1.0 / 3.0};
  s.target.kind = ShapeKind::BSpline;
  s.target.points = {Vec2(0.05, 0.0), Vec2(0.0, 0.05), Vec2(-0.05, 0.0), Vec2(0.0, -0.05), Vec2(0.03, -0.03)};
  s.target.degree = 2;
  s.target.center = Vec2(-0.001, 0.002);
  s.target.rotation = -33.0 * kDeg;
  s.target.scale = 0.9;
  s.actuators.count = 4;
  s.actuators.firstAngleDeg = 7.5;
  s.actuators.nodes = {0, 12, 24, 36};
  s.actuators.arm = ArmParameters{0.07, 0.05, 0.8, 0.3, 0.04, 0.02, 3.0e-4, 0.7e-4};
  s.actuators.baseRadius = 0.2;
  s.actuators.bases = {Vec2(0.15, 0.0), Vec2(0.0, 0.15), Vec2(-0.15, 0.0), Vec2(0.0, -0.15)};
  s.actuators.elbowSign = -1;
  s.controller.kp = 400.0;
  s.controller.kd = 40.0;
  s.controller.robust = RobustSpec{true, 250.0, 2.0, 1e-5, 0.25, 2.5, 0.125};
  s.planner.weight = Vec2(2.0, 0.5);
  s.planner.seedSamples = 360;
  s.planner.tolerance = 1e-10;
  s.integrator = IntegratorSpec{20.0, 0.02, 0.1, 1e-7, 1e-10, 0.25};
  s.gripper.frictionCoefficient = 1.2, s.gripper.gripForce = 2.5, s.gripper.gravity = 9.80665;
  s.gripper.fingertipRadius = 0.01, s.gripper.shapeControl = true, s.gripper.pad = PadType::Attached;
  s.gripper.pickPosition = Vec2(0.1, -0.05), s.gripper.placePosition = Vec2(-0.2, 0.3),
  s.gripper.duration = 12.0;
  s.gripper.openRadius = 0.07;
  s.gripper.waypoints = {Vec2(0.05, 0.1), Vec2(-0.1, 0.2)};
  s.gripper.approachTime = 0.25, s.gripper.closeTime = 0.75, s.gripper.squeezeTime = 1.5,
  s.gripper.liftTime = 0.5;
  s.gripper.carryTime = 5.0, s.gripper.lowerTime = 0.5, s.gripper.openTime = 1.5;
  s.gripper.walls = {TrayWall{Vec2(-0.3, 0.2), Vec2(-0.29, 0.4)}};
  s.gripper.penetrationTolerance = 2e-4;
  s.gripper.shapeKp = 1000.0 / 3.0, s.gripper.shapeKd = 25.0, s.gripper.stickStiffness = 1500.0;
  s.gripper.macroStep = 5e-4;
  return s;
}

// A square of side 0.1 m with a centre node: 5 nodes, 8 elements, boundary 0-1-2-3 counter-clockwise.
const char* const kSquareMesh = R"({"nodes": [[0, 0], [0.1, 0], [0.1, 0.1], [0, 0.1], [0.05, 0.05]],
  "elements": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 4], [1, 4], [2, 4], [3, 4]],
  "boundary": [0, 1, 2, 3]})";

// kSquareMesh with one key's value replaced.
std::string squareMeshWith(const std::string& key, const std::string& value) {
  std::string nodes = R"([[0, 0], [0.1, 0], [0.1, 0.1], [0, 0.1], [0.05, 0.05]])";
  std::string elements = R"([[0, 1], [1, 2], [2, 3], [3, 0], [0, 4], [1, 4], [2, 4], [3, 4]])";
  std::string boundary = "[0, 1, 2, 3]";
  (key == "nodes" ? nodes : key == "elements" ? elements : boundary) = value;
  return R"({"nodes": )" + nodes + R"(, "elements": )" + elements + R"(, "boundary": )" + boundary + "}";
}

}  // namespace

class TestScenario : public QObject {
  Q_OBJECT

private slots:
  // ---- defaults and round trips -------------------------------------------------------------

  void minimalDocumentIsThePaperDefault() {
    const Scenario s = parseScenario(doc());
    // Section 5 of the paper, typed in here independently of the headers.
    QVERIFY(s.type == ScenarioType::Shaping);
    QVERIFY(s.initialShape.kind == ShapeKind::Circle);
    QCOMPARE(s.initialShape.radius, 0.04);  // diameter 0.08 m
    QVERIFY(s.target.kind == ShapeKind::Ellipse);
    QCOMPARE(s.target.a, 0.05);
    QCOMPARE(s.target.b, 0.032);
    QCOMPARE(s.mesh.boundaryNodes, 72);
    QVERIFY((s.mesh.ringNodes == std::vector<int>{6, 12, 18, 36}));
    QCOMPARE(1 + 6 + 12 + 18 + 36 + s.mesh.boundaryNodes, 145);
    QVERIFY(s.mesh.file.empty());
    QCOMPARE(s.plant.nodeMass, 0.006);
    QCOMPARE(s.plant.k1, 460.0);
    QCOMPARE(s.plant.c1, 2452.0);
    QCOMPARE(s.plant.c2, 4904.0);
    QVERIFY(s.model == s.plant);  // exact model
    QCOMPARE(s.actuators.count, 36);
    QVERIFY(s.actuators.nodes.empty());
    QVERIFY(s.actuators.bases.empty());
    QCOMPARE(s.controller.kp, 500.0);
    QCOMPARE(s.controller.kd, 50.0);
    QVERIFY(!s.controller.robust.enabled);
    QVERIFY(s.planner.weight == Vec2(1.0, 1.0));  // W_i = I
    QCOMPARE(s.integrator.tEnd, 60.0);
    QCOMPARE(s.integrator.samplePeriod, 0.01);
    QCOMPARE(s.gripper.frictionCoefficient, 1.6);
    QCOMPARE(s.gripper.gripForce, 1.78);  // 0.87 kg * 9.81 / (3 * 1.6)
    QVERIFY(std::abs(0.87 * s.gripper.gravity / (3 * s.gripper.frictionCoefficient) - s.gripper.gripForce) <
            0.005);
    QCOMPARE(s.gripper.duration, 10.0);
    compareScenarios(s, Scenario{});
  }

  void absentModelIsThePlant() {
    const Scenario s =
        parseScenario(doc(R"("material": {"plant": {"k1_N_per_m": 575, "c2_Ns_per_m": 9000}})"));
    QCOMPARE(s.plant.k1, 575.0);
    QCOMPARE(s.plant.c2, 9000.0);
    QCOMPARE(s.plant.c1, 2452.0);
    QVERIFY(s.model == s.plant);
    const Scenario t = parseScenario(doc(R"("material": {"plant": {"k1_N_per_m": 575}, "model": {}})"));
    QCOMPARE(t.model.k1, 575.0);  // an empty model section still starts from the plant
  }

  void defaultRoundTrip() {
    const Scenario original;
    const std::string text = scenarioToJson(original);
    const Scenario back = parseScenario(text);
    compareScenarios(back, original);
    QCOMPARE(scenarioToJson(back), text);
    // Written files document themselves: every section is there, indented by two spaces.
    for (const char* key :
         {"\"object\"", "\"material\"", "\"model\"", "\"target\"", "\"actuators\"", "\"arm\"",
          "\"controller\"", "\"robust\"", "\"planner\"", "\"integrator\"", "\"gripper\""})
      QVERIFY2(text.find(key) != std::string::npos, key);
    QVERIFY(text.find("\n  \"version\": 1,\n") != std::string::npos);
  }

  void everyFieldRoundTrips() {
    const Scenario original = everyFieldChanged();
    const std::string text = scenarioToJson(original);
    const Scenario back = parseScenario(text);
    compareScenarios(back, original);
    if (QTest::currentTestFailed()) qWarning("%s", text.c_str());
    QCOMPARE(scenarioToJson(back), text);
    QVERIFY(text.find("\"rotation_deg\": 12.5,") != std::string::npos);  // the shortest degrees come back
  }

  void rotationDegreesRoundTripExactly_data() {
    QTest::addColumn<double>("degrees");
    for (double d :
         {0.0, 1.0, -1.0, 12.5, 30.0, 45.0, 89.99, 90.0, 180.0, -270.0, 359.0, 1e-7, 123.456789012345})
      QTest::newRow(QByteArray::number(d, 'g', 17).constData()) << d;
    // A sweep of awkward values: each must read back to the same radians after a write.
    for (int k = 1; k <= 40; ++k) {
      const double d = k * 7.123456789 - 150.0;
      QTest::newRow(("sweep " + std::to_string(k)).c_str()) << d;
    }
  }
  void rotationDegreesRoundTripExactly() {
    QFETCH(double, degrees);
    const Scenario first = parseScenario(
        doc(R"("target": {"rotation_deg": )" + QByteArray::number(degrees, 'g', 17).toStdString() + "}"));
    const Scenario second = parseScenario(scenarioToJson(first));
    QVERIFY2(second.target.rotation == first.target.rotation, std::to_string(first.target.rotation).c_str());
  }

  // A field added to a scenario struct but not to the file format would silently keep its default
  // in every file and be lost on save. The sizes below are the fields the format knows (x86-64).
  void everyStructFieldIsInTheFormat_data() {
    QTest::addColumn<qulonglong>("actual");
    QTest::addColumn<qulonglong>("known");
    constexpr qulonglong d = sizeof(double), v = 16, vec = 24, str = 32;  // Vec2 is 16-aligned
    QTest::newRow("Material") << qulonglong(sizeof(Material)) << 4 * d;
    QTest::newRow("ArmParameters") << qulonglong(sizeof(ArmParameters)) << 8 * d;
    QTest::newRow("RobustSpec") << qulonglong(sizeof(RobustSpec)) << d /* bool, padded */ + 6 * d;
    QTest::newRow("ControllerSpec") << qulonglong(sizeof(ControllerSpec)) << 2 * d + sizeof(RobustSpec);
    QTest::newRow("PlannerOptions") << qulonglong(sizeof(PlannerOptions)) << v + d /* int, padded */ + d;
    QTest::newRow("IntegratorSpec") << qulonglong(sizeof(IntegratorSpec)) << 6 * d;
    QTest::newRow("TrayWall") << qulonglong(sizeof(TrayWall)) << 2 * v;
    QTest::newRow("GripperSpec") << qulonglong(sizeof(GripperSpec))
                                 << d /* pad, padded */ + 4 * d + d /* bool, padded to the Vec2 */ + 2 * v +
                                        2 * d /* duration, open radius */ + vec /* waypoints */ +
                                        7 * d /* phases */ + vec /* walls */ + 5 * d;
    QTest::newRow("MeshSpec") << qulonglong(sizeof(MeshSpec)) << d /* int, padded */ + vec + str;
    QTest::newRow("ActuatorSpec") << qulonglong(sizeof(ActuatorSpec))
                                  << d /* int */ + d + vec + sizeof(ArmParameters) + d + vec + d /* int */;
    QTest::newRow("ShapeSpec") << qulonglong(sizeof(ShapeSpec))
                               << d /* kind */ + 4 * d /* radius, a, b, exponent */ + d /* lobes */ +
                                      d /* amplitude */ + vec /* points */ + v /* degree, padded to Vec2 */ +
                                      v /* center */ + 2 * d;
  }
  void everyStructFieldIsInTheFormat() {
    QFETCH(qulonglong, actual);
    QFETCH(qulonglong, known);
    QVERIFY2(actual == known,
             "the struct changed: add its new field to core/scenario.cpp (read, check, write), "
             "docs/scenario-format.md and compareScenarios() here");
  }

  void integersMayBeWrittenAsWholeFloats() {
    const Scenario s =
        parseScenario(doc(R"("actuators": {"count": 12.0}, "object": {"mesh": {"boundary_nodes": 7.2e1}})"));
    QCOMPARE(s.actuators.count, 12);
    QCOMPARE(s.mesh.boundaryNodes, 72);
  }

  void explicitNodesSetTheCount() {
    const Scenario s = parseScenario(doc(R"("actuators": {"nodes": [0, 18, 36, 54]})"));
    QCOMPARE(s.actuators.count, 4);
    QVERIFY((s.actuators.nodes == std::vector<int>{0, 18, 36, 54}));
  }

  // The scenarios shipped in resources/scenarios/ are read by the CLI, the GUI and the benchmarks.
  void bundledScenariosLoadAndRoundTrip_data() {
    QTest::addColumn<QString>("path");
    const QDir folder(QStringLiteral(RHEOSHAPE_SOURCE_DIR "/resources/scenarios"));
    const QStringList files = folder.entryList({QStringLiteral("*.json")}, QDir::Files, QDir::Name);
    if (files.isEmpty()) QTest::newRow("none") << QString();
    for (const QString& name : files) QTest::newRow(qPrintable(name)) << folder.filePath(name);
  }
  void bundledScenariosLoadAndRoundTrip() {
    QFETCH(QString, path);
    if (path.isEmpty()) QSKIP("no bundled scenarios yet");
    const Scenario s = loadScenario(path.toStdString());
    compareScenarios(parseScenario(scenarioToJson(s)), s);
  }

  // ---- errors ---------------------------------------------------------------------------------

  void badScenarioNamesTheField_data() {
    QTest::addColumn<QByteArray>("json");
    QTest::addColumn<QString>("field");
    QTest::addColumn<QString>("message");  // a fragment that makes the message specific

    auto row = [](const char* name, const std::string& json, const char* field, const char* message) {
      QTest::newRow(name) << QByteArray::fromStdString(json) << QString::fromUtf8(field)
                          << QString::fromUtf8(message);
    };
    // The document itself.
    row("not JSON", "{\"format\": \"rheoshape-scenario\",\n \"version\": 1,\n \"name\": }", "", "line 3");
    row("not JSON byte", "{\"format\": \"rheoshape-scenario\", \"version\": 1,,}", "", "byte");
    row("trailing garbage", doc() + " x", "", "not JSON");
    row("empty", "", "", "empty");
    row("only blanks", " \n\t ", "", "empty");
    row("top-level array", "[1, 2]", "", "top level");
    row("top-level string", "\"scenario\"", "", "top level");
    // The root object and 63 arrays are allowed; the 64th array is refused, at the path of its slot.
    std::string deepPath = "name";
    for (int k = 0; k < 63; ++k) deepPath += "[0]";
    row("nested too deep", doc(R"("name": )" + std::string(100, '[') + std::string(100, ']')),
        deepPath.c_str(), "nested deeper than 64 levels");
    row("duplicate key", doc(R"("material": {"plant": {"k1_N_per_m": 1, "k1_N_per_m": 2}})"),
        "material.plant.k1_N_per_m", "duplicate key");
    // Format and version.
    row("format missing", R"({"version": 1})", "format", "missing");
    row("format other", R"({"format": "other", "version": 1})", "format", "not a RheoShape scenario");
    row("format not a string", R"({"format": 1, "version": 1})", "format", "not a RheoShape scenario");
    row("version missing", R"({"format": "rheoshape-scenario"})", "version", "missing");
    row("version 2", R"({"format": "rheoshape-scenario", "version": 2, "new_key": 1})", "version",
        "this file is format version 2; this RheoShape reads version 1");
    row("version 0", R"({"format": "rheoshape-scenario", "version": 0})", "version", "format version 0");
    row("version string", R"({"format": "rheoshape-scenario", "version": "1"})", "version",
        "expected an integer");
    row("version float", R"({"format": "rheoshape-scenario", "version": 1.5})", "version",
        "expected an integer");
    // Unknown keys, with and without a suggestion.
    row("unknown top key near", doc(R"("controler": {})"), "controler", "did you mean \"controller\"");
    row("unknown top key far", doc(R"("colour": "red")"), "colour", "known keys: format, version, name");
    row("unknown material key", doc(R"("material": {"plant": {"k1_N_per_mm": 460}})"),
        "material.plant.k1_N_per_mm", "did you mean \"k1_N_per_m\"");
    row("unknown material section", doc(R"("material": {"plants": {}})"), "material.plants",
        "did you mean \"plant\"");
    row("unknown arm key", doc(R"("actuators": {"arm": {"i1_kg_m2": 1e-4}})"), "actuators.arm.i1_kg_m2",
        "did you mean \"I1_kg_m2\"");
    row("unknown robust key", doc(R"("controller": {"robust": {"lamda": 1e-4}})"), "controller.robust.lamda",
        "did you mean \"lambda\"");
    row("unknown integrator key", doc(R"("integrator": {"dt": 0.001})"), "integrator.dt",
        "unknown key \"dt\"");
    row("shape key of another kind", doc(R"("object": {"shape": {"kind": "circle", "a_m": 0.05}})"),
        "object.shape.a_m", "for a circle, which takes radius_m");
    row("shape key typo", doc(R"("object": {"shape": {"radius": 0.05}})"), "object.shape.radius",
        "did you mean \"radius_m\"");
    row("unknown shape kind", doc(R"("target": {"kind": "triangle"})"), "target.kind",
        "unknown shape kind \"triangle\"");
    row("unknown type", doc(R"("type": "pick-and-place")"), "type", "known types: shaping, pick_and_place");
    // Wrong types.
    row("string for number", doc(R"("material": {"plant": {"k1_N_per_m": "460"}})"),
        "material.plant.k1_N_per_m", "expected a number, got the string \"460\"");
    row("bool for number", doc(R"("controller": {"kp_per_s2": true})"), "controller.kp_per_s2",
        "expected a number");
    row("null for number", doc(R"("integrator": {"t_end_s": null})"), "integrator.t_end_s",
        "expected a number, got null");
    row("float for int", doc(R"("actuators": {"count": 12.5})"), "actuators.count",
        "expected an integer, got 12.5");
    row("float for ring", doc(R"("object": {"mesh": {"ring_nodes": [6, 12.5]}})"),
        "object.mesh.ring_nodes[1]", "expected an integer");
    row("int out of range", doc(R"("actuators": {"count": 99999999999})"), "actuators.count", "out of range");
    row("rotation past ten turns", doc(R"("target": {"rotation_deg": 3601})"), "target.rotation_deg",
        "within -3600 and 3600 degrees");
    row("first angle past ten turns", doc(R"("actuators": {"first_angle_deg": -1e300})"),
        "actuators.first_angle_deg", "within -3600 and 3600 degrees");
    row("whole float out of range", doc(R"("actuators": {"count": 1e10})"), "actuators.count",
        "out of range");
    row("string for bool", doc(R"("controller": {"robust": {"enabled": "yes"}})"),
        "controller.robust.enabled", "expected true or false");
    row("number for name", doc(R"("name": 5)"), "name", "expected a string");
    row("array for section", doc(R"("material": [])"), "material", "expected an object");
    row("number for shape", doc(R"("object": {"shape": 5})"), "object.shape", "expected a shape object");
    row("point of one number", doc(R"("target": {"kind": "polygon", "points_m": [[0, 0], [1]]})"),
        "target.points_m[1]", "expected [x, y]");
    row("point a string", doc(R"("target": {"kind": "polygon", "points_m": [[0, 0], [0.1, 0], "x"]})"),
        "target.points_m[2]", "expected [x, y]");
    row("weight not a pair", doc(R"("planner": {"weight": 1})"), "planner.weight", "expected [x, y]");
    // Non-finite numbers: JSON has no NaN, and 1e999 overflows the lexer.
    row("inf", doc(R"("material": {"plant": {"k1_N_per_m": 1e999}})"), "material.plant.k1_N_per_m", "finite");
    row("minus inf in a point", doc(R"("target": {"kind": "polygon", "points_m": [[0, 0], [-1e999, 0]]})"),
        "target.points_m[1][0]", "finite");
    row("NaN literal", doc(R"("integrator": {"t_end_s": NaN})"), "", "not JSON");
    // Material.
    row("negative mass", doc(R"("material": {"plant": {"node_mass_kg": -0.006}})"),
        "material.plant.node_mass_kg", "must be in (0, 1e+06], got -0.006");
    row("zero mass", doc(R"("material": {"plant": {"node_mass_kg": 0}})"), "material.plant.node_mass_kg",
        "must be in (0, ");
    row("zero stiffness", doc(R"("material": {"plant": {"k1_N_per_m": 0}})"), "material.plant.k1_N_per_m",
        "must be in (0, ");
    row("negative c1", doc(R"("material": {"plant": {"c1_Ns_per_m": -5}})"), "material.plant.c1_Ns_per_m",
        "must be in (0, ");
    row("zero c2", doc(R"("material": {"plant": {"c2_Ns_per_m": 0}})"), "material.plant.c2_Ns_per_m",
        "must be in (0, ");
    row("bad model mass", doc(R"("material": {"model": {"node_mass_kg": -1}})"),
        "material.model.node_mass_kg", "must be in (0, ");
    // Mesh sizes.
    row("boundary too small", doc(R"("object": {"mesh": {"boundary_nodes": 2}})"),
        "object.mesh.boundary_nodes", "must be in [3, 20000], got 2");
    row("boundary too large", doc(R"("object": {"mesh": {"boundary_nodes": 20001}})"),
        "object.mesh.boundary_nodes", "must be in [3, 20000]");
    row("ring too small", doc(R"("object": {"mesh": {"ring_nodes": [6, 2]}})"), "object.mesh.ring_nodes[1]",
        "at least 3 nodes");
    row("too many nodes",
        doc(R"("object": {"mesh": {"boundary_nodes": 20000, "ring_nodes": [100000, 90000]}})"),
        "object.mesh.ring_nodes", "more than 200000 nodes");
    row("file and counts", doc(R"("object": {"mesh": {"file": "m.json", "boundary_nodes": 72}})"),
        "object.mesh.file", "not both");
    row("empty file name", doc(R"("object": {"mesh": {"file": ""}})"), "object.mesh.file", "is empty");
    row("missing mesh file", doc(R"("object": {"mesh": {"file": "/nonexistent/rheoshape/mesh.json"}})"),
        "object.mesh.file", "cannot open /nonexistent/rheoshape/mesh.json");
    // Actuators.
    row("more actuators than boundary nodes", doc(R"("actuators": {"count": 80})"), "actuators.count",
        "80 actuators but the boundary has 72 nodes");
    row("actuators vs smaller boundary",
        doc(R"("object": {"mesh": {"boundary_nodes": 24}}, "actuators": {"count": 36})"), "actuators.count",
        "36 actuators but the boundary has 24 nodes");
    row("no actuators", doc(R"("actuators": {"count": 0})"), "actuators.count", "at least 1");
    row("node twice", doc(R"("actuators": {"nodes": [0, 5, 0]})"), "actuators.nodes[2]",
        "already held by actuators.nodes[0]");
    row("node out of range", doc(R"("actuators": {"nodes": [0, 72]})"), "actuators.nodes[1]", "out of range");
    row("negative node", doc(R"("actuators": {"nodes": [-1]})"), "actuators.nodes[0]", "out of range");
    row("count disagrees with nodes", doc(R"("actuators": {"count": 3, "nodes": [0, 1]})"), "actuators.count",
        "3 actuators but actuators.nodes lists 2 nodes");
    row("bases count", doc(R"("actuators": {"bases": [[0.2, 0]]})"), "actuators.bases",
        "1 bases for 36 actuators");
    row("elbow zero", doc(R"("actuators": {"elbow": 0})"), "actuators.elbow", "must be 1 or -1");
    row("elbow two", doc(R"("actuators": {"elbow": 2})"), "actuators.elbow", "must be 1 or -1");
    row("negative link", doc(R"("actuators": {"arm": {"l1_m": -0.06}})"), "actuators.arm.l1_m",
        "must be in (0, ");
    row("zero link mass", doc(R"("actuators": {"arm": {"m2_kg": 0}})"), "actuators.arm.m2_kg",
        "must be in (0, ");
    row("zero inertia", doc(R"("actuators": {"arm": {"I2_kg_m2": 0}})"), "actuators.arm.I2_kg_m2",
        "must be in (0, ");
    row("zero base radius", doc(R"("actuators": {"base_radius_m": 0})"), "actuators.base_radius_m",
        "must be > 0");
    // Integrator limits.
    row("zero end time", doc(R"("integrator": {"t_end_s": 0})"), "integrator.t_end_s", "(0, 1e5]");
    row("huge end time", doc(R"("integrator": {"t_end_s": 1e6})"), "integrator.t_end_s", "(0, 1e5]");
    row("tiny sample period", doc(R"("integrator": {"sample_period_s": 1e-6})"), "integrator.sample_period_s",
        "[1e-5 s");
    row("sample period past end",
        doc(R"("integrator": {"t_end_s": 1, "sample_period_s": 2, "frame_period_s": 2})"),
        "integrator.sample_period_s", "t_end_s = 1.0 s");
    row("too many samples", doc(R"("integrator": {"t_end_s": 1e5, "sample_period_s": 1e-4})"),
        "integrator.sample_period_s", "at most 1e7");
    row("frame faster than samples", doc(R"("integrator": {"frame_period_s": 0.001})"),
        "integrator.frame_period_s", ">= sample_period_s");
    row("too many frame positions",
        doc(R"("object": {"mesh": {"boundary_nodes": 20000, "ring_nodes": [60000, 100000]}},
               "integrator": {"t_end_s": 1000, "frame_period_s": 0.1})"),
        "integrator.frame_period_s", "raise the period");
    row("loose rel tol", doc(R"("integrator": {"rel_tol": 0.1})"), "integrator.rel_tol", "[1e-12, 1e-2]");
    row("tight rel tol", doc(R"("integrator": {"rel_tol": 1e-13})"), "integrator.rel_tol", "[1e-12, 1e-2]");
    row("zero abs tol", doc(R"("integrator": {"abs_tol_m": 0})"), "integrator.abs_tol_m", "[1e-15, 1e-3] m");
    row("abs tol below rounding", doc(R"("integrator": {"abs_tol_m": 1e-20})"), "integrator.abs_tol_m",
        "[1e-15, 1e-3] m");
    row("loose abs tol", doc(R"("integrator": {"abs_tol_m": 0.01})"), "integrator.abs_tol_m",
        "[1e-15, 1e-3] m");
    row("zero max step", doc(R"("integrator": {"max_step_s": 0})"), "integrator.max_step_s", ">= 1e-6 s");
    row("tiny max step", doc(R"("integrator": {"max_step_s": 1e-300})"), "integrator.max_step_s",
        ">= 1e-6 s");
    row("too many least steps",
        doc(R"("integrator": {"t_end_s": 1e5, "sample_period_s": 100, "frame_period_s": 100,
                                          "max_step_s": 1e-3})"),
        "integrator.max_step_s", "the run takes 100000000 steps at least");
    // 1e7 samples pass the count, but with 36 contact forces each they would take 6.9 GB.
    row("samples too large for memory", doc(R"("integrator": {"t_end_s": 1e5})"),
        "integrator.sample_period_s", "10000002 samples would take about 7.");
    // Places.
    row("far centre", doc(R"("target": {"center_m": [2000, 0]})"), "target.center_m",
        "within 1000 m of the origin");
    row("far base", doc(R"("actuators": {"count": 1, "bases": [[0, -1e155]]})"), "actuators.bases[0]",
        "within 1000 m of the origin");
    row("far place", doc(R"("gripper": {"place_position_m": [1e155, 1e155]})"), "gripper.place_position_m",
        "within 1000 m of the origin");
    row("far waypoint", doc(R"("gripper": {"waypoints_m": [[0.1, 0], [0, 1e4]]})"), "gripper.waypoints_m[1]",
        "within 1000 m of the origin");
    row("far wall", doc(R"("gripper": {"walls_m": [[[-1e9, 0.1], [0.2, 0.2]]]})"), "gripper.walls_m[0]",
        "within 1000 m of the origin");
    row("far base radius", doc(R"("actuators": {"base_radius_m": 5000})"), "actuators.base_radius_m",
        "must be <= 1000 m");
    row("far polygon point",
        doc(R"("target": {"kind": "polygon", "points_m": [[0, 0], [0.1, 0], [5000, 0.1]]})"),
        "target.points_m[2]", "within 1000 m of the origin");
    row("centre of mass off the link", doc(R"("actuators": {"arm": {"lc1_m": 1e300}})"),
        "actuators.arm.lc1_m", "must lie on the link, in [0, l1_m = 0.06 m]");
    row("negative centre of mass", doc(R"("actuators": {"arm": {"lc2_m": -0.01}})"), "actuators.arm.lc2_m",
        "must lie on the link");
    // Controller.
    row("zero kp", doc(R"("controller": {"kp_per_s2": 0})"), "controller.kp_per_s2", "must be in (0, ");
    row("negative kd", doc(R"("controller": {"kd_per_s": -50})"), "controller.kd_per_s", "must be in (0, ");
    // Far beyond any physical value: refused, not left to fail the first step with CVODE's message.
    row("absurd kp", doc(R"("controller": {"kp_per_s2": 1e300})"), "controller.kp_per_s2",
        "must be in (0, 1e+12], got 1e+300");
    row("absurd node mass", doc(R"("material": {"plant": {"node_mass_kg": 1e300}})"),
        "material.plant.node_mass_kg", "must be in (0, 1e+06]");
    row("absurd inertia", doc(R"("actuators": {"arm": {"I2_kg_m2": 1e12}})"), "actuators.arm.I2_kg_m2",
        "must be in (0, 1e+06]");
    row("absurd damper", doc(R"("material": {"model": {"c2_Ns_per_m": 1e13}})"), "material.model.c2_Ns_per_m",
        "must be in (0, 1e+12]");
    row("zero lambda", doc(R"("controller": {"robust": {"lambda": 0}})"), "controller.robust.lambda",
        "must be > 0");
    row("zero Q position", doc(R"("controller": {"robust": {"q_position_per_s2": 0}})"),
        "controller.robust.q_position_per_s2", "must be in (0, ");
    row("mass uncertainty 0.5", doc(R"("controller": {"robust": {"mass_uncertainty": 0.5}})"),
        "controller.robust.mass_uncertainty", "[0, 0.5), so that 1 - delta2 > 0");
    row("negative mass uncertainty", doc(R"("controller": {"robust": {"mass_uncertainty": -0.1}})"),
        "controller.robust.mass_uncertainty", "[0, 0.5)");
    row("tension uncertainty 11", doc(R"("controller": {"robust": {"tension_uncertainty": 11}})"),
        "controller.robust.tension_uncertainty", "[0, 10]");
    row("negative disturbance floor", doc(R"("controller": {"robust": {"disturbance_floor_m_per_s2": -1}})"),
        "controller.robust.disturbance_floor_m_per_s2", "must be >= 0");
    // Planner.
    row("zero weight", doc(R"("planner": {"weight": [1, 0]})"), "planner.weight", "must be > 0");
    row("no seed samples", doc(R"("planner": {"seed_samples": 0})"), "planner.seed_samples", "[1, 100000]");
    row("zero planner tolerance", doc(R"("planner": {"tolerance": 0})"), "planner.tolerance", "(0, 1e-2]");
    // Gripper.
    row("zero friction", doc(R"("gripper": {"friction_coefficient": 0})"), "gripper.friction_coefficient",
        "must be > 0");
    row("unknown pad", doc(R"("gripper": {"pad": "velcro"})"), "gripper.pad",
        "unknown pad \"velcro\" (known pads: friction, attached)");
    row("pad not a string", doc(R"("gripper": {"pad": 1})"), "gripper.pad", "expected a string");
    row("negative grip", doc(R"("gripper": {"grip_force_N": -1})"), "gripper.grip_force_N", "must be >= 0");
    row("zero duration", doc(R"("gripper": {"duration_s": 0})"), "gripper.duration_s", "(0, 1e5] s");
    row("zero fingertip", doc(R"("gripper": {"fingertip_radius_m": 0})"), "gripper.fingertip_radius_m",
        "must be > 0");
    row("open radius inside the finger", doc(R"("gripper": {"open_radius_m": 0.005})"),
        "gripper.open_radius_m", "larger than fingertip_radius_m");
    row("phases too long", doc(R"("gripper": {"carry_s": 9})"), "gripper.duration_s", "longer than");
    row("zero lift", doc(R"("gripper": {"lift_s": 0})"), "gripper.lift_s", "must be > 0");
    row("wall upside down", doc(R"("gripper": {"walls_m": [[[0.3, 0.1], [0.2, 0.2]]]})"),
        "gripper.walls_m[0]", "above and right");
    row("wall with one corner", doc(R"("gripper": {"walls_m": [[[0.3, 0.1]]]})"), "gripper.walls_m[0]",
        "two corners");
    row("macro step too long", doc(R"("gripper": {"macro_step_s": 0.1})"), "gripper.macro_step_s",
        "[1e-5, 0.01]");
    // Shapes: parameters (from makeCurve), self-intersection, zero area.
    row("negative radius", doc(R"("object": {"shape": {"radius_m": -0.04}})"), "object.shape",
        "radius: must be > 0");
    row("zero semi-axis", doc(R"("target": {"b_m": 0})"), "target", "b: must be > 0");
    row("star amplitude", doc(R"("object": {"shape": {"kind": "star", "amplitude": 1.5}})"), "object.shape",
        "amplitude: must be in [0, 1)");
    row("zero scale", doc(R"("target": {"scale": 0})"), "target", "scale: must be > 0");
    // Sizes beyond the 1000 m scene name their parameter (1e12 read "encloses no area (1e11 m^2)", 1e300
    // "the area is not finite", and a scale of 1e300 blamed a).
    row("centre coordinate a string", doc(R"("target": {"center_m": ["0", 0]})"), "target.center_m[0]",
        "expected a number, got the string \"0\"");
    row("huge semi-axis", doc(R"("target": {"a_m": 1e12})"), "target", "a: must be <= 1000 m, got 1e+12 m");
    row("absurd semi-axis", doc(R"("target": {"a_m": 1e300})"), "target", "a: must be <= 1000 m");
    row("absurd scale", doc(R"("object": {"shape": {"scale": 1e300}})"), "object.shape",
        "scale: makes the shape reach");
    row("superellipse exponent", doc(R"("target": {"kind": "superellipse", "exponent": -2})"), "target",
        "exponent: must be > 0");
    row("superellipse exponent tiny", doc(R"("target": {"kind": "superellipse", "exponent": 0.001})"),
        "target", "exponent: must be in [0.1, 100]");
    row("superellipse exponent huge", doc(R"("target": {"kind": "superellipse", "exponent": 1000})"),
        "target", "exponent: must be in [0.1, 100]");
    row("star lobes", doc(R"("object": {"shape": {"kind": "star", "lobes": 2147483647}})"), "object.shape",
        "lobes: must be in [2, 64]");
    row("polygon too few points", doc(R"("target": {"kind": "polygon", "points_m": [[0, 0], [0.1, 0]]})"),
        "target", "points: need at least 3");
    row("bspline degree", doc(R"("target": {"kind": "bspline", "degree": 4,
        "points_m": [[0.05, 0], [0, 0.05], [-0.05, 0], [0, -0.05]]})"),
        "target", "degree: must be <");
    row("bspline degree too high", doc(R"("target": {"kind": "bspline", "degree": 12, "points_m": [
        [0.05, 0], [0.04, 0.03], [0.02, 0.045], [0, 0.05], [-0.02, 0.045], [-0.04, 0.03], [-0.05, 0],
        [-0.04, -0.03], [-0.02, -0.045], [0, -0.05], [0.02, -0.045], [0.04, -0.03], [0.05, -0.01]]})"),
        "target", "degree: must be in [1, 11]");
    // A NUL in a key would cut the printed message short: the key is named quoted and escaped.
    row("control character in a key", doc(R"("na\u0000me": "x")"), R"("na\u0000me")", "unknown key");
    row("self-intersecting polygon",
        doc(R"("target": {"kind": "polygon", "points_m": [[0, 0], [0, 0.05], [0.2, 0], [0.2, 0.1]]})"),
        "target", "crosses itself");
    row("zero-area polygon",
        doc(R"("target": {"kind": "polygon", "points_m": [[0, 0], [0.05, 0], [0.1, 0]]})"), "target",
        "zero area");
    row("clockwise polygon",
        doc(R"("object": {"shape": {"kind": "polygon", "points_m": [[0, 0], [0, 0.1], [0.1, 0.1], [0.1, 0]]}})"),
        "object.shape", "clockwise");
    row(
        "too many points",
        [] {
          std::string points;
          for (int k = 0; k < 10001; ++k) points += (k ? ", " : "") + std::string("[0, 0]");
          return doc(R"("target": {"kind": "polygon", "points_m": [)" + points + "]}");
        }(),
        "target.points_m", "at most 10000");
  }
  // A superellipse of exponent 0.1 is nearly a cross: the rings of the generated mesh put two nodes at
  // one place. It is refused when the mesh is made (validate took it; the run failed at t = 0 with
  // CVODE's message only). 0.2 is thin but sound.
  void aShapeTooThinForItsMeshIsRefused() {
    ShapeSpec thin;
    thin.kind = ShapeKind::Superellipse;
    thin.a = thin.b = 0.04;
    thin.exponent = 0.1;
    try {
      generateMesh(*makeCurve(thin), MeshSpec{});
      QFAIL("a mesh with coincident nodes was made");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString::fromStdString(e.field()), QString("object.shape"));
      QVERIFY2(QString(e.what()).contains("too thin"), e.what());
    }
    thin.exponent = 0.2;
    QCOMPARE(generateMesh(*makeCurve(thin), MeshSpec{}).nodeCount(), 145);
  }

  // rheoshape-cli --t-end: the limits are checked again, over the run's own length (a pick and place ends
  // with its operation).
  void aNewEndTimeIsCheckedLikeTheFile() {
    Scenario shaping = parseScenario(doc(R"("integrator": {"t_end_s": 0.1, "sample_period_s": 1e-5})"));
    try {
      setEndTime(shaping, 1e5);
      QFAIL("accepted 1e10 samples");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString::fromStdString(e.field()), QString("integrator.sample_period_s"));
    }
    Scenario pickAndPlace =
        loadScenario(std::string(RHEOSHAPE_SOURCE_DIR "/resources/scenarios/paper-set2-shape-off.json"));
    setEndTime(pickAndPlace, 1e5);  // the operation still lasts 10 s
    QCOMPARE(pickAndPlace.integrator.tEnd, 1e5);
    pickAndPlace.gripper.duration = 1e5;  // 1e8 macro steps of 1 ms (and samples few enough)
    pickAndPlace.integrator.samplePeriod = pickAndPlace.integrator.framePeriod = 1.0;
    try {
      setEndTime(pickAndPlace, 1e5);
      QFAIL("accepted 1e8 macro steps");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString::fromStdString(e.field()), QString("gripper.macro_step_s"));
    }
  }

  void badScenarioNamesTheField() {
    QFETCH(QByteArray, json);
    QFETCH(QString, field);
    QFETCH(QString, message);
    try {
      parseScenario(json.toStdString());
      QFAIL("accepted");
    } catch (const ScenarioError& e) {
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(QString::fromStdString(e.field()) == field, e.what());
      QVERIFY2(what.contains(message), qPrintable(what));
      // what() leads with the path, so a user sees where to look.
      if (!field.isEmpty()) QVERIFY2(what.startsWith(field + QLatin1String(": ")), qPrintable(what));
    }
  }

  void hugeDocumentIsRefused() {
    const std::string text = doc("\"name\": \"" + std::string(17u << 20, 'x') + "\"");
    try {
      parseScenario(text);
      QFAIL("accepted");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString::fromStdString(e.field()), QString());
      QVERIFY2(QString::fromUtf8(e.what()).contains(QLatin1String("16 MiB")), e.what());
    }
  }

  // ---- files ----------------------------------------------------------------------------------

  void loadScenarioFileErrors_data() {
    QTest::addColumn<QString>("kind");
    QTest::addColumn<QString>("field");
    QTest::addColumn<QString>("message");
    QTest::newRow("missing") << "missing"
                             << "file"
                             << "No such file or directory";
    QTest::newRow("empty") << "empty"
                           << "file"
                           << "is empty";
    QTest::newRow("too large") << "large"
                               << "file"
                               << "too large";
    QTest::newRow("folder") << "folder"
                            << "file"
                            << "is a folder";
    QTest::newRow("not JSON") << "garbage"
                              << ""
                              << "line 2";
    QTest::newRow("bad value") << "bad"
                               << "material.plant.k1_N_per_m"
                               << "must be in (0, 1e+12]";
  }
  void loadScenarioFileErrors() {
    QFETCH(QString, kind);
    QFETCH(QString, field);
    QFETCH(QString, message);
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    std::string path = dir.filePath(QStringLiteral("s.json")).toStdString();
    if (kind == QLatin1String("empty")) writeAll(path, "");
    if (kind == QLatin1String("large")) writeAll(path, doc() + std::string((16u << 20) + 1, ' '));
    if (kind == QLatin1String("folder")) path = dir.path().toStdString();
    if (kind == QLatin1String("garbage")) writeAll(path, "{\n  oops\n}");
    if (kind == QLatin1String("bad")) writeAll(path, doc(R"("material": {"plant": {"k1_N_per_m": -1}})"));
    try {
      loadScenario(path);
      QFAIL("accepted");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString::fromStdString(e.field()), field);
      QVERIFY2(QString::fromUtf8(e.what()).contains(message), e.what());
    }
  }

  void meshFileIsResolvedAgainstTheScenarioFolder() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string folder = dir.path().toStdString();
    QVERIFY(QDir(dir.path()).mkdir(QStringLiteral("meshes")));
    writeAll(folder + "/meshes/square.json", kSquareMesh);
    const std::string scenarioPath = folder + "/s.json";
    writeAll(scenarioPath,
             doc(R"("object": {"mesh": {"file": "meshes/square.json"}}, "actuators": {"count": 4})"));

    const Scenario s = loadScenario(scenarioPath);
    const std::string expected =
        std::filesystem::path(folder + "/meshes/square.json").lexically_normal().string();
    QCOMPARE(s.mesh.file, expected);
    QCOMPARE(s.mesh.boundaryNodes, 4);  // taken from the file

    // parseScenario with the folder as baseDir gives the same; saving writes it relative again.
    compareScenarios(parseScenario(readAll(scenarioPath), folder), s);
    const std::string copyPath = folder + "/copy.json";
    saveScenario(s, copyPath);
    QVERIFY(readAll(copyPath).find("\"file\": \"meshes/square.json\"") != std::string::npos);
    compareScenarios(loadScenario(copyPath), s);

    // The actuator count is checked against the file's boundary (4 nodes).
    writeAll(scenarioPath,
             doc(R"("object": {"mesh": {"file": "meshes/square.json"}}, "actuators": {"count": 5})"));
    try {
      loadScenario(scenarioPath);
      QFAIL("accepted");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString::fromStdString(e.field()), QStringLiteral("actuators.count"));
      QVERIFY2(
          QString::fromUtf8(e.what()).contains(QLatin1String("5 actuators but the boundary has 4 nodes")),
          e.what());
    }

    // A broken mesh file is reported under object.mesh.file, with the mesh's own path inside.
    writeAll(folder + "/meshes/square.json", squareMeshWith("boundary", "[3, 2, 1, 0]"));
    writeAll(scenarioPath,
             doc(R"("object": {"mesh": {"file": "meshes/square.json"}}, "actuators": {"count": 4})"));
    try {
      loadScenario(scenarioPath);
      QFAIL("accepted");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString::fromStdString(e.field()), QStringLiteral("object.mesh.file"));
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(what.contains(QLatin1String("square.json: boundary: ")) &&
                   what.contains(QLatin1String("clockwise")),
               e.what());
    }
  }

  void saveThenLoadGivesTheSameScenario() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = dir.filePath(QStringLiteral("every.json")).toStdString();
    const Scenario original = everyFieldChanged();
    saveScenario(original, path);
    compareScenarios(loadScenario(path), original);
    QCOMPARE(readAll(path), scenarioToJson(original));
    QCOMPARE(leftoverTemporaries(dir.path()), 0);
    // A new file gets the usual permissions, not mkstemp's 0600.
    struct stat st {};
    QCOMPARE(::stat(path.c_str(), &st), 0);
    const mode_t mask = ::umask(022);
    ::umask(mask);
    QCOMPARE(st.st_mode & 0777, 0666u & ~mask);
  }

  void saveKeepsTheOldPermissions() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = dir.filePath(QStringLiteral("s.json")).toStdString();
    writeAll(path, "old");
    QCOMPARE(::chmod(path.c_str(), 0640), 0);
    saveScenario(Scenario{}, path);
    struct stat st {};
    QCOMPARE(::stat(path.c_str(), &st), 0);
    QCOMPARE(st.st_mode & 07777, 0640u);
    compareScenarios(loadScenario(path), Scenario{});
  }

  void saveIntoImpossiblePathFails() {
    // A parent that is a regular file: even root cannot create anything below it.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string file = dir.filePath(QStringLiteral("plain")).toStdString();
    writeAll(file, "I am a file");
    const std::string path = file + "/sub/s.json";
    try {
      saveScenario(Scenario{}, path);
      QFAIL("saved");
    } catch (const std::runtime_error& e) {
      const QString what = QString::fromUtf8(e.what());
      QVERIFY2(what.contains(QString::fromStdString(path)) && what.contains(QLatin1String("Not a directory")),
               e.what());
    }
    QCOMPARE(readAll(file), std::string("I am a file"));
  }

  void saveIntoReadOnlyFolderFailsAndKeepsTheOldFile() {
    if (::geteuid() == 0)
      QSKIP("running as root: permission bits do not stop root (the other save tests cover failures)");
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = dir.filePath(QStringLiteral("s.json")).toStdString();
    writeAll(path, "old contents");
    QCOMPARE(::chmod(dir.path().toLocal8Bit().constData(), 0555), 0);
    bool threw = false;
    try {
      saveScenario(Scenario{}, path);
    } catch (const std::runtime_error& e) {
      threw = true;
      QVERIFY2(QString::fromUtf8(e.what()).contains(QLatin1String("Permission denied")), e.what());
    }
    ::chmod(dir.path().toLocal8Bit().constData(), 0755);
    QVERIFY(threw);
    QCOMPARE(readAll(path), std::string("old contents"));
    QCOMPARE(leftoverTemporaries(dir.path()), 0);
  }

  void failedRenameRemovesTheTemporary() {
    // The target is a non-empty folder: the temporary is written, the rename fails (as root too).
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString target = dir.filePath(QStringLiteral("s.json"));
    QVERIFY(QDir(dir.path()).mkdir(QStringLiteral("s.json")));
    writeAll((target + QStringLiteral("/keep")).toStdString(), "kept");
    try {
      writeFileAtomically(target.toStdString(), "new text");
      QFAIL("saved");
    } catch (const std::runtime_error& e) {
      QVERIFY2(QString::fromUtf8(e.what()).contains(QLatin1String("cannot rename")), e.what());
    }
    QCOMPARE(readAll((target + QStringLiteral("/keep")).toStdString()), std::string("kept"));
    QCOMPARE(leftoverTemporaries(dir.path()), 0);
  }

  void fullDiskKeepsTheOldFile() {
    // RLIMIT_FSIZE makes write() fail with EFBIG past the limit, as a full disk would, even for root.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = dir.filePath(QStringLiteral("s.json")).toStdString();
    writeAll(path, "old contents");
    rlimit saved{};
    QCOMPARE(::getrlimit(RLIMIT_FSIZE, &saved), 0);
    rlimit small = saved;
    small.rlim_cur = 4096;
    const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    QCOMPARE(::setrlimit(RLIMIT_FSIZE, &small), 0);
    QString what;
    try {
      writeFileAtomically(path, std::string(100000, 'x'));
    } catch (const std::runtime_error& e) {
      what = QString::fromUtf8(e.what());
    }
    ::setrlimit(RLIMIT_FSIZE, &saved);
    std::signal(SIGXFSZ, oldHandler);
    QVERIFY2(what.contains(QLatin1String("cannot write")) && what.contains(QLatin1String("File too large")),
             qPrintable(what));
    QCOMPARE(readAll(path), std::string("old contents"));
    QCOMPARE(leftoverTemporaries(dir.path()), 0);
  }

  void failingProducerKeepsTheOldFile() {
    // A producer that throws half way: the old file stays as it was and no temporary is left.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = dir.filePath(QStringLiteral("f.csv")).toStdString();
    writeAll(path, "old contents");
    bool threw = false;
    try {
      writeFileAtomically(path, [](const TextSink& write) {
        write("half of the ");
        throw std::logic_error("producer failed");
      });
    } catch (const std::logic_error&) {
      threw = true;
    }
    QVERIFY(threw);
    QCOMPARE(readAll(path), std::string("old contents"));
    QCOMPARE(leftoverTemporaries(dir.path()), 0);
  }

  void saveThroughSymlinkReplacesTheTarget() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string real = dir.filePath(QStringLiteral("real.json")).toStdString();
    const std::string link = dir.filePath(QStringLiteral("link.json")).toStdString();
    writeAll(real, "old");
    QCOMPARE(::symlink(real.c_str(), link.c_str()), 0);
    writeFileAtomically(link, "new");
    QVERIFY(std::filesystem::is_symlink(link));
    QCOMPARE(readAll(real), std::string("new"));
  }

  // ---- mesh files -----------------------------------------------------------------------------

  void meshRoundTrip() {
    Mesh mesh;
    mesh.nodes = {Vec2(0.0, 0.0), Vec2(0.1, 1.0 / 3.0), Vec2(-0.0, 0.2 + 0.1), Vec2(-1e-17, 0.05),
                  Vec2(std::nextafter(0.07, 1.0), -0.02)};
    mesh.elements = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 0}, {4, 1}, {3, 4}};
    mesh.boundary = {0, 4, 1, 2, 3};
    const std::string text = meshToJson(mesh);
    const Mesh back = parseMeshJson(text);
    QVERIFY(back.nodes == mesh.nodes);  // exact
    QVERIFY(back.elements == mesh.elements);
    QVERIFY(back.boundary == mesh.boundary);
    QCOMPARE(meshToJson(back), text);
  }

  void meshFileLoads() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const std::string path = dir.filePath(QStringLiteral("m.json")).toStdString();
    writeAll(path, kSquareMesh);
    const Mesh mesh = loadMeshFile(path);
    QCOMPARE(mesh.nodeCount(), 5);
    QCOMPARE(mesh.elementCount(), 8);
    QVERIFY((mesh.boundary == std::vector<int>{0, 1, 2, 3}));
    QCOMPARE(polygonArea(mesh.boundaryPolygon(mesh.nodes)), 0.01);  // 0.1 m x 0.1 m
    try {
      loadMeshFile(dir.filePath(QStringLiteral("none.json")).toStdString());
      QFAIL("loaded");
    } catch (const ScenarioError& e) {
      QCOMPARE(QString::fromStdString(e.field()), QStringLiteral("file"));
    }
  }

  void nodesInsideAConcaveBoundaryOrOnItLoad() {
    // The L of badMeshNamesTheField's "node in a notch", its corner node 8 moved inside, with node 9 on the
    // boundary edge 2-3 (not a boundary node) and node 10 level with the concave corner 4.
    const Mesh mesh = parseMeshJson(
        R"({"nodes": [[0, 0], [0.1, 0], [0.2, 0], [0.2, 0.1], [0.1, 0.1], [0.1, 0.2], [0, 0.2], [0, 0.1],
                      [0.05, 0.15], [0.2, 0.05], [0.05, 0.1]],
            "elements": [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 6], [6, 7], [7, 0], [1, 4], [4, 7], [5, 8],
                         [9, 1], [10, 4]],
            "boundary": [0, 1, 2, 3, 4, 5, 6, 7]})");
    QCOMPARE(mesh.nodeCount(), 11);
  }

  void boundaryPolygonFollowsThePositions() {
    const Mesh mesh = parseMeshJson(kSquareMesh);
    std::vector<Vec2> moved = mesh.nodes;
    for (Vec2& p : moved) p = 2.0 * p + Vec2(1.0, -1.0);
    const std::vector<Vec2> polygon = mesh.boundaryPolygon(moved);
    QCOMPARE(static_cast<int>(polygon.size()), 4);
    QVERIFY(polygon[2] == Vec2(1.2, -0.8));
    QCOMPARE(polygonArea(polygon), 0.04);
    QVERIFY_THROWS_EXCEPTION(std::invalid_argument, mesh.boundaryPolygon({Vec2(0.0, 0.0)}));
  }

  void badMeshNamesTheField_data() {
    QTest::addColumn<QByteArray>("json");
    QTest::addColumn<QString>("field");
    QTest::addColumn<QString>("message");
    auto row = [](const char* name, const std::string& json, const char* field, const char* message) {
      QTest::newRow(name) << QByteArray::fromStdString(json) << QString::fromUtf8(field)
                          << QString::fromUtf8(message);
    };
    const std::string elements8 = R"([[0, 1], [1, 2], [2, 3], [3, 0], [0, 4], [1, 4], [2, 4], [3, 4]])";
    row("not JSON", "{\"nodes\": [\n", "", "not JSON");
    row("top-level array", "[]", "", "expected a JSON object");
    row("nested too deep", squareMeshWith("boundary", std::string(40, '[') + std::string(40, ']')), "",
        "nested deeper than 16 levels");
    row("unknown key", R"({"node": []})", "node", "unknown key");
    row("duplicate key", squareMeshWith("boundary", R"([0, 1, 2, 3], "boundary": [3, 2, 1, 0])"), "boundary",
        "duplicate key");
    row("nodes missing", R"({"elements": [], "boundary": []})", "nodes", "missing");
    row("nodes not an array", squareMeshWith("nodes", "5"), "nodes", "expected an array");
    row("too few nodes", squareMeshWith("nodes", "[[0, 0], [1, 0]]"), "nodes", "at least 3 nodes");
    row("coordinate a string",
        squareMeshWith("nodes", R"([[0, 0], [0.1, 0], [0.1, 0.1], ["0", 0.1], [0.05, 0.05]])"), "nodes[3][0]",
        "expected a number in metres, got the string");
    row("node not a pair",
        squareMeshWith("nodes", "[[0, 0], [0.1, 0], [0.1, 0.1, 0], [0, 0.1], [0.05, 0.05]]"), "nodes[2]",
        "expected [x, y]");
    row("inf coordinate", squareMeshWith("nodes", "[[0, 0], [1e999, 0], [0.1, 0.1], [0, 0.1], [0.05, 0.05]]"),
        "", "finite");
    row("index out of range",
        squareMeshWith("elements", R"([[0, 1], [1, 2], [2, 3], [3, 0], [0, 200], [1, 4], [2, 4], [3, 4]])"),
        "elements[4]", "node index 200 out of range (mesh has 5 nodes)");
    row("negative index",
        squareMeshWith("elements", R"([[0, 1], [1, 2], [2, 3], [3, -1], [0, 4], [1, 4], [2, 4], [3, 4]])"),
        "elements[3]", "node index -1 out of range");
    row("fractional index",
        squareMeshWith("elements", R"([[0, 1], [1, 2.5], [2, 3], [3, 0], [0, 4], [1, 4], [2, 4], [3, 4]])"),
        "elements[1]", "an integer");
    row("element not a pair", squareMeshWith("elements", R"([[0, 1, 2]])"), "elements[0]",
        "two node indices");
    row("duplicate element",
        squareMeshWith("elements", elements8.substr(0, elements8.size() - 1) + ", [1, 0]]"), "elements[8]",
        "duplicate element: nodes 0 and 1 are already joined by elements[0]");
    row("element to itself",
        squareMeshWith("elements",
                       R"([[0, 1], [1, 2], [2, 2], [2, 3], [3, 0], [0, 4], [1, 4], [2, 4], [3, 4]])"),
        "elements[2]", "joins node 2 to itself");
    row("no elements", squareMeshWith("elements", "[]"), "elements", "at least one element");
    // Far denser than a mesh: more than 10 elements a node (counted before they are read), or a node
    // in more than 64 (a hub of 65 spokes).
    std::string many = "[";
    for (int k = 0; k < 51; ++k) many += std::string(k ? ", " : "") + "[0, 1]";
    row("too many elements", squareMeshWith("elements", many + "]"), "elements",
        "51 elements for 5 nodes; a mesh may have at most 10 elements a node");
    std::string hubNodes = "[[0, 0]", spokes = "[";
    for (int k = 0; k < 65; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 65.0;
      hubNodes += ", [" + std::to_string(std::cos(a)) + ", " + std::to_string(std::sin(a)) + "]";
      spokes += std::string(k ? ", " : "") + "[0, " + std::to_string(k + 1) + "]";
    }
    row("a hub of 65 elements",
        R"({"nodes": )" + hubNodes + R"(], "elements": )" + spokes + R"(], "boundary": [1, 2, 3]})",
        "elements[64]", "node 0 would join more than 64 elements");
    row("coincident nodes",
        R"({"nodes": [[0, 0], [0.1, 0], [0.1, 0.1], [0, 0.1], [0.05, 0.05], [0.05, 0.05]],
            "elements": )" +
            elements8.substr(0, elements8.size() - 1) + R"(, [4, 5]], "boundary": [0, 1, 2, 3]})",
        "elements[8]", "same position");
    row("free node",
        R"({"nodes": [[0, 0], [0.1, 0], [0.1, 0.1], [0, 0.1], [0.05, 0.05], [0.02, 0.03]],
            "elements": )" +
            elements8 + R"(, "boundary": [0, 1, 2, 3]})",
        "nodes[5]", "in no element");
    row("two pieces",
        R"({"nodes": [[0, 0], [0.1, 0], [0.1, 0.1], [0, 0.1], [0.05, 0.05], [0.2, 0], [0.3, 0], [0.25, 0.05]],
            "elements": )" +
            elements8.substr(0, elements8.size() - 1) +
            R"(, [5, 6], [6, 7], [7, 5]], "boundary": [0, 1, 2, 3]})",
        "nodes[5]", "the mesh is in pieces");
    row("clockwise boundary", squareMeshWith("boundary", "[3, 2, 1, 0]"), "boundary", "clockwise");
    row("repeated boundary node", squareMeshWith("boundary", "[0, 1, 2, 3, 0]"), "boundary[4]",
        "node 0 is already on the boundary at boundary[0]");
    row("too short boundary", squareMeshWith("boundary", "[0, 1]"), "boundary", "at least 3 nodes");
    row("boundary out of range", squareMeshWith("boundary", "[0, 1, 9]"), "boundary[2]",
        "node index 9 out of range");
    row("crossing boundary", squareMeshWith("boundary", "[0, 2, 1, 3]"), "boundary", "crosses itself");
    row("flat boundary folds back", squareMeshWith("boundary", "[0, 4, 2]"), "boundary", "crosses itself");
    row("inner ring as boundary", squareMeshWith("boundary", "[0, 1, 4]"), "nodes[2]",
        "outside the boundary");
    // An L of three unit cells (0.1 m): the boundary leaves out the fourth cell's corner, node 8.
    row("node in a notch",
        R"({"nodes": [[0, 0], [0.1, 0], [0.2, 0], [0.2, 0.1], [0.1, 0.1], [0.1, 0.2], [0, 0.2], [0, 0.1], [0.2, 0.2]],
            "elements": [[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 6], [6, 7], [7, 0], [1, 4], [4, 7], [5, 8], [3, 8]],
            "boundary": [0, 1, 2, 3, 4, 5, 6, 7]})",
        "nodes[8]", "outside the boundary");
  }
  void badMeshNamesTheField() {
    QFETCH(QByteArray, json);
    QFETCH(QString, field);
    QFETCH(QString, message);
    try {
      parseMeshJson(json.toStdString());
      QFAIL("accepted");
    } catch (const ScenarioError& e) {
      QVERIFY2(QString::fromStdString(e.field()) == field, e.what());
      QVERIFY2(QString::fromUtf8(e.what()).contains(message), e.what());
    }
  }
};

QTEST_APPLESS_MAIN(TestScenario)
#include "tst_scenario.moc"
