#include "ui/shape_csv.h"

#include "ui/shape_presets.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace rheo::ui {

std::string shapePointsToCsv(const std::vector<Vec2>& points) {
  std::string out = "x_m,y_m\n";
  char number[32];  // the longest double std::to_chars writes has 24 characters
  const auto append = [&out, &number](double v) {
    // The shortest text that reads back as the same double, as the result files write them.
    out.append(number, std::to_chars(number, number + sizeof number, v).ptr);
  };
  for (const Vec2& p : points) {
    append(p.x());
    out += ',';
    append(p.y());
    out += '\n';
  }
  return out;
}

namespace {
bool parseNumber(const std::string& field, double* value) {
  const char* begin = field.c_str();
  while (*begin == ' ' || *begin == '\t') ++begin;
  if (*begin == '\0') return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(begin, &end);
  while (*end == ' ' || *end == '\t' || *end == '\r') ++end;
  return errno == 0 && *end == '\0' && std::isfinite(*value);
}
}  // namespace

std::vector<Vec2> parseShapePointsCsv(const std::string& text) {
  std::vector<Vec2> points;
  std::istringstream in(text);
  std::string line;
  int lineNumber = 0;
  bool headerSeen = false;
  while (std::getline(in, line)) {
    ++lineNumber;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto firstChar = line.find_first_not_of(" \t");
    if (firstChar == std::string::npos || line[firstChar] == '#') continue;
    std::replace(line.begin(), line.end(), ';', ',');
    const auto comma = line.find(',');
    if (comma == std::string::npos)
      throw std::runtime_error("line " + std::to_string(lineNumber) + ": expected two columns x_m,y_m");
    double x = 0.0;
    double y = 0.0;
    std::string second = line.substr(comma + 1);
    if (const auto extra = second.find(','); extra != std::string::npos) second.resize(extra);
    const bool ok = parseNumber(line.substr(0, comma), &x) && parseNumber(second, &y);
    if (!ok) {
      if (points.empty() && !headerSeen) {  // the header line, e.g. "x_m,y_m"
        headerSeen = true;
        continue;
      }
      throw std::runtime_error("line " + std::to_string(lineNumber) + ": not a number pair: " + line);
    }
    points.emplace_back(x, y);
  }
  if (points.size() < 3)
    throw std::runtime_error("a shape needs at least 3 points, found " + std::to_string(points.size()));
  return points;
}

std::vector<Vec2> exportPointsOf(const ShapeSpec& spec) {
  if (hasControlPoints(spec)) return posedControlPoints(spec);
  return makeCurve(spec)->resampleArcLength(72);
}

ShapeSpec shapeFromImportedPoints(std::vector<Vec2> points, bool asBSpline) {
  if (polygonArea(points) < 0.0) std::reverse(points.begin(), points.end());
  ShapeSpec spec;
  spec.kind = asBSpline ? ShapeKind::BSpline : ShapeKind::Polygon;
  spec.degree = 3;
  spec.points = std::move(points);
  spec.center = Vec2::Zero();
  spec.rotation = 0.0;
  spec.scale = 1.0;
  return spec;
}

}  // namespace rheo::ui
