#pragma once
// Scrolling a panel with the mouse wheel must not change the fields that pass under the cursor (a scroll
// down the Parameters tab set the velocity gain to 0). A spin box or combo box takes the wheel only while
// it has the keyboard focus, which a click or Tab gives it and the wheel does not; otherwise the wheel
// goes on to what holds it, the panel's scroll area.
class QWidget;

namespace rheo::ui {

/// Guards every spin box and combo box under root (those that exist now).
void guardWheel(QWidget* root);

}  // namespace rheo::ui
