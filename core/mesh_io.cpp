// Mesh files: {"nodes": [[x, y], ...], "elements": [[i, j], ...], "boundary": [i, ...]}, metres,
// boundary counter-clockwise (docs/scenario-format.md, "Mesh files"). A mesh read here is checked
// for everything the simulation relies on without re-checking: indices in range, every element
// once and of non-zero length, every node in some element, a simple counter-clockwise boundary that
// encloses every node.
#include "core/json_messages.h"
#include "core/mesh.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unordered_map>
#include <vector>

namespace rheo {
namespace {

using json_text::describe;
using json_text::element;
using json_text::fail;
using json_text::keyName;

// The first node of `nodes` outside the closed polygon `outline` and farther than `onEdge` from it, or
// nodes.size(). Nodes with isVertex[k] are the outline's own. Ray casting along +x, each node against only
// the edges that span its height, found through horizontal slabs (a 200 000-node mesh with a 20 000-node
// boundary would otherwise test 4e9 pairs).
std::size_t firstNodeOutside(const std::vector<Vec2>& nodes, const std::vector<char>& isVertex,
                             const std::vector<Vec2>& outline, double onEdge) {
  Eigen::AlignedBox2d box;
  for (const Vec2& p : outline) box.extend(p);
  const std::size_t edges = outline.size();
  const std::size_t slabs = edges;
  const double bottom = box.min().y() - onEdge;
  const double slabHeight = (box.sizes().y() + 2.0 * onEdge) / static_cast<double>(slabs);
  const auto slabOf = [&](double y) {
    const double s = std::floor((y - bottom) / slabHeight);
    return static_cast<std::size_t>(std::clamp(s, 0.0, static_cast<double>(slabs - 1)));
  };
  std::vector<std::vector<std::size_t>> edgesInSlab(slabs);
  for (std::size_t e = 0; e < edges; ++e) {
    const Vec2& a = outline[e];
    const Vec2& b = outline[(e + 1) % edges];
    for (std::size_t s = slabOf(std::min(a.y(), b.y()) - onEdge);
         s <= slabOf(std::max(a.y(), b.y()) + onEdge); ++s)
      edgesInSlab[s].push_back(e);
  }
  const Eigen::AlignedBox2d reach(box.min() - Vec2::Constant(onEdge), box.max() + Vec2::Constant(onEdge));
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (isVertex[k]) continue;
    const Vec2& p = nodes[k];
    if (!reach.contains(p)) return k;
    bool inside = false;
    for (const std::size_t e : edgesInSlab[slabOf(p.y())]) {
      const Vec2& a = outline[e];
      const Vec2& b = outline[(e + 1) % edges];
      const Vec2 ab = b - a;
      if (ab.squaredNorm() == 0.0) continue;  // two boundary nodes at one place: no edge
      const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((a + t * ab - p).norm() <= onEdge) {
        inside = true;  // on the boundary
        break;
      }
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) / ab.y() * ab.x())
        inside = !inside;
    }
    if (!inside) return k;
  }
  return nodes.size();
}

using Json = nlohmann::ordered_json;

// A 200 000-node mesh written by meshToJson is about 25 MB.
constexpr std::size_t kMaxMeshBytes = 64u << 20;
constexpr int kMaxMeshNesting = 16;              // levels of arrays and objects
constexpr std::size_t kMaxElementsPerNode = 10;  // on average; a triangulation has under 3
constexpr int kMaxElementsOfNode = 64;           // at one node

Vec2 readPoint(const Json& v, const std::string& path) {
  if (v.is_array() && v.size() == 2)  // a pair with a coordinate that is no number: name that one
    for (std::size_t k = 0; k < 2; ++k)
      if (!v[k].is_number()) fail(element(path, k), "expected a number in metres, got " + describe(v[k]));
  if (!v.is_array() || v.size() != 2)
    fail(path, "expected [x, y] in metres (two numbers), got " + describe(v));
  Vec2 p(v[0].get<double>(), v[1].get<double>());
  if (!p.allFinite()) fail(path, "coordinates must be finite");
  return p;
}

// A node index; 7 and 7.0 are accepted, 7.5 is not.
int readIndex(const Json& v, const std::string& path, std::size_t nodeCount) {
  if (!v.is_number()) fail(path, "expected a node index (an integer), got " + describe(v));
  const double x = v.get<double>();
  if (v.is_number_float() && std::floor(x) != x)
    fail(path, "expected a node index (an integer), got " + v.dump());
  if (x < 0.0 || x >= static_cast<double>(nodeCount))
    fail(path, "node index " + v.dump() + " out of range (mesh has " + std::to_string(nodeCount) + " nodes)");
  return static_cast<int>(x);
}

const Json& requireArray(const Json& doc, const char* key) {
  const auto it = doc.find(key);
  if (it == doc.end()) fail(key, "missing; a mesh file has \"nodes\", \"elements\" and \"boundary\"");
  if (!it->is_array()) fail(key, "expected an array, got " + describe(*it));
  return *it;
}

}  // namespace

