// The run controller on its own (no window): load, runTo, step, pause/play in quick succession,
// reset and a failing load; the GUI-thread mirror of the recording must equal the engine's own
// recording of the same scenario run standalone.
#include "core/simulation.h"
#include "ui/run_controls.h"
#include "ui/simulation_controller.h"

#include <QSignalSpy>
#include <QtTest>

using namespace rheo;
using namespace rheo::ui;

namespace {
Scenario shortScenario() {
  Scenario s;
  s.actuators.count = 12;
  s.integrator.tEnd = 1.0;
  return s;
}
}  // namespace

class SimulationControllerTest : public QObject {
  Q_OBJECT

private slots:
  // The speed label next to the slider: two significant digits, written out (it read "3.2e+02x").
  void speedLabelsAreWrittenOut() {
    QCOMPARE(RunControls::speedText(0.0), QStringLiteral("fastest"));
    QCOMPARE(RunControls::speedText(RunControls::speedForPosition(90)), QStringLiteral("316\u00d7"));
    QCOMPARE(RunControls::speedText(RunControls::speedForPosition(50)), QStringLiteral("3.2\u00d7"));
    QCOMPARE(RunControls::speedText(1.0), QStringLiteral("1.0\u00d7"));
    QCOMPARE(RunControls::speedText(RunControls::speedForPosition(10)), QStringLiteral("0.032\u00d7"));
    QCOMPARE(RunControls::factorText(1850.4), QStringLiteral("1850\u00d7"));  // the RTF label's, not 1.85e+03
  }

  void loadThenRunToMirrorsTheEngine() {
    SimulationController controller;
    QSignalSpy loaded(&controller, &SimulationController::loaded);
    QSignalSpy reached(&controller, &SimulationController::targetReached);
    controller.load(shortScenario());
    QVERIFY(controller.isLoading());
    QVERIFY(loaded.wait(60000));
    QCOMPARE(controller.state(), SimulationController::State::Ready);
    QCOMPARE(controller.time(), 0.0);
    QCOMPARE(controller.recording().samples.size(), std::size_t(1));  // the t = 0 sample

    controller.runTo(0.5);
    QCOMPARE(controller.state(), SimulationController::State::Running);
    QVERIFY(reached.wait(120000));
    QCOMPARE(reached.last().first().toDouble(), 0.5);
    QCOMPARE(controller.state(), SimulationController::State::Paused);
    QCOMPARE(controller.time(), 0.5);

    Simulation reference(shortScenario());
    reference.advanceTo(0.5);
    const auto& expected = reference.recording().samples;
    const auto& mirrored = controller.recording().samples;
    QCOMPARE(mirrored.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      QCOMPARE(mirrored[i].t, expected[i].t);
      QCOMPARE(mirrored[i].rmsError, expected[i].rmsError);
      QCOMPARE(mirrored[i].contactForce, expected[i].contactForce);
    }
    QCOMPARE(controller.recording().frames.size(), reference.recording().frames.size());
    QCOMPARE(controller.snapshot().nodes, reference.snapshot().nodes);
    // withSimulation reads the worker's own Simulation (it is paused: no wait).
    double simTime = -1.0;
    QVERIFY(controller.withSimulation([&](const Simulation& sim) { simTime = sim.time(); }));
    QCOMPARE(simTime, 0.5);

    // Continue to the end.
    QSignalSpy state(&controller, &SimulationController::stateChanged);
    controller.play();
    QTRY_COMPARE_WITH_TIMEOUT(controller.state(), SimulationController::State::Finished, 120000);
    QCOMPARE(controller.time(), 1.0);
    QCOMPARE(controller.recording().samples.size(), std::size_t(101));
    QVERIFY(controller.realTimeFactor() > 0.0);
    QVERIFY(controller.runInfo().wallSeconds > 0.0);
    // Finished: play and step do nothing.
    controller.play();
    controller.step();
    QCOMPARE(controller.state(), SimulationController::State::Finished);
  }

