#include "core/simulation.h"

#include "core/coupled_dynamics.h"
#include "core/format_number.h"
#include "core/reduced_newton_solver.h"
#include "core/shaping_recorder.h"
#include "core/stiff_integrator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace rheo {

std::string toString(RunStatus status) {
  switch (status) {
    case RunStatus::Ready: return "ready";
    case RunStatus::Running: return "running";
    case RunStatus::Finished: return "ok";
    case RunStatus::Diverged: return "diverged";
    case RunStatus::Error: return "error";
  }
  return "error";
}

namespace {

constexpr int kDesiredPolygonPoints = 4096;  // chord error < 2e-8 m on the paper's shapes

std::string armName(int c, const Contact& contact) {
  // The angle to a thousandth of a degree: an atan2 of a node on the x axis gives 7e-16 deg, not 0.
  const double angle = std::round(contact.angleDeg * 1e3) * 1e-3;
  return "arm " + std::to_string(c) + " (contact at " + formatNumber(angle == 0.0 ? 0.0 : angle, 4) + " deg)";
}

}  // namespace

class ShapingEngine final : public Engine {
public:
  ShapingEngine(const Scenario& scenario, SetupMode mode, const EngineChecks& checks);

  const Scenario& scenario() const override { return scenario_; }
  const Mesh& mesh() const override { return mesh_; }
  const std::vector<Contact>& contacts() const override { return contacts_; }
  double desiredArea() const override { return desiredArea_; }
  const std::vector<Vec2>& desiredPolygon() const override { return desiredPolygon_; }
  double time() const override { return t_; }
  RunStatus status() const override { return status_; }
  const std::string& message() const override { return message_; }
  long steps() const override { return integrator->steps(); }
  long rhsEvaluations() const override { return integrator->rhsEvaluations(); }
  long jacobianEvaluations() const override { return integrator->jacobianEvaluations(); }
  std::string integratorStatistics() const override { return integrator->statistics(); }
  RunStatus advanceTo(double t) override;
  void requestStop() override { stopRequested = true; }
  Snapshot snapshot() const override;
  const Recording& recording() const override { return recording_; }

private:
  Scenario scenario_;
  Mesh mesh_;
  std::vector<Contact> contacts_;
  std::unique_ptr<ClosedCurve> desired;
  std::vector<Vec2> desiredPolygon_;
  double desiredArea_ = 0.0;
  std::unique_ptr<CoupledDynamics> dynamics;
  std::unique_ptr<StiffIntegrator> integrator;
  RunStatus status_ = RunStatus::Ready;
  std::string message_;
  Recording recording_;
  long sampleIndex = 0;
  long frameIndex = 0;
  bool recordFrames = true;  // not in SetupMode::Batch
  std::atomic<bool> stopRequested{false};
  double objectSize = 0.0;  // m, largest extent of the initial mesh
  double t_ = 0.0;          // s, the last sample time (the integrator's steps run ahead of it)

  // The samples are recorded step by step: the sample times a step covers are collected while the
  // integrator is at that step, and recorded from its polynomial before the next step (or when
  // advanceTo returns). The recorder forms its per-step polynomials once for all of them.
  std::unique_ptr<ShapingRecorder> recorder;
  StiffIntegrator::LocalPolynomial polynomial;
  bool polynomialCurrent = false;                         // polynomial belongs to the integrator's last step
  std::vector<ShapingRecorder::SampleTime> pendingTimes;  // in the last step, not recorded yet

  /// Adds sample time t (and a frame) to the integrator's last step; false when its polynomial is missing.
  bool queueSample(double t, bool frameToo);
  /// Records the pending sample times.
  void recordPending();
  bool checkState();
  RunStatus advanceSteps(double t);  // advanceTo() but for the recording's last samples
};

