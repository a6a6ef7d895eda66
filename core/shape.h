#pragma once
// Closed planar curves c(sigma), sigma in [0, 1), the paper's eq. 1. Units: metres.
// Every curve runs counter-clockwise; sigma = 0 is the point the shape's definition starts at
// (for a circle or ellipse the +x axis, for the paper's square the vertex (a, 0)).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace rheo {

using Vec2 = Eigen::Vector2d;

/// What kind of closed curve a ShapeSpec describes.
enum class ShapeKind { Circle, Ellipse, Superellipse, Star, Polygon, BSpline };

std::string toString(ShapeKind kind);  // "circle", "ellipse", ... (the scenario file's names)
bool shapeKindFromString(const std::string& name, ShapeKind* kind);

// The ranges makeCurve() accepts (docs/scenario-format.md; the shape editor's fields have the same).
constexpr double kMinSuperellipseExponent = 0.1, kMaxSuperellipseExponent = 100.0;
constexpr int kMaxStarLobes = 64;
constexpr int kMaxBSplineDegree = 11;
// m, |x| and |y| of any place in a scenario or mesh file, and a shape's largest size
// (docs/scenario-format.md, "Limits"); here because makeCurve checks sizes against it too.
constexpr double kMaxSceneCoordinate = 1e3;

/// A plain description of a shape, as stored in a scenario. Defaults: the paper's circle (d = 0.08 m).
struct ShapeSpec {
  ShapeKind kind = ShapeKind::Circle;
  double radius = 0.04;      // m, circle; star: mean radius
  double a = 0.05;           // m, semi-axis along x (ellipse, superellipse)
  double b = 0.032;          // m, semi-axis along y (ellipse, superellipse)
  double exponent = 4.0;     // superellipse |x/a|^n + |y/b|^n = 1, n in [0.1, 100]
  int lobes = 5;             // star: r(t) = radius * (1 + amplitude * cos(lobes * t))
  double amplitude = 0.2;    // star, dimensionless, in [0, 1)
  std::vector<Vec2> points;  // m, polygon vertices or B-spline control points, counter-clockwise
  int degree = 3;            // B-spline degree (1 = the polygon through its control points)
  // Pose applied after the definition: scale about the origin, rotate, then translate.
  Vec2 center = Vec2::Zero();  // m
  double rotation = 0.0;       // rad, counter-clockwise
  double scale = 1.0;          // dimensionless, > 0
};

/// The paper's square: vertices (a,0), (0,a), (-a,0), (0,-a) as a closed B-spline of degree 1.
/// Degree 1 is the only degree whose curve has the paper's stated area 2 a^2 = 0.005 m^2 for
/// a = 0.05 m and passes through the vertices; a cubic through the same control points rounds
/// the corners off to 61 a^2 / 45 = 0.00339 m^2.
ShapeSpec paperSquare(double a = 0.05);
ShapeSpec paperEllipse(double a = 0.05, double b = 0.032);
ShapeSpec paperCircle(double radius = 0.04);

/// sigma taken modulo 1, into [0, 1).
double wrapUnit(double sigma);

/// A closed curve. Implementations are immutable and cheap to evaluate.
class ClosedCurve {
public:
  virtual ~ClosedCurve() = default;
  /// c(sigma), m. sigma is taken modulo 1.
  virtual Vec2 point(double sigma) const = 0;
  /// dc/dsigma, m per unit sigma (not normalised). One-sided (from above) at a B-spline corner.
  virtual Vec2 tangent(double sigma) const = 0;
  /// Enclosed area, m^2 (positive for counter-clockwise curves). Exact where a formula exists.
  virtual double area() const;
  /// Length of the whole curve, m. The circle's is 2 pi r.
  virtual double perimeter() const;
  /// n points at sigma = k/n.
  std::vector<Vec2> sample(int n) const;
  /// The n parameters sigma_k whose points are equidistant in arc length, sigma_0 = 0. The circle's are
  /// k / n.
  virtual std::vector<double> arcLengthParameters(int n) const;
  /// The n points at arcLengthParameters(n).
  std::vector<Vec2> resampleArcLength(int n) const;
  /// True when the curve crosses itself, checked on a dense polygon. The ellipse, superellipse and star
  /// are simple by construction and answer without it.
  virtual bool selfIntersects() const;
  /// The area centroid, m. The ellipse, superellipse and star (at least two lobes) are symmetric about
  /// their centre, which is their centroid.
  virtual Vec2 centroid() const;
};

/// Builds the curve a spec describes. Throws std::invalid_argument naming the bad parameter.
std::unique_ptr<ClosedCurve> makeCurve(const ShapeSpec& spec);

/// Area of a closed polygon (shoelace), m^2, positive when counter-clockwise.
double polygonArea(const std::vector<Vec2>& polygon);
/// Distance from p to the closest point of the closed polygon, m.
double distanceToPolygon(const Vec2& p, const std::vector<Vec2>& polygon);
/// True when two non-adjacent edges of the closed polygon cross.
bool polygonSelfIntersects(const std::vector<Vec2>& polygon);

}  // namespace rheo
