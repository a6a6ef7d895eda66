#pragma once
// Contact geometry of the three-finger gripper, from Box2D's narrow phase (b2CollideEdgeAndCircle,
// b2CollidePolygonAndCircle, b2CollideCircles with b2WorldManifold). The fingers, the tray walls and the
// dough's boundary are all kinematic or quasi-static here (the dough moves under its own implicit
// integrator, the fingers under the gripper's control), so no b2World is stepped: Box2D answers only
// "where do these two shapes touch, along which normal, and how far do they overlap".
//
// Box2D works in float; every query is made in coordinates centred on the finger, so positions of a few
// centimetres keep ~1e-9 m resolution. Skin radii (b2_polygonRadius) are set to zero: the shapes are
// the exact geometry.
#include "core/scenario.h"

#include <vector>

namespace rheo {

/// Where a fingertip (a circle) meets another shape.
struct ContactGeometry {
  bool found = false;          // the shapes are within the query margin of each other
  double separation = 0.0;     // m, gap between the surfaces, < 0 when they overlap
  Vec2 normal = Vec2::Zero();  // unit, from the other shape towards the finger
  Vec2 point = Vec2::Zero();   // m, the closest point on the other shape's surface
  int edge = -1;               // boundary contacts: edge k joins boundary nodes k and k + 1 (mod n)
  double lambda = 0.0;         // boundary contacts: position of point along the edge, 0 at node k, 1 at k + 1
};

/// The finger of radius r centred at c against the closed polygon (counter-clockwise boundary nodes, m).
/// Each edge is a two-sided b2EdgeShape; the edge with the smallest separation wins. Nothing is found
/// farther than margin (m) from touching.
ContactGeometry fingerBoundaryContact(const std::vector<Vec2>& boundary, const Vec2& c, double r,
                                      double margin);

/// Every edge of the polygon within margin of the finger (a finger pressed into a dent touches several).
std::vector<ContactGeometry> fingerBoundaryContacts(const std::vector<Vec2>& boundary, const Vec2& c,
                                                    double r, double margin);

/// The finger against an axis-aligned wall (a b2PolygonShape box).
ContactGeometry fingerWallContact(const TrayWall& wall, const Vec2& c, double r, double margin);

/// Finger at c against another finger at other (both radius r, b2CollideCircles).
ContactGeometry fingerFingerContact(const Vec2& c, const Vec2& other, double r, double margin);

/// How deep a point lies inside an axis-aligned wall, m (0 outside).
double pointWallDepth(const TrayWall& wall, const Vec2& p);

}  // namespace rheo
