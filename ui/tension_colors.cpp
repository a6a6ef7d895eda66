#include "ui/tension_colors.h"

#include <algorithm>
#include <cmath>

namespace rheo::ui {

namespace {
QColor mix(const QColor& a, const QColor& b, double t) {
  return QColor::fromRgbF(static_cast<float>(a.redF() + (b.redF() - a.redF()) * t),
                          static_cast<float>(a.greenF() + (b.greenF() - a.greenF()) * t),
                          static_cast<float>(a.blueF() + (b.blueF() - a.blueF()) * t));
}
}  // namespace

QColor tensionColor(double tension, double range) {
  static const QColor compression(33, 102, 172);            // blue
  static const QColor neutral(200, 200, 200);               // light grey, still visible on white
  static const QColor stretched(178, 24, 43);               // red
  if (!std::isfinite(tension)) return QColor(255, 0, 255);  // magenta: a broken state is obvious
  const double u = std::clamp(tension / std::max(range, 1e-300), -1.0, 1.0);
  return u >= 0.0 ? mix(neutral, stretched, u) : mix(neutral, compression, -u);
}

double tensionLegendRange(const std::vector<double>& tensions, double minimumRange) {
  double largest = 0.0;
  for (double t : tensions) {
    if (std::isfinite(t)) largest = std::max(largest, std::abs(t));
  }
  largest = std::max(largest, minimumRange);
  const double decade = std::pow(10.0, std::floor(std::log10(largest)));
  for (double mantissa : {1.0, 2.0, 5.0, 10.0}) {
    if (mantissa * decade >= largest * (1.0 - 1e-12)) return mantissa * decade;
  }
  return 10.0 * decade;
}

}  // namespace rheo::ui
