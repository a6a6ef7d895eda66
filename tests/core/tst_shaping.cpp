// The paper's Simulation Set 1 claims, run on the bundled scenario files (the same files
// the CLI, the GUI's Examples menu and the benchmarks use), and the analytic closed-loop check.
#include "core/boundary_distance.h"
#include "core/scenario.h"
#include "core/shaping_recorder.h"
#include "core/simulation.h"
#include "paper_runs.h"

#include <QtTest>
#include <algorithm>
#include <cmath>
#include <map>

using namespace rheo;

namespace {

using paper_runs::bundled;
using paper_runs::settlingTime;
using paper_runs::status;

const Sample& sampleAt(const Recording& r, double t) {
  return *std::min_element(r.samples.begin(), r.samples.end(), [t](const Sample& a, const Sample& b) {
    return std::abs(a.t - t) < std::abs(b.t - t);
  });
}

double totalForce(const Sample& s) {
  double f = 0.0;
  for (const auto& c : s.contactForce) f += c.norm();
  return f;
}

}  // namespace

class TestShaping : public QObject {
  Q_OBJECT
  std::map<QString, double> finalBoundaryError_;  // scenario -> m, filled by set1Claims

private slots:
  void exactModelFollowsAnalyticErrorDynamics() {
    // With an exact model every contact error obeys e'' + Kd e' + Kp e = 0 from rest, so
    // e_i(t) = phi(t) e_i(0) with phi = (l2 exp(l1 t) - l1 exp(l2 t)) / (l2 - l1) and RMS(t) = phi(t) RMS(0).
    // Tight tolerances: this checks the physics, not the default accuracy (tested below).
    Scenario s = bundled("default.json");
    s.integrator.tEnd = 2.0;
    s.integrator.relTol = 1e-9;
    s.integrator.absTolPosition = 1e-12;
    Simulation sim(s);
    QCOMPARE(status(sim.run()), QString("ok"));
    const double kp = s.controller.kp, kd = s.controller.kd;
    const double disc = std::sqrt(kd * kd - 4 * kp);
    const double l1 = (-kd + disc) / 2, l2 = (-kd - disc) / 2;  // -13.82, -36.18 1/s
    QVERIFY(std::abs(l1 + 13.8197) < 1e-3 && std::abs(l2 + 36.1803) < 1e-3);
    const auto& samples = sim.recording().samples;
    const double rms0 = samples.front().rmsError;
    double worst = 0.0;
    for (const Sample& x : samples) {
      const double phi = (l2 * std::exp(l1 * x.t) - l1 * std::exp(l2 * x.t)) / (l2 - l1);
      worst = std::max(worst, std::abs(x.rmsError - phi * rms0));
    }
    QVERIFY2(worst < 1e-6 * rms0, qPrintable(QString("worst deviation %1 m of %2 m").arg(worst).arg(rms0)));
  }

