#pragma once
// Ctrl+Z in a spin box undid only the box's own unentered text, so the document's Undo seemed not to
// work until the focus left the field. A field's text is entered on Return or when the focus leaves
// (keyboard tracking is off), so there is little of its own to undo: the undo and redo keys go to the
// window's Edit actions instead.
class QWidget;

namespace rheo::ui {

/// For every spin box under root (those that exist now).
void routeUndoKeysToTheWindow(QWidget* root);

}  // namespace rheo::ui
