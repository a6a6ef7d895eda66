// The paper's Task 2: the plant's m, k1, c1 are 25 % higher and c2 = 9000 N s/m, the controller
// keeps the nominal values. The nominal computed-torque law then needs tens of seconds to bring
// the RMS error below 1e-4 m; the robust outer loop (appendix, eq. 21-36), with the documented
// default bounds, Q_s and lambda, gets there at least ten times sooner and stays there.
#include "core/controller.h"
#include "core/scenario.h"
#include "core/simulation.h"
#include "paper_runs.h"

#include <Eigen/Eigenvalues>
#include <QtTest>
#include <cmath>
#include <limits>

using namespace rheo;

namespace {

using paper_runs::bundled;
using paper_runs::settlingTime;
using paper_runs::status;

void bothShapes() {
  QTest::addColumn<QString>("shape");
  QTest::newRow("ellipse") << "ellipse";
  QTest::newRow("square") << "square";
}

}  // namespace

class TestRobustness : public QObject {
  Q_OBJECT
private slots:
  void scenariosStateTheMismatch() {
    const Scenario s = bundled("paper-task2-ellipse-nominal.json");
    QCOMPARE(s.plant.nodeMass, 0.0075);  // +25 %
    QCOMPARE(s.plant.k1, 575.0);         // +25 %
    QCOMPARE(s.plant.c1, 3065.0);        // +25 %
    QCOMPARE(s.plant.c2, 9000.0);
    QCOMPARE(s.model, Material{});  // the controller keeps the paper's nominal values
    QVERIFY(!s.controller.robust.enabled);
    QVERIFY(bundled("paper-task2-ellipse-robust.json").controller.robust.enabled);
  }

  // The appendix's conditions, for the robust files' controller: A - BK is Hurwitz, P_s solves eq. 32 and
  // is positive definite, and 1 - delta2 > 0 holds with the mismatch of Task 2 inside the mass bound.
  void appendixConditionsHold() {
    const Scenario s = bundled("paper-task2-ellipse-robust.json");
    const double kp = s.controller.kp, kd = s.controller.kd;
    const RobustSpec& r = s.controller.robust;
    Eigen::Matrix2d closedLoop;  // A - BK for one axis, on (e, edot)
    closedLoop << 0.0, 1.0, -kp, -kd;
    const Eigen::Vector2cd poles = closedLoop.eigenvalues();
    QVERIFY2(poles.real().maxCoeff() < 0.0, "A - BK is not Hurwitz");
    const LyapunovBlock block = solveLyapunovBlock(kp, kd, r.qPosition, r.qVelocity);
    Eigen::Matrix2d P;
    P << block.p11, block.p12, block.p12, block.p22;
    const Eigen::Matrix2d Q = Eigen::Vector2d(r.qPosition, r.qVelocity).asDiagonal();
    const Eigen::Matrix2d residual = closedLoop.transpose() * P + P * closedLoop + Q;
    QVERIFY2(residual.norm() < 1e-12 * Q.norm(), qPrintable(QString::number(residual.norm())));
    QVERIFY(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(P).eigenvalues().minCoeff() > 0.0);
    // delta2 = |(Lambda + m)^-1 (m_hat - m)| is bounded by eps_m m_hat / (lambda_min + (1 - eps_m) m_hat)
    // when |m_hat - m| <= eps_m m_hat: Task 2's plant is 25 % heavier, the bound assumes 30 %. Below
    // eps_m = 0.5 (the file's limit) the bound is below 1 even for a massless arm (lambda_min = 0).
    QVERIFY(std::abs(s.plant.nodeMass - s.model.nodeMass) <= r.massUncertainty * s.model.nodeMass);
    QVERIFY(r.massUncertainty / (1.0 - r.massUncertainty) < 1.0);
    QVERIFY(kMaxMassUncertainty / (1.0 - kMaxMassUncertainty) <= 1.0);
  }

  void robustLoopConvergesTenTimesSooner_data() { bothShapes(); }
  void robustLoopConvergesTenTimesSooner() {
    QFETCH(QString, shape);
    Simulation nominal(bundled("paper-task2-" + shape + "-nominal.json"));
    Simulation robust(bundled("paper-task2-" + shape + "-robust.json"));
    QCOMPARE(status(nominal.run()), QString("ok"));
    QCOMPARE(status(robust.run()), QString("ok"));
    const double tNominal = settlingTime(nominal.recording(), 1e-4);
    const double tRobust = settlingTime(robust.recording(), 1e-4);
    qInfo("%s: RMS < 1e-4 m from %.2f s (nominal) and %.2f s (robust); final %.2e / %.2e m",
          qPrintable(shape), tNominal, tRobust, nominal.recording().samples.back().rmsError,
          robust.recording().samples.back().rmsError);
    QVERIFY2(tNominal >= 10.0, qPrintable(QString::number(tNominal)));  // tens of seconds
    // Figs. 14a/15a: "not converged to zero up to 200 s". At 200 s the nominal error is still 1e-5 m or more
    // (measured: 1.5e-5 m ellipse, 8.4e-5 m square), 600 times or more the robust loop's.
    const double nominalEnd = nominal.recording().samples.back().rmsError;
    QVERIFY2(nominalEnd >= 1e-5, qPrintable(QString::number(nominalEnd)));
    QVERIFY(nominalEnd >= 600.0 * robust.recording().samples.back().rmsError);
    QVERIFY2(tRobust * 10.0 <= tNominal, qPrintable(QString("%1 vs %2").arg(tRobust).arg(tNominal)));
  }

