#include "ui/scenario_document.h"

#include "ui/scenario_edit_command.h"

namespace rheo::ui {

ScenarioDocument::ScenarioDocument(QObject* parent) : QObject(parent), preview_(buildPlanPreview(scenario_)) {
  connect(&undoStack_, &QUndoStack::cleanChanged, this, [this] { emit dirtyChanged(isDirty()); });
}

ScenarioDocument::~ScenarioDocument() {
  // ~QUndoStack emits cleanChanged; nobody may hear it from a document being destroyed.
  QObject::disconnect(&undoStack_, nullptr, this, nullptr);
}

void ScenarioDocument::edit(const Scenario& next, const QString& description, int mergeId) {
  // An "edit" that changes nothing (a kind chosen again, a drag that snapped back) is no step.
  if (sameScenario(next, scenario_)) return;
  undoStack_.push(new ScenarioEditCommand(this, scenario_, next, description, mergeId, step_));
}

void ScenarioDocument::reset(const Scenario& scenario, const QString& fileName) {
  recovered_ = false;
  undoStack_.clear();
  fileName_ = fileName;
  setScenario(scenario);
  undoStack_.setClean();
  emit fileNameChanged(fileName_);
  emit dirtyChanged(false);
}

void ScenarioDocument::resetRecovered(const Scenario& scenario, const QString& fileName) {
  reset(scenario, fileName);
  recovered_ = true;
  emit dirtyChanged(true);
}

void ScenarioDocument::markSaved(const QString& fileName) {
  const bool wasRecovered = recovered_;
  recovered_ = false;
  fileName_ = fileName;
  undoStack_.setClean();
  emit fileNameChanged(fileName_);
  if (wasRecovered) emit dirtyChanged(false);
}

int ScenarioDocument::newGestureId() {
  // Ids below 1000 are free for fixed uses; gesture ids never repeat within a session.
  static int next = 1000;
  return ++next;
}

void ScenarioDocument::setScenario(const Scenario& scenario) {
  scenario_ = scenario;
  preview_ = buildPlanPreview(scenario_);
  emit scenarioChanged();
}

}  // namespace rheo::ui
