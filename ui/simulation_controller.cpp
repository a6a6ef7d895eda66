#include "ui/simulation_controller.h"

#include "ui/simulation_worker.h"

#include <limits>

namespace rheo::ui {

SimulationController::SimulationController(QObject* parent) : QObject(parent) {
  qRegisterMetaType<RunProgressPtr>();
  worker_ = new SimulationWorker(simulationMutex_, simulation_, latestGeneration_);
  worker_->moveToThread(&thread_);
  connect(worker_, &SimulationWorker::progress, this, &SimulationController::onProgress);
  connect(worker_, &SimulationWorker::loadFailed, this, &SimulationController::onLoadFailed);
  thread_.setObjectName(QStringLiteral("rheoshape-simulation"));
  thread_.start();
}

SimulationController::~SimulationController() {
  // Stop the worker's timer in its own thread (waits for a slice in progress), then end the thread.
  QMetaObject::invokeMethod(
      worker_, [w = worker_] { w->shutdown(); }, Qt::BlockingQueuedConnection);
  thread_.quit();
  thread_.wait();
  delete worker_;
}

void SimulationController::load(const Scenario& scenario) {
  const quint64 generation = beginGeneration(scenario);
  const quint64 command = nextCommand();
  QMetaObject::invokeMethod(
      worker_, [w = worker_, scenario, generation, command] { w->load(scenario, generation, command); },
      Qt::QueuedConnection);
  awaitingLoad_ = true;
  setState(State::Empty);
}

void SimulationController::loadRecorded(const Scenario& scenario, std::shared_ptr<const RecordedRun> run) {
  const quint64 generation = beginGeneration(scenario);
  const quint64 command = nextCommand();
  QMetaObject::invokeMethod(
      worker_,
      [w = worker_, scenario, run = std::move(run), generation, command] {
        w->loadRecorded(scenario, run, generation, command);
      },
      Qt::QueuedConnection);
  awaitingLoad_ = true;
  setState(State::Empty);
}

quint64 SimulationController::beginGeneration(const Scenario& scenario) {
  worker_->requestStop();
  scenario_ = scenario;
  ++generation_;
  latestGeneration_ = generation_;
  recording_.clear();
  snapshot_ = Snapshot{};
  realTimeFactor_ = wallSeconds_ = 0.0;
  steps_ = 0;
  message_.clear();
  return generation_;
}

void SimulationController::reset() { load(scenario_); }

bool SimulationController::canAdvance() const {
  if (state_ == State::Empty) return awaitingLoad_;  // queued behind the load
  return state_ != State::Failed && state_ != State::Finished;
}

void SimulationController::play() {
  if (!canAdvance()) return;
  const quint64 command = nextCommand();
  QMetaObject::invokeMethod(
      worker_, [w = worker_, command] { w->play(std::numeric_limits<double>::infinity(), command); },
      Qt::QueuedConnection);
  setState(State::Running);
}

void SimulationController::runTo(double t) {
  if (!canAdvance()) {
    emit targetReached(time());
    return;
  }
  const quint64 command = nextCommand();
  QMetaObject::invokeMethod(
      worker_, [w = worker_, t, command] { w->play(t, command); }, Qt::QueuedConnection);
  setState(State::Running);
}

void SimulationController::pause() {
  worker_->requestStop();  // thread-safe: ends the slice in progress at its next sample
  const quint64 command = nextCommand();
  QMetaObject::invokeMethod(
      worker_, [w = worker_, command] { w->pause(command); }, Qt::QueuedConnection);
  if (state_ == State::Running) setState(time() > 0.0 ? State::Paused : State::Ready);
}

void SimulationController::step() {
  if (!canAdvance()) return;
  const quint64 command = nextCommand();
  const double duration = stepDuration();
  QMetaObject::invokeMethod(
      worker_, [w = worker_, duration, command] { w->step(duration, command); }, Qt::QueuedConnection);
  if (state_ == State::Running) setState(State::Paused);
}

void SimulationController::setSpeed(double factor) {
  speed_ = factor;
  QMetaObject::invokeMethod(
      worker_, [w = worker_, factor] { w->setSpeed(factor); }, Qt::QueuedConnection);
}

double SimulationController::stepDuration() const {
  return stepDuration_ > 0.0 ? stepDuration_ : scenario_.integrator.framePeriod;
}

RunInfo SimulationController::runInfo() const {
  RunInfo info;
  info.scenarioName = scenario_.name;
  info.wallSeconds = wallSeconds_;
  return info;
}

bool SimulationController::withSimulation(const std::function<void(const Simulation&)>& f) const {
  std::lock_guard lock(simulationMutex_);
  if (!simulation_) return false;
  f(*simulation_);
  return true;
}

void SimulationController::onProgress(const RunProgressPtr& progress) {
  if (!progress || progress->generation != generation_) return;  // from a run that was replaced
  const bool firstOfGeneration = awaitingLoad_;
  awaitingLoad_ = false;
  snapshot_ = progress->snapshot;
  recording_.samples.insert(recording_.samples.end(), progress->newSamples.begin(),
                            progress->newSamples.end());
  recording_.frames.insert(recording_.frames.end(), progress->newFrames.begin(), progress->newFrames.end());
  realTimeFactor_ = progress->realTimeFactor;
  wallSeconds_ = progress->wallSeconds;
  steps_ = progress->steps;
  message_ = progress->message;
  // A progress posted before the latest command carries data but no say about the state: the
  // command (play, pause, ...) has already set it, and the worker will answer it.
  const bool current = progress->commandSerial >= commandSerial_;
  if (current || (firstOfGeneration && state_ == State::Empty)) {
    State next;
    if (progress->status == RunStatus::Finished)
      next = State::Finished;
    else if (progress->status == RunStatus::Diverged || progress->status == RunStatus::Error)
      next = State::Failed;
    else if (progress->running)
      next = State::Running;
    else
      next = snapshot_.t > 0.0 ? State::Paused : State::Ready;
    setState(next);
  }
  if (firstOfGeneration) emit loaded();
  emit progressed();
  if (current && progress->targetReached) emit targetReached(snapshot_.t);
}

void SimulationController::onLoadFailed(quint64 generation, const QString& message) {
  if (generation != generation_) return;
  awaitingLoad_ = false;
  message_ = message;
  setState(State::Empty);
  emit loadFailed(message);
}

void SimulationController::setState(State state) {
  if (state == state_) return;
  state_ = state;
  emit stateChanged(state_);
}

}  // namespace rheo::ui
