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

#include <memory>
#include <string>
#include <vector>

namespace rheo {

enum class RunStatus { Ready, Running, Finished, Diverged, Error };
std::string toString(RunStatus status);  // "ready", "running", "ok", "diverged", "error"

/// A contact: one actuation point, a boundary node held by one arm.
struct Contact {
  int node = 0;               // index into Mesh::nodes
  double angleDeg = 0.0;      // deg, initial polar angle about the object's centroid
  Vec2 initial;               // m, initial position
  Vec2 target;                // m, planned position on the desired curve
  double sigma = 0.0;         // planned curve parameter on the desired curve
  Vec2 base;                  // m, arm base
  bool reachable = true;      // the target is inside the arm's workspace
};

/// The current state in a form for drawing and checking.
struct Snapshot {
  double t = 0.0;                         // s
  std::vector<Vec2> nodes;                // m
  std::vector<Vec2> velocities;           // m/s
  std::vector<double> tension;            // N per element
  std::vector<Vec2> contactForce;         // N, exerted on the object by each contact
  std::vector<Eigen::Vector2d> armAngles; // rad per arm
  std::vector<Eigen::Vector2d> armTorques;// N m per arm
};

class SimulationEngine;  // the integrator and dynamics, core/simulation.cpp

/// Run: every problem throws. Preview (editors): an unreachable target is only marked
/// (Contact::reachable = false) so it can be drawn, and advanceTo() refuses to run.
enum class SetupMode { Run, Preview };

class Simulation {
public:
  /// Builds mesh, arms and plan. Throws ScenarioError naming the field (or the arm) at fault:
  /// unmeshable shape, actuator count larger than the boundary, unreachable target, singular arm.
  explicit Simulation(const Scenario& scenario, SetupMode mode = SetupMode::Run);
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

private:
  std::unique_ptr<SimulationEngine> engine_;
};

}  // namespace rheo
