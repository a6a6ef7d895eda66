#include "ui/scene_painter.h"

#include "ui/tension_colors.h"

#include <QFontMetricsF>
#include <QLinearGradient>
#include <QPainterPath>
#include <QPolygonF>
#include <algorithm>
#include <cmath>
#include <exception>

namespace rheo::ui {

namespace {

// The paper's colours: initial blue dashed, desired black dotted, achieved red solid (Figs. 7-8);
// initial contacts blue circles, targets red asterisks (Fig. 6).
const QColor kInitialColor(31, 119, 180);
const QColor kDesiredColor(20, 20, 20);
const QColor kBoundaryColor(200, 30, 30);
const QColor kTargetColor(214, 39, 40);
const QColor kUnreachableColor(230, 0, 180);
const QColor kArmColor(110, 110, 120);
const QColor kAssignmentColor(150, 150, 150);
const QColor kDesiredHandleColor(255, 140, 0);
const QColor kInitialHandleColor(31, 119, 180);
const QColor kFingerColor(160, 160, 170, 180);
const QColor kSlippingFingerColor(255, 150, 150, 180);
const QColor kForceArrowColor(235, 120, 0);  // orange: apart from the tension reds and blues
// m per N of a contact-force arrow: the paper's 1.78 N grip is drawn 18 mm long, under half the object.
constexpr double kForceArrowMetresPerNewton = 0.01;

QPolygonF toPolygon(const std::vector<Vec2>& points, const ViewTransform& view) {
  QPolygonF polygon;
  polygon.reserve(static_cast<qsizetype>(points.size()) + 1);
  for (const Vec2& p : points) polygon << view.toWidget(p);
  if (!points.empty()) polygon << view.toWidget(points.front());
  return polygon;
}

QPen cosmeticPen(const QColor& color, double width, Qt::PenStyle style = Qt::SolidLine) {
  QPen pen(color, width, style, Qt::RoundCap, Qt::RoundJoin);
  pen.setCosmetic(true);
  return pen;
}

void drawAsterisk(QPainter& p, const QPointF& c, double r) {
  for (int k = 0; k < 3; ++k) {
    const double a = M_PI / 2.0 + k * M_PI / 3.0;
    const QPointF d(r * std::cos(a), r * std::sin(a));
    p.drawLine(c - d, c + d);
  }
}

/// A line from tail to head with a filled head about 8 px long (pen and brush set by the caller).
void drawArrow(QPainter& p, const QPointF& tail, const QPointF& head) {
  const QPointF d = head - tail;
  const double length = std::hypot(d.x(), d.y());
  if (length < 1e-9) return;
  const QPointF u = d / length;
  const QPointF n(-u.y(), u.x());
  const double headLength = std::min(8.0, 0.5 * length);
  const QPointF base = head - u * headLength;
  p.drawLine(tail, base);
  p.drawPolygon(QPolygonF({head, base + n * (0.45 * headLength), base - n * (0.45 * headLength)}));
}

void drawCross(QPainter& p, const QPointF& c, double r) {
  p.drawLine(c + QPointF(-r, -r), c + QPointF(r, r));
  p.drawLine(c + QPointF(-r, r), c + QPointF(r, -r));
}

const std::vector<Vec2>& positionsOf(const SceneContent& content) {
  return content.nodes.size() == content.mesh.nodes.size() ? content.nodes : content.mesh.nodes;
}

void paintMesh(QPainter& p, const SceneContent& content, const ViewTransform& view, double range) {
  const auto& nodes = positionsOf(content);
  const bool haveTension = content.tension.size() == content.mesh.elements.size();
  for (std::size_t e = 0; e < content.mesh.elements.size(); ++e) {
    const auto& el = content.mesh.elements[e];
    if (el[0] < 0 || el[1] < 0 || el[0] >= static_cast<int>(nodes.size()) ||
        el[1] >= static_cast<int>(nodes.size()))
      continue;
    const QColor color = haveTension ? tensionColor(content.tension[e], range) : QColor(190, 190, 190);
    p.setPen(cosmeticPen(color, haveTension ? 1.6 : 1.0));
    p.drawLine(view.toWidget(nodes[static_cast<std::size_t>(el[0])]),
               view.toWidget(nodes[static_cast<std::size_t>(el[1])]));
  }
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(60, 60, 60));
  for (const Vec2& n : nodes) p.drawEllipse(view.toWidget(n), 1.6, 1.6);
}

void paintBoundary(QPainter& p, const SceneContent& content, const ViewTransform& view) {
  const auto& nodes = positionsOf(content);
  if (content.mesh.boundary.empty()) return;
  QPolygonF polygon;
  for (int b : content.mesh.boundary)
    if (b >= 0 && b < static_cast<int>(nodes.size()))
      polygon << view.toWidget(nodes[static_cast<std::size_t>(b)]);
  if (polygon.isEmpty()) return;
  polygon << polygon.front();
  p.setPen(cosmeticPen(kBoundaryColor, 2.0));
  p.setBrush(Qt::NoBrush);
  p.drawPolyline(polygon);
}

void paintArms(QPainter& p, const SceneContent& content, const ViewTransform& view) {
  for (std::size_t c = 0; c < content.contacts.size(); ++c) {
    const Contact& contact = content.contacts[c];
    const QPointF base = view.toWidget(contact.base);
    Vec2 elbow;
    Vec2 tip;
    if (armJoints(content, static_cast<int>(c), &elbow, &tip)) {
      p.setPen(cosmeticPen(kArmColor, 2.4));
      p.drawLine(base, view.toWidget(elbow));
      p.drawLine(view.toWidget(elbow), view.toWidget(tip));
      p.setPen(cosmeticPen(kArmColor.darker(130), 1.0));
      p.setBrush(Qt::white);
      p.drawEllipse(view.toWidget(elbow), 2.5, 2.5);
    } else {
      p.setPen(cosmeticPen(kArmColor, 1.0, Qt::DashLine));
      p.drawLine(base, view.toWidget(contact.initial));
    }
    // The base: a small filled square, as a fixed joint is drawn in robotics sketches.
    p.setPen(cosmeticPen(kArmColor.darker(150), 1.0));
    p.setBrush(QColor(170, 170, 180));
    p.drawRect(QRectF(base - QPointF(3.5, 3.5), QSizeF(7.0, 7.0)));
  }
}

void paintPlan(QPainter& p, const SceneContent& content, const ViewTransform& view) {
  // Assignment lines of Fig. 6: from each initial contact to its planned target (not for a gripper,
  // whose targets are the contacts carried to the place pose).
  for (const Contact& c : content.contacts) {
    if (content.hasWorkCell) break;
    p.setPen(cosmeticPen(c.reachable ? kAssignmentColor : kUnreachableColor, 1.0));
    p.drawLine(view.toWidget(c.initial), view.toWidget(c.target));
  }
  p.setBrush(Qt::NoBrush);
  for (const Contact& c : content.contacts) {
    p.setPen(cosmeticPen(kInitialColor, 1.3));
    p.drawEllipse(view.toWidget(c.initial), 4.5, 4.5);
  }
  for (const Contact& c : content.contacts) {
    if (c.reachable) {
      p.setPen(cosmeticPen(kTargetColor, 1.4));
      drawAsterisk(p, view.toWidget(c.target), 4.5);
    } else {
      p.setPen(cosmeticPen(kUnreachableColor, 2.2));
      drawCross(p, view.toWidget(c.target), 6.0);
      p.drawEllipse(view.toWidget(c.target), 8.0, 8.0);
    }
  }
}

void paintContacts(QPainter& p, const SceneContent& content, const ViewTransform& view) {
  const auto& nodes = positionsOf(content);
  for (std::size_t c = 0; c < content.contacts.size(); ++c) {
    const int node = content.contacts[c].node;
    if (node < 0 || node >= static_cast<int>(nodes.size())) continue;
    const QPointF at = view.toWidget(nodes[static_cast<std::size_t>(node)]);
    const auto picked = content.pickedContacts.find(static_cast<int>(c));
    if (picked != content.pickedContacts.end()) {
      p.setPen(cosmeticPen(picked->second, 3.0));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(at, 8.0, 8.0);
    }
    const bool hot = static_cast<int>(c) == content.highlightedContact;
    p.setPen(cosmeticPen(Qt::black, hot ? 2.0 : 1.0));
    p.setBrush(hot ? QColor(255, 220, 0) : QColor(40, 40, 40));
    // Small enough that the initial-contact circle (r = 4.5 px) stays visible around it at t = 0.
    p.drawEllipse(at, hot ? 5.0 : 2.4, hot ? 5.0 : 2.4);
  }
}

void paintHandles(QPainter& p, const SceneContent& content, const ViewTransform& view) {
  if (content.controlPoints.empty()) return;
  const QColor color = content.editingDesired ? kDesiredHandleColor : kInitialHandleColor;
  p.setPen(cosmeticPen(color, 1.0, Qt::DashLine));
  p.setBrush(Qt::NoBrush);
  p.drawPolyline(toPolygon(content.controlPoints, view));
  p.setPen(cosmeticPen(color.darker(140), 1.2));
  p.setBrush(color);
  for (const Vec2& q : content.controlPoints)
    p.drawRect(QRectF(view.toWidget(q) - QPointF(4, 4), QSizeF(8, 8)));
}

// top: below the caption, which a narrow view would otherwise run into the legend's title.
void paintTensionLegend(QPainter& p, const QRectF& viewport, double top, double range) {
  const QFontMetricsF fm(p.font());
  const double h = 140.0;
  const double w = 12.0;
  const double labelWidth = fm.horizontalAdvance(QStringLiteral("-0.000e+00 N"));
  const QRectF bar(viewport.right() - labelWidth - w - 14.0, top + 6.0 + fm.height(), w, h);
  QLinearGradient gradient(bar.topLeft(), bar.bottomLeft());
  for (int k = 0; k <= 10; ++k)
    gradient.setColorAt(k / 10.0, tensionColor(range * (1.0 - 2.0 * k / 10.0), range));
  p.setPen(cosmeticPen(Qt::black, 1.0));
  p.setBrush(gradient);
  p.drawRect(bar);
  p.setPen(Qt::black);
  p.drawText(QPointF(bar.left() - 4.0, bar.top() - 6.0), QStringLiteral("Element tension"));
  const auto label = [&](double value, double y) {
    p.drawText(QPointF(bar.right() + 5.0, y + fm.ascent() / 2.5), QString::asprintf("%+.3g N", value));
  };
  label(range, bar.top());
  label(0.0, bar.center().y());
  label(-range, bar.bottom());
}

void paintSymbolLegend(QPainter& p, const QRectF& viewport, double top, bool gripper) {
  const QFontMetricsF fm(p.font());
  double y = top;
  const double x = viewport.left() + 12.0;
  const auto row = [&](const QString& text, auto&& drawSymbol) {
    drawSymbol(QPointF(x + 12.0, y + fm.height() / 2.0));
    p.setPen(Qt::black);
    p.drawText(QPointF(x + 30.0, y + fm.ascent()), text);
    y += fm.height() + 3.0;
  };
  row(QStringLiteral("initial shape"), [&](QPointF c) {
    p.setPen(cosmeticPen(kInitialColor, 1.6, Qt::DashLine));
    p.drawLine(c - QPointF(11, 0), c + QPointF(11, 0));
  });
  row(QStringLiteral("desired shape"), [&](QPointF c) {
    p.setPen(cosmeticPen(kDesiredColor, 1.8, Qt::DotLine));
    p.drawLine(c - QPointF(11, 0), c + QPointF(11, 0));
  });
  row(QStringLiteral("object boundary"), [&](QPointF c) {
    p.setPen(cosmeticPen(kBoundaryColor, 2.0));
    p.drawLine(c - QPointF(11, 0), c + QPointF(11, 0));
  });
  row(QStringLiteral("initial contact"), [&](QPointF c) {
    p.setPen(cosmeticPen(kInitialColor, 1.3));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(c, 4.0, 4.0);
  });
  row(QStringLiteral("planned target"), [&](QPointF c) {
    p.setPen(cosmeticPen(kTargetColor, 1.4));
    drawAsterisk(p, c, 4.5);
  });
  if (!gripper)
    row(QStringLiteral("unreachable target"), [&](QPointF c) {
      p.setPen(cosmeticPen(kUnreachableColor, 2.0));
      drawCross(p, c, 4.5);
    });
  if (gripper) {
    row(QStringLiteral("fingertip (red: slipping)"), [&](QPointF c) {
      p.setPen(cosmeticPen(QColor(40, 40, 40), 1.2));
      p.setBrush(kFingerColor);
      p.drawEllipse(c, 5.0, 5.0);
    });
    row(QStringLiteral("contact force (10 mm per N)"), [&](QPointF c) {
      p.setPen(cosmeticPen(kForceArrowColor, 2.2));
      p.setBrush(kForceArrowColor);
      drawArrow(p, c - QPointF(11, 0), c + QPointF(11, 0));
    });
    row(QStringLiteral("hand path, pick and place \u00d7"), [&](QPointF c) {
      p.setPen(cosmeticPen(QColor(44, 160, 44), 1.4, Qt::DashDotLine));
      p.drawLine(c - QPointF(11, 0), c + QPointF(11, 0));
    });
  } else {
    row(QStringLiteral("arm (base, elbow, tip)"), [&](QPointF c) {
      p.setPen(cosmeticPen(kArmColor, 2.4));
      p.drawLine(c - QPointF(10, 0), c + QPointF(10, -4));
    });
  }
}

void paintScaleBar(QPainter& p, const ViewTransform& view, const QRectF& viewport) {
  const double metres = niceScaleBarLength(view.pixelsPerMetre, 110.0);
  const double pixels = metres * view.pixelsPerMetre;
  const QPointF left(viewport.left() + 16.0, viewport.bottom() - 18.0);
  const QPointF right = left + QPointF(pixels, 0.0);
  p.setPen(cosmeticPen(Qt::black, 2.0));
  p.drawLine(left, right);
  p.drawLine(left + QPointF(0, -5), left + QPointF(0, 5));
  p.drawLine(right + QPointF(0, -5), right + QPointF(0, 5));
  const double mm = metres * 1000.0;
  const QString text =
      mm >= 1.0 ? QString::asprintf("%g mm", mm) : QString::asprintf("%g \u00b5m", mm * 1000.0);
  p.drawText(QPointF(left.x(), left.y() - 8.0), text);
}

void paintWorkCell(QPainter& p, const SceneContent& content, const ViewTransform& view) {
  if (!content.hasWorkCell) return;
  const WorkCellGeometry& cell = content.workCell;
  p.setPen(cosmeticPen(QColor(90, 90, 90), 1.0));
  p.setBrush(QColor(205, 205, 210));
  for (const auto& wall : cell.walls) {
    QPolygonF polygon;
    for (const Vec2& corner : wall) polygon << view.toWidget(corner);
    p.drawPolygon(polygon);
  }
  if (cell.path.size() >= 2) {
    QPolygonF path;
    for (const Vec2& q : cell.path) path << view.toWidget(q);
    p.setPen(cosmeticPen(QColor(44, 160, 44), 1.4, Qt::DashDotLine));
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(path);
  }
  p.setPen(cosmeticPen(QColor(44, 120, 44), 1.4));
  drawCross(p, view.toWidget(cell.pick), 5.0);
  drawCross(p, view.toWidget(cell.place), 5.0);
}

void paintFingers(QPainter& p, const SceneContent& content, const ViewTransform& view) {
  const double r = std::max(content.workCell.fingertipRadius * view.pixelsPerMetre, 3.0);
  for (std::size_t f = 0; f < content.fingers.size(); ++f) {
    const bool slip = f < content.fingerSlip.size() && content.fingerSlip[f];
    p.setPen(cosmeticPen(slip ? QColor(200, 0, 0) : QColor(40, 40, 40), slip ? 2.5 : 1.2));
    p.setBrush(slip ? kSlippingFingerColor : kFingerColor);
    p.drawEllipse(view.toWidget(content.fingers[f]), r, r);
  }
}

// The force each fingertip exerts on the object, as an arrow from the fingertip's rim along the force.
// For a friction pad the force is mostly its normal push, so the rim point along it is where the finger
// touches; an attached pad may pull, and its arrow then starts on the far side of the fingertip.
void paintFingerForces(QPainter& p, const SceneContent& content, const ViewTransform& view) {
  const std::size_t count = std::min(content.fingers.size(), content.fingerForces.size());
  p.setPen(cosmeticPen(kForceArrowColor, 2.2));
  p.setBrush(kForceArrowColor);
  for (std::size_t f = 0; f < count; ++f) {
    const Vec2& force = content.fingerForces[f];
    const double newtons = force.norm();
    if (!std::isfinite(newtons) || newtons * kForceArrowMetresPerNewton * view.pixelsPerMetre < 2.0) continue;
    const Vec2 direction = force / newtons;
    const Vec2 tail = content.fingers[f] + content.workCell.fingertipRadius * direction;
    drawArrow(p, view.toWidget(tail), view.toWidget(tail + newtons * kForceArrowMetresPerNewton * direction));
  }
}

}  // namespace

