#include "ui/parameters_panel.h"

#include "ui/scientific_spin_box.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSpinBox>
#include <QVBoxLayout>

namespace rheo::ui {

ParametersPanel::ParametersPanel(QWidget* parent) : QWidget(parent) {
  auto* content = new QWidget;
  auto* layout = new QVBoxLayout(content);
  const auto group = [&](const QString& title) {
    auto* box = new QGroupBox(title, content);
    auto* form = new QFormLayout(box);
    form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
    layout->addWidget(box);
    return form;
  };

  // Scenario name and type.
  QFormLayout* general = group(tr("Scenario"));
  auto* name = new QLineEdit(content);
  name->setObjectName(QStringLiteral("scenarioName"));
  connect(name, &QLineEdit::editingFinished, this, [this, name] {
    if (name->text().toStdString() == scenario_.name) return;
    Scenario next = scenario_;
    next.name = name->text().toStdString();
    edit(next, tr("Rename scenario"), -1);
  });
  refreshers_.push_back([name](const Scenario& s) { name->setText(QString::fromStdString(s.name)); });
  general->addRow(tr("Name"), name);
  auto* type = new QComboBox(content);
  type->setObjectName(QStringLiteral("scenarioType"));
  type->addItem(tr("Shaping (Set 1)"), int(ScenarioType::Shaping));
  type->addItem(tr("Pick and place (Set 2)"), int(ScenarioType::PickAndPlace));
  connect(type, &QComboBox::activated, this, [this, type](int index) {
    Scenario next = scenario_;
    next.type = static_cast<ScenarioType>(type->itemData(index).toInt());
    edit(next, tr("Change scenario type"), -1);
  });
  refreshers_.push_back([type](const Scenario& s) { type->setCurrentIndex(type->findData(int(s.type))); });
  general->addRow(tr("Type"), type);

  // Materials: the plant integrates the true values, the controller believes the model's.
  const auto material = [&](const QString& title, const QString& key, Material Scenario::*which) {
    QFormLayout* form = group(title);
    addQuantity(form, key + QStringLiteral("Mass"), tr("Node mass m"), QStringLiteral("kg"), 1e-9, 1e6, 0.001,
                tr("Mass of every mass point"),
                [which](Scenario& s) -> double& { return (s.*which).nodeMass; });
    addQuantity(form, key + QStringLiteral("K1"), tr("Spring k1"), QStringLiteral("N/m"), 0.0, 1e12, 10.0,
                tr("Voigt spring"), [which](Scenario& s) -> double& { return (s.*which).k1; });
    addQuantity(form, key + QStringLiteral("C1"), tr("Damper c1"), QStringLiteral("N s/m"), 0.0, 1e12, 10.0,
                tr("Voigt damper (parallel to k1)"),
                [which](Scenario& s) -> double& { return (s.*which).c1; });
    addQuantity(form, key + QStringLiteral("C2"), tr("Damper c2"), QStringLiteral("N s/m"), 1e-9, 1e12, 10.0,
                tr("Series damper: the residual (plastic) deformation"),
                [which](Scenario& s) -> double& { return (s.*which).c2; });
    return form;
  };
  material(tr("Plant material (the true object)"), QStringLiteral("plant"), &Scenario::plant);
  QFormLayout* model = material(tr("Controller model material"), QStringLiteral("model"), &Scenario::model);
  auto* copy = new QPushButton(tr("Model = plant"), content);
  copy->setToolTip(tr("An exact model: the controller knows the true parameters"));
  connect(copy, &QPushButton::clicked, this, [this] {
    Scenario next = scenario_;
    next.model = next.plant;
    edit(next, tr("Model equals plant"), -1);
  });
  auto* task2 = new QPushButton(tr("Task 2 mismatch"), content);
  task2->setObjectName(QStringLiteral("task2Button"));
  task2->setToolTip(
      tr("The paper's robustness study: plant m, k1, c1 raised 25 %, c2 = 9000 N s/m; the model "
         "keeps its values"));
  connect(task2, &QPushButton::clicked, this, [this] {
    Scenario next = scenario_;
    next.plant = next.model;
    next.plant.nodeMass *= 1.25;
    next.plant.k1 *= 1.25;
    next.plant.c1 *= 1.25;
    next.plant.c2 = 9000.0;
    edit(next, tr("Task 2 parameter mismatch"), -1);
  });
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(copy);
  buttons->addWidget(task2);
  model->addRow(buttons);

  // Control.
  QFormLayout* control = group(tr("Controller"));
  addQuantity(control, QStringLiteral("kp"), tr("Position gain kp"), QStringLiteral("1/s\u00b2"), 0.0, 1e9,
              50.0, tr("Kp = kp I"), [](Scenario& s) -> double& { return s.controller.kp; });
  addQuantity(control, QStringLiteral("kd"), tr("Velocity gain kd"), QStringLiteral("1/s"), 0.0, 1e9, 5.0,
              tr("Kd = kd I"), [](Scenario& s) -> double& { return s.controller.kd; });
  addCheck(control, QStringLiteral("robustEnabled"), tr("Robust outer loop"),
           tr("The appendix's robust term (eq. 21-36) against model mismatch"),
           [](Scenario& s) -> bool& { return s.controller.robust.enabled; });
  addQuantity(control, QStringLiteral("qPosition"), tr("Q_s position weight"), QStringLiteral("1/s\u00b2"),
              0.0, 1e9, 50.0, tr("Weight of the position error in Q_s (same scale as kp)"),
              [](Scenario& s) -> double& { return s.controller.robust.qPosition; });
  addQuantity(control, QStringLiteral("qVelocity"), tr("Q_s velocity weight"), {}, 0.0, 1e9, 0.5,
              tr("Weight of the velocity error in Q_s"),
              [](Scenario& s) -> double& { return s.controller.robust.qVelocity; });
  addQuantity(
      control, QStringLiteral("lambda"), tr("Smoothing \u03bb"), QStringLiteral("m\u00b2/s\u00b2"), 1e-300,
      1e9, 0.0, tr("Smooths the switching term of eq. 33; > 0"),
      [](Scenario& s) -> double& { return s.controller.robust.lambda; }, 10.0);
  addQuantity(control, QStringLiteral("massUncertainty"), tr("Mass uncertainty"), {}, 0.0,
              kMaxMassUncertainty - 1e-3, 0.05,
              tr("Relative bound on the node mass error, < 0.5 (so that 1 - delta2 > 0, eq. 35)"),
              [](Scenario& s) -> double& { return s.controller.robust.massUncertainty; });
  addQuantity(control, QStringLiteral("tensionUncertainty"), tr("Tension uncertainty"), {}, 0.0, 10.0, 0.1,
              tr("Relative bound on each element's tension error"),
              [](Scenario& s) -> double& { return s.controller.robust.tensionUncertainty; });
  addQuantity(control, QStringLiteral("disturbanceFloor"), tr("Disturbance floor"),
              QStringLiteral("m/s\u00b2"), 0.0, 1e9, 0.1,
              tr("The part of the disturbance bound that never decays (the plant drifts from the model)"),
              [](Scenario& s) -> double& { return s.controller.robust.disturbanceFloor; });

  // Mesh.
  QFormLayout* mesh = group(tr("Mesh"));
  addInteger(
      mesh, QStringLiteral("boundaryNodes"), tr("Boundary nodes"), 3, 100000,
      tr("Nodes on the outline, equidistant in arc length; 72 puts 12, 18, 24 and 36 actuators on nodes"),
      [](Scenario& s) -> int& { return s.mesh.boundaryNodes; },
      [](Scenario& s) { s.actuators.nodes.clear(); });
  auto* rings = new QLineEdit(content);
  rings->setObjectName(QStringLiteral("ringNodes"));
  rings->setToolTip(
      tr("Nodes of each interior ring, innermost first, e.g. 6, 12, 18, 36 (a centre node is added)"));
  connect(rings, &QLineEdit::editingFinished, this, [this, rings] {
    std::vector<int> counts;
    for (const QString& part :
         rings->text().split(QRegularExpression(QStringLiteral("[,;\\s]+")), Qt::SkipEmptyParts)) {
      bool ok = false;
      const int n = part.toInt(&ok);
      if (!ok || n < 1) {
        rings->setStyleSheet(QStringLiteral("background: #ffd0d0;"));
        rings->setToolTip(tr("Not a list of positive integers: %1").arg(part));
        return;
      }
      counts.push_back(n);
    }
    rings->setStyleSheet({});
    if (counts == scenario_.mesh.ringNodes) return;
    Scenario next = scenario_;
    next.mesh.ringNodes = counts;
    edit(next, tr("Change mesh rings"), -1);
  });
  refreshers_.push_back([rings](const Scenario& s) {
    QStringList parts;
    for (int n : s.mesh.ringNodes) parts << QString::number(n);
    rings->setText(parts.join(QStringLiteral(", ")));
  });
  mesh->addRow(tr("Ring nodes"), rings);
  auto* meshFile = new QLabel(content);
  meshFile->setWordWrap(true);
  refreshers_.push_back([meshFile](const Scenario& s) {
    meshFile->setText(s.mesh.file.empty() ? tr("generated") : QString::fromStdString(s.mesh.file));
  });
  mesh->addRow(tr("Mesh file"), meshFile);

  // Integration and recording.
  QFormLayout* integ = group(tr("Integrator"));
  addQuantity(integ, QStringLiteral("tEnd"), tr("End time"), QStringLiteral("s"), 1e-6, 1e7, 10.0,
              tr("Length of the run"), [](Scenario& s) -> double& { return s.integrator.tEnd; });
  addQuantity(
      integ, QStringLiteral("samplePeriod"), tr("Sample period"), QStringLiteral("s"), 1e-9, 1e6, 0.0,
      tr("Recording period of the time series (the plots, the CSV files)"),
      [](Scenario& s) -> double& { return s.integrator.samplePeriod; }, 2.0);
  addQuantity(
      integ, QStringLiteral("framePeriod"), tr("Frame period"), QStringLiteral("s"), 1e-9, 1e6, 0.0,
      tr("Recording period of whole-mesh frames (replay)"),
      [](Scenario& s) -> double& { return s.integrator.framePeriod; }, 2.0);
  addQuantity(
      integ, QStringLiteral("relTol"), tr("Relative tolerance"), {}, 1e-15, 1.0, 0.0,
      tr("Of the adaptive BDF integrator"), [](Scenario& s) -> double& { return s.integrator.relTol; }, 10.0);
  addQuantity(
      integ, QStringLiteral("absTol"), tr("Absolute tolerance"), QStringLiteral("m"), 1e-20, 1.0, 0.0,
      tr("On positions (velocities: the same per second)"),
      [](Scenario& s) -> double& { return s.integrator.absTolPosition; }, 10.0);
  addQuantity(
      integ, QStringLiteral("maxStep"), tr("Largest step"), QStringLiteral("s"), 1e-9, 1e6, 0.0,
      tr("Upper bound of the integrator's step size"),
      [](Scenario& s) -> double& { return s.integrator.maxStep; }, 2.0);

  // Arm dynamics (the links' lengths are on the actuator panel).
  QFormLayout* arm = group(tr("Arm dynamics (every arm)"));
  addQuantity(arm, QStringLiteral("armM1"), tr("Link 1 mass"), QStringLiteral("kg"), 1e-9, 1e6, 0.05, {},
              [](Scenario& s) -> double& { return s.actuators.arm.m1; });
  addQuantity(arm, QStringLiteral("armM2"), tr("Link 2 mass"), QStringLiteral("kg"), 1e-9, 1e6, 0.05, {},
              [](Scenario& s) -> double& { return s.actuators.arm.m2; });
  addQuantity(arm, QStringLiteral("armLc1"), tr("Link 1 centre of mass"), QStringLiteral("m"), 0.0, 1e3,
              0.005, tr("Distance from the base"),
              [](Scenario& s) -> double& { return s.actuators.arm.lc1; });
  addQuantity(arm, QStringLiteral("armLc2"), tr("Link 2 centre of mass"), QStringLiteral("m"), 0.0, 1e3,
              0.005, tr("Distance from joint 2"), [](Scenario& s) -> double& { return s.actuators.arm.lc2; });
  addQuantity(
      arm, QStringLiteral("armI1"), tr("Link 1 inertia"), QStringLiteral("kg m\u00b2"), 0.0, 1e6, 0.0,
      tr("About its centre of mass"), [](Scenario& s) -> double& { return s.actuators.arm.I1; }, 2.0);
  addQuantity(
      arm, QStringLiteral("armI2"), tr("Link 2 inertia"), QStringLiteral("kg m\u00b2"), 0.0, 1e6, 0.0,
      tr("About its centre of mass"), [](Scenario& s) -> double& { return s.actuators.arm.I2; }, 2.0);

  // Planner.
  QFormLayout* planner = group(tr("Planner (eq. 15-17)"));
  addQuantity(planner, QStringLiteral("weightX"), tr("Weight W x"), {}, 0.0, 1e6, 0.1,
              tr("Diagonal of every W_i; the paper's W_i = I"),
              [](Scenario& s) -> double& { return s.planner.weight.x(); });
  addQuantity(planner, QStringLiteral("weightY"), tr("Weight W y"), {}, 0.0, 1e6, 0.1, {},
              [](Scenario& s) -> double& { return s.planner.weight.y(); });
  addInteger(planner, QStringLiteral("seedSamples"), tr("Seed samples"), 1, 1000000,
             tr("Coarse scan per contact that seeds the local optimiser"),
             [](Scenario& s) -> int& { return s.planner.seedSamples; });

  // Gripper (Set 2).
  QFormLayout* gripper = group(tr("Gripper (pick and place)"));
  auto* pad = new QComboBox(content);
  pad->setObjectName(QStringLiteral("gripperPad"));
  pad->addItem(tr("Friction"), int(PadType::Friction));
  pad->addItem(tr("Attached"), int(PadType::Attached));
  pad->setToolTip(
      tr("Friction: the pads only push, and \u03bc N carries the weight (they can slip).\n"
         "Attached: needle or suction pads, the paper's firmly attached end effectors: they push and "
         "pull, and the attachment carries the weight."));
  connect(pad, &QComboBox::activated, this, [this, pad](int index) {
    Scenario next = scenario_;
    next.gripper.pad = static_cast<PadType>(pad->itemData(index).toInt());
    edit(next, tr("Change fingertip pads"), -1);
  });
  refreshers_.push_back(
      [pad](const Scenario& s) { pad->setCurrentIndex(pad->findData(int(s.gripper.pad))); });
  gripper->addRow(tr("Fingertip pads"), pad);
  addQuantity(gripper, QStringLiteral("mu"), tr("Friction coefficient \u03bc"), {}, 0.0, 100.0, 0.1, {},
              [](Scenario& s) -> double& { return s.gripper.frictionCoefficient; });
  addQuantity(gripper, QStringLiteral("gripForce"), tr("Grip force per finger"), QStringLiteral("N"), 0.0,
              1e6, 0.1, tr("f_n = M g / (3 \u03bc)"),
              [](Scenario& s) -> double& { return s.gripper.gripForce; });
  addQuantity(gripper, QStringLiteral("gravity"), tr("Gravity"), QStringLiteral("m/s\u00b2"), 0.0, 1e3, 0.1,
              tr("Normal to the plane"), [](Scenario& s) -> double& { return s.gripper.gravity; });
  addQuantity(gripper, QStringLiteral("fingertip"), tr("Fingertip radius"), QStringLiteral("m"), 0.0, 1.0,
              0.001, {}, [](Scenario& s) -> double& { return s.gripper.fingertipRadius; });
  addCheck(gripper, QStringLiteral("gripperShapeControl"), tr("Shape control during transport"), {},
           [](Scenario& s) -> bool& { return s.gripper.shapeControl; });
  addQuantity(gripper, QStringLiteral("pickX"), tr("Pick x"), QStringLiteral("m"), -1e3, 1e3, 0.01, {},
              [](Scenario& s) -> double& { return s.gripper.pickPosition.x(); });
  addQuantity(gripper, QStringLiteral("pickY"), tr("Pick y"), QStringLiteral("m"), -1e3, 1e3, 0.01, {},
              [](Scenario& s) -> double& { return s.gripper.pickPosition.y(); });
  addQuantity(gripper, QStringLiteral("placeX"), tr("Place x"), QStringLiteral("m"), -1e3, 1e3, 0.01, {},
              [](Scenario& s) -> double& { return s.gripper.placePosition.x(); });
  addQuantity(gripper, QStringLiteral("placeY"), tr("Place y"), QStringLiteral("m"), -1e3, 1e3, 0.01, {},
              [](Scenario& s) -> double& { return s.gripper.placePosition.y(); });
  addQuantity(gripper, QStringLiteral("gripDuration"), tr("Transport duration"), QStringLiteral("s"), 0.0,
              1e6, 1.0, {}, [](Scenario& s) -> double& { return s.gripper.duration; });
  addQuantity(gripper, QStringLiteral("openRadius"), tr("Open radius"), QStringLiteral("m"), 0.0, 10.0, 0.005,
              tr("Fingertip centre to hand centre when the hand is open"),
              [](Scenario& s) -> double& { return s.gripper.openRadius; });
  const std::pair<const char*, double GripperSpec::*> phases[] = {
      {"approach", &GripperSpec::approachTime}, {"close", &GripperSpec::closeTime},
      {"squeeze", &GripperSpec::squeezeTime},   {"lift", &GripperSpec::liftTime},
      {"carry", &GripperSpec::carryTime},       {"lower", &GripperSpec::lowerTime},
      {"open", &GripperSpec::openTime}};
  for (const auto& [name, member] : phases) {
    const QString phase = QString::fromLatin1(name);
    addQuantity(gripper, phase + QStringLiteral("Time"), tr("Phase: %1").arg(phase), QStringLiteral("s"), 0.0,
                1e6, 0.1, tr("Duration of the %1 phase").arg(phase),
                [m = member](Scenario& s) -> double& { return s.gripper.*m; });
  }
  addQuantity(gripper, QStringLiteral("shapeKp"), tr("Shape servo gain"), QStringLiteral("N/m"), 0.0, 1e9,
              100.0, tr("On the contact point error, with shape control on"),
              [](Scenario& s) -> double& { return s.gripper.shapeKp; });
  addQuantity(gripper, QStringLiteral("shapeKd"), tr("Shape servo damping"), QStringLiteral("N s/m"), 0.0,
              1e9, 10.0, {}, [](Scenario& s) -> double& { return s.gripper.shapeKd; });
  addQuantity(gripper, QStringLiteral("stickStiffness"), tr("Stick stiffness"), QStringLiteral("N/m"), 0.0,
              1e9, 100.0, tr("Tangential stiffness of a sticking fingertip"),
              [](Scenario& s) -> double& { return s.gripper.stickStiffness; });
  addQuantity(
      gripper, QStringLiteral("macroStep"), tr("Co-simulation step"), QStringLiteral("s"), 1e-9, 1.0, 0.0,
      tr("Between the contact geometry and the dough"),
      [](Scenario& s) -> double& { return s.gripper.macroStep; }, 2.0);

  layout->addStretch(1);
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(content);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  outer->addWidget(scroll);
  setScenario(scenario_);
}

void ParametersPanel::addQuantity(QFormLayout* form, const QString& objectName, const QString& label,
                                  const QString& unit, double minimum, double maximum, double step,
                                  const QString& toolTip, Access access, double stepFactor) {
  auto* box = makeQuantityBox(form->parentWidget(), objectName, unit, minimum, maximum, step, toolTip);
  box->setStepFactor(stepFactor);
  const int mergeId = nextMergeId_++;
  connect(box, &QDoubleSpinBox::valueChanged, this, [this, access, label, mergeId](double v) {
    Scenario next = scenario_;
    access(next) = v;
    edit(next, tr("Change %1").arg(label), mergeId);
  });
  refreshers_.push_back([box, access](const Scenario& s) {
    Scenario copy = s;
    box->setValue(access(copy));
  });
  form->addRow(label, box);
}

void ParametersPanel::addInteger(QFormLayout* form, const QString& objectName, const QString& label,
                                 int minimum, int maximum, const QString& toolTip,
                                 std::function<int&(Scenario&)> access,
                                 std::function<void(Scenario&)> after) {
  auto* box = new QSpinBox(form->parentWidget());
  box->setObjectName(objectName);
  box->setRange(minimum, maximum);
  box->setKeyboardTracking(false);
  box->setToolTip(toolTip);
  const int mergeId = nextMergeId_++;
  connect(box, &QSpinBox::valueChanged, this, [this, access, after, label, mergeId](int v) {
    Scenario next = scenario_;
    access(next) = v;
    if (after) after(next);
    edit(next, tr("Change %1").arg(label), mergeId);
  });
  refreshers_.push_back([box, access](const Scenario& s) {
    Scenario copy = s;
    box->setValue(access(copy));
  });
  form->addRow(label, box);
}

void ParametersPanel::addCheck(QFormLayout* form, const QString& objectName, const QString& label,
                               const QString& toolTip, std::function<bool&(Scenario&)> access) {
  auto* box = new QCheckBox(form->parentWidget());
  box->setObjectName(objectName);
  box->setToolTip(toolTip);
  connect(box, &QCheckBox::toggled, this, [this, access, label](bool on) {
    Scenario next = scenario_;
    access(next) = on;
    edit(next, on ? tr("Enable %1").arg(label) : tr("Disable %1").arg(label), -1);
  });
  refreshers_.push_back([box, access](const Scenario& s) {
    Scenario copy = s;
    box->setChecked(access(copy));
  });
  form->addRow(label, box);
}

void ParametersPanel::setScenario(const Scenario& scenario) {
  scenario_ = scenario;
  // Block every child's signals while the widgets follow the document.
  const QList<QWidget*> children = findChildren<QWidget*>();
  std::vector<bool> previous;
  previous.reserve(static_cast<std::size_t>(children.size()));
  for (QWidget* w : children) previous.push_back(w->blockSignals(true));
  for (const auto& refresh : refreshers_) refresh(scenario_);
  for (qsizetype i = 0; i < children.size(); ++i)
    children[i]->blockSignals(previous[static_cast<std::size_t>(i)]);
}

}  // namespace rheo::ui