ShapingEngine::ShapingEngine(const Scenario& sc, SetupMode mode, const EngineChecks& checks)
    : scenario_(sc), recordFrames(mode != SetupMode::Batch) {
  std::unique_ptr<ClosedCurve> initial;
  try {
    initial = makeCurve(scenario_.initialShape);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("object.shape", e.what());
  }
  try {
    desired = makeCurve(scenario_.target);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("target", e.what());
  }
  if (desired->selfIntersects()) throw ScenarioError("target", "the desired curve crosses itself");
  if (!(desired->area() > 0.0)) throw ScenarioError("target", "the desired curve encloses no area");

  mesh_ = scenario_.mesh.file.empty() ? generateMesh(*initial, scenario_.mesh)
                                      : loadMeshFile(scenario_.mesh.file);
  const int nb = static_cast<int>(mesh_.boundary.size());
  desiredPolygon_ = desired->sample(kDesiredPolygonPoints);
  desiredArea_ = desired->area();

  // Centroid and size of the object at rest.
  Vec2 c0 = Vec2::Zero();
  for (const Vec2& p : mesh_.nodes) c0 += p;
  c0 /= mesh_.nodeCount();
  for (const Vec2& p : mesh_.nodes) objectSize = std::max(objectSize, 2.0 * (p - c0).norm());

  // Actuation points on boundary nodes.
  const ActuatorSpec& act = scenario_.actuators;
  std::vector<int> positions = act.nodes;
  if (positions.empty()) {
    if (act.count < 1) throw ScenarioError("actuators.count", "needs at least one actuator");
    if (act.count > nb)
      throw ScenarioError("actuators.count", std::to_string(act.count) + " actuators but the boundary has " +
                                                 std::to_string(nb) + " nodes");
    const double firstAngle = act.firstAngleDeg * M_PI / 180.0;
    int first = 0;
    double bestGap = 1e300;
    for (int b = 0; b < nb; ++b) {
      const Vec2 r = mesh_.nodes[mesh_.boundary[b]] - c0;
      const double gap = std::abs(std::remainder(std::atan2(r.y(), r.x()) - firstAngle, 2 * M_PI));
      if (gap < bestGap - 1e-12) bestGap = gap, first = b;
    }
    for (int k = 0; k < act.count; ++k)
      positions.push_back((first + static_cast<int>(std::lround(static_cast<double>(k) * nb / act.count))) %
                          nb);
  }
  std::vector<bool> used(nb, false);
  for (size_t k = 0; k < positions.size(); ++k) {
    const std::string field = "actuators.nodes[" + std::to_string(k) + "]";
    if (positions[k] < 0 || positions[k] >= nb)
      throw ScenarioError(field, "boundary position " + std::to_string(positions[k]) +
                                     " out of range (boundary has " + std::to_string(nb) + " nodes)");
    if (used[positions[k]]) throw ScenarioError(field, "two actuators on the same boundary node");
    used[positions[k]] = true;
  }
  if (!act.bases.empty() && act.bases.size() != positions.size())
    throw ScenarioError("actuators.bases", std::to_string(act.bases.size()) + " bases for " +
                                               std::to_string(positions.size()) + " actuators");

  std::vector<Vec2> initialPoints;
  initialPoints.reserve(positions.size());
  for (int b : positions) initialPoints.push_back(mesh_.nodes[mesh_.boundary[b]]);
  const PlanResult plan = planTargets(initialPoints, *desired, scenario_.planner);

  DynamicsModel model;
  for (size_t c = 0; c < positions.size(); ++c) {
    Contact contact;
    contact.node = mesh_.boundary[positions[c]];
    contact.initial = initialPoints[c];
    const Vec2 r = contact.initial - c0;
    contact.angleDeg = std::atan2(r.y(), r.x()) * 180.0 / M_PI;
    if (contact.angleDeg < 0) contact.angleDeg += 360.0;
    contact.target = plan.targets[c];
    contact.sigma = plan.sigma[c];
    contact.base = act.bases.empty() ? Vec2(c0 + act.baseRadius * r.normalized()) : act.bases[c];
    std::unique_ptr<TwoLinkArm> arm;
    try {
      arm = std::make_unique<TwoLinkArm>(act.arm, contact.base, act.elbowSign);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError("actuators.arm", e.what());
    }
    const auto qInitial = arm->inverseKinematics(contact.initial);
    if (!qInitial)
      throw UnreachableError("actuators",
                             armName(static_cast<int>(c), contact) + " cannot reach its attachment point: " +
                                 formatNumber((contact.initial - contact.base).norm(), 4) +
                                 " m from its base, reach " + formatNumber(arm->reach(), 4) + " m");
    if (arm->manipulability(*qInitial) < 1e-3)
      throw UnreachableError("actuators",
                             armName(static_cast<int>(c), contact) + " is singular at its attachment point");
    const auto qTarget = arm->inverseKinematics(contact.target);
    contact.reachable = qTarget && arm->manipulability(*qTarget) >= 1e-3;
    if (!contact.reachable && mode != SetupMode::Preview)
      throw UnreachableError(
          "actuators", armName(static_cast<int>(c), contact) + " cannot reach its target (" +
                           formatNumber(contact.target.x(), 4) + ", " + formatNumber(contact.target.y(), 4) +
                           ") m: " + formatNumber((contact.target - contact.base).norm(), 4) +
                           " m from its base, reach " + formatNumber(arm->reach(), 4) + " m" +
                           (qTarget ? " (singular there)" : ""));
    model.arms.push_back(*arm);
    HeldNode h;
    h.node = contact.node;
    h.target = contact.target;
    model.held.push_back(h);
    contacts_.push_back(contact);
  }
  model.mesh = mesh_;
  model.plant = scenario_.plant;
  model.model = scenario_.model;
  model.kp = scenario_.controller.kp;
  model.kd = scenario_.controller.kd;
  model.robust = scenario_.controller.robust;
  dynamics = std::make_unique<CoupledDynamics>(std::move(model));

  for (const Contact& c : contacts_)
    if (!c.reachable) {
      status_ = RunStatus::Error;
      message_ = "a target is out of reach; the run cannot start";
    }

  const IntegratorSpec& is = scenario_.integrator;
  StiffIntegrator::Options options;
  options.relTol = is.relTol;
  options.maxStep = is.maxStep;
  options.secondOrderSize = checks.wholeNewton ? 0 : 2 * mesh_.nodeCount();  // reduced: 2N unknowns
  options.multigridFromUnknowns = checks.directK ? 0 : ReducedNewtonSolver::kMultigridFromUnknowns;
  // One absolute tolerance for the whole state: positions and internal states in m, velocities in m/s
  // (the same number per second, docs/scenario-format.md).
  options.absTol = Eigen::VectorXd::Constant(dynamics->size(), is.absTolPosition);
  const CoupledDynamics* dyn = dynamics.get();
  integrator = std::make_unique<StiffIntegrator>(
      dynamics->restState(), 0.0, [dyn](double, const double* y, double* yd) { return dyn->rhs(y, yd); },
      [dyn](double, const double* y, SparseMatrix& J) { return dyn->jacobian(y, J); }, options);
  // The whole run's samples and frames at once (capped for very long runs): growing them by doubling
  // copies and re-faults megabytes, and page faults are slow on virtual machines.
  const auto expected = [&is](double period) {
    return static_cast<size_t>(std::min(1e6, std::ceil(is.tEnd / period) + 2.0));
  };
  if (mode != SetupMode::Preview) {  // a preview is never advanced
    recording_.samples.reserve(expected(is.samplePeriod));
    if (recordFrames) recording_.frames.reserve(expected(is.framePeriod));
  }
  recorder = std::make_unique<ShapingRecorder>(mesh_, contacts_, *dynamics, desiredPolygon_, desiredArea_,
                                               scenario_.plant.nodeMass, is.samplePeriod, recording_,
                                               !checks.exactSamples);
  polynomial.components = recorder->components();
  // Before the first step the polynomial does not exist: the rest state and f(y) give the sample.
  const Eigen::VectorXd rest = dynamics->restState();
  Eigen::VectorXd ydot(dynamics->size());
  dynamics->rhs(rest.data(), ydot.data());
  recorder->recordRest(rest, ydot, recordFrames);
}

