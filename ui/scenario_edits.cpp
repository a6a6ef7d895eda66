#include "ui/scenario_edits.h"

#include "ui/shape_presets.h"

#include <algorithm>

namespace rheo::ui {

Scenario withActuatorCount(Scenario scenario, int count) {
  scenario.actuators.count = count;
  scenario.actuators.nodes.clear();
  scenario.actuators.bases.clear();
  return scenario;
}

Scenario withEquidistantActuators(Scenario scenario) {
  if (!scenario.actuators.nodes.empty()) scenario.actuators.bases.clear();  // bases were per moved node
  scenario.actuators.nodes.clear();
  return scenario;
}

Scenario withAutomaticBases(Scenario scenario) {
  scenario.actuators.bases.clear();
  return scenario;
}

int actuatorNodeEntry(const Mesh& mesh, int meshNode) {
  const auto it = std::find(mesh.boundary.begin(), mesh.boundary.end(), meshNode);
  return it == mesh.boundary.end() ? -1 : static_cast<int>(it - mesh.boundary.begin());
}

Scenario withActuatorMoved(Scenario scenario, const Mesh& mesh, const std::vector<Contact>& contacts,
                           int index, int meshNode) {
  if (index < 0 || index >= static_cast<int>(contacts.size())) return scenario;
  std::vector<int> nodes;
  nodes.reserve(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const int node = static_cast<int>(i) == index ? meshNode : contacts[i].node;
    nodes.push_back(actuatorNodeEntry(mesh, node));
  }
  if (std::find(nodes.begin(), nodes.end(), -1) != nodes.end()) return scenario;  // not a boundary node
  scenario.actuators.nodes = std::move(nodes);
  scenario.actuators.count = static_cast<int>(contacts.size());
  return scenario;
}

Scenario withBaseMoved(Scenario scenario, const std::vector<Contact>& contacts, int index,
                       const Vec2& position) {
  if (index < 0 || index >= static_cast<int>(contacts.size())) return scenario;
  std::vector<Vec2> bases;
  bases.reserve(contacts.size());
  for (const Contact& c : contacts) bases.push_back(c.base);
  bases[static_cast<std::size_t>(index)] = position;
  scenario.actuators.bases = std::move(bases);
  return scenario;
}

int nearestBoundaryNode(const Mesh& mesh, const std::vector<Vec2>& positions, const Vec2& p) {
  int best = -1;
  double bestDistance = 1e300;
  for (int node : mesh.boundary) {
    if (node < 0 || node >= static_cast<int>(positions.size())) continue;
    const double d = (positions[static_cast<std::size_t>(node)] - p).squaredNorm();
    if (d < bestDistance) {
      bestDistance = d;
      best = node;
    }
  }
  return best;
}

ShapeSpec withControlPointMoved(ShapeSpec spec, int index, const Vec2& position) {
  if (index < 0 || index >= static_cast<int>(spec.points.size())) return spec;
  spec.points[static_cast<std::size_t>(index)] = unposedPoint(spec, position);
  return spec;
}

}  // namespace rheo::ui
