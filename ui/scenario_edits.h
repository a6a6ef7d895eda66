#pragma once
// The edits the panels and the scene make to a scenario, as pure functions from the old scenario to
// the new one. The document wraps each result in an undoable command; tests call them directly.
#include "core/mesh.h"
#include "core/scenario.h"
#include "core/simulation.h"

#include <vector>

namespace rheo::ui {

/// A new count, equidistant placement and automatic bases (explicit nodes and bases would no
/// longer match the count).
Scenario withActuatorCount(Scenario scenario, int count);
/// Back to equidistant placement (drops explicit nodes, keeps the count).
Scenario withEquidistantActuators(Scenario scenario);
/// Back to automatic, radial bases.
Scenario withAutomaticBases(Scenario scenario);
/// Contact `index` moved to boundary node `meshNode` (an index into Mesh::nodes): writes
/// ActuatorSpec::nodes for every contact from the planned ones, so the others stay where they are.
Scenario withActuatorMoved(Scenario scenario, const Mesh& mesh, const std::vector<Contact>& contacts,
                           int index, int meshNode);
/// Arm base `index` moved to `position` (m): writes ActuatorSpec::bases for every arm.
Scenario withBaseMoved(Scenario scenario, const std::vector<Contact>& contacts, int index,
                       const Vec2& position);

/// The value ActuatorSpec::nodes stores for a mesh node: the position of that node in
/// Mesh::boundary (the scenario format counts boundary nodes, so a file stays valid when the
/// interior rings change). -1 when the node is not on the boundary.
int actuatorNodeEntry(const Mesh& mesh, int meshNode);

/// The boundary node (index into Mesh::nodes) nearest to world point p (m), measured at positions.
int nearestBoundaryNode(const Mesh& mesh, const std::vector<Vec2>& positions, const Vec2& p);

/// spec with control point `index` moved to world point `position` (m), the pose inverted.
ShapeSpec withControlPointMoved(ShapeSpec spec, int index, const Vec2& position);

}  // namespace rheo::ui