bool ShapingEngine::queueSample(double t, bool frameToo) {
  if (!polynomialCurrent) {
    if (!integrator->localPolynomial(polynomial)) return false;
    polynomialCurrent = true;
  }
  pendingTimes.push_back({t, frameToo});
  return true;
}

void ShapingEngine::recordPending() {
  if (pendingTimes.empty()) return;
  const std::vector<ShapingRecorder::SampleTime> times =
      std::exchange(pendingTimes, {});  // once, even if it throws
  recorder->recordStep(polynomial, times);
}

bool ShapingEngine::checkState() {
  const Eigen::VectorXd& y = integrator->state();
  if (!y.allFinite()) {
    status_ = RunStatus::Diverged;
    message_ = "the state became non-finite at t = " + formatNumber(integrator->time(), 6) + " s";
    return false;
  }
  for (int n = 0; n < mesh_.nodeCount(); ++n) {
    const double moved = (y.segment<2>(2 * n) - mesh_.nodes[n]).norm();
    if (moved > 10.0 * objectSize) {
      status_ = RunStatus::Diverged;
      message_ = "the object exploded at t = " + formatNumber(integrator->time(), 6) + " s: node " +
                 std::to_string(n) + " moved " + formatNumber(moved, 4) + " m";
      return false;
    }
  }
  return true;
}

