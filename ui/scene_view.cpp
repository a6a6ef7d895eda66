#include "ui/scene_view.h"

#include "ui/scenario_document.h"
#include "ui/scenario_edits.h"
#include "ui/scene_painter.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QToolTip>
#include <QWheelEvent>
#include <cmath>

namespace rheo::ui {

namespace {
constexpr double kPickRadius = 9.0;  // px
constexpr double kClickSlop = 4.0;   // px a click may wander before it is a drag
}  // namespace

SceneView::SceneView(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  setAttribute(Qt::WA_OpaquePaintEvent);
  setToolTip({});
}

void SceneView::setContent(SceneContent content) {
  const int highlighted = content_.highlightedContact;
  content_ = std::move(content);
  if (highlighted < static_cast<int>(content_.contacts.size())) content_.highlightedContact = highlighted;
  // Refit only the first time: a refit on every edit would move the picture under a drag.
  if (!fitted_) fitToView();
  update();
}

void SceneView::setState(const SceneState& state) {
  if (state.nodes.size() == content_.mesh.nodes.size()) content_.nodes = state.nodes;
  content_.tension =
      state.tension.size() == content_.mesh.elements.size() ? state.tension : std::vector<double>{};
  if (state.armAngles.size() == content_.contacts.size()) content_.armAngles = state.armAngles;
  content_.fingers = state.fingers;
  content_.fingerSlip = state.fingerSlip;
  content_.fingerForces = state.fingerForces;
  content_.time = state.time;
  content_.caption = state.caption;
  update();
}

void SceneView::setPickedContacts(const std::map<int, QColor>& picked) {
  content_.pickedContacts = picked;
  update();
}

void SceneView::setError(const QString& error) {
  content_.error = error;
  update();
}

void SceneView::setView(const ViewTransform& view) {
  view_ = view;
  autoFit_ = false;
  update();
  emit viewChanged();
}

void SceneView::fitToView() {
  view_ = ViewTransform::fit(sceneWorldBounds(content_), size(), 28.0);
  autoFit_ = true;
  fitted_ = true;
  update();
  emit viewChanged();
}

void SceneView::zoomBy(double factor, const QPointF* about) {
  const QPointF centre = about ? *about : QPointF(width() / 2.0, height() / 2.0);
  view_.zoomAbout(centre, factor);
  autoFit_ = false;
  update();
  emit viewChanged();
}

ViewTransform SceneView::viewFor(const QSize& size) const {
  // Keep the on-screen framing: scale the view about the widget's centre to the new size.
  ViewTransform view = view_;
  const double factor =
      std::min(size.width() / double(std::max(1, width())), size.height() / double(std::max(1, height())));
  view.pixelsPerMetre *= factor;
  view.origin = QPointF(size.width() / 2.0, size.height() / 2.0) +
                (view_.origin - QPointF(width() / 2.0, height() / 2.0)) * factor;
  return view;
}

QImage SceneView::renderImage(const QSize& size, double devicePixelRatio) const {
  QImage image((QSizeF(size) * devicePixelRatio).toSize(), QImage::Format_ARGB32_Premultiplied);
  image.setDevicePixelRatio(devicePixelRatio);
  image.fill(Qt::white);
  QPainter painter(&image);
  painter.setFont(font());
  paintScene(painter, content_, viewFor(size), QRectF(QPointF(0, 0), QSizeF(size)), layers_);
  return image;
}

bool SceneView::savePng(const QString& path, const QSize& size, double devicePixelRatio) const {
  const QImage image = renderImage(size, devicePixelRatio);
  QSaveFile file(path);  // atomic: the old file stays until the new one is complete
  return file.open(QIODevice::WriteOnly) && image.save(&file, "PNG") && file.commit();
}

bool SceneView::saveSvg(const QString& path, const QSize& size) const {
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) return false;
  QSvgGenerator generator;
  generator.setOutputDevice(&file);
  generator.setSize(size);
  generator.setViewBox(QRect(QPoint(0, 0), size));
  generator.setTitle(QStringLiteral("RheoShape scene"));
  generator.setDescription(content_.caption);
  QPainter painter;
  if (!painter.begin(&generator)) return false;
  painter.setFont(font());
  paintScene(painter, content_, viewFor(size), QRectF(QPointF(0, 0), QSizeF(size)), layers_);
  return painter.end() && file.commit();
}

void SceneView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  paintScene(painter, content_, view_, QRectF(rect()), layers_);
  if (hasFocus()) {
    painter.setPen(QPen(palette().highlight().color(), 1.0));
    painter.setBrush(Qt::NoBrush);
    painter.drawRect(rect().adjusted(0, 0, -1, -1));
  }
}

void SceneView::resizeEvent(QResizeEvent*) {
  if (autoFit_ && drag_ == Drag::None) fitToView();
}

void SceneView::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps == 0.0) return;
  const QPointF at = event->position();
  zoomBy(std::pow(1.15, steps), &at);
  event->accept();
}

int SceneView::handleAt(const QPointF& pos) const {
  int best = -1;
  double bestDistance = kPickRadius;
  for (std::size_t i = 0; i < content_.controlPoints.size(); ++i) {
    const double d = QLineF(view_.toWidget(content_.controlPoints[i]), pos).length();
    if (d <= bestDistance) bestDistance = d, best = static_cast<int>(i);
  }
  return best;
}

int SceneView::contactAt(const QPointF& pos) const {
  const auto& nodes =
      content_.nodes.size() == content_.mesh.nodes.size() ? content_.nodes : content_.mesh.nodes;
  int best = -1;
  double bestDistance = kPickRadius;
  for (std::size_t c = 0; c < content_.contacts.size(); ++c) {
    const int node = content_.contacts[c].node;
    if (node < 0 || node >= static_cast<int>(nodes.size())) continue;
    const double d = QLineF(view_.toWidget(nodes[static_cast<std::size_t>(node)]), pos).length();
    if (d <= bestDistance) bestDistance = d, best = static_cast<int>(c);
  }
  return best;
}

