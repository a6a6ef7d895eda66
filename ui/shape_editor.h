#pragma once
// Edits one shape of the scenario (the desired one or the object's initial one): the kind (circle,
// ellipse, the paper's square, superellipse, star, polygon, closed B-spline), its parameters with
// units, its pose (move, rotate, scale), control points (dragged on the scene; added and removed
// here), the area beside the object's with a warning when they differ by more than 2 %, and CSV
// import/export of the points. It never changes the scenario itself: it emits shapeEdited with the
// new spec, and the window turns that into an undoable command.
#include "core/shape.h"
#include "ui/shape_presets.h"

#include <QWidget>

class QComboBox;
class QFormLayout;
class QLabel;
class QPushButton;
class QSpinBox;

namespace rheo::ui {

class ScientificSpinBox;

class ShapeEditor : public QWidget {
  Q_OBJECT

public:
  enum class Role { Desired, Initial };
  explicit ShapeEditor(Role role, QWidget* parent = nullptr);

  Role role() const { return role_; }
  const ShapeSpec& shape() const { return spec_; }
  /// Shows spec; objectArea (m^2) is what the area is compared with. Emits nothing.
  void setShape(const ShapeSpec& spec, double objectArea);

  /// Reads a CSV file of points (x_m,y_m) into the shape; returns an error message or empty.
  QString importCsv(const QString& path);
  /// Writes the shape's points as CSV; returns an error message or empty.
  QString exportCsv(const QString& path) const;

  /// Relative difference of the shape's area from the object's, e.g. 0.031 for 3.1 %.
  double areaMismatch() const;
  static constexpr double kAreaWarningThreshold = 0.02;

signals:
  void shapeEdited(const rheo::ShapeSpec& spec, const QString& description, int mergeId);

private:
  void emitEdit(const ShapeSpec& spec, const QString& description, int mergeId);
  void updateRows();
  void updateArea();
  void addPoint();
  void removePoint();
  void matchArea();

  Role role_;
  ShapeSpec spec_;
  double objectArea_ = 0.0;
  QComboBox* kind_ = nullptr;
  QFormLayout* form_ = nullptr;
  ScientificSpinBox* radius_ = nullptr;
  ScientificSpinBox* a_ = nullptr;
  ScientificSpinBox* b_ = nullptr;
  ScientificSpinBox* exponent_ = nullptr;
  QSpinBox* lobes_ = nullptr;
  ScientificSpinBox* amplitude_ = nullptr;
  ScientificSpinBox* squareA_ = nullptr;
  QSpinBox* degree_ = nullptr;
  QLabel* pointsLabel_ = nullptr;
  QWidget* pointButtons_ = nullptr;
  ScientificSpinBox* centerX_ = nullptr;
  ScientificSpinBox* centerY_ = nullptr;
  ScientificSpinBox* rotation_ = nullptr;
  ScientificSpinBox* scale_ = nullptr;
  QLabel* area_ = nullptr;
  QLabel* warning_ = nullptr;
};

}  // namespace rheo::ui