RunStatus ShapingEngine::advanceTo(double tRequested) {
  const RunStatus status = advanceSteps(tRequested);
  recordPending();  // the recording is complete whenever advanceTo returns, also on failure
  return status;
}

RunStatus ShapingEngine::advanceSteps(double tRequested) {
  if (status_ == RunStatus::Error || status_ == RunStatus::Diverged || status_ == RunStatus::Finished)
    return status_;
  const IntegratorSpec& is = scenario_.integrator;
  const double tEnd = std::min(tRequested, is.tEnd);
  status_ = RunStatus::Running;
  stopRequested = false;
  const double last = is.tEnd - 1e-6 * is.samplePeriod;  // a sample from here on is the run's last
  while (!stopRequested && t_ < last) {
    double tSample = static_cast<double>(sampleIndex + 1) * is.samplePeriod;
    // When t_end is not a whole number of periods, the last sample is at t_end, less than a period
    // after the one before.
    if (tSample > is.tEnd + 1e-12 * is.tEnd) tSample = is.tEnd;
    if (tSample > tEnd + 1e-12 * is.tEnd) break;
    tSample = std::min(tSample, is.tEnd);
    // Step until the last step covers the sample time; every step's state is checked.
    while (integrator->time() < tSample) {
      recordPending();
      polynomialCurrent = false;
      if (!integrator->step(is.tEnd)) {
        const int arm = dynamics->lastFailedContact();
        const std::string when = formatNumber(integrator->time(), 6);
        if (arm >= 0 && integrator->error().find("recoverable") != std::string::npos) {
          status_ = RunStatus::Error;
          message_ = armName(arm, contacts_[arm]) + " could not follow its node at t = " + when +
                     " s (out of reach or singular): " + integrator->error();
        } else {
          status_ = RunStatus::Diverged;
          message_ = "the integrator failed at t = " + when + " s: " + integrator->error();
        }
        return status_;
      }
      if (!checkState()) return status_;
    }
    ++sampleIndex;
    t_ = tSample;
    const double nextFrame = static_cast<double>(frameIndex + 1) * is.framePeriod;
    // The last sample is a frame too, so that a replay ends where the run did.
    const bool frame = recordFrames && (t_ >= nextFrame - 1e-9 * is.samplePeriod || t_ >= last);
    if (frame) ++frameIndex;
    if (!queueSample(t_, frame)) {
      status_ = RunStatus::Diverged;
      message_ = "the integrator could not interpolate its last step at t = " + formatNumber(t_, 6) + " s";
      return status_;
    }
  }
  if (t_ >= last)
    status_ = RunStatus::Finished;
  else
    status_ = RunStatus::Ready;
  return status_;
}

