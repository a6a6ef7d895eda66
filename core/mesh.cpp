#include "core/mesh.h"

#include "core/format_number.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <utility>

namespace rheo {
namespace {

// The polar angle of c(sigma) about c0 must increase monotonically with sigma, or the scaled copies
// of the curve (the rings) would cross it and each other.
void requireStarShaped(const ClosedCurve& curve, const Vec2& c0) {
  constexpr int kSamples = 2048;
  double previous = 0.0;
  double total = 0.0;
  for (int k = 0; k <= kSamples; ++k) {
    const Vec2 r = curve.point(static_cast<double>(k) / kSamples) - c0;
    if (r.norm() < 1e-12)
      throw ScenarioError("object.shape",
                          "the shape passes through its own centroid; it cannot be meshed by rings");
    const double angle = std::atan2(r.y(), r.x());
    if (k > 0) {
      double step = angle - previous;
      if (step > M_PI) step -= 2 * M_PI;
      if (step < -M_PI) step += 2 * M_PI;
      if (step <= 0.0)
        throw ScenarioError(
            "object.shape",
            "the shape is not star-shaped about its centroid, so it cannot be meshed by rings; "
            "give a mesh file (object.mesh.file) instead");
      total += step;
    }
    previous = angle;
  }
  if (std::abs(total - 2 * M_PI) > 1e-6)
    throw ScenarioError("object.shape", "the shape does not wind once around its centroid");
}

// Joins two rings (node indices in counter-clockwise order, both starting near sigma = 0) by a strip
// of triangles, advancing along whichever ring's next node comes first in normalised arc length.
void zipRings(const std::vector<int>& inner, const std::vector<int>& outer,
              std::set<std::pair<int, int>>& edges) {
  auto add = [&edges](int a, int b) { edges.insert({std::min(a, b), std::max(a, b)}); };
  const int na = static_cast<int>(inner.size());
  const int nb = static_cast<int>(outer.size());
  int ia = 0, ib = 0;
  add(inner[0], outer[0]);
  while (ia < na || ib < nb) {
    const double nextA = static_cast<double>(ia + 1) / na;
    const double nextB = static_cast<double>(ib + 1) / nb;
    if (ib >= nb || (ia < na && nextA <= nextB)) {
      add(inner[ia % na], inner[(ia + 1) % na]);
      add(inner[(ia + 1) % na], outer[ib % nb]);
      ++ia;
    } else {
      add(outer[ib % nb], outer[(ib + 1) % nb]);
      add(outer[(ib + 1) % nb], inner[ia % na]);
      ++ib;
    }
  }
}

}  // namespace

double coincidenceDistance(const std::vector<Vec2>& nodes) {
  Eigen::AlignedBox2d box;
  for (const Vec2& p : nodes) box.extend(p);
  return 1e-9 * box.diagonal().norm();
}

Mesh generateMesh(const ClosedCurve& curve, const MeshSpec& spec) {
  if (spec.boundaryNodes < 3) throw ScenarioError("object.mesh.boundary_nodes", "needs at least 3 nodes");
  for (size_t r = 0; r < spec.ringNodes.size(); ++r)
    if (spec.ringNodes[r] < 3)
      throw ScenarioError("object.mesh.ring_nodes[" + std::to_string(r) + "]",
                          "a ring needs at least 3 nodes");
  const Vec2 c0 = curve.centroid();
  requireStarShaped(curve, c0);

  Mesh mesh;
  std::set<std::pair<int, int>> edges;
  const int ringCount = static_cast<int>(spec.ringNodes.size()) + 1;  // interior rings + the boundary
  mesh.nodes.push_back(c0);                                           // centre node, index 0
  std::vector<int> previousRing;
  for (int r = 0; r < ringCount; ++r) {
    const bool isBoundary = (r == ringCount - 1);
    const int n = isBoundary ? spec.boundaryNodes : spec.ringNodes[r];
    const double scale = static_cast<double>(r + 1) / ringCount;
    // Scaling about c0 keeps the arc-length proportions, so the boundary's equidistant parameters
    // are equidistant on every ring too.
    const std::vector<double> sigma = curve.arcLengthParameters(n);
    std::vector<int> ring;
    for (int k = 0; k < n; ++k) {
      ring.push_back(mesh.nodeCount());
      mesh.nodes.push_back(c0 + scale * (curve.point(sigma[k]) - c0));
    }
    if (r == 0) {
      for (int k = 0; k < n; ++k) {
        edges.insert({0, ring[k]});
        edges.insert({std::min(ring[k], ring[(k + 1) % n]), std::max(ring[k], ring[(k + 1) % n])});
      }
    } else {
      zipRings(previousRing, ring, edges);
    }
    if (isBoundary) mesh.boundary = ring;
    previousRing = std::move(ring);
  }
  mesh.elements.reserve(edges.size());
  for (const auto& [i, j] : edges) mesh.elements.push_back({i, j});
  // A shape too thin for its rings (a superellipse of exponent 0.1 is nearly a cross) puts two nodes at
  // one place; it would pass here and fail at the run's first step. The same test as a mesh file's.
  const double coincident = coincidenceDistance(mesh.nodes);
  for (const auto& [i, j] : mesh.elements) {
    const Vec2 a = mesh.nodes[static_cast<std::size_t>(i)], b = mesh.nodes[static_cast<std::size_t>(j)];
    if ((a - b).norm() <= coincident)
      throw ScenarioError("object.shape",
                          "too thin for its mesh: two nodes of the mesh fall at one place, (" +
                              formatNumber(a.x(), 4) + ", " + formatNumber(a.y(), 4) +
                              ") m; give it more width or fewer nodes");
  }
  return mesh;
}

}  // namespace rheo
