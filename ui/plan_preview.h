#pragma once
// What the scene shows before (and beside) a run: a Simulation built from the scenario but never
// advanced. Building it meshes the object, places the arms and runs the planner, which is cheap; the
// result gives the mesh, the contacts with their planned targets, the desired curve and the arms'
// rest posture. When the scenario cannot be built, error says why (the ScenarioError text, which
// names the field) and the geometry that still can be made is kept for drawing.
#include "core/mesh.h"
#include "core/scenario.h"
#include "core/simulation.h"

#include <QString>
#include <memory>
#include <vector>

namespace rheo::ui {

struct PlanPreview {
  std::shared_ptr<const Simulation> simulation;  // null when the scenario cannot be built
  QString error;                                 // why not, empty when it can
  QString errorField;                            // ScenarioError::field(), e.g. "actuators.count"
  Mesh mesh;                                     // the simulation's mesh, or a fallback mesh
  std::vector<Contact> contacts;                 // planned contacts (empty without a simulation)
  Snapshot rest;                                 // t = 0 state (nodes at rest, arm angles)
  double desiredArea = 0.0;                      // m^2
  double initialArea = 0.0;                      // m^2, of the initial shape's curve
  int unreachableCount = 0;                      // contacts whose target the arm cannot reach

  bool valid() const { return simulation != nullptr; }
};

/// Builds the preview; never throws.
PlanPreview buildPlanPreview(const Scenario& scenario);

}  // namespace rheo::ui
