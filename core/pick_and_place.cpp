// Pick and place with a three-finger gripper (issue 4): being written.
#include "core/simulation.h"

namespace rheo {

std::unique_ptr<Engine> makePickAndPlaceEngine(const Scenario&, SetupMode) {
  throw ScenarioError("type", "pick_and_place scenarios are not supported by this build yet");
}

}  // namespace rheo
