#pragma once
// One undoable edit of the document: the scenario before and after. A Scenario is a few kilobytes,
// so storing both whole keeps every command trivially correct, whatever it changed.
#include "core/scenario.h"

#include <QUndoCommand>

namespace rheo::ui {

/// True when the two write the same scenario file: an edit from one to the other changes nothing.
inline bool sameScenario(const Scenario& a, const Scenario& b) {
  return scenarioToJson(a) == scenarioToJson(b);
}

class ScenarioDocument;

class ScenarioEditCommand : public QUndoCommand {
public:
  /// step: the document's step (ScenarioDocument::endStep); commands merge only within one.
  ScenarioEditCommand(ScenarioDocument* document, Scenario before, Scenario after, const QString& text,
                      int mergeId, int step);
  void undo() override;
  void redo() override;
  int id() const override { return mergeId_; }
  bool mergeWith(const QUndoCommand* other) override;

private:
  ScenarioDocument* document_;
  Scenario before_;
  Scenario after_;
  int mergeId_;
  int step_;
};

}  // namespace rheo::ui
