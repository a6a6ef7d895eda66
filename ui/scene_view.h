#pragma once
// The centre of the window: the object, its plan and the arms (painted by paintScene), with wheel
// zoom, drag pan and fit-to-view. Left-dragging a shape handle, an actuator (along the boundary,
// snapping to boundary nodes) or an arm base edits the scenario through signals; a click on an
// actuator toggles its force trace. Painting only reads the latest content, so a live run costs
// one paint per posted snapshot.
#include "ui/scene_content.h"
#include "ui/view_transform.h"

#include <QImage>
#include <QWidget>

namespace rheo::ui {

class SceneView : public QWidget {
  Q_OBJECT

public:
  explicit SceneView(QWidget* parent = nullptr);

  const SceneContent& content() const { return content_; }
  /// Replaces what is drawn. The view is fitted to the first content; later ones keep the view
  /// (fitToView() refits; the window does so when a scenario is opened).
  void setContent(SceneContent content);
  /// Only the moving parts: node positions, tensions, arm angles, fingers, time and caption.
  /// Parts whose size does not match the content's topology are ignored.
  void setState(const SceneState& state);
  void setPickedContacts(const std::map<int, QColor>& picked);
  /// The red message at the bottom (why the scenario cannot be built or run); empty hides it.
  void setError(const QString& error);
  /// Whether drags edit the scenario (off while a run is live); clicks still pick traces.
  void setEditingEnabled(bool enabled) { editingEnabled_ = enabled; }
  bool editingEnabled() const { return editingEnabled_; }

  const ViewTransform& view() const { return view_; }
  void setView(const ViewTransform& view);
  SceneLayers& layers() { return layers_; }

  /// Widget position of a world point (m), for tests and tools.
  QPointF widgetPosition(const Vec2& world) const { return view_.toWidget(world); }

  /// The scene as an image of the given logical size (the current view, rescaled to fit it),
  /// rendered at devicePixelRatio pixels per logical pixel.
  QImage renderImage(const QSize& size, double devicePixelRatio = 1.0) const;
  /// Writes the scene as PNG or SVG (atomically); false on failure.
  bool savePng(const QString& path, const QSize& size, double devicePixelRatio = 2.0) const;
  bool saveSvg(const QString& path, const QSize& size) const;

  QSize sizeHint() const override { return {760, 640}; }

public slots:
  void fitToView();
  void zoomIn() { zoomBy(1.25); }
  void zoomOut() { zoomBy(0.8); }

signals:
  /// A drag gesture started (gestureId groups its edits into one undo step).
  void controlPointMoved(int index, const rheo::Vec2& position, int gestureId);
  void actuatorMoved(int contact, int meshNode, int gestureId);
  void baseMoved(int contact, const rheo::Vec2& position, int gestureId);
  void contactClicked(int contact);
  void viewChanged();

protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void leaveEvent(QEvent* event) override;

private:
  enum class Drag { None, Pan, ControlPoint, Actuator, Base };
  int handleAt(const QPointF& pos) const;
  int contactAt(const QPointF& pos) const;
  int baseAt(const QPointF& pos) const;
  void zoomBy(double factor, const QPointF* about = nullptr);
  ViewTransform viewFor(const QSize& size) const;
  void updateHover(const QPointF& pos);

  SceneContent content_;
  SceneLayers layers_;
  ViewTransform view_;
  bool autoFit_ = true;  // refit on resize until the user zooms or pans
  bool fitted_ = false;
  bool editingEnabled_ = true;
  Drag drag_ = Drag::None;
  int dragIndex_ = -1;
  int gestureId_ = -1;
  bool moved_ = false;
  QPointF pressPos_;
  Vec2 grabOffset_ = Vec2::Zero();  // m, dragged item minus the world point first pressed
  QPointF lastPos_;
};

}  // namespace rheo::ui
