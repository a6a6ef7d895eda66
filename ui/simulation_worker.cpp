#include "ui/simulation_worker.h"

#include "core/recorded_run.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>

namespace rheo::ui {

namespace {
constexpr double kSliceWallSeconds = 0.03;  // s of wall time one slice should take
constexpr double kPostIntervalMs = 33.0;    // ms, at most ~30 progress posts a second
constexpr int kPacedTickMs = 15;            // ms between slices at a finite speed
bool isTerminal(RunStatus s) {
  return s == RunStatus::Finished || s == RunStatus::Diverged || s == RunStatus::Error;
}
}  // namespace

SimulationWorker::SimulationWorker(std::mutex& simulationMutex, std::shared_ptr<Simulation>& simulation,
                                   const std::atomic<quint64>& latestGeneration)
    : mutex_(simulationMutex), latestGeneration_(latestGeneration), simulation_(simulation), timer_(this) {
  timer_.setSingleShot(true);
  connect(&timer_, &QTimer::timeout, this, &SimulationWorker::tick);
  wall_.start();
  sincePost_.start();
}

double SimulationWorker::endTime() const { return simulation_ ? runEnd(simulation_->scenario()) : 0.0; }

void SimulationWorker::load(const Scenario& scenario, quint64 generation, quint64 command) {
  // A drag queues a load per mouse move; building all of them would lag behind. Only the newest
  // counts (it is queued after this one).
  if (generation != latestGeneration_.load()) return;
  std::shared_ptr<Simulation> built;
  QString error;
  try {
    built = makeCheckedSimulation(scenario);
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
  install(std::move(built), error, generation, command);
}

void SimulationWorker::loadRecorded(const Scenario& scenario, const std::shared_ptr<const RecordedRun>& run,
                                    quint64 generation, quint64 command) {
  if (generation != latestGeneration_.load()) return;
  std::shared_ptr<Simulation> built;
  QString error;
  try {
    built = std::make_shared<Simulation>(makeRecordedEngine(scenario, run->recording, run->info));
  } catch (const std::exception& e) {
    error = QString::fromStdString(e.what());
  }
  install(std::move(built), error, generation, command, run->wallSeconds);
}

void SimulationWorker::install(std::shared_ptr<Simulation> built, const QString& error, quint64 generation,
                               quint64 command, double wallSeconds) {
  timer_.stop();
  running_ = false;
  command_ = command;
  generation_ = generation;
  postedSamples_ = postedFrames_ = 0;
  history_.clear();
  realTimeFactor_ = 0.0;
  wallSeconds_ = wallSeconds;
  engineRate_ = 0.0;
  {
    std::lock_guard lock(mutex_);
    simulation_ = std::move(built);
  }
  if (!simulation_) {
    emit loadFailed(generation, error);
    return;
  }
  post(true);
}

void SimulationWorker::play(double until, quint64 command) {
  command_ = command;
  if (!simulation_) return;
  until_ = std::min(until, endTime());
  if (reached() || isTerminal(simulation_->status())) {
    running_ = false;
    post(true, reached());
    return;
  }
  running_ = true;
  restartPacing();
  timer_.start(0);
}

void SimulationWorker::pause(quint64 command) {
  command_ = command;
  timer_.stop();
  running_ = false;
  if (simulation_) post(true);
}

void SimulationWorker::step(double duration, quint64 command) {
  command_ = command;
  timer_.stop();
  running_ = false;
  if (!simulation_ || isTerminal(simulation_->status())) return;
  // At least one sample: the engine stops on the sample grid. In slices, so a long step still
  // leaves the lock free between them.
  until_ = std::min(simulation_->time() + std::max(duration, samplePeriod()), endTime());
  history_.clear();  // as restartPacing: a step after a pause is measured on its own
  while (!reached()) {
    const double before = simulation_->time();
    if (isTerminal(advance(nextSliceEnd()))) break;
    if (simulation_->time() <= before) break;  // stopped by a request
  }
  post(true);
}

void SimulationWorker::shutdown() {
  timer_.stop();
  running_ = false;
}

double SimulationWorker::samplePeriod() const { return simulation_->scenario().integrator.samplePeriod; }

bool SimulationWorker::reached() const {
  // advanceTo stops on the sample grid and at the end time (a period or less after the grid's last
  // sample), so `until` is reached when the next sample lies beyond it.
  const double h = samplePeriod();
  const double t = simulation_->time();
  const double end = endTime();
  return t >= end - 1e-6 * h || std::min(t + h, end) > until_ + 1e-9 * h;
}

double SimulationWorker::nextSliceEnd() const {
  // The first slice is one sample period; then slices are sized to take kSliceWallSeconds, and
  // never less than one sample (a shorter one would not advance at all).
  const double h = samplePeriod();
  const double slice = engineRate_ > 0.0 ? std::clamp(engineRate_ * kSliceWallSeconds, h, 10.0) : h;
  return std::min(simulation_->time() + slice + 1e-9 * h, until_ + 1e-9 * h);
}

void SimulationWorker::requestStop() {
  std::lock_guard lock(advancingMutex_);
  if (advancing_) advancing_->requestStop();
}

void SimulationWorker::restartPacing() {
  history_.clear();  // the real-time factor of a new stretch of running: time spent paused is no part of it
  anchorWall_ = wall_.nsecsElapsed() * 1e-9;
  anchorSim_ = simulation_ ? simulation_->time() : 0.0;
}

RunStatus SimulationWorker::advance(double target) {
  std::lock_guard lock(mutex_);
  const double t0 = simulation_->time();
  const double w0 = wall_.nsecsElapsed() * 1e-9;
  {
    std::lock_guard a(advancingMutex_);
    advancing_ = simulation_.get();
  }
  const RunStatus status = simulation_->advanceTo(target);
  {
    std::lock_guard a(advancingMutex_);
    advancing_ = nullptr;
  }
  const double w1 = wall_.nsecsElapsed() * 1e-9;
  const double advanced = simulation_->time() - t0;
  const double spent = std::max(w1 - w0, 1e-6);
  wallSeconds_ += w1 - w0;
  if (advanced > 0.0) {
    const double rate = advanced / spent;
    engineRate_ = engineRate_ > 0.0 ? 0.7 * engineRate_ + 0.3 * rate : rate;
  }
  history_.emplace_back(w1, simulation_->time());
  while (history_.size() > 2 && history_.front().first < w1 - 1.0) history_.pop_front();
  if (history_.size() >= 2 && history_.back().first - history_.front().first > 0.05) {
    realTimeFactor_ =
        (history_.back().second - history_.front().second) / (history_.back().first - history_.front().first);
  } else if (advanced > 0.0) {
    realTimeFactor_ = advanced / spent;
  }
  return status;
}

void SimulationWorker::tick() {
  if (!running_ || !simulation_) return;
  const double t = simulation_->time();
  double target = nextSliceEnd();
  if (!fastest()) {
    const double now = wall_.nsecsElapsed() * 1e-9;
    double wanted = anchorSim_ + speed_ * (now - anchorWall_);
    // Up to a sample period behind is waiting for the next sample (below), not lagging: at slow speeds
    // (0.01x with 0.01 s samples) a sample is due only every second of wall time.
    if (wanted - t > speed_ * 0.25 + samplePeriod()) {
      // The engine cannot keep up with the requested speed: do not try to catch up later.
      anchorSim_ = t;
      anchorWall_ = now;
      wanted = t + speed_ * kSliceWallSeconds;
    }
    if (wanted < t + samplePeriod()) {  // not yet time for the next sample
      timer_.start(kPacedTickMs);
      return;
    }
    target = std::min(wanted, target);
  }
  const RunStatus status = advance(target);
  const bool done = reached();
  if (isTerminal(status) || done) {
    running_ = false;
    post(true, done);
    return;
  }
  post(false);
  timer_.start(fastest() ? 0 : kPacedTickMs);
}

void SimulationWorker::post(bool force, bool targetReached) {
  if (!force && sincePost_.elapsed() < kPostIntervalMs) return;
  sincePost_.restart();
  auto progress = std::make_shared<RunProgress>();
  {
    std::lock_guard lock(mutex_);
    const Simulation& sim = *simulation_;
    progress->generation = generation_;
    progress->commandSerial = command_;
    progress->snapshot = sim.snapshot();
    const Recording& recording = sim.recording();
    postedSamples_ = std::min(postedSamples_, recording.samples.size());
    postedFrames_ = std::min(postedFrames_, recording.frames.size());
    progress->newSamples.assign(recording.samples.begin() + static_cast<std::ptrdiff_t>(postedSamples_),
                                recording.samples.end());
    progress->newFrames.assign(recording.frames.begin() + static_cast<std::ptrdiff_t>(postedFrames_),
                               recording.frames.end());
    postedSamples_ = recording.samples.size();
    postedFrames_ = recording.frames.size();
    progress->status = sim.status();
    progress->message = QString::fromStdString(sim.message());
    progress->steps = sim.steps();
  }
  progress->realTimeFactor = realTimeFactor_;
  progress->wallSeconds = wallSeconds_;
  progress->running = running_;
  progress->targetReached = targetReached;
  emit this->progress(progress);
}

}  // namespace rheo::ui
