// The shape editor and the scene's control points, driven through the widgets: the square preset
// chosen from the kind box, a control point dragged on the canvas (one undo step restores it), the
// area warning, the pose boxes, and CSV export and import of the points.
#include "core/scenario.h"
#include "type_into.h"
#include "ui/main_window.h"
#include "ui/scenario_document.h"
#include "ui/scene_view.h"
#include "ui/shape_editor.h"
#include "ui/shape_presets.h"

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QScrollArea>
#include <QScrollBar>
#include <QSpinBox>
#include <QTabBar>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QWheelEvent>
#include <QtTest>

using namespace rheo;
using namespace rheo::ui;

namespace {
void chooseKind(QComboBox* box, const QString& text) {
  box->setFocus();
  // Typing in a closed combo box selects the matching item and emits activated(), as a user does.
  QTest::keyClicks(box, text);
  QCOMPARE(box->currentText(), text);
}

QScrollArea* enclosingScrollArea(QWidget* field) {
  for (QWidget* p = field->parentWidget(); p; p = p->parentWidget())
    if (auto* scroll = qobject_cast<QScrollArea*>(p)) return scroll;
  return nullptr;
}
}  // namespace

class ShapeEditingTest : public QObject {
  Q_OBJECT

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("RheoShapeTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_shape_editing"));
  }

  void draggingAControlPointChangesTheShapeAndUndoRestoresIt() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    QCOMPARE(w.editorTabs()->currentIndex(), 0);  // the desired shape's editor
    auto* kind = w.findChild<QComboBox*>(QStringLiteral("desiredKind"));
    QVERIFY(kind);
    chooseKind(kind, QStringLiteral("Square"));
    QCOMPARE(presetOf(doc->scenario().target), ShapePreset::Square);
    const ShapeSpec square = doc->scenario().target;
    QCOMPARE(square.points.size(), std::size_t(4));
    SceneView* scene = w.sceneView();
    QCOMPARE(scene->content().controlPoints.size(), std::size_t(4));
    const std::vector<Vec2> outlineBefore = scene->content().desiredOutline;

    // Drag the vertex (0.05, 0) to about (0.065, 0.01).
    const QPoint from = scene->widgetPosition(Vec2(0.05, 0.0)).toPoint();
    const QPoint to = scene->widgetPosition(Vec2(0.065, 0.01)).toPoint();
    const int stepsBefore = doc->undoStack()->count();
    QTest::mousePress(scene, Qt::LeftButton, {}, from);
    QTest::mouseMove(scene, (from + to) / 2);
    QTest::mouseMove(scene, to);
    QTest::mouseRelease(scene, Qt::LeftButton, {}, to);

    const ShapeSpec dragged = doc->scenario().target;
    const double pixel = 1.0 / scene->view().pixelsPerMetre;
    QVERIFY2((dragged.points[0] - Vec2(0.065, 0.01)).norm() < 1.5 * pixel,
             qPrintable(QStringLiteral("(%1, %2)").arg(dragged.points[0].x()).arg(dragged.points[0].y())));
    for (std::size_t i = 1; i < 4; ++i) QCOMPARE(dragged.points[i], square.points[i]);
    QCOMPARE(doc->undoStack()->count(), stepsBefore + 1);  // the whole drag is one step
    QVERIFY(doc->isDirty());
    // The shape really changed: its area (the curve's own formula against the shoelace formula of
    // the degree-1 B-spline's control polygon) and the drawn outline.
    QVERIFY(std::abs(areaOf(dragged) - polygonArea(posedControlPoints(dragged))) < 1e-15);
    QVERIFY(areaOf(dragged) > areaOf(square) + 5e-4);
    QVERIFY(scene->content().desiredOutline != outlineBefore);
    QVERIFY((scene->content().controlPoints[0] - dragged.points[0]).norm() < 1e-15);
    // The planner followed: every target lies on the new outline, and the ones near 0 degrees moved.
    const std::vector<Vec2> kite = posedControlPoints(dragged);
    for (const Contact& c : doc->preview().contacts) QVERIFY(distanceToPolygon(c.target, kite) < 1e-9);
    QVERIFY(distanceToPolygon(doc->preview().contacts[0].target, posedControlPoints(square)) > 1e-3);
    // The editor warns: the area no longer matches the object's.
    auto* warning = w.findChild<QLabel*>(QStringLiteral("desiredAreaWarning"));
    QVERIFY(warning->text().contains(QStringLiteral("differs")));

    // Undo (its shortcut typed on the window) restores the square exactly.
    QTest::keySequence(&w, w.findChild<QAction*>(QStringLiteral("undoAction"))->shortcut());
    QCOMPARE(doc->scenario().target.points, square.points);
    QCOMPARE(presetOf(doc->scenario().target), ShapePreset::Square);
    QCOMPARE(scene->content().desiredOutline, outlineBefore);
    QVERIFY((scene->content().controlPoints[0] - Vec2(0.05, 0.0)).norm() < 1e-15);
    // And redo brings the drag back.
    QTest::keySequence(&w, w.findChild<QAction*>(QStringLiteral("redoAction"))->shortcut());
    QCOMPARE(doc->scenario().target.points[0], dragged.points[0]);
    // Two undos: back to the paper's ellipse, and a clean document.
    doc->undoStack()->undo();
    doc->undoStack()->undo();
    QCOMPARE(int(doc->scenario().target.kind), int(ShapeKind::Ellipse));
    QVERIFY(!doc->isDirty());
  }

  void initialShapeHandlesEditTheInitialShape() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    QTabBar* bar = w.editorTabs()->tabBar();
    QTest::mouseClick(bar, Qt::LeftButton, {}, bar->tabRect(1).center());
    QCOMPARE(w.editorTabs()->currentIndex(), 1);
    chooseKind(w.findChild<QComboBox*>(QStringLiteral("initialKind")), QStringLiteral("Polygon"));
    QCOMPARE(int(doc->scenario().initialShape.kind), int(ShapeKind::Polygon));
    QCOMPARE(int(doc->scenario().target.kind), int(ShapeKind::Ellipse));
    SceneView* scene = w.sceneView();
    QCOMPARE(scene->content().controlPoints.size(), doc->scenario().initialShape.points.size());
    QVERIFY(!scene->content().editingDesired);
    // The object is re-meshed from the new initial shape (a 12-gon inscribed in the circle).
    QVERIFY(doc->preview().valid());
    QVERIFY(doc->preview().initialArea < M_PI * 0.04 * 0.04);
  }

  void poseBoxesMoveRotateAndScale() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    // The default ellipse's area is the object's but for 1e-6 of it (pi a b against the disc's pi r^2):
    // shown as no difference, without a minus sign.
    auto* area = w.findChild<QLabel*>(QStringLiteral("desiredAreaLabel"));
    QVERIFY2(area->text().endsWith(QStringLiteral("(+0.0\u00a0%)")), qPrintable(area->text()));
    typeInto(w.findChild<QDoubleSpinBox*>(QStringLiteral("desiredRotation")), QStringLiteral("90"));
    QVERIFY(std::abs(doc->scenario().target.rotation - M_PI / 2.0) < 1e-15);
    typeInto(w.findChild<QDoubleSpinBox*>(QStringLiteral("desiredCenterX")), QStringLiteral("5"));
    QCOMPARE(doc->scenario().target.center.x(), 0.005);
    typeInto(w.findChild<QDoubleSpinBox*>(QStringLiteral("desiredScale")), QStringLiteral("1.2"));
    QCOMPARE(doc->scenario().target.scale, 1.2);
    // Rotated a quarter turn, scaled 1.2 and moved 5 mm: every target lies on the ellipse with
    // the long semi-axis 1.2 * 0.05 vertical and the short 1.2 * 0.032 horizontal about (0.005, 0).
    for (const Contact& c : doc->preview().contacts) {
      const double u = (c.target.x() - 0.005) / (1.2 * 0.032);
      const double v = c.target.y() / (1.2 * 0.05);
      QVERIFY(std::abs(u * u + v * v - 1.0) < 1e-9);
    }
    // The area grows by 1.44: the warning names the difference.
    auto* warning = w.findChild<QLabel*>(QStringLiteral("desiredAreaWarning"));
    QVERIFY2(warning->text().contains(QStringLiteral("44.0 %")), qPrintable(warning->text()));
    QVERIFY2(area->text().endsWith(QStringLiteral("(+44.0\u00a0%)")), qPrintable(area->text()));
    // "Scale to the object's area" brings it back within 2 %.
    QTest::mouseClick(w.findChild<QWidget*>(QStringLiteral("desiredMatchArea")), Qt::LeftButton);
    QVERIFY(std::abs(areaOf(doc->scenario().target) - doc->preview().initialArea) < 1e-12);
    QVERIFY(warning->text().isEmpty());
    QCOMPARE(doc->undoStack()->count(), 4);
  }

  void csvExportThenImportRoundTrips() {
    MainWindow w;
    ScenarioDocument* doc = w.document();
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("square.csv"));
    Scenario s = doc->scenario();
    s.target = paperSquare(0.05);
    s.target.center = Vec2(0.002, -0.001);
    doc->edit(s, QStringLiteral("square"));
    ShapeEditor* editor = w.desiredEditor();
    QCOMPARE(editor->exportCsv(path), QString());
    QFile file(path);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QByteArray text = file.readAll();
    QVERIFY(text.startsWith("x_m,y_m\n"));
    QCOMPARE(text.count('\n'), 5);
    file.close();
    // Import into a fresh ellipse: the imported polygon has the square's (posed) points and area.
    doc->undoStack()->undo();
    QCOMPARE(editor->importCsv(path), QString());
    QCOMPARE(int(doc->scenario().target.kind), int(ShapeKind::Polygon));
    QCOMPARE(doc->scenario().target.points.size(), std::size_t(4));
    QVERIFY((doc->scenario().target.points[0] - Vec2(0.052, -0.001)).norm() < 1e-15);
    QVERIFY(std::abs(areaOf(doc->scenario().target) - 0.005) < 1e-15);
    // A polygon that crosses itself has a shoelace area, but the file refuses it: the editor says so
    // instead of showing an area and its mismatch.
    Scenario crossed = doc->scenario();
    crossed.target.points = {Vec2(0, 0), Vec2(0, 0.02), Vec2(0.05, 0), Vec2(0.05, 0.05)};  // lobes unequal
    doc->edit(crossed, QStringLiteral("bow tie"));
    auto* warning = editor->findChild<QLabel*>(QStringLiteral("desiredAreaWarning"));
    QVERIFY(warning);
    QVERIFY2(warning->text().contains(QStringLiteral("not valid")) &&
                 warning->text().contains(QStringLiteral("crosses itself")),
             qPrintable(warning->text()));
    QCOMPARE(editor->findChild<QLabel*>(QStringLiteral("desiredAreaLabel"))->text(),
             QStringLiteral("Area: (not a valid shape)"));
    doc->undoStack()->undo();
    QVERIFY(!warning->text().contains(QStringLiteral("not valid")));
    // A broken file is refused with the line at fault; the shape stays.
    const QString bad = dir.filePath(QStringLiteral("bad.csv"));
    QFile out(bad);
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write("x_m,y_m\n0,0\n0.1,oops\n0,0.1\n");
    out.close();
    const ShapeSpec kept = doc->scenario().target;
    QVERIFY(editor->importCsv(bad).contains(QStringLiteral("line 3")));
    QCOMPARE(doc->scenario().target.points, kept.points);
  }

  // The wheel over a field it has not been clicked into scrolls the panel and leaves the field alone (a
  // scroll down the Parameters tab used to set the velocity gain to 0); a field with the focus takes it.
  // Undo steps of a field: values typed and entered at different times are steps of their own (24 then
  // 18 actuators undid to 36 in one go); its arrows merge into one step; stepped there and back is none.
  void eachEnteredValueIsOneUndoStep() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.editorTabs()->setCurrentIndex(2);  // Actuators
    auto* count = w.findChild<QSpinBox*>(QStringLiteral("actuatorCount"));
    QVERIFY(count);
    ScenarioDocument* doc = w.document();
    QUndoStack* undo = doc->undoStack();
    const int before = undo->count(), start = doc->scenario().actuators.count;
    QVERIFY(!doc->isDirty());
    const auto enter = [count](const QString& text) { typeInto(count, text); };
    enter(QStringLiteral("24"));
    enter(QStringLiteral("18"));
    QCOMPARE(undo->count(), before + 2);
    undo->undo();
    QCOMPARE(doc->scenario().actuators.count, 24);
    undo->undo();
    QCOMPARE(doc->scenario().actuators.count, start);
    QVERIFY(!doc->isDirty());
    // Arrows: three presses, one step.
    w.sceneView()->setFocus();
    count->setFocus();
    for (int k = 0; k < 3; ++k) QTest::keyClick(count, Qt::Key_Up);
    QCOMPARE(doc->scenario().actuators.count, start + 3);
    QCOMPARE(undo->count(), before + 1);
    // Back down to where the step began: no step, and the document clean again.
    for (int k = 0; k < 3; ++k) QTest::keyClick(count, Qt::Key_Down);
    QCOMPARE(doc->scenario().actuators.count, start);
    QCOMPARE(undo->index(), before);
    QVERIFY(!doc->isDirty());
    // Ctrl+Z with the focus still in the field undoes the document (it undid only the field's text).
    enter(QStringLiteral("24"));
    QVERIFY(count->hasFocus());
    QTest::keyClick(count, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(doc->scenario().actuators.count, start);
    QTest::keyClick(count, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);  // redo
    QCOMPARE(doc->scenario().actuators.count, 24);
  }

  // Every kind's fields fit the dock at the window's size: the polygon's point count and its two buttons
  // in one row made the Desired tab scroll sideways and cut "Remove point" off.
  void everyKindFitsTheDocksWidth() {
    MainWindow w;
    w.resize(1260, 810);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    auto* kind = w.findChild<QComboBox*>(QStringLiteral("desiredKind"));
    QVERIFY(kind);
    QScrollArea* scroll = enclosingScrollArea(kind);
    QVERIFY(scroll);
    for (const QString& name : {QStringLiteral("Polygon"), QStringLiteral("B-spline"), QStringLiteral("Star"),
                                QStringLiteral("Superellipse"), QStringLiteral("Ellipse")}) {
      const int index = kind->findText(name);
      QVERIFY2(index >= 0, qPrintable(name));
      kind->setCurrentIndex(index);
      emit kind->activated(index);  // as a user's choice
      QCoreApplication::processEvents();
      QVERIFY2(
          scroll->horizontalScrollBar()->maximum() == 0,
          qPrintable(
              QStringLiteral("%1: %2 px too wide").arg(name).arg(scroll->horizontalScrollBar()->maximum())));
    }
  }

  void theWheelScrollsThePanelPastItsFields() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QTabBar* bar = w.editorTabs()->tabBar();
    QTest::mouseClick(bar, Qt::LeftButton, {}, bar->tabRect(3).center());
    auto* kd = w.findChild<QDoubleSpinBox*>(QStringLiteral("kd"));
    QVERIFY(kd);
    QScrollArea* scroll = enclosingScrollArea(kd);
    QVERIFY(scroll);
    QVERIFY(scroll->verticalScrollBar()->maximum() > 0);
    const double gain = w.document()->scenario().controller.kd;
    const auto wheelDown = [kd] {
      QWheelEvent down(QPointF(5, 5), kd->mapToGlobal(QPointF(5, 5)), QPoint(), QPoint(0, -120), Qt::NoButton,
                       Qt::NoModifier, Qt::NoScrollPhase, false);
      QApplication::sendEvent(kd, &down);
    };
    QVERIFY(!kd->hasFocus());
    wheelDown();
    QVERIFY(scroll->verticalScrollBar()->value() > 0);
    QCOMPARE(kd->value(), gain);
    QCOMPARE(w.document()->scenario().controller.kd, gain);
    kd->setFocus();
    QTRY_VERIFY(kd->hasFocus());
    wheelDown();
    QVERIFY(kd->value() < gain);
  }
};

QTEST_MAIN(ShapeEditingTest)
#include "tst_shape_editing.moc"
