// The interface stays responsive during a long run: while a 2000 s run advances in the worker,
// input events sent to the window (clicks, keys, wheel, hover) are handled, and the run is still
// going after each of them. Then pause stops it and a single step advances one frame period.
// No frame-time or latency assertions: only that the events took effect while the run was live.
#include "ui/main_window.h"
#include "ui/plots_panel.h"
#include "ui/scenario_document.h"
#include "ui/scene_view.h"
#include "ui/simulation_controller.h"
#include "ui/time_series_plot.h"

#include <QCheckBox>
#include <QSlider>
#include <QTabBar>
#include <QTabWidget>
#include <QtTest>

using namespace rheo;
using namespace rheo::ui;

constexpr double kRunLength = 2000.0;  // s of simulated time

class ResponsivenessTest : public QObject {
  Q_OBJECT

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("RheoShapeTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_responsiveness"));
  }

  void inputIsHandledWhileALongRunAdvances() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    SimulationController* controller = w.controller();
    Scenario s = doc->scenario();
    s.integrator.tEnd = kRunLength;
    doc->edit(s, QStringLiteral("long run"));
    QTRY_VERIFY(!controller->isLoading());
    QVERIFY2(controller->state() == SimulationController::State::Ready, qPrintable(controller->message()));

    // 25x real time: the run lasts at least 80 s of wall time however fast the engine gets, so the
    // events below all land while it is going, even under the sanitizers, where they take seconds.
    // (Set with the slider, like a user.)
    QSlider* speed = w.findChild<QSlider*>(QStringLiteral("speedSlider"));
    speed->setFocus();
    QTest::keyClick(speed, Qt::Key_Home);
    for (int i = 0; i < 68; ++i) QTest::keyClick(speed, Qt::Key_Right);
    QVERIFY(std::abs(controller->speed() - 25.1) < 0.1);  // 10^((68 - 40) / 20)
    QTest::keyClick(&w, Qt::Key_F5);
    QTRY_VERIFY(controller->time() > 0.0);
    const auto stillRunning = [&] {
      return controller->state() == SimulationController::State::Running && controller->time() < kRunLength;
    };
    QVERIFY2(stillRunning(), qPrintable(QStringLiteral("state %1, t = %2 s: %3")
                                            .arg(int(controller->state()))
                                            .arg(controller->time())
                                            .arg(controller->message())));
    double t = controller->time();
    int handled = 0;

    // 1. A click on a check box.
    auto* log = w.findChild<QCheckBox*>(QStringLiteral("rmsLogBox"));
    QTest::mouseClick(log, Qt::LeftButton, {}, QPoint(8, log->height() / 2));
    QVERIFY(log->isChecked());
    QVERIFY(w.plots()->rmsPlot()->isLogarithmic());
    QVERIFY(stillRunning());
    ++handled;

    // 2. The wheel over the scene zooms it.
    SceneView* scene = w.sceneView();
    const double zoom = scene->view().pixelsPerMetre;
    QWheelEvent wheel(QPointF(scene->width() / 2.0, scene->height() / 2.0),
                      scene->mapToGlobal(QPointF(scene->width() / 2.0, scene->height() / 2.0)), QPoint(),
                      QPoint(0, 240), Qt::NoButton, Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(scene, &wheel);
    QVERIFY(scene->view().pixelsPerMetre > 1.3 * zoom);
    QVERIFY(stillRunning());
    ++handled;

    // 3. A tab switch by mouse.
    QTabBar* bar = w.editorTabs()->tabBar();
    QTest::mouseClick(bar, Qt::LeftButton, {}, bar->tabRect(3).center());
    QCOMPARE(w.editorTabs()->currentIndex(), 3);
    QVERIFY(stillRunning());
    ++handled;

    // 4. A click on an actuator adds its force trace, live.
    const int traces = w.plots()->forcesPlot()->traceKeys().size();
    const Contact c = doc->preview().contacts[18];
    const QPoint at =
        scene->widgetPosition(scene->content().nodes[static_cast<std::size_t>(c.node)]).toPoint();
    QTest::mouseClick(scene, Qt::LeftButton, {}, at);
    QCOMPARE(w.plots()->forcesPlot()->traceKeys().size(), traces + 1);
    QVERIFY(stillRunning());
    ++handled;

    // 5. Hovering over a plot shows a read-out.
    TimeSeriesPlot* rms = w.plots()->rmsPlot();
    QSignalSpy readout(rms, &TimeSeriesPlot::hoverReadoutChanged);
    const QPoint inside = rms->mapFromScene(rms->chart()->mapToScene(rms->chart()->plotArea().center()));
    QTest::mouseMove(rms, inside);
    QMouseEvent move(QEvent::MouseMove, QPointF(inside), rms->mapToGlobal(QPointF(inside)), Qt::NoButton,
                     Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(rms->viewport(), &move);
    QVERIFY(readout.count() >= 1);
    QVERIFY(readout.last().first().toString().startsWith(QStringLiteral("t = ")));
    QVERIFY(stillRunning());
    ++handled;

    // 6. Keys on the speed slider change the speed of the running simulation.
    const int position = speed->value();
    const double before = controller->speed();
    speed->setFocus();
    QTest::keyClick(speed, Qt::Key_PageDown);
    QVERIFY(speed->value() < position);
    QVERIFY(controller->speed() < before);
    QVERIFY(stillRunning());
    ++handled;

    // The run went on meanwhile, and the plots kept filling.
    QTRY_VERIFY(controller->time() > t);
    t = controller->time();
    QTRY_VERIFY(rms->traceData(QStringLiteral("rms")).size() > 10);
    QVERIFY(stillRunning());
    QCOMPARE(handled, 6);

    // Pause (F6) stops it: the time no longer moves.
    QTest::keyClick(&w, Qt::Key_F6);
    QTRY_COMPARE(controller->state(), SimulationController::State::Paused);
    QTest::qWait(100);  // let a progress posted before the pause arrive
    const double paused = controller->time();
    QTest::qWait(300);
    QCOMPARE(controller->time(), paused);
    QVERIFY(paused < kRunLength);
    // A single step (F7) advances exactly one frame period and pauses again.
    QTest::keyClick(&w, Qt::Key_F7);
    QTRY_VERIFY(controller->time() > paused);
    QVERIFY(std::abs(controller->time() - (paused + doc->scenario().integrator.framePeriod)) < 1e-9);
    QCOMPARE(controller->state(), SimulationController::State::Paused);
  }
};

QTEST_MAIN(ResponsivenessTest)
#include "tst_responsiveness.moc"
