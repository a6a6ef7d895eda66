#pragma once
// The mean distance of points to a closed polygon (the boundary error: boundary nodes against the desired
// curve's polygon), evaluated at every sample.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace rheo {

/// Each point remembers its last closest segment, and the search looks there first: the boundary moves
/// little between samples. The first call for a point searches all segments. A point that jumps past a
/// bump of a non-convex polygon between two calls may stay at a local minimum of the distance.
class BoundaryDistance {
public:
  using Vec2 = Eigen::Vector2d;
  explicit BoundaryDistance(const std::vector<Vec2>& polygon) : n_(static_cast<int>(polygon.size())) {
    // Segment s at index s + 1, with the last segment copied before the first and the first two after
    // the last: a segment's neighbours are then next to it, also across the seam.
    for (int slot = 0; slot < n_ + 3; ++slot) {
      const int s = n_ == 0 ? 0 : (slot - 1 + n_) % n_;
      const Vec2 a = n_ == 0 ? Vec2::Zero() : polygon[static_cast<size_t>(s)];
      const Vec2 ab = n_ == 0 ? Vec2::Zero() : Vec2(polygon[static_cast<size_t>((s + 1) % n_)] - a);
      ax_.push_back(a.x());
      ay_.push_back(a.y());
      abx_.push_back(ab.x());
      aby_.push_back(ab.y());
      inverseLengthSquared_.push_back(1.0 / std::max(ab.squaredNorm(), 1e-300));
    }
    for (int first = 0; first < n_; first += kBlock) {
      const int end = std::min(n_, first + kBlock);  // the block's last segment ends at vertex `end`
      Vec2 centre = Vec2::Zero();
      for (int v = first; v <= end; ++v) centre += polygon[static_cast<size_t>(v % n_)];
      centre /= end - first + 1;
      double radius = 0.0;
      for (int v = first; v <= end; ++v)
        radius = std::max(radius, (polygon[static_cast<size_t>(v % n_)] - centre).norm());
      blocks_.push_back({centre.x(), centre.y(), radius * (1.0 + 1e-12)});
    }
  }
  double meanDistance(const std::vector<Vec2>& points) {
    squared_.resize(points.size());
    squaredDistances(points, squared_.data(), nullptr);
    double sum = 0.0;
    for (double d2 : squared_) sum += std::sqrt(d2);
    return points.empty() ? 0.0 : sum / static_cast<double>(points.size());
  }

