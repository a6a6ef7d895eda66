#pragma once
// A scenario: everything needed to set up one run, as stored in a versioned JSON file
// (docs/scenario-format.md). In-class defaults are the paper's values (Section 5), so a
// default-constructed Scenario is the paper's Set 1 circle-to-ellipse task with 36 actuators.
#include "core/arm.h"
#include "core/material.h"
#include "core/planner.h"
#include "core/shape.h"

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rheo {

inline constexpr int kScenarioFormatVersion = 1;

struct Mesh;

enum class ScenarioType { Shaping, PickAndPlace };

/// How the object's mass points are laid out inside its initial shape.
struct MeshSpec {
  /// Nodes on the boundary, equidistant in arc length. 72 puts 12, 18, 24 and 36 equidistant
  /// actuation points on nodes.
  int boundaryNodes = 72;
  /// Interior rings (scaled copies of the boundary, innermost first), node count of each; a
  /// centre node is always added. Paper default 1 + 6 + 12 + 18 + 36 + 72 = 145 nodes.
  std::vector<int> ringNodes = {6, 12, 18, 36};
  /// If not empty: a JSON mesh file {"nodes", "elements", "boundary"} used instead (relative
  /// paths are taken from the scenario file's folder).
  std::string file;
};

/// The manipulators: one 2-link arm per actuation point, its tip rigidly attached to a boundary node.
struct ActuatorSpec {
  int count = 36;              // number of actuation points = manipulators
  double firstAngleDeg = 0.0;  // deg, polar angle (about the centroid) of the first point
  std::vector<int>
      nodes;  // optional: positions in Mesh::boundary (0 = the node at sigma = 0), overrides count/angle
  ArmParameters arm;         // every arm's links
  double baseRadius = 0.12;  // m, bases on this circle about the centroid, radially outside
  std::vector<Vec2> bases;   // optional: explicit base positions, m, one per actuator
  int elbowSign = +1;        // elbow branch of every arm (+1 or -1)
};

/// The robust loop's bound on the node mass error stays below this (exclusive). Its eq. 35 needs
/// 1 - delta2 > 0, with delta2 = eps_m m_hat / (lambda_min(Lambda) + (1 - eps_m) m_hat)
/// (core/coupled_dynamics.cpp): below 0.5 that holds whatever the arm; from 0.5 a light arm makes rho
/// change sign and the run diverge.
constexpr double kMaxMassUncertainty = 0.5;

/// The robust outer loop of the appendix (eq. 21-36). Per contact, independent of the others.
struct RobustSpec {
  bool enabled = false;
  double qPosition = 500.0;         // 1/s^2, Q_s weight on the position error (same scale as Kp)
  double qVelocity = 1.0;           // dimensionless, Q_s weight on the velocity error
  double lambda = 1e-4;             // m^2/s^2 (units of rho |w|), smoothing of eq. 33, > 0
  double massUncertainty = 0.3;     // relative bound on the node mass error, < kMaxMassUncertainty
  double tensionUncertainty = 1.0;  // relative bound on each element's tension error
  double disturbanceFloor = 1.0;    // m/s^2, part of the disturbance bound delta3 that never decays: the
                                    // plant's internal state drifts away from the controller's estimate,
                                    // so a bound made only of model terms vanishes as they relax
};

struct ControllerSpec {
  double kp = 500.0;  // 1/s^2, position gain, Kp = kp I
  double kd = 50.0;   // 1/s, velocity gain, Kd = kd I
  RobustSpec robust;
};

struct IntegratorSpec {
  double tEnd = 60.0;            // s, end of the run
  double samplePeriod = 0.01;    // s, recording period of the time series
  double framePeriod = 0.05;     // s, recording period of whole-mesh frames (replay)
  double relTol = 1e-5;          // relative tolerance of the adaptive BDF integrator (DESIGN.md,
                                 // "Integrator choice": why not looser)
  double absTolPosition = 1e-8;  // m, absolute tolerance on positions (velocities: this per second)
  double maxStep = 2.0;          // s, largest step the integrator may take (DESIGN.md: why 2 s)
};

/// One tray wall: an axis-aligned rectangle, m (a static Box2D polygon).
struct TrayWall {
  Vec2 lower = Vec2::Zero();  // m, corner with the smallest x and y
  Vec2 upper = Vec2::Zero();  // m, corner with the largest x and y
  bool operator==(const TrayWall&) const = default;
};

/// The paper's tray: four 10 mm walls, inner half-width 75 mm, around the default place pose (0.3, 0) m.
inline std::vector<TrayWall> defaultTrayWalls() {
  return {{Vec2(0.215, -0.085), Vec2(0.225, 0.085)},
          {Vec2(0.375, -0.085), Vec2(0.385, 0.085)},
          {Vec2(0.225, -0.085), Vec2(0.375, -0.075)},
          {Vec2(0.225, 0.075), Vec2(0.375, 0.085)}};
}

/// How a fingertip holds the dough. Friction: it only pushes, and mu N at each pad carries the weight
/// (slip when it cannot). Attached: needle or suction pads, the paper's "firmly attached" end effectors
/// (Section 3): they push and pull, and the attachment carries the weight, so nothing slips.
enum class PadType { Friction, Attached };

/// Three-finger gripper pick-and-place (paper Set 2); filled only for ScenarioType::PickAndPlace.
/// Phases in this order, each lasting its time: approach (the open hand descends over the object), close
/// (fingers move in until they touch), squeeze (grip force ramps to grip_force_N), lift (the weight passes
/// from the table to the fingertips), carry (the hand follows pick -> waypoints -> place, lifted above the
/// tray walls), lower (the weight goes back to the table), open (grip released, fingers open); then rest.
struct GripperSpec {
  PadType pad = PadType::Friction;
  double frictionCoefficient = 1.6;     // mu between fingertip and dough
  double gripForce = 1.78;              // N per finger, f_n = M g / (3 mu)
  double gravity = 9.81;                // m/s^2, normal to the plane
  double fingertipRadius = 0.008;       // m
  bool shapeControl = false;            // servo the contacts to the original shape during transport
  Vec2 pickPosition = Vec2(0.0, 0.0);   // m
  Vec2 placePosition = Vec2(0.3, 0.0);  // m
  double duration = 10.0;               // s
  double openRadius = 0.06;             // m, fingertip centre to hand centre when open
  std::vector<Vec2> waypoints;          // m, hand path between pick and place (straight line when empty)
  double approachTime = 0.5, closeTime = 1.0, squeezeTime = 1.0, liftTime = 1.0;  // s
  double carryTime = 4.0, lowerTime = 1.0, openTime = 1.0;                        // s
  std::vector<TrayWall> walls = defaultTrayWalls();
  double penetrationTolerance = 1e-4;  // m, largest overlap allowed between finger and dough or wall
  double shapeKp = 2000.0;             // N/m, shape servo gain on the contact point error (shape control on)
  double shapeKd = 200.0;              // N s/m, shape servo damping
  double stickStiffness = 2000.0;      // N/m, tangential stiffness of a sticking fingertip
  double macroStep = 1e-3;             // s, co-simulation step between contact geometry and the dough
};

struct Scenario {
  std::string name = "Circle to ellipse, 36 actuators";
  ScenarioType type = ScenarioType::Shaping;
  ShapeSpec initialShape = paperCircle();
  MeshSpec mesh;
  Material plant;  // the TRUE parameters, integrated by the plant
  Material model;  // what the controller believes (Task 2: differs from plant)
  ShapeSpec target = paperEllipse();
  ActuatorSpec actuators;
  ControllerSpec controller;
  PlannerOptions planner;
  IntegratorSpec integrator;
  GripperSpec gripper;
};

// Limits that scenario files and mesh files share (docs/scenario-format.md, "Limits").
constexpr long long kMaxMeshNodes = 200000;  // nodes in a mesh, generated or from a file
// kMaxSceneCoordinate (m, |x| and |y| of any place in a scenario or mesh file) is in core/shape.h.
constexpr double kMaxAngleDeg = 3600.0;  // deg, |rotation_deg| and |first_angle_deg|: ten turns

/// A scenario that cannot be used. field() is the JSON path of the culprit, e.g. "material.plant.k1_N_per_m".
class ScenarioError : public std::runtime_error {
public:
  ScenarioError(std::string field, const std::string& message)
      : std::runtime_error(field.empty() ? message : field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

private:
  std::string field_;
};

/// An arm that cannot reach its attachment point or its target, or is singular there: the file is well
/// formed but the run cannot be done (rheoshape-cli exits 1 for it, as for a run that fails).
class UnreachableError : public ScenarioError {
public:
  using ScenarioError::ScenarioError;
};

/// Parses and checks a scenario document. baseDir resolves relative file names. Throws ScenarioError.
Scenario parseScenario(const std::string& jsonText, const std::string& baseDir = ".");
/// Reads and parses a scenario file. Throws ScenarioError (field "file" when it cannot be read).
Scenario loadScenario(const std::string& path);
/// Checks a scenario's values against the documented limits, as reading a file does: for scenarios
/// edited in memory (the GUI), which must stay savable and runnable. mesh: the scenario's mesh when the
/// caller has it (a mesh file is not read again). Throws ScenarioError naming the field.
void checkScenario(const Scenario& scenario, const Mesh* mesh = nullptr);
/// Checks one shape as a scenario's `path` ("target", "object.shape"): its parameters, the scene's limits,
/// a curve that does not cross itself and encloses an area. Throws ScenarioError naming the field.
void checkShape(const ShapeSpec& spec, const std::string& path);
/// Replaces the end time (s), as rheoshape-cli's --t-end does, and checks the integrator's fields again:
/// the limits on samples, frames and steps depend on it. Throws ScenarioError naming the field.
void setEndTime(Scenario& scenario, double tEnd);
/// When a run of the scenario ends, s: t_end_s, or a pick and place's operation when that ends sooner.
inline double runEnd(const Scenario& s) {
  return s.type == ScenarioType::PickAndPlace ? std::min(s.integrator.tEnd, s.gripper.duration)
                                              : s.integrator.tEnd;
}
/// Writes the scenario as JSON text (every field, so the file documents itself).
std::string scenarioToJson(const Scenario& scenario);
/// Writes atomically (temporary file in the same folder, then rename). Throws std::runtime_error.
void saveScenario(const Scenario& scenario, const std::string& path);

/// Writes text to path atomically: the old file stays intact if anything fails. Throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& text);
/// The same for text made in pieces: produce(write) calls write(piece) for each piece, in order, so that
/// a large file need not be held in memory at once.
using TextSink = std::function<void(std::string_view)>;
void writeFileAtomically(const std::string& path, const std::function<void(const TextSink&)>& produce);

}  // namespace rheo
