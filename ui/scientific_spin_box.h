#pragma once
// A spin box for physical quantities that span many decades (1e-9 m tolerances next to 4904 N s/m
// dampers): shows and accepts numbers like 1e-06 or 2452, keeps full double precision (no rounding
// to a fixed number of decimals) and carries its unit as a suffix. Arrow steps are linear
// (singleStep) or, with a step factor > 1, multiply and divide by that factor.
#include <QDoubleSpinBox>

namespace rheo::ui {

class ScientificSpinBox : public QDoubleSpinBox {
  Q_OBJECT

public:
  explicit ScientificSpinBox(QWidget* parent = nullptr);

  /// Each arrow step multiplies (up) or divides (down) by factor; 0 or 1: linear steps.
  void setStepFactor(double factor) { stepFactor_ = factor; }
  void setSignificantDigits(int digits) { digits_ = digits; }

  QString textFromValue(double value) const override;
  double valueFromText(const QString& text) const override;
  QValidator::State validate(QString& input, int& pos) const override;
  void stepBy(int steps) override;

private:
  QString stripAffixes(const QString& text) const;
  double stepFactor_ = 0.0;
  int digits_ = 7;
};

/// A spin box with the unit `suffix`, range [minimum, maximum], a linear step and a tooltip.
ScientificSpinBox* makeQuantityBox(QWidget* parent, const QString& objectName, const QString& suffix,
                                   double minimum, double maximum, double step, const QString& toolTip);

}  // namespace rheo::ui
