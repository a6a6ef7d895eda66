#include "ui/scenario_edit_command.h"

#include "ui/scenario_document.h"

namespace rheo::ui {

ScenarioEditCommand::ScenarioEditCommand(ScenarioDocument* document, Scenario before, Scenario after,
                                         const QString& text, int mergeId)
    : QUndoCommand(text),
      document_(document),
      before_(std::move(before)),
      after_(std::move(after)),
      mergeId_(mergeId) {}

void ScenarioEditCommand::undo() { document_->setScenario(before_); }
void ScenarioEditCommand::redo() { document_->setScenario(after_); }

bool ScenarioEditCommand::mergeWith(const QUndoCommand* other) {
  if (mergeId_ < 0 || other->id() != mergeId_) return false;
  after_ = static_cast<const ScenarioEditCommand*>(other)->after_;
  return true;
}

}  // namespace rheo::ui
