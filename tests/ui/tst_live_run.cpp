// A run driven from the window: the end time typed into the parameters, F5 to run, and the live
// plots checked against the engine run standalone; then the replay slider and the log axis.
#include "core/simulation.h"
#include "type_into.h"
#include "ui/main_window.h"
#include "ui/plots_panel.h"
#include "ui/replay_bar.h"
#include "ui/scenario_document.h"
#include "ui/scene_view.h"
#include "ui/simulation_controller.h"
#include "ui/time_series_plot.h"

#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QLogValueAxis>
#include <QSlider>
#include <QStatusBar>
#include <QTabBar>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QtTest>

using namespace rheo;
using namespace rheo::ui;

namespace {

// Types text into the Parameters tab's field `name` and presses Return, as a user does.
void typeParameter(MainWindow& w, const QString& name, const QString& text) {
  QTabBar* bar = w.editorTabs()->tabBar();
  QTest::mouseClick(bar, Qt::LeftButton, {}, bar->tabRect(3).center());
  auto* box = w.findChild<QDoubleSpinBox*>(name);
  QVERIFY2(box, qPrintable(name));
  typeInto(box, text);
}

}  // namespace

class LiveRunTest : public QObject {
  Q_OBJECT

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("RheoShapeTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_live_run"));
  }

  void runToTwoSecondsFillsThePlotsWithTheEnginesValues() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    SimulationController* controller = w.controller();

    // End time 2 s, typed into the Parameters tab.
    typeParameter(w, QStringLiteral("tEnd"), QStringLiteral("2"));
    QCOMPARE(doc->scenario().integrator.tEnd, 2.0);
    QTRY_COMPARE(controller->state(), SimulationController::State::Ready);

    QTest::keyClick(&w, Qt::Key_F5);  // Run
    QCOMPARE(controller->state(), SimulationController::State::Running);
    QTRY_COMPARE_WITH_TIMEOUT(controller->state(), SimulationController::State::Finished, 300000);
    QCoreApplication::processEvents();

    // The engine on its own, same scenario.
    Simulation reference(doc->scenario());
    QCOMPARE(int(reference.run()), int(RunStatus::Finished));
    const std::vector<Sample>& expected = reference.recording().samples;
    QCOMPARE(expected.size(), std::size_t(201));  // t = 0, 0.01, ..., 2

    const TimeSeriesPlot* rms = w.plots()->rmsPlot();
    const QVector<QPointF> data = rms->traceData(QStringLiteral("rms"));
    QCOMPARE(data.size(), qsizetype(expected.size()));
    QCOMPARE(data.last().x(), expected.back().t);
    QCOMPARE(data.last().y(), expected.back().rmsError);  // exactly: same scenario, same engine
    for (qsizetype i = 0; i < data.size(); ++i)
      QCOMPARE(data[i].y(), expected[static_cast<std::size_t>(i)].rmsError);
    w.plots()->rmsPlot()->refreshNow();
    QCOMPARE(rms->displayedData(QStringLiteral("rms")).last().y(), expected.back().rmsError);
    // The paper's behaviour at the contacts: the error has fallen by orders of magnitude in 2 s.
    QVERIFY(expected.back().rmsError < 1e-3 * expected.front().rmsError);

    QCOMPARE(w.plots()->areaPlot()->traceData(QStringLiteral("area")).last().y(), expected.back().areaError);
    const QStringList forces = w.plots()->forcesPlot()->traceKeys();
    QCOMPARE(forces.size(), 3);  // 0, 50 and 90 degrees
    for (int c : {0, 5, 9}) {
      const QVector<QPointF> f = w.plots()->forcesPlot()->traceData(QStringLiteral("force:%1").arg(c));
      QCOMPARE(f.size(), qsizetype(expected.size()));
      QCOMPARE(f.last().y(), expected.back().contactForce[static_cast<std::size_t>(c)].norm());
    }
    // The scene shows the final state, the status line the time.
    const Snapshot snapshot = reference.snapshot();
    QCOMPARE(w.sceneView()->content().nodes.size(), snapshot.nodes.size());
    for (std::size_t n = 0; n < snapshot.nodes.size(); ++n)
      QCOMPARE(w.sceneView()->content().nodes[n], snapshot.nodes[n]);
    QCOMPARE(controller->time(), 2.0);

    // Replay: the slider scrubs the frames; the scene and the plots' cursor follow.
    const auto& frames = controller->recording().frames;
    QCOMPARE(frames.size(), reference.recording().frames.size());
    QSlider* slider = w.replayBar()->slider();
    QVERIFY(slider->isEnabled());
    slider->setFocus();
    QTest::keyClick(slider, Qt::Key_Home);
    for (int i = 0; i < 10; ++i) QTest::keyClick(slider, Qt::Key_Right);
    QCOMPARE(w.replayBar()->currentFrame().value_or(-1), 10);
    const Frame& frame = frames[10];
    QCOMPARE(w.sceneView()->content().nodes[7], Vec2(frame.nodes[14], frame.nodes[15]));
    QCOMPARE(w.plots()->rmsPlot()->cursorTime().value_or(-1.0), frame.t);
    QCOMPARE(frame.t, 0.5);
    // Ctrl+click in a plot seeks the replay to that time: the middle of the 0..2 s axis is 1 s.
    {
      TimeSeriesPlot* plot = w.plots()->rmsPlot();
      plot->autoscale();
      const QPoint middle = plot->mapFromScene(plot->chart()->mapToScene(plot->chart()->plotArea().center()));
      QTest::mouseClick(plot->viewport(), Qt::LeftButton, Qt::ControlModifier, middle);
      const int seeked = w.replayBar()->currentFrame().value_or(-1);
      QVERIFY(seeked >= 0);
      QVERIFY2(std::abs(frames[static_cast<std::size_t>(seeked)].t - 1.0) <= 0.025 + 1e-9,
               qPrintable(QString::number(frames[static_cast<std::size_t>(seeked)].t)));
      QCOMPARE(plot->cursorTime().value_or(-1.0), frames[static_cast<std::size_t>(seeked)].t);
    }

    // The log axis: the RMS error spans several decades.
    auto* log = w.findChild<QCheckBox*>(QStringLiteral("rmsLogBox"));
    QTest::mouseClick(log, Qt::LeftButton, {}, QPoint(8, log->height() / 2));
    QVERIFY(w.plots()->rmsPlot()->isLogarithmic());
    const auto axes = w.plots()->rmsPlot()->chart()->axes(Qt::Vertical);
    QCOMPARE(axes.size(), 1);
    auto* logAxis = qobject_cast<QLogValueAxis*>(axes.first());
    QVERIFY(logAxis);
    QVERIFY(logAxis->min() <= expected.back().rmsError);
    QVERIFY(logAxis->max() >= expected.front().rmsError);

    // A new run (Reset) keeps this one as an earlier run in every plot.
    QTest::keyClick(&w, Qt::Key_F8);
    QTRY_VERIFY(w.plots()->rmsPlot()->archivedRunCount() == 1);
    QCOMPARE(w.plots()->rmsPlot()->traceData(QStringLiteral("rms")).size(), qsizetype(1));
    QVERIFY(w.plots()->rmsPlot()->archivedTraceNames().first().contains(QStringLiteral("36 act.")));
  }

  // An end time between two samples: the run goes on to it, finishes, and plots its last sample there
  // (the window used to stop a sample short, paused, with Run doing nothing).
  void anEndBetweenTwoSamplesIsReached() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    typeParameter(w, QStringLiteral("tEnd"), QStringLiteral("0.015"));
    QCOMPARE(w.document()->scenario().integrator.tEnd, 0.015);
    SimulationController* controller = w.controller();
    QTRY_COMPARE(controller->state(), SimulationController::State::Ready);
    QTest::keyClick(&w, Qt::Key_F5);  // Run
    QTRY_COMPARE_WITH_TIMEOUT(controller->state(), SimulationController::State::Finished, 60000);
    const QVector<QPointF> data = w.plots()->rmsPlot()->traceData(QStringLiteral("rms"));
    QCOMPARE(data.size(), qsizetype(3));  // 0, 0.01 and 0.015 s
    QCOMPARE(data.last().x(), 0.015);
  }

  // Renaming a finished run keeps it: the same samples, finished, exported under the new name (the
  // rename reloaded the scenario and threw the run away). A physical edit still starts a new run.
  void renamingAFinishedRunKeepsIt() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    typeParameter(w, QStringLiteral("tEnd"), QStringLiteral("0.015"));
    SimulationController* controller = w.controller();
    QTRY_COMPARE(controller->state(), SimulationController::State::Ready);
    QTest::keyClick(&w, Qt::Key_F5);
    QTRY_COMPARE_WITH_TIMEOUT(controller->state(), SimulationController::State::Finished, 60000);
    const std::size_t samples = controller->recording().samples.size();
    QCOMPARE(samples, std::size_t(3));

    auto* name = w.findChild<QLineEdit*>(QStringLiteral("scenarioName"));
    QVERIFY(name);
    typeInto(name, QStringLiteral("renamed"));
    QCOMPARE(w.document()->scenario().name, std::string("renamed"));
    QTest::qWait(200);  // a reload would have answered by now
    QCOMPARE(controller->state(), SimulationController::State::Finished);
    QCOMPARE(controller->recording().samples.size(), samples);
    QCOMPARE(controller->runInfo().scenarioName, std::string("renamed"));

    typeParameter(w, QStringLiteral("tEnd"), QStringLiteral("0.02"));
    QTRY_COMPARE(controller->state(), SimulationController::State::Ready);
    QCOMPARE(controller->recording().samples.size(), std::size_t(1));
  }

  // A run that diverges says why in the scene too (the status bar cut the message, and a menu's hints
  // erased it), with its record kept; a reset takes the message away.
  void aDivergedRunSaysWhyInTheScene() {
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("wild.json"));
    QFile file(path);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write(R"({"format": "rheoshape-scenario", "version": 1,
        "controller": {"kp_per_s2": 1e12, "kd_per_s": 1e-3},
        "integrator": {"t_end_s": 5, "rel_tol": 1e-2, "abs_tol_m": 1e-3, "max_step_s": 0.5}})");
    file.close();
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openFile(path, false));
    SimulationController* controller = w.controller();
    QTRY_COMPARE_WITH_TIMEOUT(controller->state(), SimulationController::State::Ready, 60000);
    controller->setSpeed(0.0);
    QTest::keyClick(&w, Qt::Key_F5);
    // About 3 s here, over a minute under the sanitizers: CVODE cuts the step down to its minimum first.
    QTRY_COMPARE_WITH_TIMEOUT(controller->state(), SimulationController::State::Failed, 600000);
    const QString error = w.sceneView()->content().error;
    QVERIFY2(error.startsWith(MainWindow::runStoppedPrefix()) && error.contains(controller->message()),
             qPrintable(error));
    QVERIFY(!controller->recording().samples.empty());  // what was recorded (t = 0 here) stays
    QTest::keyClick(&w, Qt::Key_F8);                    // Reset
    QTRY_COMPARE_WITH_TIMEOUT(controller->state(), SimulationController::State::Ready, 60000);
    QVERIFY2(w.sceneView()->content().error.isEmpty(), qPrintable(w.sceneView()->content().error));
    QVERIFY(!w.statusBar()->currentMessage().startsWith(MainWindow::runStoppedPrefix()));
  }

  // A value the file format refuses (a largest step of 1 ns: at least 6e10 steps for 60 s) is refused
  // in the window too, naming the field, and the run cannot start: before, the engine took it and ran
  // for hours.
  void anEditOutsideTheFilesLimitsIsRefused() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    typeParameter(w, QStringLiteral("maxStep"), QStringLiteral("1e-9"));
    QCOMPARE(w.document()->scenario().integrator.maxStep, 1e-9);
    auto* status = w.findChild<QLabel*>(QStringLiteral("previewStatus"));
    QVERIFY(status);
    QTRY_VERIFY2(status->text().contains(QStringLiteral("integrator.max_step_s")),
                 qPrintable(status->text()));
    auto* run = w.findChild<QAction*>(QStringLiteral("runAction"));
    QVERIFY(run);
    QTRY_VERIFY(!w.controller()->message().isEmpty());
    QVERIFY(!run->isEnabled());
    QVERIFY(w.controller()->state() != SimulationController::State::Ready);
    QTRY_VERIFY2(w.statusBar()->currentMessage().startsWith(MainWindow::cannotStartPrefix()),
                 qPrintable(w.statusBar()->currentMessage()));
    // Undone, the scenario runs again, and the status bar no longer says it cannot (the message stayed).
    w.findChild<QAction*>(QStringLiteral("undoAction"))->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(w.controller()->state(), SimulationController::State::Ready, 60000);
    QVERIFY(run->isEnabled());
    QVERIFY2(!w.statusBar()->currentMessage().startsWith(MainWindow::cannotStartPrefix()),
             qPrintable(w.statusBar()->currentMessage()));
  }
};

QTEST_MAIN(LiveRunTest)
#include "tst_live_run.moc"
