#pragma once
// The document: the scenario being edited, its file name and dirty flag, and the plan preview that
// follows every change. Every edit goes through edit(), which pushes an undoable command, so the
// undo stack holds the whole editing history; undo and redo come back through setScenario().
#include "core/scenario.h"
#include "ui/plan_preview.h"

#include <QObject>
#include <QString>
#include <QUndoStack>

namespace rheo::ui {

class ScenarioDocument : public QObject {
  Q_OBJECT

public:
  explicit ScenarioDocument(QObject* parent = nullptr);
  ~ScenarioDocument() override;

  const Scenario& scenario() const { return scenario_; }
  const PlanPreview& preview() const { return preview_; }
  QUndoStack* undoStack() { return &undoStack_; }

  /// Replaces the scenario by `next` as one undoable step (none when nothing changes). Consecutive
  /// edits with the same mergeId (>= 0) collapse into one step: a drag, or a spin box stepped with
  /// its arrows.
  void edit(const Scenario& next, const QString& description, int mergeId = -1);
  /// Ends the step being merged: the next edit is a step of its own even with the same mergeId. The
  /// window calls it when a value is entered (a spin box's editingFinished) and when the focus moves,
  /// so that two values typed into one field at different times are two steps.
  void endStep() { ++step_; }
  /// A fresh document (new, open, example): clears the history and marks it clean.
  void reset(const Scenario& scenario, const QString& fileName);
  /// After a save under fileName: the current state is the clean one.
  void markSaved(const QString& fileName);
  /// Like reset(), for work brought back after a crash: fileName is where it came from, and the
  /// document stays modified until it is saved (undoing to the start does not make it clean).
  void resetRecovered(const Scenario& scenario, const QString& fileName);

  QString fileName() const { return fileName_; }
  bool isDirty() const { return recovered_ || !undoStack_.isClean(); }
  /// Restored from a recovery entry and not saved since.
  bool isRecovered() const { return recovered_; }

  /// A merge id for one drag gesture, different from every earlier one.
  static int newGestureId();

signals:
  /// After every change of the scenario (edit, undo, redo, reset); the preview is already rebuilt.
  void scenarioChanged();
  void dirtyChanged(bool dirty);
  void fileNameChanged(const QString& fileName);

private:
  friend class ScenarioEditCommand;
  void setScenario(const Scenario& scenario);

  Scenario scenario_;
  PlanPreview preview_;
  QUndoStack undoStack_;
  QString fileName_;
  bool recovered_ = false;
  int step_ = 0;  // edits merge only within one step (endStep)
};

}  // namespace rheo::ui
