#include "ui/series_decimation.h"

#include <algorithm>

namespace rheo::ui {

QVector<QPointF> decimateMinMax(const QVector<QPointF>& points, double x0, double x1, int buckets) {
  if (buckets < 1 || points.size() <= 4 * buckets || !(x1 > x0)) return points;
  const auto byX = [](const QPointF& p, double x) { return p.x() < x; };
  auto first = std::lower_bound(points.begin(), points.end(), x0, byX);
  auto last = std::lower_bound(points.begin(), points.end(), x1, byX);
  if (first != points.begin()) --first;  // the neighbour just left of the view
  if (last != points.end()) ++last;      // and just right of it
  QVector<QPointF> out;
  out.reserve(4 * buckets + 4);
  const double width = (x1 - x0) / buckets;
  auto it = first;
  while (it != last) {
    const int bucket = static_cast<int>(std::clamp((it->x() - x0) / width, -1.0, double(buckets)));
    auto end = it;
    while (end != last &&
           static_cast<int>(std::clamp((end->x() - x0) / width, -1.0, double(buckets))) == bucket)
      ++end;
    // [it, end) is one bucket: first, min, max, last in x order.
    auto lo = std::min_element(it, end, [](const QPointF& a, const QPointF& b) { return a.y() < b.y(); });
    auto hi = std::max_element(it, end, [](const QPointF& a, const QPointF& b) { return a.y() < b.y(); });
    const auto tail = end - 1;
    QVector<decltype(it)> keep = {it, lo, hi, tail};
    std::sort(keep.begin(), keep.end());
    keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
    for (auto k : keep) out.push_back(*k);
    it = end;
  }
  return out;
}

}  // namespace rheo::ui
