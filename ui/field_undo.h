#pragma once
// How the editors' fields take part in the document's undo.
// - Ctrl+Z in a spin box undid only the box's own unentered text, so the document's Undo seemed not to work
//   until the focus left the field. A field's text is entered on Return or when the focus leaves (keyboard
//   tracking is off), so there is little of its own to undo: the undo and redo keys go to the window's Edit
//   actions instead.
// - A value entered, or the focus moving on, ends an undo step (ScenarioDocument::endStep): a field's arrows
//   merge into one step, two values typed at different times do not.
class QWidget;

namespace rheo::ui {

class ScenarioDocument;

/// For every spin box under root (those that exist now) and every focus change.
void connectFieldsToUndo(QWidget* root, ScenarioDocument* document);

}  // namespace rheo::ui
