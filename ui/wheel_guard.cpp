#include "ui/wheel_guard.h"

#include <QAbstractScrollArea>
#include <QAbstractSpinBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QEvent>
#include <QWidget>

namespace rheo::ui {
namespace {

class WheelGuard : public QObject {
public:
  using QObject::QObject;
  bool eventFilter(QObject* watched, QEvent* event) override {
    if (event->type() != QEvent::Wheel) return false;
    const auto* widget = static_cast<QWidget*>(watched);
    if (widget->hasFocus()) return false;
    // To the scroll area that holds the field (QApplication would hand an ignored wheel event on to the
    // parents only when it came from the window system).
    for (QWidget* p = widget->parentWidget(); p; p = p->parentWidget())
      if (auto* area = qobject_cast<QAbstractScrollArea*>(p)) {
        QCoreApplication::sendEvent(area->viewport(), event);
        return true;
      }
    event->ignore();
    return true;
  }
};

template <class Field>
void guardAll(QWidget* root, WheelGuard* guard) {
  for (Field* field : root->findChildren<Field*>()) {
    field->setFocusPolicy(Qt::StrongFocus);  // not Qt::WheelFocus: the wheel alone gives no focus
    field->installEventFilter(guard);
  }
}

}  // namespace

void guardWheel(QWidget* root) {
  auto* guard = new WheelGuard(root);
  guardAll<QAbstractSpinBox>(root, guard);
  guardAll<QComboBox>(root, guard);
}

}  // namespace rheo::ui
