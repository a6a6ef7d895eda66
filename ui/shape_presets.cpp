#include "ui/shape_presets.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rheo::ui {

QString presetName(ShapePreset preset) {
  switch (preset) {
    case ShapePreset::Circle: return QStringLiteral("Circle");
    case ShapePreset::Ellipse: return QStringLiteral("Ellipse");
    case ShapePreset::Square: return QStringLiteral("Square");
    case ShapePreset::Superellipse: return QStringLiteral("Superellipse");
    case ShapePreset::Star: return QStringLiteral("Star");
    case ShapePreset::Polygon: return QStringLiteral("Polygon");
    case ShapePreset::BSpline: return QStringLiteral("B-spline");
  }
  return {};
}

double squareHalfDiagonal(const ShapeSpec& spec) {
  if (spec.kind != ShapeKind::BSpline || spec.degree != 1 || spec.points.size() != 4) return 0.0;
  const double a = spec.points[0].x();
  if (!(a > 0.0)) return 0.0;
  const Vec2 expected[4] = {{a, 0.0}, {0.0, a}, {-a, 0.0}, {0.0, -a}};
  for (int i = 0; i < 4; ++i) {
    if ((spec.points[static_cast<std::size_t>(i)] - expected[i]).norm() > 1e-9 * a) return 0.0;
  }
  return a;
}

ShapePreset presetOf(const ShapeSpec& spec) {
  switch (spec.kind) {
    case ShapeKind::Circle: return ShapePreset::Circle;
    case ShapeKind::Ellipse: return ShapePreset::Ellipse;
    case ShapeKind::Superellipse: return ShapePreset::Superellipse;
    case ShapeKind::Star: return ShapePreset::Star;
    case ShapeKind::Polygon: return ShapePreset::Polygon;
    case ShapeKind::BSpline:
      return squareHalfDiagonal(spec) > 0.0 ? ShapePreset::Square : ShapePreset::BSpline;
  }
  return ShapePreset::Circle;
}

namespace {
// Points sampled from the shape in its own (unposed) frame, so the pose carries over unchanged.
std::vector<Vec2> definitionSamples(const ShapeSpec& spec, int n) {
  ShapeSpec unposed = spec;
  unposed.center = Vec2::Zero();
  unposed.rotation = 0.0;
  unposed.scale = 1.0;
  try {
    return makeCurve(unposed)->sample(n);
  } catch (const std::exception&) {
    std::vector<Vec2> circle;
    for (int k = 0; k < n; ++k) {
      const double t = 2.0 * M_PI * k / n;
      circle.emplace_back(0.04 * std::cos(t), 0.04 * std::sin(t));
    }
    return circle;
  }
}
}  // namespace

ShapeSpec convertToPreset(const ShapeSpec& spec, ShapePreset preset) {
  if (presetOf(spec) == preset) return spec;
  ShapeSpec out = spec;
  switch (preset) {
    case ShapePreset::Circle: out.kind = ShapeKind::Circle; break;
    case ShapePreset::Ellipse: out.kind = ShapeKind::Ellipse; break;
    case ShapePreset::Superellipse: out.kind = ShapeKind::Superellipse; break;
    case ShapePreset::Star: out.kind = ShapeKind::Star; break;
    case ShapePreset::Square: {
      const ShapeSpec square = paperSquare(spec.a > 0.0 ? spec.a : 0.05);
      out.kind = square.kind;
      out.degree = square.degree;
      out.points = square.points;
      break;
    }
    case ShapePreset::Polygon:
      out.points = spec.points.size() >= 3 ? spec.points : definitionSamples(spec, 12);
      out.kind = ShapeKind::Polygon;
      break;
    case ShapePreset::BSpline:
      out.points = spec.points.size() >= 4 ? spec.points : definitionSamples(spec, 12);
      out.kind = ShapeKind::BSpline;
      out.degree = 3;
      break;
  }
  return out;
}

Vec2 posedPoint(const ShapeSpec& spec, const Vec2& p) {
  return spec.center + Eigen::Rotation2Dd(spec.rotation) * (spec.scale * p);
}

Vec2 unposedPoint(const ShapeSpec& spec, const Vec2& w) {
  return (Eigen::Rotation2Dd(-spec.rotation) * (w - spec.center)) / spec.scale;
}

std::vector<Vec2> posedControlPoints(const ShapeSpec& spec) {
  std::vector<Vec2> out;
  if (!hasControlPoints(spec)) return out;
  for (const Vec2& p : spec.points) out.push_back(posedPoint(spec, p));
  return out;
}

bool hasControlPoints(const ShapeSpec& spec) {
  return spec.kind == ShapeKind::Polygon || spec.kind == ShapeKind::BSpline;
}

std::vector<Vec2> outlineOf(const ShapeSpec& spec, int samples, QString* error) {
  try {
    return makeCurve(spec)->sample(samples);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromStdString(e.what());
    return {};
  }
}

double areaOf(const ShapeSpec& spec) {
  try {
    return makeCurve(spec)->area();
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace rheo::ui
