#pragma once
// The shape editor's kinds (the paper's square is a preset of the degree-1 closed B-spline, not a
// kind of its own) and the pose arithmetic that maps a ShapeSpec's definition points to the world.
#include "core/shape.h"

#include <QString>
#include <vector>

namespace rheo::ui {

enum class ShapePreset { Circle, Ellipse, Square, Superellipse, Star, Polygon, BSpline };

inline constexpr ShapePreset kAllShapePresets[] = {
    ShapePreset::Circle, ShapePreset::Ellipse, ShapePreset::Square, ShapePreset::Superellipse,
    ShapePreset::Star,   ShapePreset::Polygon, ShapePreset::BSpline};

QString presetName(ShapePreset preset);
/// Which preset a spec shows as: a degree-1 B-spline through (a,0), (0,a), (-a,0), (0,-a) is the square.
ShapePreset presetOf(const ShapeSpec& spec);
/// The half diagonal a (m) of a square preset; 0 when spec is not one.
double squareHalfDiagonal(const ShapeSpec& spec);

/// spec turned into the preset, keeping its pose and as much of its size as carries over. A polygon
/// or B-spline made from a smooth shape gets control points sampled from it.
ShapeSpec convertToPreset(const ShapeSpec& spec, ShapePreset preset);

/// The world position (m) of a definition point p: scaled about the origin, rotated, then translated.
Vec2 posedPoint(const ShapeSpec& spec, const Vec2& p);
/// The definition point whose posed position is the world point w (inverse of posedPoint).
Vec2 unposedPoint(const ShapeSpec& spec, const Vec2& w);
/// The control points in world coordinates (m); empty for kinds without points.
std::vector<Vec2> posedControlPoints(const ShapeSpec& spec);
/// True for the kinds whose control points can be dragged (polygon, B-spline, the square preset).
bool hasControlPoints(const ShapeSpec& spec);

/// A dense outline of the shape for drawing, m; empty when the spec cannot be built (error set).
std::vector<Vec2> outlineOf(const ShapeSpec& spec, int samples, QString* error = nullptr);
/// Enclosed area (m^2) of the shape; NaN when it cannot be built.
double areaOf(const ShapeSpec& spec);

}  // namespace rheo::ui
