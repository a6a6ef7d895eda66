#include "ui/actuator_panel.h"

#include "ui/scenario_edits.h"
#include "ui/scientific_spin_box.h"

#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <algorithm>

namespace rheo::ui {

namespace {
constexpr double kMm = 1e-3;
constexpr int kMergeCount = 301, kMergeAngle = 302, kMergeRadius = 303, kMergeL1 = 304, kMergeL2 = 305;
}  // namespace

ActuatorPanel::ActuatorPanel(QWidget* parent) : QWidget(parent) {
  count_ = new QSpinBox(this);
  count_->setObjectName(QStringLiteral("actuatorCount"));
  count_->setRange(1, 720);
  count_->setKeyboardTracking(false);
  count_->setToolTip(tr("Number of actuation points = manipulators, placed equidistantly on the boundary"));
  connect(count_, &QSpinBox::valueChanged, this, [this](int n) {
    emit scenarioEdited(withActuatorCount(scenario_, n), tr("Set %1 actuators").arg(n), kMergeCount);
  });
  auto* quick = new QHBoxLayout;
  for (int n : {12, 18, 24, 36}) {
    auto* button = new QPushButton(QString::number(n), this);
    button->setObjectName(QStringLiteral("actuators%1").arg(n));
    button->setToolTip(tr("%1 equidistant actuators (the paper's case %2)")
                           .arg(n)
                           .arg(n == 12   ? QStringLiteral("I")
                                : n == 18 ? QStringLiteral("II")
                                : n == 24 ? QStringLiteral("III")
                                          : QStringLiteral("IV")));
    button->setMaximumWidth(48);
    connect(button, &QPushButton::clicked, this, [this, n] {
      emit scenarioEdited(withActuatorCount(scenario_, n), tr("Set %1 actuators").arg(n), -1);
    });
    quick->addWidget(button);
  }
  quick->addStretch(1);

  firstAngle_ = makeQuantityBox(this, QStringLiteral("firstAngle"), QStringLiteral("\u00b0"), -kMaxAngleDeg,
                                kMaxAngleDeg, 5.0,
                                tr("Polar angle of the first actuation point about the object's centroid"));
  connect(firstAngle_, &QDoubleSpinBox::valueChanged, this, [this](double deg) {
    Scenario next = withEquidistantActuators(scenario_);
    next.actuators.firstAngleDeg = deg;
    emit scenarioEdited(next, tr("Change first actuator angle"), kMergeAngle);
  });
  equidistant_ = new QPushButton(tr("Equidistant placement"), this);
  equidistant_->setObjectName(QStringLiteral("equidistantButton"));
  equidistant_->setToolTip(tr("Forget actuators moved by hand and space them equally again"));
  connect(equidistant_, &QPushButton::clicked, this, [this] {
    emit scenarioEdited(withEquidistantActuators(scenario_), tr("Equidistant actuators"), -1);
  });
  placement_ = new QLabel(this);
  placement_->setWordWrap(true);

  baseRadius_ = makeQuantityBox(
      this, QStringLiteral("baseRadius"), QStringLiteral("mm"), 1.0, 10000.0, 5.0,
      tr("Automatic bases sit on this circle about the centroid, radially outside each contact"));
  connect(baseRadius_, &QDoubleSpinBox::valueChanged, this, [this](double mm) {
    Scenario next = withAutomaticBases(scenario_);
    next.actuators.baseRadius = mm * kMm;
    emit scenarioEdited(next, tr("Change base radius"), kMergeRadius);
  });
  automaticBases_ = new QPushButton(tr("Automatic bases"), this);
  automaticBases_->setObjectName(QStringLiteral("automaticBasesButton"));
  automaticBases_->setToolTip(tr("Put every base back on the base circle"));
  connect(automaticBases_, &QPushButton::clicked, this,
          [this] { emit scenarioEdited(withAutomaticBases(scenario_), tr("Automatic bases"), -1); });
  bases_ = new QLabel(this);
  bases_->setWordWrap(true);

  elbow_ = new QComboBox(this);
  elbow_->setObjectName(QStringLiteral("elbowSign"));
  elbow_->addItem(tr("q2 \u2265 0 (+1)"), +1);
  elbow_->addItem(tr("q2 \u2264 0 (\u22121)"), -1);
  connect(elbow_, &QComboBox::activated, this, [this](int index) {
    Scenario next = scenario_;
    next.actuators.elbowSign = elbow_->itemData(index).toInt();
    emit scenarioEdited(next, tr("Change elbow branch"), -1);
  });
  l1_ = makeQuantityBox(this, QStringLiteral("armL1"), QStringLiteral("mm"), 1.0, 10000.0, 5.0,
                        tr("Link 1 length"));
  l2_ = makeQuantityBox(this, QStringLiteral("armL2"), QStringLiteral("mm"), 1.0, 10000.0, 5.0,
                        tr("Link 2 length"));
  connect(l1_, &QDoubleSpinBox::valueChanged, this, [this](double mm) {
    Scenario next = scenario_;
    next.actuators.arm.l1 = mm * kMm;
    emit scenarioEdited(next, tr("Change link 1 length"), kMergeL1);
  });
  connect(l2_, &QDoubleSpinBox::valueChanged, this, [this](double mm) {
    Scenario next = scenario_;
    next.actuators.arm.l2 = mm * kMm;
    emit scenarioEdited(next, tr("Change link 2 length"), kMergeL2);
  });
  reach_ = new QLabel(this);
  reach_->setObjectName(QStringLiteral("reachLabel"));
  reach_->setWordWrap(true);

  auto* placementBox = new QGroupBox(tr("Actuation points"), this);
  auto* placementForm = new QFormLayout(placementBox);
  placementForm->addRow(tr("Count"), count_);
  placementForm->addRow(tr("Paper cases"), quick);
  placementForm->addRow(tr("First angle"), firstAngle_);
  placementForm->addRow(equidistant_);
  placementForm->addRow(placement_);

  auto* armBox = new QGroupBox(tr("Manipulators"), this);
  auto* armForm = new QFormLayout(armBox);
  armForm->addRow(tr("Base radius"), baseRadius_);
  armForm->addRow(automaticBases_);
  armForm->addRow(bases_);
  armForm->addRow(tr("Elbow"), elbow_);
  armForm->addRow(tr("Link 1"), l1_);
  armForm->addRow(tr("Link 2"), l2_);

  auto* hint =
      new QLabel(tr("In the scene: drag an actuator along the boundary (it snaps to boundary nodes), drag an "
                    "arm base to move it, click an actuator to plot its force."),
                 this);
  hint->setWordWrap(true);
  hint->setStyleSheet(QStringLiteral("color: #555;"));

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(placementBox);
  layout->addWidget(armBox);
  layout->addWidget(reach_);
  layout->addWidget(hint);
  layout->addStretch(1);
}

void ActuatorPanel::setScenario(const Scenario& scenario, const PlanPreview& preview) {
  scenario_ = scenario;
  const ActuatorSpec& a = scenario.actuators;
  const QSignalBlocker b0(count_), b1(firstAngle_), b2(baseRadius_), b3(elbow_), b4(l1_), b5(l2_);
  // The boundary bounds the count; without a mesh (a broken shape) keep the box's own limit.
  // The box shows the scenario's count even when it is more than the boundary has (the preview then says
  // so): clamped, it showed the boundary's count, and entering that number changed nothing.
  const int count = a.nodes.empty() ? a.count : static_cast<int>(a.nodes.size());
  if (!preview.mesh.boundary.empty())
    count_->setMaximum(std::max(count, static_cast<int>(preview.mesh.boundary.size())));
  count_->setValue(count);
  firstAngle_->setValue(a.firstAngleDeg);
  baseRadius_->setValue(a.baseRadius / kMm);
  elbow_->setCurrentIndex(elbow_->findData(a.elbowSign >= 0 ? +1 : -1));
  l1_->setValue(a.arm.l1 / kMm);
  l2_->setValue(a.arm.l2 / kMm);
  equidistant_->setEnabled(!a.nodes.empty());
  placement_->setText(a.nodes.empty() ? tr("Placement: equidistant from the first angle.")
                                      : tr("Placement: by hand (boundary positions in actuators.nodes)."));
  automaticBases_->setEnabled(!a.bases.empty());
  bases_->setText(a.bases.empty() ? tr("Bases: automatic, radially outside each contact.")
                                  : tr("Bases: placed by hand."));
  if (!preview.valid()) {
    reach_->setStyleSheet(QStringLiteral("color: #b00000;"));
    reach_->setText(tr("Cannot plan: %1").arg(preview.error));
  } else if (preview.unreachableCount > 0) {
    reach_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold;"));
    reach_->setText(
        tr("%n target(s) out of reach of their arm (marked \u2715 in the scene); the run cannot start.",
           nullptr, preview.unreachableCount));
  } else {
    reach_->setStyleSheet(QStringLiteral("color: #205020;"));
    reach_->setText(
        tr("%n contact(s), every target within reach.", nullptr, static_cast<int>(preview.contacts.size())));
  }
}

}  // namespace rheo::ui