bool armJoints(const SceneContent& content, int c, Vec2* elbow, Vec2* tip) {
  if (c < 0 || c >= static_cast<int>(content.contacts.size()) ||
      c >= static_cast<int>(content.armAngles.size()))
    return false;
  try {
    const TwoLinkArm arm(content.arm, content.contacts[static_cast<std::size_t>(c)].base, content.elbowSign);
    const Eigen::Vector2d& q = content.armAngles[static_cast<std::size_t>(c)];
    *elbow = arm.elbow(q);
    *tip = arm.endEffector(q);
    return elbow->allFinite() && tip->allFinite();
  } catch (const std::exception&) {
    return false;
  }
}

QString fittedCaption(const QString& caption, const QFontMetricsF& fm, double width) {
  if (fm.horizontalAdvance(caption) <= width) return caption;
  const qsizetype split = caption.lastIndexOf(QStringLiteral("   "));
  if (split <= 0) return fm.elidedText(caption, Qt::ElideRight, width);
  const QString time = caption.mid(split);
  return fm.elidedText(caption.left(split), Qt::ElideRight,
                       std::max(0.0, width - fm.horizontalAdvance(time))) +
         time;
}

QRectF sceneWorldBounds(const SceneContent& content) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  const auto add = [&](const Vec2& p) {
    if (!p.allFinite()) return;
    x0 = std::min(x0, p.x());
    y0 = std::min(y0, p.y());
    x1 = std::max(x1, p.x());
    y1 = std::max(y1, p.y());
  };
  for (const Vec2& p : positionsOf(content)) add(p);
  for (const Vec2& p : content.initialOutline) add(p);
  for (const Vec2& p : content.desiredOutline) add(p);
  for (const Vec2& p : content.controlPoints) add(p);
  if (content.hasWorkCell) {
    for (const auto& wall : content.workCell.walls)
      for (const Vec2& corner : wall) add(corner);
    for (const Vec2& q : content.workCell.path) add(q);
  }
  for (const Vec2& f : content.fingers) add(f);
  for (std::size_t c = 0; c < content.contacts.size(); ++c) {
    if (!content.hasWorkCell) add(content.contacts[c].base);
    add(content.contacts[c].target);
    Vec2 elbow;
    Vec2 tip;
    if (armJoints(content, static_cast<int>(c), &elbow, &tip)) add(elbow);
  }
  if (x0 > x1) return QRectF(-0.05, -0.05, 0.1, 0.1);
  return QRectF(QPointF(x0, y0), QPointF(x1, y1));
}

