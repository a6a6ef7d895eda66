#pragma once
// The mean distance of points to a closed polygon (the boundary error: boundary nodes against the desired
// curve's polygon), evaluated at every sample.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <vector>

namespace rheo {

/// Each point remembers its last closest segment, and the search walks downhill from there: the boundary
/// moves little between samples. A walk alone can stop at a local minimum: inside a corner, or near a
/// concave part, the distance along the polygon has one minimum per side. So a point's walk is trusted
/// only within a distance of where the point was last certified. A certificate, at the point's place,
/// takes the walk's minimum d and its basin (the segments on either side up to a rise of `reach_`, or to
/// where the distance falls again, or to a turn of the polygon of 0.5 rad) and finds R, the distance of the
/// nearest segment outside the basin (all segments are searched when R < d). While the point stays within
/// (R - d) / 2 of that place, no segment outside the basin can come closer than the basin's best. The
/// turn limit keeps a basin to a nearly straight piece of the polygon, on which a nearby point's distance
/// has one minimum: a basin through a corner (a point beyond the corner's side sees the corner as the
/// closest point of the far side) let a second minimum appear on the far side as the point moved.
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
    Eigen::Vector2d low = Eigen::Vector2d::Constant(1e300), high = -low;
    for (const Vec2& v : polygon) low = low.cwiseMin(v), high = high.cwiseMax(v);
    reach_ = n_ == 0 ? 0.0 : 0.05 * (high - low).norm();
    // The turn at each vertex v, between segments v - 1 and v, rad.
    for (int v = 0; v < n_; ++v) {
      const Vec2 in = polygon[static_cast<size_t>(v)] - polygon[static_cast<size_t>((v - 1 + n_) % n_)];
      const Vec2 out = polygon[static_cast<size_t>((v + 1) % n_)] - polygon[static_cast<size_t>(v)];
      turn_.push_back(std::abs(std::atan2(in.x() * out.y() - in.y() * out.x(), in.dot(out))));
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
  /// Full searches so far (certificates), for tests and benchmarks.
  long certificates() const { return certificates_; }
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
    if (cache_.size() != points.size()) cache_.assign(points.size(), Track{});
    for (size_t k = 0; k < points.size(); ++k) {
      const double px = points[k].x(), py = points[k].y();
      squared[k] = squaredDistance(px, py, cache_[k]);
      if (!feature) continue;
      if (n_ == 0) {
        feature[k] = kNoFeature;
        continue;
      }
      const int slot = cache_[k].segment + 1;  // segment s is stored at s + 1
      const auto i = static_cast<size_t>(slot);
      const double dx = px - ax_[i], dy = py - ay_[i];
      const double t = (dx * abx_[i] + dy * aby_[i]) * inverseLengthSquared_[i];
      const bool right = dx * aby_[i] - dy * abx_[i] > 0.0;
      feature[k] = 4 * cache_[k].segment + (t <= 0.0   ? kStart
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
  // A point's search state: its closest segment at the last call, and where it was certified.
  struct Track {
    int segment = -1;
    double x = 0.0, y = 0.0;       // m, the place of the last certificate
    double trustedSquared = -1.0;  // m^2, how far from there a walk is trusted, squared
  };
  double squaredDistance(double px, double py, Track& track) {
    if (n_ == 0) return 0.0;
    const double mx = px - track.x, my = py - track.y;
    if (mx * mx + my * my < track.trustedSquared) return walk(px, py, track.segment);
    return certify(px, py, track);
  }
  // Walks downhill from segment `cached` to the nearest local minimum, forwards and, when forwards does not
  // descend, backwards; cached becomes that minimum. Mostly the segment is still the closest: its
  // neighbours, evaluated together with it, say so.
  double walk(double px, double py, int& cached) const {
    const int n = n_;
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
  // A certificate at (px, py) (the class comment). The walk's minimum is checked against the nearest
  // segment outside its basin; only when that is nearer (the walk stopped at a local minimum) does it
  // search all segments. The first call searches all.
  double certify(double px, double py, Track& track) {
    ++certificates_;
    double best = track.segment < 0 ? closestSegment(px, py, track.segment) : walk(px, py, track.segment);
    Basin basin = basinOf(px, py, track.segment, best);
    if (basin.outside < best) {
      best = closestSegment(px, py, track.segment);
      basin = basinOf(px, py, track.segment, best);
    }
    // Rounding: the basin's best and a segment outside it could differ by less than the error of the two.
    const double d = std::sqrt(best);
    const double trusted = 0.5 * (std::sqrt(basin.outside) - d) - 1e-12 * (d + reach_);
    track.x = px, track.y = py;
    track.trustedSquared = basin.whole ? 1e300 : trusted > 0.0 ? trusted * trusted : -1.0;
    return best;
  }
  struct Basin {
    double outside;  // m^2, the squared distance of the nearest segment outside, at most the cap
    bool whole;      // the basin is the whole polygon
  };
  // The basin of a local minimum `segment` at squared distance best: the segments on either side while
  // the distance does not fall, up to the cap (d + reach)^2.
  Basin basinOf(double px, double py, int segment, double best) const {
    const int n = n_;
    const double d = std::sqrt(best);
    const double cap = (d + reach_) * (d + reach_);
    int forward = 0, backward = 0;  // segments of the basin after and before the minimum
    double turned = 0.0;            // rad, the polygon's turning from the minimum on
    for (double previous = best; forward + backward < n - 1; ++forward) {
      const int s = segment + forward + 1 >= n ? segment + forward + 1 - n : segment + forward + 1;
      turned += turn_[static_cast<size_t>(s)];  // at vertex s, where segment s begins
      const double next = segmentSquaredDistance(px, py, s);
      if (next < previous || next >= cap || turned > kMaxBasinTurn) break;
      previous = next;
    }
    turned = 0.0;
    for (double previous = best; forward + backward < n - 1; ++backward) {
      const int s = segment - backward - 1 < 0 ? segment - backward - 1 + n : segment - backward - 1;
      turned += turn_[static_cast<size_t>(s + 1 == n ? 0 : s + 1)];  // at vertex s + 1, where segment s ends
      const double next = segmentSquaredDistance(px, py, s);
      if (next < previous || next >= cap || turned > kMaxBasinTurn) break;
      previous = next;
    }
    const int first = segment - backward < 0 ? segment - backward + n : segment - backward;
    const int length = forward + backward + 1;
    if (length == n) return {cap, true};
    double outside = cap;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (farBlock(blocks_[b], px, py, outside)) continue;
      const int end = std::min(n, static_cast<int>(b + 1) * kBlock);
      for (int s = static_cast<int>(b) * kBlock; s < end; ++s) {
        const int offset = s >= first ? s - first : s - first + n;  // from the basin's first segment
        if (offset >= length) outside = std::min(outside, segmentSquaredDistance(px, py, s));
      }
    }
    return {outside, false};
  }
  // The search over all segments: the closest one, the first of equals, as a plain scan finds it. Blocks
  // of segments whose bounding circle is farther than a distance already found are skipped (with a
  // margin for rounding).
  double closestSegment(double px, double py, int& cached) const {
    double bound = 1e300;  // m^2, an upper bound of the answer: the blocks' first segments
    for (size_t b = 0; b < blocks_.size(); ++b)
      bound = std::min(bound, segmentSquaredDistance(px, py, static_cast<int>(b) * kBlock));
    double best = 1e300;
    cached = 0;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      if (farBlock(blocks_[b], px, py, bound)) continue;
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
  // True when every segment of the block is farther from (px, py) than sqrt(bound) (bound in m^2), with a
  // margin for rounding.
  static bool farBlock(const Block& block, double px, double py, double bound) {
    const double dx = px - block.cx, dy = py - block.cy;
    const double reach = block.radius + std::sqrt(bound * (1.0 + 1e-9));
    return dx * dx + dy * dy > reach * reach;
  }
  std::vector<Block> blocks_;
  int n_;
  std::vector<double> ax_, ay_, abx_, aby_;   // m, segment starts and directions (padded, see above)
  std::vector<double> inverseLengthSquared_;  // 1/m^2
  // m, how far above its best a certificate follows the basin: 5 % of the polygon's size.
  double reach_ = 0.0;
  static constexpr double kMaxBasinTurn = 0.5;  // rad, how far the polygon may turn within a basin
  std::vector<double> turn_;                    // rad, |turn| at each vertex
  std::vector<Track> cache_;
  long certificates_ = 0;
  std::vector<double> squared_;  // meanDistance()'s scratch
};

}  // namespace rheo
