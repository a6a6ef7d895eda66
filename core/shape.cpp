// Closed planar curves c(sigma): the analytic shapes, closed uniform B-splines, and what every curve
// derives from point() and tangent() alone (arc length, area, centroid, self-intersection). Units: metres.
#include "core/shape.h"

#include "core/format_number.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace rheo {

double wrapUnit(double sigma) {
  const double w = sigma - std::floor(sigma);
  return w >= 1.0 ? 0.0 : w;  // -1e-18 - floor(-1e-18) rounds to 1.0
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kEps = std::numeric_limits<double>::epsilon();

/// (cos 2 pi sigma, sin 2 pi sigma) with the quarter turns taken exactly: near the axes the small
/// component keeps its full relative accuracy (cos(2 pi * 0.25) is 0, not 6e-17), which the
/// superellipse's |cos|^n needs next to its cusps.
Vec2 unitCircle(double sigma) {
  // A non-finite sigma has no point: NaN, not the undefined float-to-int cast below.
  if (!std::isfinite(sigma)) return Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
  const double quarters = std::round(4.0 * sigma);
  const double rest = sigma - 0.25 * quarters;  // exact, |rest| <= 1/8
  const double c = std::cos(kTwoPi * rest), s = std::sin(kTwoPi * rest);
  switch (static_cast<int>(quarters - 4.0 * std::floor(quarters / 4.0))) {
    case 1: return Vec2(-s, c);
    case 2: return Vec2(-c, -s);
    case 3: return Vec2(s, -c);
    default: return Vec2(c, s);
  }
}

// ---------------------------------------------------------------------------------------------
// Quadrature. The 15-point Gauss-Kronrod rule with its embedded 7-point Gauss rule (QUADPACK's
// qk15): the difference of the two is a pessimistic error estimate, so a globally adaptive bisection
// on it reaches near machine precision on smooth panels in one step and still converges on a panel
// that ends in an integrable singularity (a superellipse with exponent < 1 has infinite speed at its
// cusps).
struct KronrodPair {
  double kronrod;   // the 15-point estimate
  double gauss;     // the embedded 7-point estimate
  double absolute;  // the 15-point estimate of the integral of |f|: the scale of rounding errors
};

template <class F>
KronrodPair kronrod15(const F& f, double a, double b) {
  static constexpr std::array<double, 8> xk = {
      0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
      0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
      0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
      0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
  static constexpr std::array<double, 8> wk = {
      0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
      0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
      0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
      0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
  static constexpr std::array<double, 4> wg = {
      0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
      0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
  const double centre = 0.5 * (a + b);
  const double half = 0.5 * (b - a);
  const double fc = f(centre);
  double k = wk[7] * fc;
  double g = wg[3] * fc;
  double absolute = wk[7] * std::abs(fc);
  for (int j = 0; j < 7; ++j) {
    const std::size_t i = static_cast<std::size_t>(j);
    const double dx = half * xk[i];
    const double f1 = f(centre - dx), f2 = f(centre + dx);
    k += wk[i] * (f1 + f2);
    absolute += wk[i] * (std::abs(f1) + std::abs(f2));
    if (j % 2 == 1) g += wg[i / 2] * (f1 + f2);
  }
  return {k * half, g * half, absolute * std::abs(half)};
}

/// Integral of f over [a, b] to the absolute tolerance absTol, or as close as rounding allows:
/// the piece with the largest error estimate is bisected until the total estimate is below the
/// tolerance (or below 50 eps times the integral of |f|), at most maxPieces pieces.
/// `whole` is kronrod15(f, a, b), when the caller has it already.
template <class F>
double integrate(const F& f, double a, double b, const KronrodPair& whole, double absTol,
                 std::size_t maxPieces = 400) {
  struct Piece {
    double lo, hi, value, error, absolute;
  };
  auto piece = [](double lo, double hi, const KronrodPair& e) {
    return Piece{lo, hi, e.kronrod, std::abs(e.kronrod - e.gauss), e.absolute};
  };
  auto make = [&f, &piece](double lo, double hi) { return piece(lo, hi, kronrod15(f, lo, hi)); };
  auto byError = [](const Piece& l, const Piece& r) { return l.error < r.error; };
  std::vector<Piece> pieces{piece(a, b, whole)};
  for (std::size_t step = 0; step < 2 * maxPieces && pieces.size() < maxPieces; ++step) {
    double error = 0.0, absolute = 0.0;
    for (const Piece& p : pieces) {
      error += p.error;
      absolute += p.absolute;
    }
    if (!std::isfinite(error)) break;  // a non-finite integrand: more pieces will not help
    if (error <= std::max(absTol, 50.0 * kEps * absolute)) break;
    std::pop_heap(pieces.begin(), pieces.end(), byError);
    const Piece worst = pieces.back();
    const double m = 0.5 * (worst.lo + worst.hi);
    if (!(m > worst.lo && m < worst.hi)) {  // cannot be split further: accept it as it is
      pieces.back().error = 0.0;
      std::push_heap(pieces.begin(), pieces.end(), byError);
      continue;
    }
    pieces.back() = make(worst.lo, m);
    std::push_heap(pieces.begin(), pieces.end(), byError);
    pieces.push_back(make(m, worst.hi));
    std::push_heap(pieces.begin(), pieces.end(), byError);
  }
  double value = 0.0;
  for (const Piece& p : pieces) value += p.value;
  return value;
}
template <class F>
double integrate(const F& f, double a, double b, double absTol, std::size_t maxPieces = 400) {
  return integrate(f, a, b, kronrod15(f, a, b), absTol, maxPieces);
}

// ---------------------------------------------------------------------------------------------
// The pose of a ShapeSpec: scale about the origin, rotate, translate.
struct Pose {
  Vec2 center = Vec2::Zero();  // m
  double cosR = 1.0;
  double sinR = 0.0;
  double scale = 1.0;

  Vec2 applyVector(const Vec2& v) const {
    return scale * Vec2(cosR * v.x() - sinR * v.y(), sinR * v.x() + cosR * v.y());
  }
  Vec2 apply(const Vec2& p) const { return center + applyVector(p); }
};

Pose poseOf(const ShapeSpec& spec) {
  Pose pose;
  pose.center = spec.center;
  pose.cosR = std::cos(spec.rotation);
  pose.sinR = std::sin(spec.rotation);
  pose.scale = spec.scale;
  return pose;
}

// ---------------------------------------------------------------------------------------------
// Arc length as a table over panels on which the curve is smooth; inverse look-ups refine inside one
// panel by Newton's method on s(sigma), whose derivative is the speed |c'(sigma)|.
struct ArcTable {
  std::vector<double> edges;       // sigma, ascending from 0 to 1 (M + 1 values)
  std::vector<double> cumulative;  // m, arc length from sigma = 0 to each edge (M + 1 values)
};

/// Sigma values in [0, 1), ascending, starting at 0, between which the curve is smooth.
std::vector<double> breakpointsOf(const ClosedCurve& curve);

/// Panel edges from 0 to 1 that contain every breakpoint, at least minPanels panels.
std::vector<double> panelEdges(const ClosedCurve& curve, int minPanels) {
  std::vector<double> knots = breakpointsOf(curve);
  knots.push_back(1.0);
  const int intervals = static_cast<int>(knots.size()) - 1;
  const int perInterval = std::max(1, (minPanels + intervals - 1) / intervals);
  std::vector<double> edges;
  edges.reserve(static_cast<std::size_t>(intervals) * static_cast<std::size_t>(perInterval) + 1);
  for (int i = 0; i < intervals; ++i) {
    const double lo = knots[static_cast<std::size_t>(i)];
    const double hi = knots[static_cast<std::size_t>(i) + 1];
    for (int j = 0; j < perInterval; ++j)
      edges.push_back(lo + (hi - lo) * static_cast<double>(j) / perInterval);
  }
  edges.push_back(1.0);
  return edges;
}

double speed(const ClosedCurve& curve, double sigma) { return curve.tangent(sigma).norm(); }

ArcTable buildArcTable(const ClosedCurve& curve) {
  ArcTable table;
  table.edges = panelEdges(curve, 256);
  const std::size_t panels = table.edges.size() - 1;
  auto f = [&curve](double s) { return speed(curve, s); };
  // A first pass gives the length scale the tolerance of the second is relative to.
  std::vector<KronrodPair> rough(panels);
  double roughTotal = 0.0;
  for (std::size_t j = 0; j < panels; ++j) {
    rough[j] = kronrod15(f, table.edges[j], table.edges[j + 1]);
    roughTotal += rough[j].kronrod;
  }
  const double tol = 1e-15 * roughTotal / static_cast<double>(panels) + 1e-300;
  table.cumulative.assign(panels + 1, 0.0);
  for (std::size_t j = 0; j < panels; ++j)
    table.cumulative[j + 1] =
        table.cumulative[j] + integrate(f, table.edges[j], table.edges[j + 1], rough[j], tol);
  return table;
}

// ---------------------------------------------------------------------------------------------
// The common base of the curves built here: it knows where its curve's pieces join (so quadrature
// never straddles a knot or a corner) and computes its arc-length table once, on first use.
class CurveBase : public ClosedCurve {
public:
  /// Sigma values in [0, 1), ascending, starting at 0, between which the curve is smooth.
  virtual std::vector<double> breakpoints() const { return {0.0}; }

  const ArcTable& arcTable() const {
    std::call_once(arcOnce_, [this] { arc_ = buildArcTable(*this); });
    return arc_;
  }

private:
  mutable std::once_flag arcOnce_;
  mutable ArcTable arc_;
};

std::vector<double> breakpointsOf(const ClosedCurve& curve) {
  if (const auto* base = dynamic_cast<const CurveBase*>(&curve)) return base->breakpoints();
  return {0.0};
}

/// The arc-length table, cached for our curves, computed afresh for a curve defined elsewhere.
template <class Use>
auto withArcTable(const ClosedCurve& curve, Use use) {
  if (const auto* base = dynamic_cast<const CurveBase*>(&curve)) return use(base->arcTable());
  const ArcTable table = buildArcTable(curve);
  return use(table);
}

// ---------------------------------------------------------------------------------------------
// Ellipse (and circle): c = (a cos 2 pi sigma, b sin 2 pi sigma).
class EllipseCurve final : public CurveBase {
public:
  EllipseCurve(double a, double b, const Pose& pose) : a_(a), b_(b), pose_(pose) {}
  Vec2 point(double sigma) const override {
    const Vec2 u = unitCircle(wrapUnit(sigma));
    return pose_.apply(Vec2(a_ * u.x(), b_ * u.y()));
  }
  Vec2 tangent(double sigma) const override {
    const Vec2 u = unitCircle(wrapUnit(sigma));
    return pose_.applyVector(Vec2(-kTwoPi * a_ * u.y(), kTwoPi * b_ * u.x()));
  }
  double area() const override { return std::numbers::pi * a_ * b_ * pose_.scale * pose_.scale; }
  bool selfIntersects() const override { return false; }  // a, b > 0 (makeCurve)
  Vec2 centroid() const override { return pose_.center; }
  // A circle's speed is constant: no arc-length table (the paper's object is one).
  double perimeter() const override {
    return a_ == b_ ? kTwoPi * a_ * pose_.scale : ClosedCurve::perimeter();
  }
  std::vector<double> arcLengthParameters(int n) const override {
    if (a_ != b_) return ClosedCurve::arcLengthParameters(n);
    std::vector<double> sigma(static_cast<std::size_t>(std::max(n, 0)));
    for (int k = 0; k < n; ++k) sigma[static_cast<std::size_t>(k)] = static_cast<double>(k) / n;
    return sigma;
  }

private:
  double a_, b_;  // m
  Pose pose_;
};

// Curves given in polar form r(theta), theta = 2 pi sigma: c = r u with u = (cos, sin),
// c' = 2 pi (r' u + r (-sin, cos)).
Vec2 polarTangent(double r, double drdTheta, const Vec2& u) {
  return kTwoPi * Vec2(drdTheta * u.x() - r * u.y(), drdTheta * u.y() + r * u.x());
}

// Superellipse |x/a|^n + |y/b|^n = 1 in polar form. The polar angle is the parameter because the
// usual x = a sgn(cos t)|cos t|^(2/n) has infinite speed at the axes for every n > 2 (the paper-like
// n = 4 included); r(theta) = (|cos/a|^n + |sin/b|^n)^(-1/n) is smooth there for n > 1.
class SuperellipseCurve final : public CurveBase {
public:
  SuperellipseCurve(double a, double b, double n, const Pose& pose) : a_(a), b_(b), n_(n), pose_(pose) {}
  Vec2 point(double sigma) const override {
    const Vec2 u = unitCircle(wrapUnit(sigma));
    return pose_.apply(radius(u) * u);
  }
  Vec2 tangent(double sigma) const override {
    const Vec2 direction = unitCircle(wrapUnit(sigma));
    const double c = direction.x(), s = direction.y();
    const double r = radius(direction);
    // u, v are |cos/a|^n, |sin/b|^n divided by the larger of the two (no overflow for large n);
    // r'/r = (u tan - v cot) / (u + v), each term taken as its limit 0 where its cos or sin is 0.
    const double x = std::abs(c) / a_, y = std::abs(s) / b_;
    const double m = std::max(x, y);
    const double u = std::pow(x / m, n_), v = std::pow(y / m, n_);
    const double termU = c == 0.0 ? 0.0 : u * s / c;
    const double termV = s == 0.0 ? 0.0 : v * c / s;
    const double logSlope = (termU - termV) / (u + v);
    return pose_.applyVector(polarTangent(r, r * logSlope, direction));
  }
  /// 4 a b Gamma(1 + 1/n)^2 / Gamma(1 + 2/n), exact.
  double area() const override {
    const double g = std::tgamma(1.0 + 1.0 / n_);
    return 4.0 * a_ * b_ * g * g / std::tgamma(1.0 + 2.0 / n_) * pose_.scale * pose_.scale;
  }
  // At the axes |cos|^n and |sin|^n are only finitely smooth (cusps for n < 1, corners for n = 1).
  std::vector<double> breakpoints() const override { return {0.0, 0.25, 0.5, 0.75}; }
  // One point at each polar angle, r(theta) > 0: a polar curve is simple.
  bool selfIntersects() const override { return false; }
  Vec2 centroid() const override { return pose_.center; }  // symmetric about the centre

private:
  double radius(const Vec2& u) const {
    const double x = std::abs(u.x()) / a_, y = std::abs(u.y()) / b_;
    const double m = std::max(x, y);
    return 1.0 / (m * std::pow(std::pow(x / m, n_) + std::pow(y / m, n_), 1.0 / n_));
  }
  double a_, b_, n_;  // m, m, dimensionless
  Pose pose_;
};

// Star r(theta) = R (1 + A cos(k theta)); A < 1 keeps r > 0, so the curve is simple.
class StarCurve final : public CurveBase {
public:
  StarCurve(double radius, int lobes, double amplitude, const Pose& pose)
      : radius_(radius), lobes_(lobes), amplitude_(amplitude), pose_(pose) {}
  Vec2 point(double sigma) const override {
    const double s = wrapUnit(sigma);
    return pose_.apply(r(s) * unitCircle(s));
  }
  Vec2 tangent(double sigma) const override {
    const double s = wrapUnit(sigma);
    const double dr = -radius_ * amplitude_ * lobes_ * unitCircle(wrapUnit(lobes_ * s)).y();
    return pose_.applyVector(polarTangent(r(s), dr, unitCircle(s)));
  }
  /// (1/2) integral of r^2 dtheta = pi R^2 (1 + A^2 / 2), exact.
  double area() const override {
    return std::numbers::pi * radius_ * radius_ * (1.0 + 0.5 * amplitude_ * amplitude_) * pose_.scale *
           pose_.scale;
  }
  bool selfIntersects() const override { return false; }   // r > 0 in polar form (A < 1)
  Vec2 centroid() const override { return pose_.center; }  // lobes >= 2 (makeCurve): symmetric about it

private:
  double r(double sigma) const {
    return radius_ * (1.0 + amplitude_ * unitCircle(wrapUnit(lobes_ * sigma)).x());
  }
  double radius_;  // m
  int lobes_;
  double amplitude_;  // dimensionless
  Pose pose_;
};

/// de Boor's algorithm for one span of a uniform B-spline of degree q with integer knots: d holds
/// the q + 1 control points acting on the span, t in [0, 1] is the position in it; d is overwritten.
Vec2 deBoorUniform(Vec2* d, int q, double t) {
  for (int r = 1; r <= q; ++r) {
    for (int j = q; j >= r; --j) {
      const double alpha = (t + q - j) / (q + 1 - r);
      d[j] = (1.0 - alpha) * d[j - 1] + alpha * d[j];
    }
  }
  return d[q];
}

// Closed uniform B-spline of degree p over n control points: n periodic spans, span j on
// sigma in [j/n, (j+1)/n). Span j is driven by control points j - floor(p/2) ... j - floor(p/2) + p,
// so that for odd degrees sigma = k/n sits opposite control point k, and for degree 1 the curve is
// the polygon with c(k/n) = P_k exactly. The pose is applied to the control points (a B-spline is
// invariant under similarity transforms).
class BSplineCurve final : public CurveBase {
public:
  BSplineCurve(const std::vector<Vec2>& localPoints, int degree, const Pose& pose)
      : local_(localPoints), degree_(degree), scale_(pose.scale) {
    posed_.reserve(local_.size());
    for (const Vec2& p : local_) posed_.push_back(pose.apply(p));
  }
  Vec2 point(double sigma) const override {
    int span = 0;
    double t = 0.0;
    locate(sigma, &span, &t);
    if (degree_ == 1) {
      const Vec2& p0 = posed_[index(span)];
      const Vec2& p1 = posed_[index(span + 1)];
      return t == 0.0 ? p0 : Vec2((1.0 - t) * p0 + t * p1);
    }
    Buffer buffer(degree_ + 1);
    Vec2* d = buffer.data();
    const int first = span - degree_ / 2;
    for (int i = 0; i <= degree_; ++i) d[i] = posed_[index(first + i)];
    return deBoorUniform(d, degree_, t);
  }
  /// From above at a knot: the derivative of span j at its start.
  Vec2 tangent(double sigma) const override {
    int span = 0;
    double t = 0.0;
    locate(sigma, &span, &t);
    const double n = static_cast<double>(posed_.size());
    const int first = span - degree_ / 2;
    if (degree_ == 1) return n * (posed_[index(first + 1)] - posed_[index(first)]);
    // The derivative is a B-spline of degree p - 1 over the control point differences.
    Buffer buffer(degree_);
    Vec2* d = buffer.data();
    for (int i = 1; i <= degree_; ++i) d[i - 1] = posed_[index(first + i)] - posed_[index(first + i - 1)];
    return n * deBoorUniform(d, degree_ - 1, t);
  }
  double area() const override {
    if (degree_ == 1) return polygonArea(local_) * scale_ * scale_;  // the control polygon, exact
    // Green's theorem per span: the integrand is a polynomial of degree 2p - 1 in the span
    // parameter, which the 15-point Kronrod rule integrates exactly up to p = 11. Once: a setup asks
    // for it several times.
    std::call_once(areaOnce_, [this] { area_ = ClosedCurve::area(); });
    return area_;
  }
  std::vector<double> breakpoints() const override {
    std::vector<double> knots(posed_.size());
    for (std::size_t k = 0; k < knots.size(); ++k)
      knots[k] = static_cast<double>(k) / static_cast<double>(knots.size());
    return knots;
  }

private:
  // Control points of one span: on the stack for the usual low degrees.
  class Buffer {
  public:
    explicit Buffer(int size) {
      if (size > static_cast<int>(small_.size()))
        large_.resize(static_cast<std::size_t>(size));
      else
        small_.fill(Vec2::Zero());
    }
    Vec2* data() { return large_.empty() ? small_.data() : large_.data(); }

  private:
    std::array<Vec2, 16> small_;
    std::vector<Vec2> large_;
  };

  std::size_t index(int i) const {
    const int n = static_cast<int>(posed_.size());
    return static_cast<std::size_t>(((i % n) + n) % n);
  }
  // Span and position in it. sigma * n lands within rounding of an integer for sigma = k/n (for
  // example (1/49) * 49 = 0.999...); it is snapped so that c(k/n) is control point k exactly.
  void locate(double sigma, int* span, double* t) const {
    const int n = static_cast<int>(posed_.size());
    double u = wrapUnit(sigma) * n;
    if (!std::isfinite(u)) {  // a non-finite sigma: span 0, and the NaN goes on into the point
      *span = 0;
      *t = std::numeric_limits<double>::quiet_NaN();
      return;
    }
    const double nearest = std::round(u);
    if (std::abs(u - nearest) <= 4.0 * kEps * n) u = nearest;
    int j = static_cast<int>(std::floor(u));
    double local = u - j;
    if (j >= n) {
      j = 0;
      local = 0.0;
    }
    *span = j;
    *t = local;
  }

  std::vector<Vec2> local_;  // m, before the pose
  std::vector<Vec2> posed_;  // m
  int degree_;
  double scale_;
  mutable std::once_flag areaOnce_;
  mutable double area_ = 0.0;  // m^2, for degree > 1
};

// ---------------------------------------------------------------------------------------------
// Validation of a ShapeSpec: every message starts with the parameter's name.
std::string formatPoint(const Vec2& p) {
  std::ostringstream out;
  out << '(' << p.x() << ", " << p.y() << ')';
  return out.str();
}

[[noreturn]] void reject(const std::string& name, const std::string& what) {
  throw std::invalid_argument(name + ": " + what);
}
void requireShapeParameterFinite(const std::string& name, double v) {
  if (!std::isfinite(v)) reject(name, "must be finite, got " + formatNumber(v));
}
void requireShapeParameterPositive(const std::string& name, double v) {
  requireShapeParameterFinite(name, v);
  if (!(v > 0.0)) reject(name, "must be > 0, got " + formatNumber(v));
}
void requireShapeSize(const std::string& name, double v) {
  requireShapeParameterPositive(name, v);
  // Every place in a scenario lies within 1000 m of the origin; a larger size read as an area problem
  // ("encloses no area (1e11 m^2)") or a non-finite area.
  if (v > kMaxSceneCoordinate) reject(name, "must be <= 1000 m, got " + formatNumber(v) + " m");
}

void validatePoints(const ShapeSpec& spec, bool polygonal) {
  const std::size_t n = spec.points.size();
  if (n < 3) reject("points", "need at least 3, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = spec.points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
      reject("points[" + std::to_string(i) + "]", "must be finite, got " + formatPoint(p));
  }
  // A polygon edge of zero length has no direction: its tangent would vanish.
  if (polygonal) {
    for (std::size_t i = 0; i < n; ++i) {
      if (spec.points[i] == spec.points[(i + 1) % n])
        reject("points[" + std::to_string((i + 1) % n) + "]",
               "coincides with points[" + std::to_string(i) + "], got " + formatPoint(spec.points[i]));
    }
  }
}

/// Zero and clockwise areas are rejected for point lists (the analytic shapes are positive by construction
/// of their parameters, unless a size under- or overflows).
void validateArea(const ShapeSpec& spec, const ClosedCurve& curve) {
  const double area = curve.area();
  const bool fromPoints = spec.kind == ShapeKind::Polygon || spec.kind == ShapeKind::BSpline;
  if (!fromPoints) {
    const std::string name = spec.kind == ShapeKind::Circle || spec.kind == ShapeKind::Star ? "radius" : "a";
    if (!std::isfinite(area) || !(area > 0.0))
      reject(name, "gives an area of " + formatNumber(area) + " m^2 (size out of range)");
    return;
  }
  Eigen::Vector2d lo = spec.points.front(), hi = spec.points.front();
  for (const Vec2& p : spec.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - lo).norm() * spec.scale;
  if (!std::isfinite(area) || !(std::abs(area) > 1e-12 * extent * extent))
    reject("points", "enclose zero area (signed area " + formatNumber(area) + " m^2)");
  if (area < 0.0)
    reject("points",
           "are clockwise (signed area " + formatNumber(area) + " m^2); list them counter-clockwise");
}

Vec2 segmentClosestPoint(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

double orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}
int sign(double v) { return (v > 0.0) - (v < 0.0); }
bool withinBox(const Vec2& a, const Vec2& b, const Vec2& p) {
  return p.x() >= std::min(a.x(), b.x()) && p.x() <= std::max(a.x(), b.x()) &&
         p.y() >= std::min(a.y(), b.y()) && p.y() <= std::max(a.y(), b.y());
}
/// True when the closed segments ab and cd share a point (touching counts).
bool segmentsIntersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = sign(orientation(a, b, c)), o2 = sign(orientation(a, b, d));
  const int o3 = sign(orientation(c, d, a)), o4 = sign(orientation(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;  // a proper crossing
  return (o1 == 0 && withinBox(a, b, c)) || (o2 == 0 && withinBox(a, b, d)) ||
         (o3 == 0 && withinBox(c, d, a)) || (o4 == 0 && withinBox(c, d, b));
}

}  // namespace

// -------------------------------------------------------------------------------------------------
std::string toString(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::Circle: return "circle";
    case ShapeKind::Ellipse: return "ellipse";
    case ShapeKind::Superellipse: return "superellipse";
    case ShapeKind::Star: return "star";
    case ShapeKind::Polygon: return "polygon";
    case ShapeKind::BSpline: return "bspline";
  }
  return "unknown";
}

bool shapeKindFromString(const std::string& name, ShapeKind* kind) {
  static constexpr std::array<ShapeKind, 6> kinds = {ShapeKind::Circle,       ShapeKind::Ellipse,
                                                     ShapeKind::Superellipse, ShapeKind::Star,
                                                     ShapeKind::Polygon,      ShapeKind::BSpline};
  for (ShapeKind k : kinds) {
    if (toString(k) == name) {
      if (kind) *kind = k;
      return true;
    }
  }
  return false;
}

ShapeSpec paperSquare(double a) {
  ShapeSpec spec;
  spec.kind = ShapeKind::BSpline;
  spec.degree = 1;
  spec.points = {Vec2(a, 0.0), Vec2(0.0, a), Vec2(-a, 0.0), Vec2(0.0, -a)};
  return spec;
}

ShapeSpec paperEllipse(double a, double b) {
  ShapeSpec spec;
  spec.kind = ShapeKind::Ellipse;
  spec.a = a;
  spec.b = b;
  return spec;
}

ShapeSpec paperCircle(double radius) {
  ShapeSpec spec;
  spec.kind = ShapeKind::Circle;
  spec.radius = radius;
  return spec;
}

// -------------------------------------------------------------------------------------------------
// What every closed curve derives from point() and tangent().

double ClosedCurve::area() const {
  // Green's theorem, A = 1/2 closed integral of (x y' - y x') dsigma, about c(0) to limit cancellation.
  const std::vector<double> edges = panelEdges(*this, 64);
  const Vec2 ref = point(0.0);
  double size = 0.0;
  for (std::size_t j = 0; j + 1 < edges.size(); ++j) size = std::max(size, (point(edges[j]) - ref).norm());
  auto integrand = [this, &ref](double s) {
    const Vec2 p = point(s) - ref;
    const Vec2 t = tangent(s);
    return 0.5 * (p.x() * t.y() - p.y() * t.x());
  };
  const double tol = 1e-16 * size * size / static_cast<double>(edges.size()) + 1e-300;
  double area = 0.0;
  for (std::size_t j = 0; j + 1 < edges.size(); ++j)
    area += integrate(integrand, edges[j], edges[j + 1], tol);
  return area;
}

double ClosedCurve::perimeter() const {
  return withArcTable(*this, [](const ArcTable& table) { return table.cumulative.back(); });
}

std::vector<Vec2> ClosedCurve::sample(int n) const {
  std::vector<Vec2> points;
  if (n <= 0) return points;
  points.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) points.push_back(point(static_cast<double>(k) / n));
  return points;
}

std::vector<double> ClosedCurve::arcLengthParameters(int n) const {
  if (n <= 0) return {};
  return withArcTable(*this, [this, n](const ArcTable& table) {
    const std::vector<double>& edges = table.edges;
    const std::vector<double>& cum = table.cumulative;
    const double total = cum.back();
    const std::size_t panels = edges.size() - 1;
    const double snap = 1e-14 * total;  // a target this close to a panel edge is that edge (corner-exact)
    const double tol = 1e-16 * total / static_cast<double>(panels) + 1e-300;
    auto f = [this](double s) { return speed(*this, s); };
    std::vector<double> sigma(static_cast<std::size_t>(n), 0.0);
    for (int k = 1; k < n; ++k) {
      const double target = total * k / n;
      std::size_t j =
          static_cast<std::size_t>(std::upper_bound(cum.begin(), cum.end(), target) - cum.begin());
      j = std::clamp<std::size_t>(j, 1, panels) - 1;  // cum[j] <= target < cum[j + 1]
      const double remaining = target - cum[j];
      if (remaining <= snap) {
        sigma[static_cast<std::size_t>(k)] = edges[j];
        continue;
      }
      if (cum[j + 1] - target <= snap) {
        sigma[static_cast<std::size_t>(k)] = edges[j + 1];
        continue;
      }
      // Newton on s(x) - s(edge_j) = remaining, safeguarded by bisection of [lo, hi].
      double lo = edges[j], hi = edges[j + 1];
      double x = lo + (hi - lo) * remaining / (cum[j + 1] - cum[j]);
      for (int it = 0; it < 60; ++it) {
        const double residual = integrate(f, edges[j], x, tol) - remaining;
        if (residual == 0.0) break;
        (residual > 0.0 ? hi : lo) = x;
        const double v = f(x);
        double next = v > 0.0 ? x - residual / v : 0.5 * (lo + hi);
        // A Newton step below rounding: x is the root as closely as a double can tell (and x itself is
        // now an end of the bracket, so the test below would throw it away for a bisection).
        if (next == x) break;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        const bool converged = std::abs(next - x) <= 2.0 * kEps * std::max(1.0, std::abs(x));
        x = next;
        if (converged || hi - lo <= 2.0 * kEps) break;
      }
      sigma[static_cast<std::size_t>(k)] = x;
    }
    return sigma;
  });
}

std::vector<Vec2> ClosedCurve::resampleArcLength(int n) const {
  std::vector<Vec2> points;
  for (double s : arcLengthParameters(n)) points.push_back(point(s));
  return points;
}

bool ClosedCurve::selfIntersects() const {
  // A dense polygon whose vertices include every breakpoint, so a polygon's own corners are kept.
  const std::vector<double> edges = panelEdges(*this, 2048);
  std::vector<Vec2> polygon;
  polygon.reserve(edges.size() - 1);
  for (std::size_t j = 0; j + 1 < edges.size(); ++j) polygon.push_back(point(edges[j]));
  return polygonSelfIntersects(polygon);
}

Vec2 ClosedCurve::centroid() const {
  // Green's theorem: A x_c = 1/2 closed integral of x^2 dy, A y_c = -1/2 closed integral of y^2 dx,
  // in coordinates relative to c(0).
  const std::vector<double> edges = panelEdges(*this, 64);
  const Vec2 ref = point(0.0);
  double size = 0.0;
  for (std::size_t j = 0; j + 1 < edges.size(); ++j) size = std::max(size, (point(edges[j]) - ref).norm());
  // 1e-13 relative: a tighter request only makes the adaptive rule split to its piece limit.
  const double tol = 1e-13 * size * size * size / static_cast<double>(edges.size()) + 1e-300;
  auto mx = [this, &ref](double s) {
    const Vec2 p = point(s) - ref;
    return 0.5 * p.x() * p.x() * tangent(s).y();
  };
  auto my = [this, &ref](double s) {
    const Vec2 p = point(s) - ref;
    return -0.5 * p.y() * p.y() * tangent(s).x();
  };
  double momentX = 0.0, momentY = 0.0;
  for (std::size_t j = 0; j + 1 < edges.size(); ++j) {
    momentX += integrate(mx, edges[j], edges[j + 1], tol);
    momentY += integrate(my, edges[j], edges[j + 1], tol);
  }
  const double a = area();
  return ref + Vec2(momentX / a, momentY / a);
}

// -------------------------------------------------------------------------------------------------
std::unique_ptr<ClosedCurve> makeCurve(const ShapeSpec& spec) {
  std::unique_ptr<ClosedCurve> curve;
  switch (spec.kind) {
    case ShapeKind::Circle: requireShapeSize("radius", spec.radius); break;
    case ShapeKind::Ellipse:
      requireShapeSize("a", spec.a);
      requireShapeSize("b", spec.b);
      break;
    case ShapeKind::Superellipse:
      requireShapeSize("a", spec.a);
      requireShapeSize("b", spec.b);
      requireShapeParameterPositive("exponent", spec.exponent);
      // Beyond these the shape is a cross or a rectangle to rounding; below n = 0.0117 Gamma(1 + 2/n)
      // overflows.
      if (!(spec.exponent >= kMinSuperellipseExponent && spec.exponent <= kMaxSuperellipseExponent))
        reject("exponent", "must be in [0.1, 100], got " + formatNumber(spec.exponent));
      break;
    case ShapeKind::Star:
      requireShapeSize("radius", spec.radius);
      if (spec.lobes < 2 || spec.lobes > kMaxStarLobes)
        reject("lobes", "must be in [2, 64], got " + std::to_string(spec.lobes));
      requireShapeParameterFinite("amplitude", spec.amplitude);
      if (!(spec.amplitude >= 0.0 && spec.amplitude < 1.0))
        reject("amplitude", "must be in [0, 1), got " + formatNumber(spec.amplitude));
      break;
    case ShapeKind::Polygon: validatePoints(spec, true); break;
    case ShapeKind::BSpline: {
      // The area's quadrature is exact up to degree 11 (BSplineCurve::area), and a point costs degree^2.
      if (spec.degree < 1 || spec.degree > kMaxBSplineDegree)
        reject("degree", "must be in [1, 11], got " + std::to_string(spec.degree));
      validatePoints(spec, spec.degree == 1);
      const int n = static_cast<int>(spec.points.size());
      if (spec.degree >= n)
        reject("degree", "must be < the number of points (" + std::to_string(n) + "), got " +
                             std::to_string(spec.degree));
      break;
    }
    default: reject("kind", "unknown shape kind " + std::to_string(static_cast<int>(spec.kind)));
  }
  if (!std::isfinite(spec.center.x()) || !std::isfinite(spec.center.y()))
    reject("center", "must be finite, got " + formatPoint(spec.center));
  requireShapeParameterFinite("rotation", spec.rotation);
  requireShapeParameterPositive("scale", spec.scale);
  // The scaled shape's reach from its centre (a point list's from the origin of its points), m.
  double reach = 0.0;
  switch (spec.kind) {
    case ShapeKind::Ellipse:
    case ShapeKind::Superellipse: reach = std::max(spec.a, spec.b); break;
    case ShapeKind::Star: reach = spec.radius * (1.0 + spec.amplitude); break;
    case ShapeKind::Polygon:
    case ShapeKind::BSpline:
      for (const Vec2& p : spec.points) reach = std::max(reach, p.norm());
      break;
    default: reach = spec.radius;
  }
  if (!(spec.scale * reach <= kMaxSceneCoordinate))
    reject("scale", "makes the shape reach " + formatNumber(spec.scale * reach) +
                        " m from its centre; at most 1000 m");

  const Pose pose = poseOf(spec);
  switch (spec.kind) {
    case ShapeKind::Circle: curve = std::make_unique<EllipseCurve>(spec.radius, spec.radius, pose); break;
    case ShapeKind::Ellipse: curve = std::make_unique<EllipseCurve>(spec.a, spec.b, pose); break;
    case ShapeKind::Superellipse:
      curve = std::make_unique<SuperellipseCurve>(spec.a, spec.b, spec.exponent, pose);
      break;
    case ShapeKind::Star:
      curve = std::make_unique<StarCurve>(spec.radius, spec.lobes, spec.amplitude, pose);
      break;
    case ShapeKind::Polygon: curve = std::make_unique<BSplineCurve>(spec.points, 1, pose); break;
    case ShapeKind::BSpline: curve = std::make_unique<BSplineCurve>(spec.points, spec.degree, pose); break;
  }
  validateArea(spec, *curve);
  return curve;
}

// -------------------------------------------------------------------------------------------------
double polygonArea(const std::vector<Vec2>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return 0.0;
  const Vec2& ref = polygon.front();  // about the first vertex: no cancellation far from the origin
  double twice = 0.0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 p = polygon[i] - ref, q = polygon[i + 1] - ref;
    twice += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * twice;
}

double distanceToPolygon(const Vec2& p, const std::vector<Vec2>& polygon) {
  if (polygon.empty()) return std::numeric_limits<double>::infinity();
  double best = (p - polygon.front()).norm();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 q = segmentClosestPoint(p, polygon[i], polygon[(i + 1) % polygon.size()]);
    best = std::min(best, (p - q).norm());
  }
  return best;
}

bool polygonSelfIntersects(const std::vector<Vec2>& polygon) {
  const std::size_t n = polygon.size();
  if (n < 3) return false;
  auto start = [&](std::size_t e) -> const Vec2& { return polygon[e]; };
  auto end = [&](std::size_t e) -> const Vec2& { return polygon[(e + 1) % n]; };
  // Sweep over x: only edges whose x-ranges overlap are compared, O(n log n) for usual curves.
  std::vector<std::size_t> order(n);
  for (std::size_t e = 0; e < n; ++e) order[e] = e;
  auto minX = [&](std::size_t e) { return std::min(start(e).x(), end(e).x()); };
  auto maxX = [&](std::size_t e) { return std::max(start(e).x(), end(e).x()); };
  std::sort(order.begin(), order.end(), [&](std::size_t l, std::size_t r) { return minX(l) < minX(r); });
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t e = order[i];
    for (std::size_t j = i + 1; j < n && minX(order[j]) <= maxX(e); ++j) {
      const std::size_t f = order[j];
      const bool fFollows = f == (e + 1) % n, eFollows = e == (f + 1) % n;
      if (fFollows || eFollows) {
        // Neighbours share a vertex; they overlap elsewhere only when the polygon folds back on itself.
        const std::size_t first = fFollows ? e : f, second = fFollows ? f : e;
        const Vec2& shared = end(first);
        const Vec2 back = start(first) - shared, forward = end(second) - shared;
        const bool collinear = back.x() * forward.y() - back.y() * forward.x() == 0.0;
        if (collinear && back.dot(forward) > 0.0) return true;
        continue;
      }
      if (segmentsIntersect(start(e), end(e), start(f), end(f))) return true;
    }
  }
  return false;
}

}  // namespace rheo
