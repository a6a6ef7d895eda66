#pragma once
// Display decimation of long time series: per horizontal bucket keep the first, the smallest, the
// largest and the last point, so peaks survive and a 20 000-sample run draws as a few thousand
// points. Only the plots' display uses it; exports and the CSV files always use the full series.
#include <QPointF>
#include <QVector>

namespace rheo::ui {

/// Points of `points` (sorted by x) decimated into `buckets` equal x-intervals over [x0, x1].
/// Points outside [x0, x1] keep one neighbour on each side so lines leave the view correctly.
/// Returns the input unchanged when it is already short (<= 4 * buckets points).
QVector<QPointF> decimateMinMax(const QVector<QPointF>& points, double x0, double x1, int buckets);

}  // namespace rheo::ui
