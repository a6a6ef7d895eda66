#pragma once
// The mapping between the world (metres, y up) and a widget (pixels, y down) used by the scene view
// and by the scene's PNG/SVG export, so both draw the same picture.
#include "core/shape.h"

#include <QPointF>
#include <QRectF>
#include <QSizeF>

namespace rheo::ui {

struct ViewTransform {
  double pixelsPerMetre = 4000.0;  // px/m
  QPointF origin;                  // px, where the world origin (0, 0) lands in the widget

  QPointF toWidget(const Vec2& world) const {
    return {origin.x() + world.x() * pixelsPerMetre, origin.y() - world.y() * pixelsPerMetre};
  }
  Vec2 toWorld(const QPointF& widget) const {
    return {(widget.x() - origin.x()) / pixelsPerMetre, (origin.y() - widget.y()) / pixelsPerMetre};
  }
  /// Zooms by factor about a fixed widget point (the cursor), so the point under it stays put.
  void zoomAbout(const QPointF& widgetPoint, double factor) {
    origin = widgetPoint + (origin - widgetPoint) * factor;
    pixelsPerMetre *= factor;
  }
  void pan(const QPointF& deltaPixels) { origin += deltaPixels; }

  /// The transform that shows worldBounds (m) centred in a widget of the given size with a margin (px).
  static ViewTransform fit(const QRectF& worldBounds, const QSizeF& widgetSize, double marginPixels = 24.0);
};

/// The length of a scale bar near targetPixels long: 1, 2 or 5 times a power of ten millimetres, in m.
double niceScaleBarLength(double pixelsPerMetre, double targetPixels);

}  // namespace rheo::ui
