#include "ui/view_transform.h"

#include <algorithm>
#include <cmath>

namespace rheo::ui {

ViewTransform ViewTransform::fit(const QRectF& worldBounds, const QSizeF& widgetSize, double marginPixels) {
  ViewTransform view;
  const double usableW = std::max(1.0, widgetSize.width() - 2.0 * marginPixels);
  const double usableH = std::max(1.0, widgetSize.height() - 2.0 * marginPixels);
  // A degenerate box (one point) still gets a sensible zoom: 0.1 m across.
  const double w = std::max(worldBounds.width(), 1e-6);
  const double h = std::max(worldBounds.height(), 1e-6);
  view.pixelsPerMetre = std::min(usableW / w, usableH / h);
  if (worldBounds.width() <= 0.0 && worldBounds.height() <= 0.0) view.pixelsPerMetre = usableW / 0.1;
  const QPointF centreWorld = worldBounds.center();
  const QPointF centreWidget(widgetSize.width() / 2.0, widgetSize.height() / 2.0);
  view.origin = QPointF(centreWidget.x() - centreWorld.x() * view.pixelsPerMetre,
                        centreWidget.y() + centreWorld.y() * view.pixelsPerMetre);
  return view;
}

double niceScaleBarLength(double pixelsPerMetre, double targetPixels) {
  const double targetMetres = targetPixels / std::max(pixelsPerMetre, 1e-12);
  const double decade = std::pow(10.0, std::floor(std::log10(targetMetres)));
  double best = decade;
  for (double mantissa : {1.0, 2.0, 5.0, 10.0}) {
    if (mantissa * decade <= targetMetres) best = mantissa * decade;
  }
  return best;
}

}  // namespace rheo::ui