  void set1Claims_data() {
    QTest::addColumn<QString>("file");
    for (const char* shape : {"ellipse", "square"})
      for (int n : {12, 18, 24, 36}) {
        const QString f = QString("paper-set1-%1-n%2.json").arg(shape).arg(n);
        QTest::newRow(qPrintable(f)) << f;
      }
  }
  void set1Claims() {
    QFETCH(QString, file);
    Simulation sim(bundled(file));
    QCOMPARE(status(sim.run()), QString("ok"));
    const Recording& r = sim.recording();
    // RMS shape error below 1e-4 m within 0.5 s and at numerical zero (1e-8 m) by 2 s.
    QVERIFY2(settlingTime(r, 1e-4) <= 0.5, qPrintable(QString::number(settlingTime(r, 1e-4))));
    QVERIFY2(settlingTime(r, 1e-8) <= 2.0, qPrintable(QString::number(settlingTime(r, 1e-8))));
    // Contact forces peak early at tens of newtons, then decay as the material relaxes.
    double peak = 0.0, peakT = 0.0;
    for (const Sample& x : r.samples)
      for (const auto& f : x.contactForce)
        if (f.norm() > peak) peak = f.norm(), peakT = x.t;
    QVERIFY2(peak >= 10.0 && peak < 100.0, qPrintable(QString::number(peak)));
    QVERIFY2(peakT < 0.2, qPrintable(QString::number(peakT)));
    const double f2 = totalForce(sampleAt(r, 2.0)), f20 = totalForce(sampleAt(r, 20.0)),
                 f60 = totalForce(sampleAt(r, 60.0));
    QVERIFY(f20 < f2 && f60 < f20);
    QVERIFY2(f60 < 0.1 * f2, qPrintable(QString("%1 vs %2").arg(f60).arg(f2)));
    // Once the contacts hold still the forces relax with the material: the e-folding time of the
    // summed contact force between 20 s and 60 s is the relaxation time (c1 + c2) / k1 = 16.0 s.
    const double tau = 40.0 / std::log(f20 / f60);
    const double relaxation = sim.scenario().plant.relaxationTime();
    QVERIFY2(std::abs(tau - relaxation) < 0.05 * relaxation,
             qPrintable(QString("%1 s vs %2 s").arg(tau).arg(relaxation)));
    // "The forces of all other contact points also reduce" (Figs. 12-13): from 1 s on, every contact's
    // force falls from sample to sample, and by 60 s to under 3 % of its value at 2 s (measured: 2.60-2.68
    // %).
    const Sample& at2 = sampleAt(r, 2.0);
    for (size_t c = 0; c < at2.contactForce.size(); ++c) {
      double previous = std::numeric_limits<double>::infinity();
      for (const Sample& x : r.samples) {
        if (x.t < 1.0) continue;
        const double f = x.contactForce[c].norm();
        QVERIFY2(f <= previous + 1e-9, qPrintable(QString("contact %1 rises at %2 s").arg(c).arg(x.t)));
        previous = f;
      }
      QVERIFY2(previous < 0.03 * at2.contactForce[c].norm(), qPrintable(QString("contact %1").arg(c)));
    }
    // "The dissimilarity is finite and bounded; hence the final shape is stable": over the last 30 s the
    // boundary error moves by under 0.1 % of itself and the area error by under 1e-6 m^2 (0.02 % of the
    // area; measured: at most 4.5e-7 m and 1.9e-7 m^2).
    const Sample& at30 = sampleAt(r, 30.0);
    const Sample& last = r.samples.back();
    QVERIFY(std::abs(last.boundaryError - at30.boundaryError) < 1e-3 * last.boundaryError);
    QVERIFY(std::abs(last.areaError - at30.areaError) < 1e-6);
    finalBoundaryError_[file] = r.samples.back().boundaryError;
  }

  void boundaryErrorFallsWithMoreActuationPoints() {
    for (const char* shape : {"ellipse", "square"}) {
      double previous = std::numeric_limits<double>::infinity();
      for (int n : {12, 18, 24, 36}) {
        const QString f = QString("paper-set1-%1-n%2.json").arg(shape).arg(n);
        QVERIFY2(finalBoundaryError_.count(f), "set1Claims must run first");
        const double e = finalBoundaryError_[f];
        QVERIFY2(e < previous, qPrintable(QString("%1: %2 m, not below %3 m").arg(f).arg(e).arg(previous)));
        previous = e;
      }
    }
  }

