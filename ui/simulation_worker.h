#pragma once
// The worker side of SimulationController (read the locking rule there). Lives in the controller's
// QThread; every public method runs in that thread, invoked by queued calls from the controller.
#include "core/scenario.h"
#include "core/simulation.h"
#include "ui/run_progress.h"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <utility>

namespace rheo::ui {

class SimulationWorker : public QObject {
  Q_OBJECT

public:
  SimulationWorker(std::mutex& simulationMutex, std::shared_ptr<Simulation>& simulation,
                   const std::atomic<quint64>& latestGeneration);

  void load(const Scenario& scenario, quint64 generation, quint64 command);
  /// A finished run from a recording (crash recovery): built here like any run, never advanced.
  void loadRecorded(const Scenario& scenario, const std::shared_ptr<const RecordedRun>& run,
                    quint64 generation, quint64 command);
  /// Advances until `until` (s; infinity: the end time) at the current speed.
  void play(double until, quint64 command);
  void pause(quint64 command);
  void step(double duration, quint64 command);
  void setSpeed(double factor) {
    speed_ = factor;
    restartPacing();
  }
  void shutdown();
  /// Thread-safe: makes an advanceTo in progress return at its next sample (pause within a sample).
  void requestStop();

signals:
  void progress(const rheo::ui::RunProgressPtr& progress);
  void loadFailed(quint64 generation, const QString& message);

private:
  void tick();
  /// One advanceTo(target) under the lock; updates the cost estimate and the wall clock.
  RunStatus advance(double target);
  void post(bool force, bool targetReached = false);
  /// Makes `built` the current run of `generation` (nullptr: it failed with `error`) and posts it.
  void install(std::shared_ptr<Simulation> built, const QString& error, quint64 generation, quint64 command,
               double wallSeconds = 0.0);
  void restartPacing();
  bool fastest() const { return !(speed_ > 0.0) || speed_ > 1e9; }
  double endTime() const;
  double samplePeriod() const;
  /// True when the run cannot advance further towards until_ (the next sample lies beyond it).
  bool reached() const;
  double nextSliceEnd() const;

  std::mutex& mutex_;
  const std::atomic<quint64>& latestGeneration_;  // the controller's newest load: older ones are skipped
  std::shared_ptr<Simulation>& simulation_;       // owned here in effect; shared with the controller's lock
  std::mutex advancingMutex_;
  Simulation* advancing_ = nullptr;  // set while advanceTo runs, for requestStop() from the GUI thread
  quint64 generation_ = 0;
  quint64 command_ = 0;
  QTimer timer_;
  bool running_ = false;
  double until_ = 0.0;  // s
  double speed_ = 0.0;
  // Pacing: simulated time anchored to a wall clock while running at a finite speed.
  QElapsedTimer wall_;
  double anchorSim_ = 0.0;   // s
  double anchorWall_ = 0.0;  // s
  // The engine's cost: simulated seconds it advances per wall second, smoothed.
  double engineRate_ = 0.0;
  double wallSeconds_ = 0.0;
  std::deque<std::pair<double, double>> history_;  // (wall s, simulated s), last second of running
  double realTimeFactor_ = 0.0;
  QElapsedTimer sincePost_;
  std::size_t postedSamples_ = 0;
  std::size_t postedFrames_ = 0;
};

}  // namespace rheo::ui
