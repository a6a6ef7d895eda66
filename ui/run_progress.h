#pragma once
// What the simulation worker posts to the GUI thread after a slice: copies only, so the GUI never
// touches the Simulation the worker is advancing.
#include "core/recorded_run.h"
#include "core/recording.h"
#include "core/simulation.h"

#include <QMetaType>
#include <QString>
#include <memory>
#include <vector>

namespace rheo::ui {

struct RunProgress {
  quint64 generation = 0;          // which load/reset this belongs to; stale ones are dropped
  Snapshot snapshot;               // the state at snapshot.t
  std::vector<Sample> newSamples;  // samples recorded since the previous progress
  std::vector<Frame> newFrames;    // frames recorded since the previous progress
  RunStatus status = RunStatus::Ready;
  QString message;              // Simulation::message() when diverged / error
  long steps = 0;               // integrator steps so far
  double realTimeFactor = 0.0;  // simulated s per wall s over the last second of running
  double wallSeconds = 0.0;     // s, wall time spent advancing since the reset
  bool running = false;         // the worker is still advancing after this slice
  bool targetReached = false;   // a runTo() target was reached with this slice
  quint64 commandSerial = 0;    // the last controller command the worker had taken in
};

using RunProgressPtr = std::shared_ptr<const RunProgress>;

/// A finished run brought back from a recovery file (SimulationController::loadRecorded).
struct RecordedRun {
  Recording recording;
  RecordedRunInfo info;
  double wallSeconds = 0.0;  // s, wall time of the original run
};

}  // namespace rheo::ui

Q_DECLARE_METATYPE(rheo::ui::RunProgressPtr)