std::vector<Vec2> Mesh::boundaryPolygon(const std::vector<Vec2>& positions) const {
  if (positions.size() != nodes.size())
    throw std::invalid_argument("boundaryPolygon: " + std::to_string(positions.size()) +
                                " positions for a mesh of " + std::to_string(nodes.size()) + " nodes");
  std::vector<Vec2> polygon;
  polygon.reserve(boundary.size());
  for (const int node : boundary) polygon.push_back(positions[static_cast<std::size_t>(node)]);
  return polygon;
}

Mesh parseMeshJson(const std::string& jsonText) {
  if (jsonText.size() > kMaxMeshBytes) fail("", "too large (a mesh file may have at most 64 MiB)");
  Json doc;
  try {
    // A mesh file is 3 levels deep; refusing absurd nesting early keeps a hostile file cheap.
    // A repeated key would keep only its last value, unseen: refused, as in scenario files.
    std::vector<std::string> keys;
    doc = Json::parse(jsonText, [&keys](int depth, nlohmann::json::parse_event_t event, Json& parsed) {
      if ((event == nlohmann::json::parse_event_t::object_start ||
           event == nlohmann::json::parse_event_t::array_start) &&
          depth >= kMaxMeshNesting)
        fail("", "nested deeper than " + std::to_string(kMaxMeshNesting) + " levels");
      if (event == nlohmann::json::parse_event_t::key && depth == 1) {
        std::string key = parsed.get<std::string>();
        if (std::find(keys.begin(), keys.end(), key) != keys.end()) fail(keyName(key), "duplicate key");
        keys.push_back(std::move(key));
      }
      return true;
    });
  } catch (const nlohmann::json::parse_error& e) {
    fail("", "not JSON: " + cleanJsonParserMessage(e.what()) + " (byte " + std::to_string(e.byte) + ")");
  } catch (const nlohmann::json::exception& e) {
    fail("", "not JSON: " + cleanJsonParserMessage(e.what()) + "; numbers must be finite");
  }
  if (!doc.is_object())
    fail("", "expected a JSON object {\"nodes\", \"elements\", \"boundary\"}, got " + describe(doc));
  for (const auto& [key, value] : doc.items())
    if (key != "nodes" && key != "elements" && key != "boundary")
      fail(keyName(key), "unknown key; a mesh file has only \"nodes\", \"elements\" and \"boundary\"");

  Mesh mesh;
  const Json& nodes = requireArray(doc, "nodes");
  if (nodes.size() < 3) fail("nodes", "a mesh needs at least 3 nodes, got " + std::to_string(nodes.size()));
  if (nodes.size() > static_cast<std::size_t>(kMaxMeshNodes))
    fail("nodes",
         std::to_string(nodes.size()) + " nodes; a mesh may have at most " + std::to_string(kMaxMeshNodes));
  mesh.nodes.reserve(nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    mesh.nodes.push_back(readPoint(nodes[k], element("nodes", k)));
    if (mesh.nodes.back().cwiseAbs().maxCoeff() > kMaxSceneCoordinate)
      fail(element("nodes", k),
           "must lie within 1000 m of the origin in x and y, as every place in a scenario");
  }
  const std::size_t n = mesh.nodes.size();

  const double coincident = coincidenceDistance(mesh.nodes);
  Eigen::AlignedBox2d box;  // for the area test below
  for (const Vec2& p : mesh.nodes) box.extend(p);

  const Json& elements = requireArray(doc, "elements");
  if (elements.empty()) fail("elements", "a mesh needs at least one element");
  // A planar triangulation has fewer than 3 elements a node. Far denser networks (a complete graph of a
  // few thousand nodes: 1e6 elements, gigabytes and minutes to set up, a dense Newton matrix) are refused.
  if (elements.size() > kMaxElementsPerNode * n)
    fail("elements", std::to_string(elements.size()) + " elements for " + std::to_string(n) +
                         " nodes; a mesh may have at most " + std::to_string(kMaxElementsPerNode) +
                         " elements a node");
  std::vector<int> degree(n, 0);
  std::unordered_map<std::uint64_t, std::size_t> firstSeen;
  firstSeen.reserve(elements.size());
  std::vector<char> used(n, 0);
  mesh.elements.reserve(elements.size());
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const std::string path = element("elements", k);
    const Json& e = elements[k];
    if (!e.is_array() || e.size() != 2) fail(path, "expected [i, j], two node indices, got " + describe(e));
    const int i = readIndex(e[0], path, n);
    const int j = readIndex(e[1], path, n);
    if (i == j) fail(path, "joins node " + std::to_string(i) + " to itself");
    const auto lo = static_cast<std::uint64_t>(std::min(i, j));
    const auto hi = static_cast<std::uint64_t>(std::max(i, j));
    const auto [it, inserted] = firstSeen.emplace(lo * n + hi, k);
    if (!inserted)
      fail(path, "duplicate element: nodes " + std::to_string(lo) + " and " + std::to_string(hi) +
                     " are already joined by " + element("elements", it->second));
    if ((mesh.nodes[static_cast<std::size_t>(i)] - mesh.nodes[static_cast<std::size_t>(j)]).norm() <=
        coincident)
      fail(path, "joins nodes " + std::to_string(i) + " and " + std::to_string(j) +
                     ", which are at the same position");
    for (const int node : {i, j})
      if (++degree[static_cast<std::size_t>(node)] > kMaxElementsOfNode)
        fail(path, "node " + std::to_string(node) + " would join more than " +
                       std::to_string(kMaxElementsOfNode) + " elements");
    used[static_cast<std::size_t>(i)] = used[static_cast<std::size_t>(j)] = 1;
    mesh.elements.push_back({i, j});
  }
  for (std::size_t k = 0; k < n; ++k)
    if (!used[k]) fail(element("nodes", k), "the node is in no element (it would be a free mass point)");
  // One piece: a part joined to nothing the actuators hold would float free.
  std::vector<std::vector<int>> neighbours(n);
  for (const auto& [i, j] : mesh.elements) {
    neighbours[static_cast<std::size_t>(i)].push_back(j);
    neighbours[static_cast<std::size_t>(j)].push_back(i);
  }
  std::vector<char> reached(n, 0);
  std::vector<int> queue = {0};
  reached[0] = 1;
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (const int next : neighbours[static_cast<std::size_t>(queue[q])])
      if (!reached[static_cast<std::size_t>(next)]) {
        reached[static_cast<std::size_t>(next)] = 1;
        queue.push_back(next);
      }
  if (queue.size() < n) {
    const auto loose =
        static_cast<std::size_t>(std::find(reached.begin(), reached.end(), 0) - reached.begin());
    fail(element("nodes", loose), "no chain of elements joins this node to nodes[0]: the mesh is in pieces");
  }

  const Json& boundary = requireArray(doc, "boundary");
  if (boundary.size() < 3) fail("boundary", "needs at least 3 nodes, got " + std::to_string(boundary.size()));
  std::vector<long long> boundaryIndex(n, -1);
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const std::string path = element("boundary", k);
    const int node = readIndex(boundary[k], path, n);
    long long& first = boundaryIndex[static_cast<std::size_t>(node)];
    if (first >= 0)
      fail(path, "node " + std::to_string(node) + " is already on the boundary at " +
                     element("boundary", static_cast<std::size_t>(first)));
    first = static_cast<long long>(k);
    mesh.boundary.push_back(node);
  }
  const std::vector<Vec2> outline = mesh.boundaryPolygon(mesh.nodes);
  if (polygonSelfIntersects(outline)) fail("boundary", "the boundary crosses itself");
  const double area = polygonArea(outline);
  const double size = box.diagonal().squaredNorm();
  if (std::abs(area) <= 1e-12 * size) fail("boundary", "the boundary encloses no area");
  if (area < 0.0)
    fail("boundary", "the boundary runs clockwise (area " + Json(area).dump() +
                         " m^2); list its nodes counter-clockwise");
  std::vector<char> onBoundary(n, 0);
  for (const int node : mesh.boundary) onBoundary[static_cast<std::size_t>(node)] = 1;
  const std::size_t outside = firstNodeOutside(mesh.nodes, onBoundary, outline, coincident);
  if (outside < n)
    fail(element("nodes", outside),
         "lies outside the boundary; \"boundary\" must be the mesh's outer ring, counter-clockwise");
  return mesh;
}