void paintScene(QPainter& painter, const SceneContent& content, const ViewTransform& view,
                const QRectF& viewport, const SceneLayers& layers) {
  painter.save();
  painter.setClipRect(viewport);
  painter.fillRect(viewport, Qt::white);
  painter.setRenderHint(QPainter::Antialiasing, true);

  const double range = tensionLegendRange(content.tension);
  paintWorkCell(painter, content, view);
  // A gripper's fingers are not arms: its contacts have no arm to draw.
  if (layers.arms && !content.hasWorkCell) paintArms(painter, content, view);
  if (layers.mesh) paintMesh(painter, content, view, range);

  painter.setBrush(Qt::NoBrush);
  if (!content.initialOutline.empty()) {
    painter.setPen(cosmeticPen(kInitialColor, 1.6, Qt::DashLine));
    painter.drawPolyline(toPolygon(content.initialOutline, view));
  }
  paintBoundary(painter, content, view);
  if (!content.desiredOutline.empty()) {
    painter.setPen(cosmeticPen(kDesiredColor, 1.8, Qt::DotLine));
    painter.setBrush(Qt::NoBrush);
    painter.drawPolyline(toPolygon(content.desiredOutline, view));
  }
  if (layers.targets) paintPlan(painter, content, view);
  paintFingers(painter, content, view);
  paintFingerForces(painter, content, view);
  paintContacts(painter, content, view);
  paintHandles(painter, content, view);

  // Overlays in widget coordinates.
  const QFontMetricsF fm(painter.font());
  double textTop = viewport.top() + 8.0;
  painter.setPen(Qt::black);
  if (!content.caption.isEmpty()) {
    painter.drawText(QPointF(viewport.left() + 12.0, textTop + fm.ascent()),
                     fittedCaption(content.caption, fm, viewport.width() - 24.0));
    textTop += fm.height() + 6.0;
  }
  if (layers.legend) {
    paintSymbolLegend(painter, viewport, textTop, content.hasWorkCell);
    if (!content.tension.empty()) paintTensionLegend(painter, viewport, textTop, range);
  }
  if (layers.scaleBar) paintScaleBar(painter, view, viewport);
  if (!content.error.isEmpty()) {
    QFont bold = painter.font();
    bold.setBold(true);
    painter.setFont(bold);
    // Above the scale bar and its label (which reach 40 px up from the bottom).
    const QRectF box(viewport.left() + 12.0, viewport.bottom() - 104.0, viewport.width() - 24.0, 60.0);
    painter.setPen(QColor(180, 0, 0));
    painter.drawText(box, Qt::AlignRight | Qt::AlignBottom | Qt::TextWordWrap, content.error);
  }
  painter.restore();
}

}  // namespace rheo::ui
