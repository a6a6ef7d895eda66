// Pick and place with the three-finger gripper (paper Set 2, issue 4): the friction budget and slip,
// action and reaction, no penetration, walls that stop fingers, the shape error with the shape servo off
// and on (attached pads, as the paper assumes, and friction pads), and the smallest grip force that holds.
#include "core/gripper_geometry.h"
#include "core/gripper_path.h"
#include "core/pick_and_place.h"
#include "core/simulation.h"

#include <QtTest>

#include <algorithm>
#include <cmath>
#include <memory>

using namespace rheo;

namespace {

Scenario bundled(const std::string& file) {
  return loadScenario(std::string(RHEOSHAPE_SOURCE_DIR "/resources/scenarios/") + file);
}

Scenario paperSet2(bool shapeControl, double gripForce = 1.78) {
  Scenario s = bundled(shapeControl ? "paper-set2-shape-on.json" : "paper-set2-shape-off.json");
  s.gripper.gripForce = gripForce;
  return s;
}

// M g / (3 mu) from the scenario's own numbers: the mass is node mass x node count of the mesh.
double formulaGrip(const PickAndPlaceEngine& e) {
  const GripperSpec& g = e.scenario().gripper;
  return e.objectMass() * g.gravity / (3.0 * g.frictionCoefficient);
}

std::unique_ptr<PickAndPlaceEngine> runToEnd(const Scenario& s) {
  auto e = std::make_unique<PickAndPlaceEngine>(s, SetupMode::Run);
  e->advanceTo(s.gripper.duration);
  return e;
}

double rmsAt(const PickAndPlaceEngine& e, double t) {
  for (const Sample& s : e.recording().samples)
    if (s.t >= t - 1e-9) return s.rmsError;
  return -1.0;
}

}  // namespace

class TestPickAndPlace : public QObject {
  Q_OBJECT
  // The two bundled paper runs and the shape servo with friction pads, shared by several tests.
  std::unique_ptr<PickAndPlaceEngine> off, on, onFriction;

private slots:
  void initTestCase() {
    off = runToEnd(paperSet2(false));
    on = runToEnd(paperSet2(true));
    onFriction = runToEnd(bundled("set2-shape-on-friction-pads.json"));
    QVERIFY(off->status() == RunStatus::Finished);
    QVERIFY(on->status() == RunStatus::Finished);
    QVERIFY(onFriction->status() == RunStatus::Finished);
    QVERIFY(off->scenario().gripper.pad == PadType::Friction &&
            on->scenario().gripper.pad == PadType::Attached);
    QVERIFY(onFriction->scenario().gripper.pad == PadType::Friction &&
            onFriction->scenario().gripper.shapeControl);
    qInfo("shape error at 10 s: off %.4g m, on (attached pads) %.4g m, on (friction pads) %.4g m",
          off->recording().samples.back().rmsError, on->recording().samples.back().rmsError,
          onFriction->recording().samples.back().rmsError);
  }

  // The paper's object: 145 nodes of 6 g = 0.87 kg; its f_n = 1.78 N is M g / (3 mu) to three digits.
  void paperNumbers() {
    QCOMPARE(off->mesh().nodeCount(), 145);
    QVERIFY(std::abs(off->objectMass() - 0.87) < 1e-12);
    QVERIFY(std::abs(formulaGrip(*off) - 1.78) < 0.005);
  }

  void formulaGripHolds() {
    QVERIFY2(!off->statistics().slipped, "1.78 N per finger must carry the weight with the shape servo off");
    QVERIFY2(!onFriction->statistics().slipped,
             "1.78 N per finger must carry the weight with the shape servo on");
    // The weight was really on the fingertips: each transmitted M g / 3 of friction during the carry.
    const double W = off->objectMass() * off->scenario().gripper.gravity / 3.0;
    bool carried = false;
    for (const Sample& s : off->recording().samples)
      if (std::abs(s.t - 5.0) < 1e-9)
        for (const FingerSample& f : s.fingers)
          carried = std::abs(f.tangential - W) < 0.05 * W && std::abs(f.normal - 1.78) < 1e-9;
    QVERIFY(carried);
    // And the object arrived: its centroid at the place position.
    const Eigen::Vector3d pose = off->recording().samples.back().pose;
    QVERIFY2((pose.head<2>() - off->scenario().gripper.placePosition).norm() < 1e-3,
             "the object was not carried to the place");
  }