  void defaultToleranceAgreesWithATightReference() {
    // The final shape at the default tolerances against a run at 100x tighter tolerances.
    Scenario s = bundled("paper-set1-ellipse-n36.json");
    Simulation loose(s);
    s.integrator.relTol /= 100;
    s.integrator.absTolPosition /= 100;
    Simulation tight(s);
    QCOMPARE(status(loose.run()), QString("ok"));
    QCOMPARE(status(tight.run()), QString("ok"));
    const auto a = loose.snapshot().nodes, b = tight.snapshot().nodes;
    double worst = 0.0;
    for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - b[k]).norm());
    QVERIFY2(worst < 1e-6, qPrintable(QString("%1 m").arg(worst)));
    QVERIFY(tight.steps() > loose.steps());
  }

  void lastSampleAndFrameDescribeTheSnapshot_data() {
    QTest::addColumn<double>("t");
    QTest::newRow("frame time") << 0.3;
    QTest::newRow("sample only") << 0.31;
  }
  void lastSampleAndFrameDescribeTheSnapshot() {
    // Samples read only some of the state, in the engine's own order; a frame and the snapshot read all
    // of it. In the transient, with the last step running past the sample time (the run goes on to
    // 60 s), they must describe the same state.
    QFETCH(double, t);
    Simulation sim(bundled("paper-set1-ellipse-n36.json"));
    QCOMPARE(status(sim.advanceTo(t)), QString("ready"));
    const Snapshot snap = sim.snapshot();
    const Sample& last = sim.recording().samples.back();
    QCOMPARE(last.t, snap.t);
    const int n = sim.mesh().nodeCount();
    Vec2 centroid = Vec2::Zero();
    for (int k = 0; k < n; ++k) centroid += snap.nodes[k];
    centroid /= n;
    std::vector<Vec2> boundary;
    for (int b : sim.mesh().boundary) boundary.push_back(snap.nodes[b]);
    QVERIFY(std::abs(polygonArea(boundary) - last.area) <= 1e-12 * last.area);
    double sq = 0.0;
    for (const Contact& c : sim.contacts()) sq += (snap.nodes[c.node] - c.target).squaredNorm();
    const double rms = std::sqrt(sq / static_cast<double>(sim.contacts().size()));
    QVERIFY2(std::abs(rms - last.rmsError) <= 1e-9 * last.rmsError, qPrintable(QString::number(rms)));
    QVERIFY2((centroid - last.pose.head<2>()).norm() <= 1e-15,
             qPrintable(QString::number((centroid - last.pose.head<2>()).norm())));
    const Frame& frame = sim.recording().frames.back();
    if (frame.t != snap.t) {
      QCOMPARE(t, 0.31);  // not a frame time
      return;
    }
    QCOMPARE(int(frame.nodes.size()), 2 * n);
    for (int k = 0; k < n; ++k) {
      QCOMPARE(frame.nodes[2 * k], static_cast<float>(snap.nodes[k].x()));
      QCOMPARE(frame.nodes[2 * k + 1], static_cast<float>(snap.nodes[k].y()));
    }
    // The tensions of the frame are those of the snapshot (floats of the same doubles).
    QCOMPARE(frame.tension.size(), snap.tension.size());
    for (size_t e = 0; e < snap.tension.size(); ++e)
      QCOMPARE(frame.tension[e], static_cast<float>(snap.tension[e]));
  }
  void slicedRunRecordsWhatOneRunRecords() {
    // The samples are recorded step by step, from each step's polynomial, once the step is done or the
    // call returns. Advancing in the GUI's short slices (which end inside steps) must give, bit for bit,
    // what one call gives, and every slice must return with its samples recorded.
    const Scenario scenario = bundled("paper-set1-square-n24.json");
    const double tEnd = 6.0;  // steps of 0.3 s and more after 3 s: their samples come from a fit
    Simulation whole(scenario);
    QCOMPARE(status(whole.advanceTo(tEnd)), QString("ready"));
    Simulation sliced(scenario);
    double t = 0.0;
    for (int k = 0; t < tEnd; ++k) {
      t = std::min(tEnd, t + (k % 3 == 0 ? 1.0 / 60.0 : 0.0037 * (k % 7)));
      sliced.advanceTo(t);
      QCOMPARE(sliced.recording().samples.back().t, sliced.time());
      QVERIFY(sliced.time() <= t + 1e-12 && sliced.time() > t - scenario.integrator.samplePeriod);
    }
    const Recording& a = whole.recording();
    const Recording& b = sliced.recording();
    const QString difference = firstSampleDifference(a, b);
    QVERIFY2(difference.isEmpty(), qPrintable(difference));
    QCOMPARE(b.frames.size(), a.frames.size());
    for (size_t i = 0; i < a.frames.size(); ++i) {
      QCOMPARE(b.frames[i].t, a.frames[i].t);
      QVERIFY(b.frames[i].nodes == a.frames[i].nodes);
      QVERIFY(b.frames[i].tension == a.frames[i].tension);
      QVERIFY(b.frames[i].armAngles == a.frames[i].armAngles);
    }
  }

  // An end time between two samples: in the GUI's 1/60 s slices the run ends with a sample at t_end, which
  // is a frame too (the replay ends where the run did); it is finished, and not a sample more. An end a
  // hair past a grid point ends on that point.
  void anEndBetweenSamplesIsTheLastSampleAndFrame_data() {
    QTest::addColumn<double>("tEnd");
    QTest::addColumn<QList<double>>("samples");
    QTest::addColumn<QList<double>>("frames");
    QTest::newRow("0.025 s") << 0.025 << QList<double>{0.0, 0.01, 0.02, 0.025} << QList<double>{0.0, 0.025};
    QTest::newRow("0.12 s") << 0.12 << QList<double>{0.0,  0.01, 0.02, 0.03, 0.04, 0.05, 0.06,
                                                     0.07, 0.08, 0.09, 0.1,  0.11, 0.12}
                            << QList<double>{0.0, 0.05, 0.1, 0.12};
    QTest::newRow("a hair past 0.02 s")
        << 0.02 + 3e-11 << QList<double>{0.0, 0.01, 0.02} << QList<double>{0.0, 0.02};
  }
  void anEndBetweenSamplesIsTheLastSampleAndFrame() {
    QFETCH(double, tEnd);
    QFETCH(QList<double>, samples);
    QFETCH(QList<double>, frames);
    Scenario scenario = bundled("paper-set1-ellipse-n36.json");
    scenario.integrator.tEnd = tEnd;
    Simulation sim(scenario, SetupMode::Run);
    for (double t = 1.0 / 60.0; status(sim.advanceTo(t)) == QString("ready"); t += 1.0 / 60.0)
      QVERIFY(t < 1.0);
    QCOMPARE(status(sim.advanceTo(1.0)), QString("ok"));  // finished
    const Recording& r = sim.recording();
    QCOMPARE(r.samples.size(), size_t(samples.size()));
    for (qsizetype k = 0; k < samples.size(); ++k)
      QVERIFY2(std::abs(r.samples[size_t(k)].t - samples[k]) < 1e-12, qPrintable(QString::number(k)));
    QCOMPARE(r.frames.size(), size_t(frames.size()));
    for (qsizetype k = 0; k < frames.size(); ++k)
      QVERIFY2(std::abs(r.frames[size_t(k)].t - frames[k]) < 1e-12, qPrintable(QString::number(k)));
    QCOMPARE(sim.time(), r.samples.back().t);
  }

  void batchRunRecordsTheSamplesOfARunAndNoFrames() {
    // The command-line runner's mode: the same steps and, bit for bit, the same samples, without frames.
    const Scenario scenario = bundled("paper-set1-ellipse-n12.json");
    Simulation run(scenario, SetupMode::Run);
    Simulation batch(scenario, SetupMode::Batch);
    QCOMPARE(status(run.advanceTo(6.0)), QString("ready"));  // fitted steps after 3 s
    QCOMPARE(status(batch.advanceTo(6.0)), QString("ready"));
    QCOMPARE(batch.steps(), run.steps());
    QCOMPARE(run.recording().frames.size(), size_t{121});  // t = 0, 0.05, ..., 6 s
    QVERIFY(batch.recording().frames.empty());
    QVERIFY(!run.recording().samples.empty());
    const QString difference = firstSampleDifference(run.recording(), batch.recording());
    QVERIFY2(difference.isEmpty(), qPrintable(difference));
    QVERIFY(batch.snapshot().nodes == run.snapshot().nodes);
  }

  // Which boundary nodes' distances a fitted step sums (a polynomial only on one side of one segment),
  // which fit their squared distance, which are evaluated at every sample.
  void distanceFitFollowsTheFeatures_data() {
    using BD = BoundaryDistance;
    QTest::addColumn<std::vector<int>>("features");
    QTest::addColumn<std::vector<double>>("distances");  // m, at the fit's nodes in time order
    QTest::addColumn<int>("expected");
    const int left = 4 * 7 + BD::kInteriorLeft, right = 4 * 7 + BD::kInteriorRight;
    const std::vector<double> far = {1.0e-3, 1.01e-3, 1.02e-3, 1.04e-3, 1.05e-3};
    const auto fit = [](ShapingRecorder::DistanceFit f) { return static_cast<int>(f); };
    QTest::newRow("one side of one segment")
        << std::vector<int>(7, left) << far << fit(ShapingRecorder::DistanceFit::Interior);
    QTest::newRow("the other side") << std::vector<int>(7, right) << far
                                    << fit(ShapingRecorder::DistanceFit::Interior);
    std::vector<int> crossing(7, left);
    crossing[6] = right;  // a check point on the other side
    QTest::newRow("crosses the segment") << crossing << far << fit(ShapingRecorder::DistanceFit::Squared);
    QTest::newRow("near the segment for how its distance changes")
        << std::vector<int>(7, left) << std::vector<double>{5e-6, 4e-6, 3e-6, 4.5e-6, 6e-6}
        << fit(ShapingRecorder::DistanceFit::Squared);
    QTest::newRow("keeps a vertex") << std::vector<int>(7, 4 * 7 + BD::kStart) << far
                                    << fit(ShapingRecorder::DistanceFit::Squared);
    std::vector<int> next(7, left);
    next[3] = 4 * 8 + BD::kInteriorLeft;
    QTest::newRow("moves on to the next segment") << next << far << fit(ShapingRecorder::DistanceFit::Exact);
    std::vector<int> toVertex(7, left);
    toVertex[2] = 4 * 7 + BD::kEnd;
    QTest::newRow("moves on to a vertex") << toVertex << far << fit(ShapingRecorder::DistanceFit::Exact);
    QTest::newRow("no exact points") << std::vector<int>{} << std::vector<double>{}
                                     << fit(ShapingRecorder::DistanceFit::Exact);
  }
  void distanceFitFollowsTheFeatures() {
    QFETCH(std::vector<int>, features);
    QFETCH(std::vector<double>, distances);
    QFETCH(int, expected);
    std::vector<double> squared;
    for (double d : distances) squared.push_back(d * d);
    QCOMPARE(static_cast<int>(ShapingRecorder::distanceFit(features, squared)), expected);
  }

  // A long step's samples come from a fit of degree 2 q through exact values at 2 q + 1 points of the step
  // (core/step_fit.h). Against a run that evaluates every sample exactly, it must give the same numbers
  // but for rounding: the squared RMS, the area and the squared distances are polynomials that the fit
  // reproduces, and the forces, smooth, come out as close.
  // At rel_tol 1e-3 most long steps are of order 1, and 33 of their 116 degree-2 fits miss the forces; the
  // second fit of those, of degree 10, must be used (without it 4 210 of the 6 001 samples came from fits,
  // with it 5 893).
  void fittedSamplesAreTheExactOnes_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<double>("relTol");  // 0: the file's
    QTest::addColumn<double>("fittedShare");
    QTest::newRow("Set 1 ellipse n36") << "paper-set1-ellipse-n36.json" << 0.0 << 0.5;
    QTest::newRow("Set 1 square n12") << "paper-set1-square-n12.json" << 0.0 << 0.5;
    QTest::newRow("Set 1 ellipse n36, rel_tol 1e-3") << "paper-set1-ellipse-n36.json" << 1e-3 << 0.9;
  }
  void fittedSamplesAreTheExactOnes() {
    QFETCH(QString, file);
    QFETCH(double, relTol);
    QFETCH(double, fittedShare);
    Scenario scenario = bundled(file);
    if (relTol > 0.0) {
      scenario.integrator.relTol = relTol;
      scenario.integrator.absTolPosition = relTol * 1e-3;
    }
    Simulation exact(scenario, SetupMode::Batch, EngineChecks{.exactSamples = true});
    Simulation fitted(scenario, SetupMode::Batch);
    QCOMPARE(status(exact.run()), QString("ok"));
    QCOMPARE(status(fitted.run()), QString("ok"));
    const std::vector<Sample>& a = exact.recording().samples;
    const std::vector<Sample>& b = fitted.recording().samples;
    QCOMPARE(b.size(), a.size());
    double rms = 0.0, area = 0.0, boundary = 0.0, force = 0.0, largestForce = 0.0;
    size_t differing = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      QCOMPARE(b[i].t, a[i].t);
      QVERIFY(b[i].pose == a[i].pose);  // a polynomial of the step, evaluated alike
      rms = std::max(rms, std::abs(b[i].rmsError - a[i].rmsError));
      area = std::max(area, std::abs(b[i].area - a[i].area));
      boundary = std::max(boundary, std::abs(b[i].boundaryError - a[i].boundaryError));
      for (size_t c = 0; c < a[i].contactForce.size(); ++c) {
        force = std::max(force, (b[i].contactForce[c] - a[i].contactForce[c]).cwiseAbs().maxCoeff());
        largestForce = std::max(largestForce, a[i].contactForce[c].cwiseAbs().maxCoeff());
      }
      differing += b[i].rmsError != a[i].rmsError || b[i].contactForce != a[i].contactForce;
    }
    const QString worst = QString("rms %1 m, area %2 m^2, boundary %3 m, force %4 N")
                              .arg(rms)
                              .arg(area)
                              .arg(boundary)
                              .arg(force);
    qInfo("%s: %zu of %zu samples differ from the exact ones; worst differences %s", qPrintable(file),
          differing, a.size(), qPrintable(worst));
    // Rounding, with a margin: the fit's own test admits forces 1e-12 of the largest off at its checks.
    QVERIFY2(rms <= 1e-15 && area <= 1e-16 && boundary <= 2e-17 && force <= 1e-13 * largestForce,
             qPrintable(worst));
    QVERIFY2(static_cast<double>(differing) > fittedShare * static_cast<double>(a.size()),
             "most samples of these runs lie in long steps: the fit must be used");
  }

private:
  // Empty when the two recordings have the same samples, bit for bit; else where they first differ.
  static QString firstSampleDifference(const Recording& a, const Recording& b) {
    if (a.samples.size() != b.samples.size())
      return QString("%1 samples against %2").arg(a.samples.size()).arg(b.samples.size());
    for (size_t i = 0; i < a.samples.size(); ++i) {
      const Sample& x = a.samples[i];
      const Sample& y = b.samples[i];
      const char* field = y.t != x.t                           ? "t"
                          : y.rmsError != x.rmsError           ? "rms error"
                          : y.area != x.area                   ? "area"
                          : y.boundaryError != x.boundaryError ? "boundary error"
                          : y.pose != x.pose                   ? "pose"
                          : y.contactForce != x.contactForce   ? "contact forces"
                                                               : nullptr;
      if (field) return QString("sample %1 (t = %2 s): %3 differs").arg(i).arg(x.t).arg(field);
    }
    return {};
  }
};

QTEST_APPLESS_MAIN(TestShaping)
#include "tst_shaping.moc"