  // The reaching phase's boundary layer makes modes near the imaginary axis, where BDF of order 3-5
  // is unstable. Without CVODE's stability limit detection the square run took 773 000 steps (two
  // minutes) for its first 0.05 s on one machine. With it, 2 400 - 12 500 steps before session 9, when
  // the count moved with any round-off change, hence the wide limit; 1 500 - 1 800 with the tighter Newton
  // test.
  void reachingPhaseTakesFewSteps_data() { bothShapes(); }
  void reachingPhaseTakesFewSteps() {
    QFETCH(QString, shape);
    Scenario s = bundled("paper-task2-" + shape + "-robust.json");
    s.integrator.tEnd = 0.05;
    Simulation robust(s);
    QCOMPARE(status(robust.run()), QString("ok"));
    qInfo("%s: %ld steps for the first 0.05 s", qPrintable(shape), robust.steps());
    QVERIFY2(robust.steps() < 50000, qPrintable(QString::number(robust.steps())));
  }

  // The final approach, where w, e~ and the element rates pass close to zero again and again. Before their
  // norms were made smooth there, the ellipse run failed CVODE's error test (t = 15.8 s at rel_tol 3e-6,
  // 12.5 s at 9e-6) and the square run took 304 000 steps at 9e-6; any round-off change could do the same
  // at the files' own tolerance. The whole run matters: CVODE's first step depends on the end time.
  // Longer steps (max_step_s 2 s, the default since session 9): once a step of seconds fails its error test,
  // the restarted low-order steps must come down to the boundary layer's scale. With CVODE's default limit of
  // 7 error test failures per step both runs stopped as diverged (t = 15.0 s and 22.0 s); the limit is
  // now 20.
  // The step counts: with CVODE's default Newton convergence coefficient (0.1) the iteration error fed the
  // local error estimate in the boundary layer, and the counts jumped with the tolerance: 5 669 for the
  // square at 2e-5, 36 854 for the ellipse at 2e-5 (max_step 0.5 s; 5 446 and 36 611 at 2 s), where they are
  // 1 495 - 2 439 at the engine's 0.01. The shorter step limit is the one of sessions 1-8.
  void finalApproachFinishesAtOtherTolerances_data() {
    QTest::addColumn<QString>("shape");
    QTest::addColumn<double>("relTol");
    QTest::addColumn<double>("maxStep");
    QTest::newRow("ellipse, rel_tol 9e-6") << "ellipse" << 9e-6 << 2.0;
    QTest::newRow("square, rel_tol 2e-5") << "square" << 2e-5 << 2.0;
    // Before session 9: 610 000 steps with the old rate scale, 700 000 and more without either of the others.
    QTest::newRow("square, rel_tol 2e-5, max_step 0.5 s") << "square" << 2e-5 << 0.5;
    QTest::newRow("ellipse, rel_tol 2e-5") << "ellipse" << 2e-5 << 2.0;
    QTest::newRow("ellipse, max_step 0.5 s") << "ellipse" << 1e-6 << 0.5;
    QTest::newRow("square, max_step 0.5 s") << "square" << 1e-6 << 0.5;
  }
  void finalApproachFinishesAtOtherTolerances() {
    QFETCH(QString, shape);
    QFETCH(double, relTol);
    QFETCH(double, maxStep);
    Scenario s = bundled("paper-task2-" + shape + "-robust.json");
    QCOMPARE(s.integrator.maxStep, 2.0);  // the rows above: the files' (the default) step limit ...
    QCOMPARE(s.integrator.relTol, 1e-6);  // ... and tolerance are these
    s.integrator.relTol = relTol;
    s.integrator.maxStep = maxStep;
    Simulation robust(s, SetupMode::Batch);
    QCOMPARE(status(robust.run()), QString("ok"));
    qInfo("%s at rel_tol %g, max_step %g s: %ld steps", qPrintable(shape), relTol, maxStep, robust.steps());
    QVERIFY2(robust.steps() < 5000, qPrintable(QString::number(robust.steps())));
    QVERIFY(robust.recording().samples.back().rmsError < 1e-6);
  }
};

QTEST_APPLESS_MAIN(TestRobustness)
#include "tst_robustness.moc"
