#pragma once
// Where the manipulators hold the object: the number of actuation points (the paper's 12, 18, 24
// and 36 one click away), equidistant placement from a first angle, the arm bases (automatic on a
// circle, or placed by hand in the scene) and the arms' links. Moving an actuator or a base by
// hand happens in the scene view; this panel shows that it happened and can undo the placement.
#include "core/scenario.h"
#include "ui/plan_preview.h"

#include <QWidget>

class QLabel;
class QPushButton;
class QSpinBox;
class QComboBox;

namespace rheo::ui {

class ScientificSpinBox;

class ActuatorPanel : public QWidget {
  Q_OBJECT

public:
  explicit ActuatorPanel(QWidget* parent = nullptr);
  void setScenario(const Scenario& scenario, const PlanPreview& preview);

signals:
  void scenarioEdited(const rheo::Scenario& scenario, const QString& description, int mergeId);

private:
  Scenario scenario_;
  QSpinBox* count_ = nullptr;
  ScientificSpinBox* firstAngle_ = nullptr;
  QPushButton* equidistant_ = nullptr;
  QLabel* placement_ = nullptr;
  ScientificSpinBox* baseRadius_ = nullptr;
  QPushButton* automaticBases_ = nullptr;
  QLabel* bases_ = nullptr;
  QComboBox* elbow_ = nullptr;
  ScientificSpinBox* l1_ = nullptr;
  ScientificSpinBox* l2_ = nullptr;
  QLabel* reach_ = nullptr;
};

}  // namespace rheo::ui
