#pragma once
// The run: one rheo::Simulation advanced in a worker thread, in short time slices, at a chosen
// speed, with pause, single step, stop and reset available at any moment. The GUI thread talks to
// the controller only; views read the controller's copies (snapshot, recording mirror).
//
// Threading and locking rule:
//  - The Simulation object lives in the worker thread (SimulationWorker). Only the worker calls
//    its non-const methods (construction, advanceTo), and only while holding simulationMutex_.
//  - Every slice is short (its length in simulated time adapts so that one advanceTo takes about
//    30 ms of wall time), so commands queued to the worker (pause, step, reset, speed) take effect
//    within one slice and the worker never holds the mutex for long. pause() and load() also call
//    Simulation::requestStop() (documented thread-safe) on the slice in progress, through the
//    worker's separate small advancingMutex_, so a pause lands at the next sample.
//  - After a slice the worker posts COPIES (RunProgress: snapshot, new samples, new frames) to the
//    GUI thread by a queued signal. The GUI thread keeps them in its own mirror and never reads the
//    worker's Simulation, except through withSimulation(), which takes the same mutex and so waits
//    at most one slice (it is for exports, which need the Simulation itself).
//  - Each load/reset starts a new generation; progress of an older generation is dropped.
#include "core/output.h"
#include "core/recording.h"
#include "core/scenario.h"
#include "core/simulation.h"
#include "ui/run_progress.h"

#include <QObject>
#include <QString>
#include <QThread>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>

namespace rheo::ui {

class SimulationWorker;

class SimulationController : public QObject {
  Q_OBJECT

public:
  enum class State {
    Empty,     // nothing loaded, or the scenario could not be built (see message())
    Ready,     // loaded, at t = 0
    Running,   // advancing
    Paused,    // stopped by the user or at a runTo() target, 0 < t < tEnd
    Finished,  // reached the scenario's end time
    Failed     // the run diverged or the engine reported an error (see message())
  };
  Q_ENUM(State)

  explicit SimulationController(QObject* parent = nullptr);
  ~SimulationController() override;

  /// A new run of `scenario` at t = 0 (a running run stops). Building happens in the worker; the
  /// recording mirror is cleared now and loaded() follows when the new run is ready.
  void load(const Scenario& scenario);
  /// A finished run of `scenario` from its recording (crash recovery): loaded() and progressed()
  /// follow with every sample and frame, then the state is Finished (or Failed). It does not advance.
  void loadRecorded(const Scenario& scenario, std::shared_ptr<const RecordedRun> run);
  /// The same scenario again from t = 0.
  void reset();
  /// Runs to the end time at the current speed.
  void play();
  /// Runs to t (s) and pauses there; targetReached() follows.
  void runTo(double t);
  /// Stops advancing at the next sample. The run can be continued with play().
  void pause();
  /// Advances by stepDuration() and pauses.
  void step();

  /// Simulated seconds per wall second; <= 0 (or infinite) runs as fast as possible.
  void setSpeed(double factor);
  double speed() const { return speed_; }
  /// s, how far step() advances; default: the scenario's frame period.
  void setStepDuration(double seconds) { stepDuration_ = seconds; }
  double stepDuration() const;

  State state() const { return state_; }
  bool isRunning() const { return state_ == State::Running; }
  /// True between load() and the worker's answer to it.
  bool isLoading() const { return awaitingLoad_; }
  double time() const { return snapshot_.t; }
  double endTime() const { return runEnd(scenario_); }
  double realTimeFactor() const { return realTimeFactor_; }
  long steps() const { return steps_; }
  QString message() const { return message_; }
  const Scenario& scenario() const { return scenario_; }
  /// The run's scenario under a new name (the name is not part of the physics: the run goes on).
  void rename(const std::string& name) { scenario_.name = name; }
  quint64 generation() const { return generation_; }
  /// The GUI thread's copy of everything recorded in this generation so far.
  const Recording& recording() const { return recording_; }
  /// The latest state the worker posted.
  const Snapshot& snapshot() const { return snapshot_; }
  /// Name and wall time for summary.json.
  RunInfo runInfo() const;

  /// Calls f with the worker's Simulation under the lock (waits at most one slice). False when
  /// there is no simulation (nothing loaded or the scenario failed to build).
  bool withSimulation(const std::function<void(const Simulation&)>& f) const;

signals:
  /// A new generation is at t = 0 (after load or reset); the mirror is empty but for t = 0.
  void loaded();
  /// New state and samples are in the mirror.
  void progressed();
  void stateChanged(rheo::ui::SimulationController::State state);
  /// A runTo() target was reached (t in s).
  void targetReached(double t);
  /// The scenario could not be built (message names the field).
  void loadFailed(const QString& message);

private:
  void onProgress(const rheo::ui::RunProgressPtr& progress);
  void onLoadFailed(quint64 generation, const QString& message);
  void setState(State state);
  quint64 nextCommand() { return ++commandSerial_; }
  /// Stops the current run and clears the mirror for a new generation of `scenario`; returns it.
  quint64 beginGeneration(const Scenario& scenario);
  bool canAdvance() const;

  QThread thread_;
  SimulationWorker* worker_ = nullptr;
  mutable std::mutex simulationMutex_;
  std::shared_ptr<Simulation> simulation_;  // written by the worker only, under simulationMutex_

  Scenario scenario_;
  quint64 generation_ = 0;
  std::atomic<quint64> latestGeneration_{0};  // generation_, readable by the worker
  quint64 commandSerial_ = 0;
  State state_ = State::Empty;
  bool awaitingLoad_ = false;  // load() was queued, its first progress has not arrived
  double speed_ = 0.0;
  double stepDuration_ = 0.0;
  double realTimeFactor_ = 0.0;
  double wallSeconds_ = 0.0;
  long steps_ = 0;
  QString message_;
  Snapshot snapshot_;
  Recording recording_;
};

}  // namespace rheo::ui