int SceneView::baseAt(const QPointF& pos) const {
  int best = -1;
  double bestDistance = kPickRadius;
  for (std::size_t c = 0; c < content_.contacts.size(); ++c) {
    const double d = QLineF(view_.toWidget(content_.contacts[c].base), pos).length();
    if (d <= bestDistance) bestDistance = d, best = static_cast<int>(c);
  }
  return best;
}

void SceneView::mousePressEvent(QMouseEvent* event) {
  setFocus(Qt::MouseFocusReason);
  pressPos_ = lastPos_ = event->position();
  moved_ = false;
  dragIndex_ = -1;
  drag_ = Drag::Pan;
  if (event->button() == Qt::LeftButton) {
    if (const int h = editingEnabled_ ? handleAt(pressPos_) : -1; h >= 0) {
      drag_ = Drag::ControlPoint;
      dragIndex_ = h;
      grabOffset_ = content_.controlPoints[static_cast<std::size_t>(h)] - view_.toWorld(pressPos_);
    } else if (const int c = contactAt(pressPos_); c >= 0) {
      drag_ = Drag::Actuator;  // a drag only when editing is on; a click always picks
      dragIndex_ = c;
    } else if (const int b = editingEnabled_ ? baseAt(pressPos_) : -1; b >= 0) {
      drag_ = Drag::Base;
      dragIndex_ = b;
      grabOffset_ = content_.contacts[static_cast<std::size_t>(b)].base - view_.toWorld(pressPos_);
    }
  }
  gestureId_ = ScenarioDocument::newGestureId();
  if (drag_ == Drag::Pan) setCursor(Qt::ClosedHandCursor);
  event->accept();
}

void SceneView::mouseMoveEvent(QMouseEvent* event) {
  const QPointF pos = event->position();
  if (drag_ == Drag::None) {
    updateHover(pos);
    return;
  }
  if (!moved_ && QLineF(pos, pressPos_).length() < kClickSlop) return;
  moved_ = true;
  const Vec2 world = view_.toWorld(pos);
  switch (drag_) {
    case Drag::Pan:
      view_.pan(pos - lastPos_);
      autoFit_ = false;
      update();
      emit viewChanged();
      break;
    case Drag::ControlPoint:
      // The grab offset keeps the handle where it was taken, not under the cursor's hot spot.
      emit controlPointMoved(dragIndex_, world + grabOffset_, gestureId_);
      break;
    case Drag::Actuator: {
      if (!editingEnabled_) break;
      // Snap to the nearest free boundary node of the object at rest.
      Mesh candidates = content_.mesh;
      candidates.boundary.clear();
      for (int b : content_.mesh.boundary) {
        bool taken = false;
        for (std::size_t c = 0; c < content_.contacts.size(); ++c)
          taken |= static_cast<int>(c) != dragIndex_ && content_.contacts[c].node == b;
        if (!taken) candidates.boundary.push_back(b);
      }
      const int node = nearestBoundaryNode(candidates, content_.mesh.nodes, world);
      if (node >= 0 && node != content_.contacts[static_cast<std::size_t>(dragIndex_)].node)
        emit actuatorMoved(dragIndex_, node, gestureId_);
      break;
    }
    case Drag::Base: emit baseMoved(dragIndex_, world + grabOffset_, gestureId_); break;
    case Drag::None: break;
  }
  lastPos_ = pos;
}

void SceneView::mouseReleaseEvent(QMouseEvent* event) {
  if (drag_ == Drag::Actuator && !moved_) emit contactClicked(dragIndex_);
  drag_ = Drag::None;
  dragIndex_ = -1;
  unsetCursor();
  updateHover(event->position());
  event->accept();
}

void SceneView::mouseDoubleClickEvent(QMouseEvent* event) {
  if (contactAt(event->position()) < 0 && handleAt(event->position()) < 0) fitToView();
}

void SceneView::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_F: fitToView(); break;
    case Qt::Key_Plus:
    case Qt::Key_Equal: zoomIn(); break;
    case Qt::Key_Minus: zoomOut(); break;
    default: QWidget::keyPressEvent(event); return;
  }
  event->accept();
}

void SceneView::leaveEvent(QEvent*) {
  if (content_.highlightedContact != -1) {
    content_.highlightedContact = -1;
    update();
  }
}

void SceneView::updateHover(const QPointF& pos) {
  const int c = contactAt(pos);
  if (c != content_.highlightedContact) {
    content_.highlightedContact = c;
    update();
  }
  if (c >= 0) {
    const Contact& contact = content_.contacts[static_cast<std::size_t>(c)];
    QToolTip::showText(
        mapToGlobal(pos.toPoint()),
        tr("Contact %1 at %2\u00b0 (node %3)\ntarget (%4, %5) mm%6\nclick: show its force; drag: move it")
            .arg(c)
            .arg(contact.angleDeg, 0, 'f', 1)
            .arg(contact.node)
            .arg(contact.target.x() * 1000.0, 0, 'f', 2)
            .arg(contact.target.y() * 1000.0, 0, 'f', 2)
            .arg(contact.reachable ? QString() : tr("\nUNREACHABLE by its arm")),
        this);
  } else if (handleAt(pos) >= 0) {
    setCursor(Qt::SizeAllCursor);
    return;
  } else if (baseAt(pos) >= 0) {
    QToolTip::showText(mapToGlobal(pos.toPoint()), tr("Arm base: drag to move it"), this);
  } else {
    QToolTip::hideText();
  }
  unsetCursor();
}

}  // namespace rheo::ui
