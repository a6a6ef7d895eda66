// Actuator placement driven through the real widgets: the paper's counts one click away, a count
// typed in, dragging an actuator along the boundary and an arm base by hand, an unreachable target.
// Every change re-plans the targets, and the plan is checked against the planner called directly.
#include "core/mesh.h"
#include "core/planner.h"
#include "type_into.h"
#include "ui/main_window.h"
#include "ui/scenario_document.h"
#include "ui/scene_painter.h"
#include "ui/scene_view.h"
#include "ui/simulation_controller.h"

#include <QAction>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTabBar>
#include <QTabWidget>
#include <QtTest>

using namespace rheo;
using namespace rheo::ui;

namespace {
double ellipseResidual(const Vec2& p, double a, double b) {
  return std::abs(std::pow(p.x() / a, 2) + std::pow(p.y() / b, 2) - 1.0);
}

void clickTab(QTabWidget* tabs, int index) {
  QTabBar* bar = tabs->tabBar();
  QTest::mouseClick(bar, Qt::LeftButton, {}, bar->tabRect(index).center());
  QCOMPARE(tabs->currentIndex(), index);
}

void drag(QWidget* w, QPointF from, QPointF to) {
  QTest::mousePress(w, Qt::LeftButton, {}, from.toPoint());
  const QPointF mid = (from + to) / 2.0;
  QTest::mouseMove(w, mid.toPoint());
  QTest::mouseMove(w, to.toPoint());
  QTest::mouseRelease(w, Qt::LeftButton, {}, to.toPoint());
}
}  // namespace