Mesh loadMeshFile(const std::string& path) {
  return parseMeshJson(json_text::readFileLimited(path, kMaxMeshBytes, "mesh"));
}

std::string meshToJson(const Mesh& mesh) {
  // One node or element a line: pretty-printing every number on its own line would make a
  // 145-node mesh 1500 lines long. Numbers use nlohmann's shortest round-trip form.
  auto number = [](double x) { return Json(x).dump(); };
  std::string out = "{\n  \"nodes\": [";
  for (std::size_t k = 0; k < mesh.nodes.size(); ++k)
    out += std::string(k ? "," : "") + "\n    [" + number(mesh.nodes[k].x()) + ", " +
           number(mesh.nodes[k].y()) + "]";
  out += "\n  ],\n  \"elements\": [";
  for (std::size_t k = 0; k < mesh.elements.size(); ++k)
    out += std::string(k ? "," : "") + "\n    [" + std::to_string(mesh.elements[k][0]) + ", " +
           std::to_string(mesh.elements[k][1]) + "]";
  out += "\n  ],\n  \"boundary\": [";
  for (std::size_t k = 0; k < mesh.boundary.size(); ++k)
    out += std::string(k ? "," : "") + (k % 16 == 0 ? "\n    " : " ") + std::to_string(mesh.boundary[k]);
  out += "\n  ]\n}\n";
  return out;
}

}  // namespace rheo