  /// Point k's squared distance at p (m^2), after a call of squaredDistances() for all of them.
  double squaredDistanceOf(size_t k, const Vec2& p) { return squaredDistance(p.x(), p.y(), cache_[k]); }
  /// The part of segment s closest to a point: its feature is 4 s + the part. Left is the interior's side
  /// of a counter-clockwise polygon; a point on the segment counts as left.
  enum SegmentPart { kInteriorLeft = 0, kStart = 1, kEnd = 2, kInteriorRight = 3 };
  static constexpr int kNoFeature = -1;  // of any point, when the polygon is empty
  static bool onInterior(int feature) {
    const int part = feature % 4;
    return feature >= 0 && (part == kInteriorLeft || part == kInteriorRight);
  }
  /// The squared distance of each point (m^2) and the feature of the polygon closest to it. While a point
  /// keeps its feature, its squared distance is a quadratic function of its position; on an interior
  /// its distance is linear in it. feature may be nullptr.
  void squaredDistances(const std::vector<Vec2>& points, double* squared, int* feature) {
    if (cache_.size() != points.size()) cache_.assign(points.size(), -1);
    for (size_t k = 0; k < points.size(); ++k) {
      const double px = points[k].x(), py = points[k].y();
      squared[k] = squaredDistance(px, py, cache_[k]);
      if (!feature) continue;
      if (n_ == 0) {
        feature[k] = kNoFeature;
        continue;
      }
      const int slot = cache_[k] + 1;  // segment s is stored at s + 1
      const auto i = static_cast<size_t>(slot);
      const double dx = px - ax_[i], dy = py - ay_[i];
      const double t = (dx * abx_[i] + dy * aby_[i]) * inverseLengthSquared_[i];
      const bool right = dx * aby_[i] - dy * abx_[i] > 0.0;
      feature[k] = 4 * cache_[k] + (t <= 0.0   ? kStart
                                    : t >= 1.0 ? kEnd
                                    : right    ? kInteriorRight
                                               : kInteriorLeft);
    }
  }

private:
  // Squared distances to the segments s and s + 1 (s may be -1 or n), m^2.
  Eigen::Array2d pairSquaredDistance(double px, double py, int s) const {
    using Map = Eigen::Map<const Eigen::Array2d>;
    const int slot = s + 1;  // segment s is stored at s + 1 (see the constructor)
    const auto i = static_cast<size_t>(slot);
    const Eigen::Array2d ax = Map(&ax_[i]), ay = Map(&ay_[i]), abx = Map(&abx_[i]), aby = Map(&aby_[i]);
    const Eigen::Array2d t =
        (((px - ax) * abx + (py - ay) * aby) * Map(&inverseLengthSquared_[i])).max(0.0).min(1.0);
    const Eigen::Array2d ex = ax + t * abx - px, ey = ay + t * aby - py;
    return ex * ex + ey * ey;
  }
  double segmentSquaredDistance(double px, double py, int s) const {
    const int slot = s + 1;  // segment s is stored at s + 1 (see the constructor)
    const auto i = static_cast<size_t>(slot);
    const double dx = px - ax_[i], dy = py - ay_[i];
    const double t = std::clamp((dx * abx_[i] + dy * aby_[i]) * inverseLengthSquared_[i], 0.0, 1.0);
    const double ex = ax_[i] + t * abx_[i] - px, ey = ay_[i] + t * aby_[i] - py;
    return ex * ex + ey * ey;
  }
  double squaredDistance(double px, double py, int& cached) const {
    const int n = n_;
    if (n == 0) return 0.0;
    if (cached < 0) return closestSegment(px, py, cached);  // first call
    // Later calls: walk downhill from the last closest segment to the nearest local minimum, forwards
    // and, when forwards does not descend, backwards. Mostly the segment is still the closest: its
    // neighbours, evaluated together with it, say so.
    const Eigen::Array2d before = pairSquaredDistance(px, py, cached - 1);  // cached - 1, cached
    const Eigen::Array2d after = pairSquaredDistance(px, py, cached + 1);   // cached + 1, cached + 2
    double best = before(1);
    if (after(0) < best) {
      best = after(0);
      cached = cached + 1 == n ? 0 : cached + 1;
      for (int step = 1; step < n; ++step) {
        const int next = cached + 1 == n ? 0 : cached + 1;
        const double d = segmentSquaredDistance(px, py, next);
        if (d >= best) break;
        best = d, cached = next;
      }
    } else if (before(0) < best) {
      best = before(0);
      cached = cached == 0 ? n - 1 : cached - 1;
      for (int step = 1; step < n; ++step) {
        const int next = cached == 0 ? n - 1 : cached - 1;
        const double d = segmentSquaredDistance(px, py, next);
        if (d >= best) break;
        best = d, cached = next;
      }
    }
    return best;
  }
  // The first call's search over all segments: the closest one, the first of equals, as a plain scan
  // finds it. Blocks of segments whose bounding circle is farther than a distance already found are
  // skipped (with a margin for rounding).
  double closestSegment(double px, double py, int& cached) const {
    double bound = 1e300;  // m^2, an upper bound of the answer: the blocks' first segments
    for (size_t b = 0; b < blocks_.size(); ++b)
      bound = std::min(bound, segmentSquaredDistance(px, py, static_cast<int>(b) * kBlock));
    double best = 1e300;
    cached = 0;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const Block& block = blocks_[b];
      const double lower = std::hypot(px - block.cx, py - block.cy) - block.radius;
      if (lower > 0.0 && lower * lower > bound * (1.0 + 1e-9)) continue;
      const int end = std::min(n_, static_cast<int>(b + 1) * kBlock);
      for (int s = static_cast<int>(b) * kBlock; s < end; ++s)
        if (const double d = segmentSquaredDistance(px, py, s); d < best) best = d, cached = s;
      bound = std::min(bound, best);
    }
    return best;
  }
  static constexpr int kBlock = 64;
  struct Block {
    double cx, cy, radius;  // m, a circle around the block's segments
  };
  std::vector<Block> blocks_;
  int n_;
  std::vector<double> ax_, ay_, abx_, aby_;   // m, segment starts and directions (padded, see above)
  std::vector<double> inverseLengthSquared_;  // 1/m^2
  std::vector<int> cache_;
  std::vector<double> squared_;  // meanDistance()'s scratch
};

}  // namespace rheo
