#include "ui/scientific_spin_box.h"

#include <QLocale>
#include <cfloat>
#include <cmath>

namespace rheo::ui {

ScientificSpinBox::ScientificSpinBox(QWidget* parent) : QDoubleSpinBox(parent) {
  setDecimals(DBL_MAX_10_EXP + DBL_DIG);  // no rounding: the value is what was typed
  setKeyboardTracking(false);             // one valueChanged per committed edit, not per keystroke
  setAccelerated(true);
  setCorrectionMode(QAbstractSpinBox::CorrectToPreviousValue);
  setMinimumWidth(110);
}

QString ScientificSpinBox::textFromValue(double value) const { return QString::number(value, 'g', digits_); }

QString ScientificSpinBox::stripAffixes(const QString& text) const {
  QString t = text;
  if (!prefix().isEmpty() && t.startsWith(prefix())) t.remove(0, prefix().size());
  if (!suffix().isEmpty() && t.endsWith(suffix())) t.chop(suffix().size());
  return t.trimmed();
}

double ScientificSpinBox::valueFromText(const QString& text) const {
  bool ok = false;
  const double v = stripAffixes(text).toDouble(&ok);
  return ok ? v : value();
}

QValidator::State ScientificSpinBox::validate(QString& input, int&) const {
  const QString t = stripAffixes(input);
  if (t.isEmpty()) return QValidator::Intermediate;
  for (QChar c : t)
    if (!(c.isDigit() || c == u'.' || c == u'e' || c == u'E' || c == u'+' || c == u'-'))
      return QValidator::Invalid;
  bool ok = false;
  const double v = t.toDouble(&ok);
  if (!ok || !std::isfinite(v)) return QValidator::Intermediate;  // e.g. "1e" on the way to "1e-6"
  return v >= minimum() && v <= maximum() ? QValidator::Acceptable : QValidator::Intermediate;
}

void ScientificSpinBox::stepBy(int steps) {
  if (stepFactor_ > 1.0 && value() != 0.0) {
    setValue(value() * std::pow(stepFactor_, steps));
    selectAll();
    return;
  }
  QDoubleSpinBox::stepBy(steps);
}

ScientificSpinBox* makeQuantityBox(QWidget* parent, const QString& objectName, const QString& suffix,
                                   double minimum, double maximum, double step, const QString& toolTip) {
  auto* box = new ScientificSpinBox(parent);
  box->setObjectName(objectName);
  box->setRange(minimum, maximum);
  box->setSingleStep(step);
  if (!suffix.isEmpty()) box->setSuffix(QStringLiteral(" ") + suffix);
  box->setToolTip(toolTip);
  return box;
}

}  // namespace rheo::ui
