#include "core/gripper_geometry.h"

#include <box2d/box2d.h>

#include <algorithm>

namespace rheo {
namespace {

b2Vec2 toB2(const Vec2& p) { return b2Vec2(static_cast<float>(p.x()), static_cast<float>(p.y())); }
Vec2 fromB2(const b2Vec2& p) { return Vec2(p.x, p.y); }

// The finger as a circle at the origin of the query frame, inflated by margin so that Box2D also
// reports shapes that are close but not yet touching.
b2CircleShape fingerShape(double r, double margin) {
  b2CircleShape circle;
  circle.m_p.SetZero();
  circle.m_radius = static_cast<float>(r + margin);
  return circle;
}

// Normal and separation of a manifold between shape A (radius 0) and the inflated finger B.
bool readManifold(const b2Manifold& manifold, double r, double margin, ContactGeometry& out) {
  if (manifold.pointCount < 1) return false;
  b2Transform identity;
  identity.SetIdentity();
  b2WorldManifold world;
  world.Initialize(&manifold, identity, 0.0f, identity, static_cast<float>(r + margin));
  out.found = true;
  out.normal = fromB2(world.normal).normalized();
  out.separation = static_cast<double>(world.separations[0]) + margin;
  return true;
}

}  // namespace

std::vector<ContactGeometry> fingerBoundaryContacts(const std::vector<Vec2>& boundary, const Vec2& c,
                                                    double r, double margin) {
  std::vector<ContactGeometry> found;
  const int n = static_cast<int>(boundary.size());
  const b2CircleShape circle = fingerShape(r, margin);
  b2Transform identity;
  identity.SetIdentity();
  for (int k = 0; k < n; ++k) {
    const Vec2 a = boundary[k] - c, b = boundary[(k + 1) % n] - c;
    const b2Vec2 from = toB2(a), to = toB2(b);
    // Box2D asserts an edge of non-zero length. One shorter than float rounding here (or not finite, in
    // a run that is about to stop as diverged) touches nothing.
    if (!(b2DistanceSquared(from, to) > 0.0f)) continue;
    b2EdgeShape edge;
    edge.SetTwoSided(from, to);
    edge.m_radius = 0.0f;
    b2Manifold manifold;
    b2CollideEdgeAndCircle(&manifold, &edge, identity, &circle, identity);
    ContactGeometry g;
    if (!readManifold(manifold, r, margin, g)) continue;
    // The closest point on the edge, in double precision, for the load split between its two nodes.
    const Vec2 ab = b - a;
    g.lambda = std::clamp(-a.dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    g.point = c + a + g.lambda * ab;
    g.edge = k;
    found.push_back(g);
  }
  return found;
}

ContactGeometry fingerBoundaryContact(const std::vector<Vec2>& boundary, const Vec2& c, double r,
                                      double margin) {
  ContactGeometry best;
  for (const ContactGeometry& g : fingerBoundaryContacts(boundary, c, r, margin))
    if (!best.found || g.separation < best.separation) best = g;
  return best;
}

ContactGeometry fingerWallContact(const TrayWall& wall, const Vec2& c, double r, double margin) {
  const Vec2 half = 0.5 * (wall.upper - wall.lower);
  const Vec2 centre = 0.5 * (wall.upper + wall.lower) - c;
  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(half.x()), static_cast<float>(half.y()), toB2(centre), 0.0f);
  box.m_radius = 0.0f;
  const b2CircleShape circle = fingerShape(r, margin);
  b2Transform identity;
  identity.SetIdentity();
  b2Manifold manifold;
  b2CollidePolygonAndCircle(&manifold, &box, identity, &circle, identity);
  ContactGeometry g;
  if (!readManifold(manifold, r, margin, g)) return g;
  const Vec2 clamped(std::clamp(c.x(), wall.lower.x(), wall.upper.x()),
                     std::clamp(c.y(), wall.lower.y(), wall.upper.y()));
  g.point = clamped;
  return g;
}

ContactGeometry fingerFingerContact(const Vec2& c, const Vec2& other, double r, double margin) {
  b2CircleShape a;
  a.m_p = toB2(other - c);
  a.m_radius = static_cast<float>(r);
  b2CircleShape b;
  b.m_p.SetZero();
  b.m_radius = static_cast<float>(r + margin);
  b2Transform identity;
  identity.SetIdentity();
  b2Manifold manifold;
  b2CollideCircles(&manifold, &a, identity, &b, identity);
  ContactGeometry g;
  if (manifold.pointCount < 1) return g;
  b2WorldManifold world;
  world.Initialize(&manifold, identity, a.m_radius, identity, b.m_radius);
  g.found = true;
  g.normal = fromB2(world.normal).normalized();
  g.separation = static_cast<double>(world.separations[0]) + margin;
  g.point = other - r * g.normal;
  return g;
}

double pointWallDepth(const TrayWall& wall, const Vec2& p) {
  const double d = std::min(
      {p.x() - wall.lower.x(), wall.upper.x() - p.x(), p.y() - wall.lower.y(), wall.upper.y() - p.y()});
  return std::max(0.0, d);
}

}  // namespace rheo
