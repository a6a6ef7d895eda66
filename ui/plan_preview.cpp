#include "ui/plan_preview.h"

#include "ui/shape_presets.h"

#include <exception>

namespace rheo::ui {

PlanPreview buildPlanPreview(const Scenario& scenario) {
  PlanPreview preview;
  preview.initialArea = areaOf(scenario.initialShape);
  preview.desiredArea = areaOf(scenario.target);
  try {
    // An edited value out of the file's limits would not save, or not run.
    std::shared_ptr<const Simulation> simulation = makeCheckedSimulation(scenario, SetupMode::Preview);
    preview.mesh = simulation->mesh();
    preview.contacts = simulation->contacts();
    preview.rest = simulation->snapshot();
    preview.desiredArea = simulation->desiredArea();
    for (const Contact& c : preview.contacts) preview.unreachableCount += c.reachable ? 0 : 1;
    preview.simulation = std::move(simulation);
    return preview;
  } catch (const ScenarioError& e) {
    preview.error = QString::fromStdString(e.what());
    preview.errorField = QString::fromStdString(e.field());
  } catch (const std::exception& e) {
    preview.error = QString::fromStdString(e.what());
  }
  // Keep what can still be drawn: the mesh of the initial shape, if that part is sound.
  try {
    preview.mesh = scenario.mesh.file.empty() ? generateMesh(*makeCurve(scenario.initialShape), scenario.mesh)
                                              : loadMeshFile(scenario.mesh.file);
    preview.rest.nodes = preview.mesh.nodes;
  } catch (const std::exception&) {
    preview.mesh = Mesh{};
  }
  return preview;
}

}  // namespace rheo::ui
