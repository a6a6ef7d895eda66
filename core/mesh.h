#pragma once
// The object's discretisation: mass points joined by three-element rheological elements (two-node,
// axial). The boundary is the closed, counter-clockwise list of nodes on the object's outline.
#include "core/scenario.h"
#include "core/shape.h"

#include <array>
#include <string>
#include <vector>

namespace rheo {

struct Mesh {
  std::vector<Vec2> nodes;                   // m, rest positions
  std::vector<std::array<int, 2>> elements;  // node index pairs, each pair once
  std::vector<int> boundary;                 // node indices, counter-clockwise, closed implicitly

  int nodeCount() const { return static_cast<int>(nodes.size()); }
  int elementCount() const { return static_cast<int>(elements.size()); }
  /// The boundary nodes' positions as a closed polygon, m.
  std::vector<Vec2> boundaryPolygon(const std::vector<Vec2>& positions) const;
};

/// Two nodes closer than this are at one place, m: an element between them would have no direction,
/// and the element force divides by its length (1e-9 of the nodes' bounding box, for any mesh's size).
double coincidenceDistance(const std::vector<Vec2>& nodes);
/// Meshes the inside of a closed curve: spec.boundaryNodes nodes equidistant in arc length on the
/// curve (the first at sigma = 0), rings of spec.ringNodes nodes on copies of the curve scaled about
/// its centroid, a centre node, and the edges of a triangulation between consecutive rings as
/// elements. The curve must be star-shaped about its centroid. Throws ScenarioError (field "mesh").
Mesh generateMesh(const ClosedCurve& curve, const MeshSpec& spec);
/// Reads {"nodes": [[x, y], ...], "elements": [[i, j], ...], "boundary": [i, ...]} (metres, boundary
/// counter-clockwise) and checks indices, duplicates and orientation. Throws ScenarioError.
Mesh parseMeshJson(const std::string& jsonText);
Mesh loadMeshFile(const std::string& path);
/// The mesh as that JSON document.
std::string meshToJson(const Mesh& mesh);

}  // namespace rheo