std::unique_ptr<Engine> makeShapingEngine(const Scenario& scenario, SetupMode mode,
                                          const EngineChecks& checks) {
  return std::make_unique<ShapingEngine>(scenario, mode, checks);
}

Simulation::Simulation(const Scenario& scenario, SetupMode mode, const EngineChecks& checks)
    : engine_(scenario.type == ScenarioType::PickAndPlace ? makePickAndPlaceEngine(scenario, mode, checks)
                                                          : makeShapingEngine(scenario, mode, checks)) {}
Simulation::Simulation(std::unique_ptr<Engine> engine) : engine_(std::move(engine)) {}

std::shared_ptr<Simulation> makeCheckedSimulation(const Scenario& scenario, SetupMode mode) {
  const bool meshFile = !scenario.mesh.file.empty();
  if (!meshFile) checkScenario(scenario);
  auto simulation = std::make_shared<Simulation>(scenario, mode);
  if (meshFile) checkScenario(scenario, &simulation->mesh());
  return simulation;
}
Simulation::~Simulation() = default;
const Scenario& Simulation::scenario() const { return engine_->scenario(); }
const Mesh& Simulation::mesh() const { return engine_->mesh(); }
const std::vector<Contact>& Simulation::contacts() const { return engine_->contacts(); }
double Simulation::desiredArea() const { return engine_->desiredArea(); }
const std::vector<Vec2>& Simulation::desiredPolygon() const { return engine_->desiredPolygon(); }
double Simulation::time() const { return engine_->time(); }
RunStatus Simulation::status() const { return engine_->status(); }
const std::string& Simulation::message() const { return engine_->message(); }
long Simulation::steps() const { return engine_->steps(); }
long Simulation::rhsEvaluations() const { return engine_->rhsEvaluations(); }
long Simulation::jacobianEvaluations() const { return engine_->jacobianEvaluations(); }
std::string Simulation::integratorStatistics() const { return engine_->integratorStatistics(); }
RunStatus Simulation::advanceTo(double t) { return engine_->advanceTo(t); }
void Simulation::requestStop() { engine_->requestStop(); }
const Recording& Simulation::recording() const { return engine_->recording(); }
Snapshot Simulation::snapshot() const { return engine_->snapshot(); }

Snapshot ShapingEngine::snapshot() const {
  const ShapingEngine& e = *this;
  Eigen::VectorXd y = integrator->state();
  // The steps run ahead of the last sample: the state there from the last step's polynomial when the
  // last sample took it, else from the integrator.
  if (polynomialCurrent) {
    Eigen::VectorXd values(polynomial.c.rows());
    polynomial.values(t_, static_cast<int>(values.size()), values.data());
    for (size_t r = 0; r < polynomial.components.size(); ++r)
      y[polynomial.components[r]] = values[static_cast<Eigen::Index>(r)];
  } else if (integrator->steps() > 0) {
    integrator->interpolate(t_, y);
  }
  Snapshot s;
  s.t = e.time();
  const int N = e.mesh_.nodeCount();
  for (int n = 0; n < N; ++n) {
    s.nodes.push_back(y.segment<2>(2 * n));
    s.velocities.push_back(y.segment<2>(2 * N + 2 * n));
  }
  s.tension = e.dynamics->tensions(y.data());
  std::vector<ContactReading> readings;
  e.dynamics->contactReadings(y.data(), readings);
  for (const ContactReading& r : readings) {
    s.contactForce.push_back(r.force);
    s.armAngles.push_back(r.q);
    s.armTorques.push_back(r.torque);
  }
  return s;
}

}  // namespace rheo
