#pragma once
// A run brought back from its recording (the GUI's crash recovery): an Engine that does not
// advance, with the scenario's geometry (mesh, contacts, desired curve) from a preview build and
// the recorded samples and frames. Wrapped in a Simulation, it feeds the same exports as a live run.
#include "core/simulation.h"

#include <memory>
#include <string>

namespace rheo {

/// What the recording itself does not hold.
struct RecordedRunInfo {
  RunStatus status =
      RunStatus::Finished;  // Diverged/Error keep the message; anything else counts as finished
  std::string message;
  long steps = 0;  // integrator steps the original run took
};

/// Throws ScenarioError when the scenario cannot be built (as Simulation(scenario, Preview) does).
/// The state (snapshot) is the last recorded frame's; time() is the last sample's.
std::unique_ptr<Engine> makeRecordedEngine(const Scenario& scenario, Recording recording,
                                           RecordedRunInfo info);

}  // namespace rheo
