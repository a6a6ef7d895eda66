#include "ui/field_undo.h"

#include "ui/scenario_document.h"

#include <QAbstractSpinBox>
#include <QApplication>
#include <QEvent>
#include <QKeyEvent>
#include <QWidget>

namespace rheo::ui {
namespace {

class UndoKeyRouter : public QObject {
public:
  using QObject::QObject;
  bool eventFilter(QObject*, QEvent* event) override {
    // A shortcut override the field does not accept is offered to the window's shortcuts.
    if (event->type() != QEvent::ShortcutOverride) return false;
    const auto* key = static_cast<QKeyEvent*>(event);
    if (!key->matches(QKeySequence::Undo) && !key->matches(QKeySequence::Redo)) return false;
    event->ignore();
    return true;
  }
};

}  // namespace

void connectFieldsToUndo(QWidget* root, ScenarioDocument* document) {
  auto* router = new UndoKeyRouter(root);
  for (QAbstractSpinBox* box : root->findChildren<QAbstractSpinBox*>()) {
    box->installEventFilter(router);
    QObject::connect(box, &QAbstractSpinBox::editingFinished, document, &ScenarioDocument::endStep);
  }
  QObject::connect(qApp, &QApplication::focusChanged, document, &ScenarioDocument::endStep);
}

}  // namespace rheo::ui
