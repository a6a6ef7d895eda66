#pragma once
// The one object a front end talks to. It owns the constant model built from a scenario (mesh,
// plant and controller parameters, arms, planned targets) and the evolving state, and advances the
// state with the adaptive implicit integrator, recording as it goes.
//
// Threading rule: a Simulation is not thread-safe. One thread at a time calls its methods; the GUI's
// worker owns it during a run and hands out copies of snapshot() and recording samples.
#include "core/mesh.h"
#include "core/recording.h"
#include "core/scenario.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace rheo {

enum class RunStatus { Ready, Running, Finished, Diverged, Error };
std::string toString(RunStatus status);  // "ready", "running", "ok", "diverged", "error"

/// A contact: one actuation point, a boundary node held by one arm.
struct Contact {
  int node = 0;           // index into Mesh::nodes
  double angleDeg = 0.0;  // deg, initial polar angle about the object's centroid
  Vec2 initial;           // m, initial position
  Vec2 target;            // m, planned position on the desired curve
  double sigma = 0.0;     // planned curve parameter on the desired curve
  Vec2 base;              // m, arm base
  bool reachable = true;  // the target is inside the arm's workspace
};

/// The pick-and-place work cell for drawing: tray walls, path, finger size (empty for shaping).
struct WorkCellGeometry {
  std::vector<std::array<Vec2, 4>> walls;          // m, corners of each tray wall, counter-clockwise
  std::vector<Vec2> path;                          // m, the gripper centre's path
  double fingertipRadius = 0.0;                    // m
  Vec2 pick = Vec2::Zero(), place = Vec2::Zero();  // m
};

/// Run: every problem throws. Batch: as Run, but no frames are recorded, for a front end that keeps
/// only the time series (the command-line runner writes no frames; a Set 1 run spends more on its
/// 1 201 frames than on its 6 001 samples). Preview (editors): an unreachable target is only marked
/// (Contact::reachable = false) so it can be drawn, and advanceTo() refuses to run.
enum class SetupMode { Run, Batch, Preview };

/// The engine's shortcuts turned off, for comparisons (tests): the results agree with the defaults to
/// rounding (DESIGN.md, steps 4 and "The Newton solve").
struct EngineChecks {
  bool exactSamples = false;  // every sample evaluated exactly: no fits of long steps (core/step_fit.h)
  bool wholeNewton = false;   // KLU on the whole Newton system instead of the reduced one
  bool directK = false;       // the reduced system by LU on every mesh, not by multigrid on large ones
};

/// The current state in a form for drawing and checking.
struct Snapshot {
  double t = 0.0;                           // s
  std::vector<Vec2> nodes;                  // m
  std::vector<Vec2> velocities;             // m/s
  std::vector<double> tension;              // N per element
  std::vector<Vec2> contactForce;           // N, exerted on the object by each contact
  std::vector<Eigen::Vector2d> armAngles;   // rad per arm
  std::vector<Eigen::Vector2d> armTorques;  // N m per arm
  std::vector<FingerSample> fingers;        // pick and place only
};

/// What a run is, behind Simulation: shaping by arms (core/simulation.cpp) or pick and place by a
/// three-finger gripper (core/pick_and_place.cpp). Simulation forwards every call.
class Engine {
public:
  virtual ~Engine() = default;
  virtual const Scenario& scenario() const = 0;
  virtual const Mesh& mesh() const = 0;
  virtual const std::vector<Contact>& contacts() const = 0;
  virtual double desiredArea() const = 0;
  virtual const std::vector<Vec2>& desiredPolygon() const = 0;
  virtual double time() const = 0;
  virtual RunStatus status() const = 0;
  virtual const std::string& message() const = 0;
  virtual long steps() const = 0;
  virtual long rhsEvaluations() const = 0;
  virtual long jacobianEvaluations() const = 0;
  virtual std::string integratorStatistics() const = 0;
  virtual RunStatus advanceTo(double t) = 0;
  virtual void requestStop() = 0;
  virtual Snapshot snapshot() const = 0;
  virtual const Recording& recording() const = 0;
  virtual const WorkCellGeometry* workCell() const { return nullptr; }
};

std::unique_ptr<Engine> makeShapingEngine(const Scenario& scenario, SetupMode mode,
                                          const EngineChecks& checks = {});
/// Defined in core/pick_and_place.cpp.
std::unique_ptr<Engine> makePickAndPlaceEngine(const Scenario& scenario, SetupMode mode,
                                               const EngineChecks& checks = {});

class Simulation {
public:
  /// Builds mesh, arms and plan. Throws ScenarioError naming the field (or the arm) at fault:
  /// unmeshable shape, actuator count larger than the boundary, unreachable target, singular arm.
  explicit Simulation(const Scenario& scenario, SetupMode mode = SetupMode::Run,
                      const EngineChecks& checks = {});
  /// Around an engine made elsewhere (a recorded run brought back: core/recorded_run.h).
  explicit Simulation(std::unique_ptr<Engine> engine);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const Scenario& scenario() const;
  const Mesh& mesh() const;
  const std::vector<Contact>& contacts() const;
  /// Area of the desired curve, m^2.
  double desiredArea() const;
  /// Dense polygon of the desired curve, m (for drawing and the boundary error).
  const std::vector<Vec2>& desiredPolygon() const;

  double time() const;
  RunStatus status() const;
  /// Why the run stopped (diverged / error), empty otherwise.
  const std::string& message() const;
  /// Integrator steps taken so far.
  long steps() const;

  /// Advances to min(t, tEnd), recording samples and frames on the way. Returns the status.
  /// A non-finite or exploding state stops the run with Diverged; what was recorded is kept.
  RunStatus advanceTo(double t);
  /// Asks a running advanceTo() (on another thread) to return at its next sample; safe from any thread.
  void requestStop();
  /// Integrator statistics: right-hand-side and Jacobian evaluations so far.
  long rhsEvaluations() const;
  long jacobianEvaluations() const;
  /// The integrator's counters as one line of text.
  std::string integratorStatistics() const;
  /// Runs to the scenario's end time.
  RunStatus run() { return advanceTo(scenario().integrator.tEnd); }

  Snapshot snapshot() const;
  const Recording& recording() const;
  /// The work cell of a pick-and-place run, nullptr for shaping.
  const WorkCellGeometry* workCell() const { return engine_->workCell(); }

private:
  std::unique_ptr<Engine> engine_;
};

/// A Simulation of a scenario edited in memory (the GUI), checked against the file format's limits
/// (checkScenario): before the setup, so that absurd sizes stop there, or, when the mesh is a file, after
/// it with the mesh the setup read, so that the file is read once. Throws ScenarioError.
std::shared_ptr<Simulation> makeCheckedSimulation(const Scenario& scenario, SetupMode mode = SetupMode::Run);

}  // namespace rheo