class ActuatorPlacementTest : public QObject {
  Q_OBJECT

private slots:
  // The scene's caption keeps its time when a long scenario name does not fit (Task 2's names hid it).
  void aLongCaptionKeepsItsTime() {
    const QFontMetricsF fm(QGuiApplication::font());
    const QString name =
        QStringLiteral("Task 2: circle to square, 36 points, mismatched plant, robust controller");
    const QString caption = name + QStringLiteral("   t = 12.34 s");
    const double width = fm.horizontalAdvance(caption) * 0.6;
    const QString fitted = fittedCaption(caption, fm, width);
    QVERIFY2(fitted.endsWith(QStringLiteral("   t = 12.34 s")), qPrintable(fitted));
    QVERIFY2(fitted.startsWith(QStringLiteral("Task 2: circle")), qPrintable(fitted));
    QVERIFY(fitted.contains(QChar(0x2026)));  // the ellipsis
    QVERIFY(fm.horizontalAdvance(fitted) <= width);
    QCOMPARE(fittedCaption(caption, fm, 1e6), caption);  // room enough: unchanged
  }

  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("RheoShapeTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_actuator_placement"));
  }

  void paperCountButtonReplansTheTargets() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    QCOMPARE(doc->preview().contacts.size(), std::size_t(36));
    clickTab(w.editorTabs(), 2);

    auto* twelve = w.findChild<QPushButton*>(QStringLiteral("actuators12"));
    QVERIFY(twelve);
    QTest::mouseClick(twelve, Qt::LeftButton);
    QCOMPARE(doc->scenario().actuators.count, 12);
    const auto& contacts = doc->preview().contacts;
    QCOMPARE(contacts.size(), std::size_t(12));
    QCOMPARE(w.sceneView()->content().contacts.size(), std::size_t(12));

    // Independent reference: the same mesh, every 6th of the 72 boundary nodes, the planner itself.
    const Scenario& s = doc->scenario();
    const Mesh mesh = generateMesh(*makeCurve(s.initialShape), s.mesh);
    std::vector<Vec2> initial;
    for (int k = 0; k < 12; ++k)
      initial.push_back(mesh.nodes[static_cast<std::size_t>(mesh.boundary[static_cast<std::size_t>(6 * k)])]);
    const PlanResult plan = planTargets(initial, *makeCurve(s.target), s.planner);
    for (std::size_t c = 0; c < 12; ++c) {
      QVERIFY((contacts[c].initial - initial[c]).norm() < 1e-15);
      QVERIFY((contacts[c].target - plan.targets[c]).norm() < 1e-12);
      QVERIFY(ellipseResidual(contacts[c].target, 0.05, 0.032) < 1e-9);
    }
    // Analytic: from (0.04, 0) the nearest point of the ellipse is its vertex (0.05, 0); from
    // (0, 0.04) it is (0, 0.032) (both inside the radius of curvature there).
    QVERIFY((contacts[0].target - Vec2(0.05, 0.0)).norm() < 1e-7);
    QVERIFY((contacts[3].target - Vec2(0.0, 0.032)).norm() < 1e-7);

    // A count typed into the spin box.
    auto* count = w.findChild<QSpinBox*>(QStringLiteral("actuatorCount"));
    QVERIFY(count);
    typeInto(count, QStringLiteral("18"));
    QCOMPARE(doc->scenario().actuators.count, 18);
    QCOMPARE(doc->preview().contacts.size(), std::size_t(18));
    for (const Contact& c : doc->preview().contacts) QVERIFY(ellipseResidual(c.target, 0.05, 0.032) < 1e-9);
    QCOMPARE(w.sceneView()->content().contacts.size(), std::size_t(18));

    // Undo goes back to 12 (and re-plans).
    w.findChild<QAction*>(QStringLiteral("undoAction"))->trigger();
    QCOMPARE(doc->scenario().actuators.count, 12);
    QCOMPARE(doc->preview().contacts.size(), std::size_t(12));
  }

  // Fewer boundary nodes than actuators: the Count box shows the scenario's 36 (it showed the
  // boundary's 20, clamped, and entering 20 then changed nothing), and 20 entered there is taken.
  void aCountAboveTheBoundaryIsShownAndCanBeLowered() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    clickTab(w.editorTabs(), 3);
    auto* boundary = w.findChild<QSpinBox*>(QStringLiteral("boundaryNodes"));
    QVERIFY(boundary);
    typeInto(boundary, QStringLiteral("20"));
    QCOMPARE(doc->scenario().mesh.boundaryNodes, 20);
    QCOMPARE(doc->scenario().actuators.count, 36);
    clickTab(w.editorTabs(), 2);
    auto* count = w.findChild<QSpinBox*>(QStringLiteral("actuatorCount"));
    QVERIFY(count);
    QCOMPARE(count->value(), 36);
    typeInto(count, QStringLiteral("20"));
    QCOMPARE(doc->scenario().actuators.count, 20);
    QCOMPARE(doc->preview().contacts.size(), std::size_t(20));
  }

  void draggingAnActuatorSnapsToBoundaryNodes() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    clickTab(w.editorTabs(), 2);
    QTest::mouseClick(w.findChild<QPushButton*>(QStringLiteral("actuators12")), Qt::LeftButton);
    const Mesh mesh = doc->preview().mesh;
    const Contact before = doc->preview().contacts[1];  // at 30 degrees: boundary position 6
    QCOMPARE(before.node, mesh.boundary[6]);
    SceneView* scene = w.sceneView();
    QTRY_VERIFY(!w.controller()->isLoading());
    // Drop it near boundary position 8 (40 degrees), a little outside the object.
    const QPointF from = scene->widgetPosition(before.initial);
    const QPointF to = scene->widgetPosition(1.08 * mesh.nodes[static_cast<std::size_t>(mesh.boundary[8])]);
    const int undoBefore = doc->undoStack()->count();
    drag(scene, from, to);
    QCOMPARE(doc->scenario().actuators.nodes.size(), std::size_t(12));
    QCOMPARE(doc->scenario().actuators.nodes[1], 8);
    QCOMPARE(doc->scenario().actuators.nodes[2], 12);
    const Contact& after = doc->preview().contacts[1];
    QCOMPARE(after.node, mesh.boundary[8]);
    QVERIFY(ellipseResidual(after.target, 0.05, 0.032) < 1e-9);
    QVERIFY((after.target - before.target).norm() > 1e-3);  // re-planned for the new place
    QCOMPARE(doc->undoStack()->count(), undoBefore + 1);    // one gesture, one undo step
    doc->undoStack()->undo();
    QVERIFY(doc->scenario().actuators.nodes.empty());
    QCOMPARE(doc->preview().contacts[1].node, before.node);
  }

  void clickingAnActuatorTogglesItsForceTrace() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTRY_VERIFY(!w.controller()->isLoading());
    SceneView* scene = w.sceneView();
    // 36 contacts: 0, 50 and 90 degrees are contacts 0, 5 and 9 (the paper's Figs. 12-13).
    QCOMPARE(scene->content().pickedContacts.size(), std::size_t(3));
    QVERIFY(scene->content().pickedContacts.count(5));
    const Contact c = w.document()->preview().contacts[20];
    QTest::mouseClick(scene, Qt::LeftButton, {}, scene->widgetPosition(c.initial).toPoint());
    QVERIFY(scene->content().pickedContacts.count(20));
    QTest::mouseClick(scene, Qt::LeftButton, {}, scene->widgetPosition(c.initial).toPoint());
    QVERIFY(!scene->content().pickedContacts.count(20));
    QVERIFY(!w.document()->isDirty());  // a click is not an edit
  }

  void draggingABaseMovesThatArm() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    SceneView* scene = w.sceneView();
    const Contact c = doc->preview().contacts[9];  // base at (0, 0.12)
    const Vec2 drop(0.01, 0.115);
    drag(scene, scene->widgetPosition(c.base), scene->widgetPosition(drop));
    QCOMPARE(doc->scenario().actuators.bases.size(), std::size_t(36));
    const double pixel = 1.0 / scene->view().pixelsPerMetre;
    // The mouse moves in whole pixels: from and to are each rounded by up to half a pixel per axis.
    QVERIFY((doc->scenario().actuators.bases[9] - drop).norm() < 1.5 * pixel);
    QVERIFY((doc->preview().contacts[9].base - doc->scenario().actuators.bases[9]).norm() == 0.0);
    QCOMPARE(doc->scenario().actuators.bases[8], doc->preview().contacts[8].base);
    auto* automatic = w.findChild<QPushButton*>(QStringLiteral("automaticBasesButton"));
    QVERIFY(automatic->isEnabled());
    clickTab(w.editorTabs(), 2);
    QTest::mouseClick(automatic, Qt::LeftButton);
    QVERIFY(doc->scenario().actuators.bases.empty());
    QVERIFY((doc->preview().contacts[9].base - c.base).norm() < 1e-15);
  }

  void anUnreachableTargetIsShownAndTheRunRefused() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    clickTab(w.editorTabs(), 2);
    // Links of 42.5 mm reach 85 mm: the contact at 90 degrees starts 80 mm from its base
    // (reachable) but its target (0, 0.032) is 88 mm away.
    for (const char* name : {"armL1", "armL2"}) {
      auto* box = w.findChild<QDoubleSpinBox*>(QString::fromLatin1(name));
      QVERIFY(box);
      typeInto(box, QStringLiteral("42.5"));
    }
    QCOMPARE(doc->scenario().actuators.arm.l1, 0.0425);
    QCOMPARE(doc->scenario().actuators.arm.l2, 0.0425);
    const PlanPreview& preview = doc->preview();
    QVERIFY(preview.valid());
    QVERIFY(preview.unreachableCount > 0);
    QVERIFY(!preview.contacts[9].reachable);
    QVERIFY(preview.contacts[0].reachable);
    QVERIFY(!w.sceneView()->content().contacts[9].reachable);
    auto* reach = w.findChild<QLabel*>(QStringLiteral("reachLabel"));
    QVERIFY2(reach->text().contains(QStringLiteral("out of reach")), qPrintable(reach->text()));
    // The run itself refuses to start, naming the arm.
    QTRY_VERIFY(!w.controller()->isLoading());
    QCOMPARE(w.controller()->state(), SimulationController::State::Empty);
    QVERIFY2(w.controller()->message().contains(QStringLiteral("cannot reach its target")),
             qPrintable(w.controller()->message()));
    QVERIFY(!w.findChild<QAction*>(QStringLiteral("runAction"))->isEnabled());
  }
};

QTEST_MAIN(ActuatorPlacementTest)
#include "tst_actuator_placement.moc"
