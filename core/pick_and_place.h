#pragma once
// Pick and place with a three-finger gripper (paper Set 2, issue 4).
//
// Model (the choices, in one place):
// - A work cell seen from above. Gravity is normal to the plane: the weight M g (M = node mass x nodes,
//   0.87 kg for the paper's 145-node mesh) is carried by fingertip friction once the hand lifts, a share
//   M g / 3 per finger, ramped in during lift and out during lower (the table carries the rest).
// - Three fingers (circles) 120 degrees apart at 0, 120, 240 degrees about the hand centre, each on a
//   radial slide of the hand. A finger is force-controlled along its slide: it closes until Box2D reports
//   contact with the dough's boundary, then presses with the commanded grip force and follows the surface
//   (it is moved along its slide until the Box2D separation is zero), so it never sinks into the dough.
//   A tray wall or another finger in the way stops its motion along the slide (line search on the Box2D
//   separation). The walls count unless the hand is lifted above them (the carry).
// - Contact force on the dough at a finger = -N n + F_t (n: Box2D normal from the dough towards the
//   finger), split between the two nodes of the touched boundary edge by the contact's position on it.
//   The force on the finger is exactly minus that. F_t: a sticking fingertip is a tangential spring-damper
//   (stick_stiffness_N_per_m, critically damped for a third of the object's mass) between the material
//   point it grabbed and the fingertip. Coulomb at mu: stick while |F_t|^2 + W^2 <= (mu N)^2 (W the
//   weight share of the finger), else slip with kinetic friction: the in-plane part of mu N left after the
//   weight, sqrt((mu N)^2 - W^2), opposing the sliding; the anchor is re-taken where the fingertip is.
//   When mu N < W the object slides out of the grip (falls): the run stops there with status Error and a
//   message naming the time and the finger (the record kept, its last sample showing the slip).
// - The dough: CoupledDynamics with no arms (the mesh's three-element network alone), integrated by the
//   implicit StiffIntegrator with the finger forces as constant external loads over each macro step
//   (a co-simulation with a fixed step, macro_step_s = 1 ms by default).
// - Pads (GripperSpec::pad). Friction (the default): what is said above. Attached (needle or suction
//   pads, the paper's firmly attached end effectors, Section 3): the pad pushes and pulls and the
//   attachment carries the weight, so there is no friction cone and no slip.
// - Shape control off: N = grip force. On: the fingers also servo the grabbed boundary nodes to their
//   original positions carried with the hand (a PD, shape_kp / shape_kd).
//   - Attached pads: the servo alone sets the contact force, in any direction, with no squeeze.
//   - Friction pads: the servo is added to the grip force in any in-plane direction, limited by the
//     friction cone: the pad load N may not fall below what keeps mu N >= sqrt(W^2 + |F_t|^2) and may not
//     pull (N >= 0), and F_t is clipped to the cone. From lift to lower the pad must press with at least
//     M g / (3 mu), and under that sustained squeeze the three-element material flows (rate T / c2 per
//     element) whatever the contact points are servoed to. The servo only relieves the squeeze where the
//     weight allows (before the lift and after the lower): the error at 10 s is about 0.8 of the
//     uncontrolled one. The paper's Fig. 19b (the shape preserved) needs attached pads.
// - Shape error (Sample::rmsError): RMS over ALL boundary nodes of the distance to the original boundary
//   polygon carried with the object's pose (centroid and best-fit rotation of rest to current nodes).
#include "core/simulation.h"

#include <atomic>
#include <memory>

