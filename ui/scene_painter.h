#pragma once
// Paints a SceneContent with a ViewTransform. One function for the screen and for exports, so the
// saved picture is the one on screen.
#include "ui/scene_content.h"
#include "ui/view_transform.h"

#include <QFontMetricsF>
#include <QPainter>
#include <QRectF>

namespace rheo::ui {

/// Paints into the rectangle `viewport` (device pixels of the painter, white background included).
void paintScene(QPainter& painter, const SceneContent& content, const ViewTransform& view,
                const QRectF& viewport, const SceneLayers& layers = {});

/// World bounds (m) of everything the scene draws: mesh, outlines, targets, bases, arms.
QRectF sceneWorldBounds(const SceneContent& content);

/// The caption as it fits in width (pixels of fm): its time, the part from its last three spaces on
/// ("   t = 1.20 s"), stays whole; the scenario name before it is cut short with an ellipsis.
QString fittedCaption(const QString& caption, const QFontMetricsF& fm, double width);

/// Elbow and tip (m) of contact c's arm from its base and angles; false without angles.
bool armJoints(const SceneContent& content, int c, Vec2* elbow, Vec2* tip);

}  // namespace rheo::ui