  void stepAdvancesOneFramePeriod() {
    SimulationController controller;
    QSignalSpy loaded(&controller, &SimulationController::loaded);
    controller.load(shortScenario());
    QVERIFY(loaded.wait(60000));
    QSignalSpy progressed(&controller, &SimulationController::progressed);
    controller.step();
    QVERIFY(progressed.wait(60000));
    QCOMPARE(controller.time(), 0.05);  // framePeriod
    QCOMPARE(controller.state(), SimulationController::State::Paused);
    QCOMPARE(controller.recording().frames.size(), std::size_t(2));
    controller.setStepDuration(0.2);
    controller.step();
    QTRY_COMPARE(controller.time(), 0.25);
    // A step after a pause: its real-time factor is its own, not the pause's (it read 0.04x: 0.05 s
    // over the second and more spent paused). A 0.05 s step takes a few ms of the engine.
    QTest::qWait(1200);
    controller.setStepDuration(0.05);
    QSignalSpy stepped(&controller, &SimulationController::progressed);
    controller.step();
    QVERIFY(stepped.wait(60000));
    QTRY_COMPARE(controller.time(), 0.3);
    QVERIFY2(controller.realTimeFactor() > 0.5, qPrintable(QString::number(controller.realTimeFactor())));
  }

  void pauseAndPlayInQuickSuccessionEndRunning() {
    SimulationController controller;
    QSignalSpy loaded(&controller, &SimulationController::loaded);
    Scenario s = shortScenario();
    s.integrator.tEnd =
        3600.0;  // s: a run that cannot finish while the test pauses and plays (30 s takes ~50 ms)
    controller.load(s);
    QVERIFY(loaded.wait(60000));
    controller.play();
    QTRY_VERIFY(controller.time() > 0.0);
    // A stale "paused" answer must not override the later play.
    controller.pause();
    controller.play();
    QCOMPARE(controller.state(), SimulationController::State::Running);
    const double t = controller.time();
    QTRY_VERIFY(controller.time() > t);
    QCOMPARE(controller.state(), SimulationController::State::Running);
    controller.pause();
    QTRY_COMPARE(controller.state(), SimulationController::State::Paused);
    // Reset: generation changes, t = 0 again, the mirror starts over.
    const quint64 generation = controller.generation();
    controller.reset();
    QVERIFY(loaded.wait(60000));
    QCOMPARE(controller.generation(), generation + 1);
    QCOMPARE(controller.time(), 0.0);
    QCOMPARE(controller.recording().samples.size(), std::size_t(1));
    QCOMPARE(controller.state(), SimulationController::State::Ready);
  }

  // At 0.01x a 0.01 s sample is due once a second of wall time: the run must advance, slowly (it stood
  // still at t = 0 below about 0.04x, each wait for a sample taken for the engine not keeping up).
  void slowSpeedsAdvance() {
    SimulationController controller;
    QSignalSpy loaded(&controller, &SimulationController::loaded);
    controller.load(shortScenario());
    QVERIFY(loaded.wait(60000));
    controller.setSpeed(RunControls::speedForPosition(0));
    QVERIFY(RunControls::speedForPosition(0) <= 0.011);
    controller.play();
    QTRY_VERIFY_WITH_TIMEOUT(controller.time() > 0.0, 20000);
    QVERIFY2(controller.time() < 0.1, qPrintable(QString::number(controller.time())));  // not at full speed
    controller.pause();
  }

  void playQueuedBehindALoadStarts() {
    SimulationController controller;
    controller.load(shortScenario());
    controller.play();  // before the worker has answered the load
    QCOMPARE(controller.state(), SimulationController::State::Running);
    QTRY_COMPARE_WITH_TIMEOUT(controller.state(), SimulationController::State::Finished, 120000);
  }

  void aScenarioThatCannotRunReportsWhy() {
    SimulationController controller;
    QSignalSpy failed(&controller, &SimulationController::loadFailed);
    Scenario s = shortScenario();
    s.actuators.arm.l1 = s.actuators.arm.l2 = 0.0425;  // the target at 90 degrees is out of reach
    controller.load(s);
    QVERIFY(failed.wait(60000));
    QCOMPARE(controller.state(), SimulationController::State::Empty);
    QVERIFY2(failed.last().first().toString().contains(QStringLiteral("cannot reach")),
             qPrintable(failed.last().first().toString()));
    QVERIFY(!controller.withSimulation([](const Simulation&) {}));
    controller.play();
    QCOMPARE(controller.state(), SimulationController::State::Empty);
  }
};

QTEST_GUILESS_MAIN(SimulationControllerTest)
#include "tst_simulation_controller.moc"