  // 0.8 f_n: mu N = 0.8 M g / 3 is used up by the weight when the lift has put 80 % of it on the
  // fingertips. The lift ramps the weight with smoothRamp, so the slip time is known in advance.
  void weakGripSlipsWhenAndWhereExpected() {
    Scenario s = paperSet2(false);
    PickAndPlaceEngine probe(s, SetupMode::Run);
    s.gripper.gripForce = 0.8 * formulaGrip(probe);
    PickAndPlaceEngine e(s, SetupMode::Run);
    e.advanceTo(s.gripper.duration);
    const GraspStatistics& st = e.statistics();
    QVERIFY(st.slipped);
    // The object falls out of the hand: the run stops with an error naming the time and the finger.
    QVERIFY(e.status() == RunStatus::Error);
    qInfo("%s", e.message().c_str());
    QVERIFY(QString::fromStdString(e.message()).contains(QString("finger %1").arg(st.firstSlipFinger)));
    QVERIFY(std::abs(e.recording().samples.back().t - st.firstSlipTime) < 1e-9);
    // smoothRamp(u*) = mu N / (M g / 3) = 0.8, solved by bisection.
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (mid - std::sin(2 * M_PI * mid) / (2 * M_PI) < 0.8 ? lo : hi) = mid;
    }
    const GripperSchedule schedule(s.gripper);
    const double expected = schedule.start(GripPhase::Lift) + lo * s.gripper.liftTime;
    qInfo("0.8 f_n: first slip at %.4f s (finger %d), expected %.4f s", st.firstSlipTime, st.firstSlipFinger,
          expected);
    QVERIFY(std::abs(st.firstSlipTime - expected) <= 2.0 * s.gripper.macroStep);
    QVERIFY(st.firstSlipFinger >= 0 && st.firstSlipFinger < 3);
    // The recording says so too: the first sample after the slip marks that finger as slipping.
    bool reported = false;
    for (const Sample& x : e.recording().samples)
      if (x.t >= st.firstSlipTime - 1e-9) reported = reported || x.fingers[st.firstSlipFinger].slip;
    QVERIFY(reported);
  }

  void strongGripHolds() {
    Scenario s = paperSet2(false);
    PickAndPlaceEngine probe(s, SetupMode::Run);
    s.gripper.gripForce = 1.2 * formulaGrip(probe);
    const auto e = runToEnd(s);
    QVERIFY(e->status() == RunStatus::Finished);
    QVERIFY(!e->statistics().slipped);
    for (const Sample& x : e->recording().samples)
      for (const FingerSample& f : x.fingers) QVERIFY(!f.slip);
  }

  // The force a finger puts on the nodes is minus the force on the finger at every contact and step;
  // and, independently, the dough's momentum (started at rest, no other external force) equals the
  // time integral of the forces on the object = minus the impulse on the fingers.
  void actionEqualsReaction() {
    QVERIFY(off->statistics().maxActionReactionError < 1e-12);
    QVERIFY(on->statistics().maxActionReactionError < 1e-12);
    Scenario s = paperSet2(false);
    PickAndPlaceEngine e(s, SetupMode::Run);
    e.advanceTo(5.5);  // mid-carry: the object moves at ~0.15 m/s
    const Vec2 p = e.momentum(), impulse = e.statistics().fingerImpulse;
    qInfo("momentum %.6g kg m/s, minus the impulse on the fingers %.6g N s", p.x(), -impulse.x());
    QVERIFY(p.norm() > 0.1);
    // The loads are held linearly over each 1 ms macro step while the integrator may step up to one
    // internal step past it: the two integrals agree to that step's share of the impulse.
    QVERIFY((p + impulse).norm() < 1e-3 * p.norm());
  }

  void noPenetrationOverTheWholeRun() {
    for (const PickAndPlaceEngine* e : {off.get(), on.get()}) {
      const GraspStatistics& st = e->statistics();
      const double tol = e->scenario().gripper.penetrationTolerance;
      qInfo(
          "penetration maxima: finger-dough %.3g m (t = %.3f s), finger-wall %.3g m, finger-finger %.3g m, "
          "dough-wall %.3g m",
          st.maxFingerDoughPenetration, st.maxFingerDoughPenetrationTime, st.maxFingerWallPenetration,
          st.maxFingerFingerPenetration, st.maxDoughWallPenetration);
      QVERIFY(st.maxFingerDoughPenetration <= tol);
      QVERIFY(st.maxFingerWallPenetration <= tol);
      QVERIFY(st.maxFingerFingerPenetration <= tol);
      QVERIFY(st.maxDoughWallPenetration <= tol);
    }
  }

  void shapeErrorOffGrowsOnStaysSmaller() {
    // Off: the dough creeps under the constant squeeze, so the error grows through the hold.
    const double times[] = {2.5, 4.0, 5.5, 7.0, 8.5};
    for (size_t k = 1; k < std::size(times); ++k) QVERIFY(rmsAt(*off, times[k]) > rmsAt(*off, times[k - 1]));
    const double offEnd = off->recording().samples.back().rmsError,
                 onEnd = on->recording().samples.back().rmsError;
    QVERIFY(offEnd > 1e-3);
    // On (attached pads): the servo holds the contacts on the original shape carried with the hand.
    QVERIFY2(5.0 * onEnd <= offEnd, qPrintable(QString("on %1 m, off %2 m").arg(onEnd).arg(offEnd)));
    for (const Sample& sample : on->recording().samples) QVERIFY(sample.rmsError <= offEnd / 5.0);
  }

  // Friction pads cannot do the same: carrying the weight needs N >= M g / (3 mu) at every pad from lift
  // to lower, and under that sustained squeeze the three-element material flows (T / c2 per element)
  // whatever the contacts are servoed to. The servo only relieves the squeeze where the weight allows.
  void frictionPadsCannotStopTheCreep() {
    const double offEnd = off->recording().samples.back().rmsError;
    const double onEnd = onFriction->recording().samples.back().rmsError;
    QVERIFY(onEnd < offEnd);
    QVERIFY(!onFriction->statistics().slipped);
    const double holding = formulaGrip(*onFriction);
    const GripperSpec& g = onFriction->scenario().gripper;
    const double carryStart = g.approachTime + g.closeTime + g.squeezeTime + g.liftTime;
    int carried = 0;
    for (const Sample& sample : onFriction->recording().samples) {
      // The carry: the whole weight on the pads.
      if (sample.t < carryStart || sample.t > carryStart + g.carryTime) continue;
      for (const FingerSample& f : sample.fingers) QVERIFY(f.normal >= 0.99 * holding);
      ++carried;
    }
    QVERIFY(carried > 300);
    qInfo("friction pads with the servo: %.3g of the uncontrolled error at 10 s", onEnd / offEnd);
  }

  // Attached pads carry the weight by the attachment: with hardly any friction the run finishes, where
  // the same gripper with friction pads drops the object.
  void attachedPadsNeedNoFriction() {
    Scenario s = paperSet2(true);
    s.gripper.frictionCoefficient = 0.05;
    const auto e = runToEnd(s);
    QVERIFY2(e->status() == RunStatus::Finished, e->message().c_str());
    QVERIFY(e->recording().samples.back().rmsError <= off->recording().samples.back().rmsError / 5.0);
    // The pads did carry the weight: M g / 3 each through the carry.
    const double W = e->objectMass() * s.gripper.gravity / 3.0;
    for (const Sample& sample : e->recording().samples)
      if (sample.t > 4.0 && sample.t < 6.0)
        for (const FingerSample& f : sample.fingers) QVERIFY(f.tangential >= W);
    Scenario friction = s;
    friction.gripper.pad = PadType::Friction;
    const auto f = runToEnd(friction);
    QVERIFY(f->statistics().slipped);  // the same gripper with friction pads drops it
  }

  // A tray whose right wall is closer than the open fingers: opening at the place, finger 0 (pointing
  // at +x) runs into it and stops there; the other two open fully.
  void trayWallStopsAFinger() {
    Scenario s = paperSet2(false);
    const double inner = 0.3 + 0.058;  // m, wall face; the open finger would reach 0.3 + 0.06 + 0.008
    s.gripper.walls = {TrayWall{Vec2(inner, -0.085), Vec2(inner + 0.01, 0.085)}};
    const auto e = runToEnd(s);
    QVERIFY(e->status() == RunStatus::Finished);
    const GraspStatistics& st = e->statistics();
    QVERIFY(st.wallStops > 0);
    QVERIFY(st.maxFingerWallPenetration <= s.gripper.penetrationTolerance);
    const Snapshot snap = e->snapshot();
    const double r = s.gripper.fingertipRadius;
    QVERIFY(snap.fingers[0].position.x() + r <= inner + s.gripper.penetrationTolerance);
    QVERIFY(snap.fingers[0].position.x() + r > inner - 1e-4);  // it stopped at the wall, not before
    for (int f : {1, 2})
      QVERIFY(std::abs((snap.fingers[f].position - s.gripper.placePosition).norm() - s.gripper.openRadius) <
              1e-9);
  }

  // Fingers so large that they meet each other before the object (at slide position 2 r / sqrt(3)):
  // Box2D's circle-circle contact stops them, and the object is never touched.
  void fingersStopEachOther() {
    Scenario s = paperSet2(false);
    s.gripper.fingertipRadius = 0.3;
    s.gripper.openRadius = 0.4;
    s.gripper.walls.clear();
    PickAndPlaceEngine e(s, SetupMode::Run);
    e.advanceTo(3.0);
    QVERIFY(e.status() == RunStatus::Ready);
    const double r = s.gripper.fingertipRadius;
    QVERIFY(e.statistics().wallStops > 0);
    QVERIFY(e.statistics().maxFingerFingerPenetration <= s.gripper.penetrationTolerance);
    const Snapshot snap = e.snapshot();
    for (int a = 0; a < 3; ++a) {
      QVERIFY((snap.fingers[a].position - snap.fingers[(a + 1) % 3].position).norm() >=
              2 * r - s.gripper.penetrationTolerance);
      QVERIFY(std::abs((snap.fingers[a].position - s.gripper.pickPosition).norm() - 2 * r / std::sqrt(3.0)) <
              1e-4);
      QCOMPARE(snap.fingers[a].normal, 0.0);
    }
  }

  void minimumHoldingGripForceIsTheFormula() {
    Scenario s = paperSet2(false);
    PickAndPlaceEngine probe(s, SetupMode::Run);
    const double formula = formulaGrip(probe);
    // The bracket, N, is what the claim below allows, with a margin: minimumHoldingGripForce throws when its
    // lower end already holds or its upper end does not, so a threshold outside it fails too, with
    // fewer bisection runs than a wide bracket (7 instead of 11; each is a run to the opening).
    const double found = minimumHoldingGripForce(s, formula - 0.002, formula + 0.003, 2e-4);
    qInfo("smallest grip force that never slips: %.5f N; M g / (3 mu) = %.5f N", found, formula);
    // Friction must carry the weight, so nothing below the formula holds. The carry's in-plane loads
    // (about 0.02 N a finger) take a little more: up to about 1e-3 N above the formula the object stays in
    // the grip but slips now and then, so the bisection may land anywhere in that range.
    QVERIFY(found >= formula);
    QVERIFY(found <= formula + 2e-3);
    // The formula itself is the edge: 0.01 % below it the object falls out of the grip, 0.01 % above it
    // the grip keeps it to the opening.
    for (const double factor : {1.0 - 1e-4, 1.0 + 1e-4}) {
      Scenario edge = s;
      edge.gripper.gripForce = factor * formula;
      PickAndPlaceEngine e(edge, SetupMode::Batch);
      const RunStatus status = e.advanceTo(GripperSchedule(edge.gripper).start(GripPhase::Open));
      const bool fell =
          status == RunStatus::Error && e.message().find("slipped out of the grip") != std::string::npos;
      QVERIFY2(fell == (factor < 1.0), e.message().c_str());
    }
  }

  // What the front ends read: samples with pose and fingers, frames with fingers, snapshot, work cell.
  void recordingAndWorkCell() {
    const Recording& r = off->recording();
    QVERIFY(r.samples.size() >= 1000);
    for (const Sample& x : r.samples) QCOMPARE(int(x.fingers.size()), 3);
    for (const Frame& f : r.frames) QCOMPARE(int(f.fingers.size()), 6);
    QCOMPARE(int(off->snapshot().fingers.size()), 3);
    const WorkCellGeometry* cell = off->workCell();
    QVERIFY(cell);
    QCOMPARE(int(cell->walls.size()), 4);
    QCOMPARE(int(cell->path.size()), 2);
    QCOMPARE(cell->fingertipRadius, 0.008);
    QVERIFY(cell->place == Vec2(0.3, 0.0));
    // Simulation picks this engine for pick-and-place scenarios.
    Simulation sim(paperSet2(false));
    QVERIFY(sim.workCell() != nullptr);
    QCOMPARE(int(sim.snapshot().fingers.size()), 3);
  }

  void batchRunRecordsTheSamplesOfARunAndNoFrames() {
    const Scenario s = paperSet2(false);
    const double t = 1.0;
    PickAndPlaceEngine run(s, SetupMode::Run);
    PickAndPlaceEngine batch(s, SetupMode::Batch);
    run.advanceTo(t);
    batch.advanceTo(t);
    QCOMPARE(toString(batch.status()), toString(run.status()));
    QCOMPARE(batch.steps(), run.steps());
    const auto frames =
        static_cast<size_t>(std::floor(t / s.integrator.framePeriod + 1e-9)) + 1;  // and t = 0
    QCOMPARE(run.recording().frames.size(), frames);
    QVERIFY(batch.recording().frames.empty());
    const auto& a = run.recording().samples;
    const auto& b = batch.recording().samples;
    QCOMPARE(b.size(), a.size());
    QVERIFY(a.back().t >= t - 1e-9);
    for (size_t k = 0; k < a.size(); ++k) {
      QCOMPARE(b[k].rmsError, a[k].rmsError);
      QVERIFY(b[k].contactForce == a[k].contactForce);
    }
  }

  // The schedule alone: phase boundaries, ramps and the path by arc length through a waypoint.
  void scheduleFollowsThePhasesAndThePath() {
    GripperSpec g;
    g.pickPosition = Vec2(0.0, 0.0);
    g.waypoints = {Vec2(0.0, 0.1)};
    g.placePosition = Vec2(0.2, 0.1);  // path length 0.1 + 0.2 = 0.3 m
    const GripperSchedule sc(g);
    QCOMPARE(sc.start(GripPhase::Close), 0.5);
    QCOMPARE(sc.start(GripPhase::Carry), 3.5);
    QCOMPARE(sc.start(GripPhase::Rest), 9.5);
    QVERIFY(sc.phase(3.49) == GripPhase::Lift && sc.phase(3.5) == GripPhase::Carry &&
            sc.phase(9.9) == GripPhase::Rest);
    QCOMPARE(sc.gripShare(1.0), 0.0);
    QVERIFY(std::abs(sc.gripShare(2.0) - 0.5) < 1e-15);  // s(1/2) = 1/2
    QCOMPARE(sc.gripShare(5.0), 1.0);
    QCOMPARE(sc.gripShare(9.0), 0.0);
    QCOMPARE(sc.weightShare(2.5), 0.0);
    QCOMPARE(sc.weightShare(5.0), 1.0);
    QCOMPARE(sc.weightShare(8.5), 0.0);
    QVERIFY(!sc.wallsActive(5.0) && sc.wallsActive(8.0));
    // Half-way through the carry (s = 1/2): 0.15 m along the path, 0.05 m past the waypoint.
    QVERIFY((sc.handCentre(5.5) - Vec2(0.05, 0.1)).norm() < 1e-15);
    QVERIFY((sc.handCentre(3.0) - g.pickPosition).norm() == 0.0);
    QVERIFY((sc.handCentre(9.0) - g.placePosition).norm() < 1e-15);
  }

  // A phase shorter than the rounding of its start time (3.5 s + 1e-20 s == 3.5 s) is a jump, not 0 / 0:
  // the hand stays finite (it reached Box2D as NaN and aborted the process).
  void aVanishingPhaseIsAJump() {
    GripperSpec g;
    g.carryTime = 1e-20;
    const GripperSchedule sc(g);
    QCOMPARE(sc.start(GripPhase::Carry), sc.start(GripPhase::Lower));
    for (const double t : {3.49, 3.5, 3.51})
      QVERIFY2(sc.handCentre(t).allFinite() && std::isfinite(sc.weightShare(t)),
               qPrintable(QString::number(t)));
    QCOMPARE(sc.handCentre(3.5), g.placePosition);
    QCOMPARE(sc.handCentre(3.49), g.pickPosition);
  }

  // Box2D asserts an edge of non-zero length: a boundary edge that is a point in float, or not finite,
  // touches nothing instead.
  void degenerateBoundaryEdgesTouchNothing() {
    const std::vector<Vec2> square = {{0.0, 0.0}, {0.01, 0.0}, {0.01, 0.01}, {0.0, 0.01}};
    QCOMPARE(fingerBoundaryContacts(square, Vec2(0.005, -0.005), 0.004, 0.002).size(), size_t(1));
    std::vector<Vec2> collapsed = square;
    collapsed.insert(collapsed.begin() + 1, Vec2(1e-12, 0.0));  // 1e-12 m: one float with (0, 0)
    QCOMPARE(fingerBoundaryContacts(collapsed, Vec2(0.005, -0.005), 0.004, 0.002).size(), size_t(1));
    QVERIFY(fingerBoundaryContacts(square, Vec2(std::nan(""), 0.0), 0.004, 0.002).empty());
  }

  // When the end is not a whole number of sample periods, the last sample is at the end.
  void theLastSampleIsAtTheEnd() {
    Scenario s = paperSet2(false);
    s.integrator.tEnd = 0.105;
    Simulation sim(s, SetupMode::Batch);
    QVERIFY(sim.run() == RunStatus::Finished);
    const std::vector<Sample>& samples = sim.recording().samples;
    QCOMPARE(samples.size(), size_t(1 + 10 + 1));  // 0, 0.01 ... 0.1, 0.105 s
    QCOMPARE(samples.back().t, 0.105);
    QVERIFY(std::abs(samples[samples.size() - 2].t - 0.1) < 1e-15);
  }

  // The dough's reduced Newton solve changes the round-off, not the run: shape control off (the case with
  // the most steps and error-test failures) with it and with KLU on the whole system
  // (EngineChecks::wholeNewton).
  void reducedAndFullNewtonGiveTheSameRun() {
    const Scenario s = paperSet2(false);
    const double t = 3.0;  // through the grasp, the lift and into the carry
    PickAndPlaceEngine reduced(s, SetupMode::Run);
    reduced.advanceTo(t);
    PickAndPlaceEngine full(s, SetupMode::Run, EngineChecks{.wholeNewton = true});
    full.advanceTo(t);
    QCOMPARE(toString(reduced.status()), toString(full.status()));
    const auto& a = reduced.recording().samples;
    const auto& b = full.recording().samples;
    QCOMPARE(a.size(), b.size());
    QVERIFY(a.back().t >= t - 1e-9);
    double worst = 0.0;
    for (size_t k = 0; k < a.size(); ++k)
      worst = std::max({worst, std::abs(a[k].rmsError - b[k].rmsError),
                        std::abs(a[k].boundaryError - b[k].boundaryError)});
    QVERIFY2(worst < 1e-7, qPrintable(QString("RMS or boundary error differ by %1 m").arg(worst)));
    const auto na = reduced.snapshot().nodes, nb = full.snapshot().nodes;
    double node = 0.0;
    for (size_t k = 0; k < na.size(); ++k) node = std::max(node, (na[k] - nb[k]).norm());
    QVERIFY2(node < 1e-7, qPrintable(QString("nodes differ by %1 m").arg(node)));
  }

  void badGripperSetupNamesTheField() {
    Scenario s = paperSet2(false);
    s.gripper.openRadius = 0.03;                                 // inside the object
    for (SetupMode mode : {SetupMode::Run, SetupMode::Batch}) {  // Batch: the command-line runner
      try {
        PickAndPlaceEngine e(s, mode);
        QFAIL("expected a ScenarioError");
      } catch (const ScenarioError& e) {
        QCOMPARE(QString::fromStdString(e.field()), QString("gripper.open_radius_m"));
      }
    }
    // An editor's preview draws it instead, marked as an error that cannot run.
    PickAndPlaceEngine preview(s, SetupMode::Preview);
    QVERIFY(preview.status() == RunStatus::Error);
    QVERIFY(QString::fromStdString(preview.message()).startsWith("gripper.open_radius_m"));
    QVERIFY(preview.advanceTo(1.0) == RunStatus::Error);
  }
};

QTEST_APPLESS_MAIN(TestPickAndPlace)
#include "tst_pick_and_place.moc"
