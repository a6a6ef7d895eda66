#pragma once
// Shape points as CSV, one point a line: a header "x_m,y_m" then x,y in metres (world frame).
// What the shape editor imports and exports; the format is the one a spreadsheet writes.
#include "core/shape.h"

#include <string>
#include <vector>

namespace rheo::ui {

std::string shapePointsToCsv(const std::vector<Vec2>& points);
/// Parses the CSV text. Accepts an optional header line, commas or semicolons, blank lines and
/// "#" comments. Throws std::runtime_error naming the line at fault; needs at least 3 points.
std::vector<Vec2> parseShapePointsCsv(const std::string& text);

/// The points export writes for a shape: its posed control points when it has them (so export and
/// import round-trip), else 72 points equidistant in arc length on the curve. Throws on a bad spec.
std::vector<Vec2> exportPointsOf(const ShapeSpec& spec);

/// A polygon (or, keepBSpline, a closed B-spline of degree 3) through the imported world points,
/// with the identity pose. Clockwise input is reversed: every curve runs counter-clockwise.
ShapeSpec shapeFromImportedPoints(std::vector<Vec2> points, bool asBSpline);

}  // namespace rheo::ui
