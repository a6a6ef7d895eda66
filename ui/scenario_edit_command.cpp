#include "ui/scenario_edit_command.h"

#include "ui/scenario_document.h"

namespace rheo::ui {

ScenarioEditCommand::ScenarioEditCommand(ScenarioDocument* document, Scenario before, Scenario after,
                                         const QString& text, int mergeId, int step)
    : QUndoCommand(text),
      document_(document),
      before_(std::move(before)),
      after_(std::move(after)),
      mergeId_(mergeId),
      step_(step) {}

void ScenarioEditCommand::undo() { document_->setScenario(before_); }
void ScenarioEditCommand::redo() { document_->setScenario(after_); }

bool ScenarioEditCommand::mergeWith(const QUndoCommand* other) {
  if (mergeId_ < 0 || other->id() != mergeId_) return false;
  const auto* next = static_cast<const ScenarioEditCommand*>(other);
  if (next->step_ != step_) return false;
  after_ = next->after_;
  // Stepped there and back (72 -> 20000 -> 72 nodes): no step at all, and the document clean again.
  setObsolete(sameScenario(after_, before_));
  return true;
}

}  // namespace rheo::ui