namespace rheo {

/// What a pick-and-place run measured besides the recording.
struct GraspStatistics {
  double maxFingerDoughPenetration = 0.0;      // m, largest overlap of a fingertip into the dough
  double maxFingerDoughPenetrationTime = 0.0;  // s, when it happened
  double maxFingerWallPenetration = 0.0;       // m, fingertip into a tray wall (while the walls count)
  double maxFingerFingerPenetration = 0.0;     // m
  double maxDoughWallPenetration = 0.0;  // m, a boundary node inside a tray wall (while the walls count)
  double maxActionReactionError =
      0.0;  // N, largest |sum of the loads a finger put on the nodes + force on the finger|
  bool slipped = false;
  double firstSlipTime = -1.0;  // s, first macro step in which a finger slipped
  int firstSlipFinger = -1;     // the finger (0, 1, 2) that slipped first
  long wallStops = 0;           // macro steps x fingers in which a wall or another finger stopped a finger
  Vec2 fingerImpulse = Vec2::Zero();  // N s, time integral of the sum of the forces on the fingers
};

/// The engine behind Simulation for ScenarioType::PickAndPlace (also used alone by tests).
class PickAndPlaceEngine final : public Engine {
public:
  PickAndPlaceEngine(const Scenario& scenario, SetupMode mode, const EngineChecks& checks = {});
  ~PickAndPlaceEngine() override;

  const Scenario& scenario() const override { return scenario_; }
  const Mesh& mesh() const override { return mesh_; }
  const std::vector<Contact>& contacts() const override { return contacts_; }
  double desiredArea() const override { return restArea_; }
  /// The original boundary carried to the place pose, m.
  const std::vector<Vec2>& desiredPolygon() const override { return desiredPolygon_; }
  double time() const override { return t_; }
  RunStatus status() const override { return status_; }
  const std::string& message() const override { return message_; }
  long steps() const override;
  long rhsEvaluations() const override;
  long jacobianEvaluations() const override;
  std::string integratorStatistics() const override;
  RunStatus advanceTo(double t) override;
  void requestStop() override { stopRequested_ = true; }
  Snapshot snapshot() const override;
  const Recording& recording() const override { return recording_; }
  const WorkCellGeometry* workCell() const override { return &workCell_; }

  const GraspStatistics& statistics() const { return stats_; }
  /// M = node mass x node count, kg.
  double objectMass() const { return mass_; }
  /// Stops advanceTo() at the first slip (for the grip-force search).
  void setStopAtSlip(bool stop) { stopAtSlip_ = stop; }
  /// The dough's total momentum, kg m/s.
  Vec2 momentum() const;

private:
  struct Finger;
  struct Dough;
  Scenario scenario_;
  bool recordFrames_ = true;  // not in SetupMode::Batch
  Mesh mesh_;
  std::vector<Contact> contacts_;
  std::vector<Vec2> desiredPolygon_, restBoundary_;
  double restArea_ = 0.0, mass_ = 0.0, objectSize_ = 0.0;
  Vec2 restCentroid_ = Vec2::Zero();
  WorkCellGeometry workCell_;
  std::unique_ptr<Dough> dough_;
  std::vector<Finger> fingers_;
  double t_ = 0.0;
  long stepIndex_ = 0, sampleIndex_ = 0, frameIndex_ = 0;
  RunStatus status_ = RunStatus::Ready;
  std::string message_;
  Recording recording_;
  GraspStatistics stats_;
  bool stopAtSlip_ = false;
  int droppedFinger_ = -1;  // the finger whose friction cone first could not carry its weight share
  std::atomic<bool> stopRequested_{false};

  bool macroStep(double h);
  void placeFingers(double t, double h);
  void computeForces(double t, double h);
  void measurePenetration(double t);
  void record(bool frameToo);
  bool checkState();
  std::vector<Vec2> boundaryNow() const;
};

/// The smallest grip force per finger (N) with which the run keeps hold (no finger slips until the end of
/// lower), by bisection over runs between lo and hi until hi - lo < tolerance. Returns hi (which holds).
/// Throws std::runtime_error when hi itself slips or lo holds.
double minimumHoldingGripForce(const Scenario& scenario, double lo, double hi, double tolerance = 1e-3);

}  // namespace rheo
