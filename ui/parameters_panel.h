#pragma once
// The numbers of a scenario that are not geometry: the plant's (true) and the controller's (model)
// material, the gains and the robust outer loop, the mesh resolution, the integrator's tolerances
// and end time, the arms' dynamics, the planner's weights and, for pick-and-place, the gripper.
// Every field shows its unit; every change is emitted as an edit for the undo stack.
#include "core/scenario.h"

#include <QWidget>
#include <functional>
#include <vector>

class QFormLayout;
class QLineEdit;
class QCheckBox;
class QComboBox;

namespace rheo::ui {

class ParametersPanel : public QWidget {
  Q_OBJECT

public:
  explicit ParametersPanel(QWidget* parent = nullptr);
  void setScenario(const Scenario& scenario);

signals:
  void scenarioEdited(const rheo::Scenario& scenario, const QString& description, int mergeId);

private:
  using Access = std::function<double&(Scenario&)>;
  void addQuantity(QFormLayout* form, const QString& objectName, const QString& label, const QString& unit,
                   double minimum, double maximum, double step, const QString& toolTip, Access access,
                   double stepFactor = 0.0);
  void addInteger(QFormLayout* form, const QString& objectName, const QString& label, int minimum,
                  int maximum, const QString& toolTip, std::function<int&(Scenario&)> access,
                  std::function<void(Scenario&)> after = {});
  void addCheck(QFormLayout* form, const QString& objectName, const QString& label, const QString& toolTip,
                std::function<bool&(Scenario&)> access);
  void edit(const Scenario& next, const QString& description, int mergeId) {
    emit scenarioEdited(next, description, mergeId);
  }

  Scenario scenario_;
  std::vector<std::function<void(const Scenario&)>> refreshers_;  // widgets <- scenario, signals blocked
  int nextMergeId_ = 400;
};

}  // namespace rheo::ui
