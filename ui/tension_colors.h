#pragma once
// The colour scale of element tension in the scene and its legend: a diverging map, blue for
// compression (T < 0), light grey at zero, red for tension (T > 0), symmetric about zero so the
// sign reads at a glance.
#include <QColor>
#include <vector>

namespace rheo::ui {

/// Colour of tension T (N) on a symmetric scale [-range, +range] (N, > 0); values outside clamp.
QColor tensionColor(double tension, double range);

/// A stable legend range for a set of tensions (N): the largest |T| rounded up to 1, 2 or 5 times
/// a power of ten, so the legend does not flicker from frame to frame. At least minimumRange.
double tensionLegendRange(const std::vector<double>& tensions, double minimumRange = 1e-3);

}  // namespace rheo::ui
