#include "ui/shape_editor.h"

#include "core/scenario.h"
#include "ui/scientific_spin_box.h"
#include "ui/shape_csv.h"

#include <QComboBox>
#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>

namespace rheo::ui {

namespace {
constexpr double kMm = 1e-3;  // the editor shows lengths in millimetres; the scenario keeps metres

enum Field {
  kKind,
  kRadius,
  kA,
  kB,
  kExponent,
  kLobes,
  kAmplitude,
  kSquare,
  kDegree,
  kCx,
  kCy,
  kRot,
  kScale,
  kPoints
};
}  // namespace

ShapeEditor::ShapeEditor(Role role, QWidget* parent) : QWidget(parent), role_(role) {
  const QString prefix = role == Role::Desired ? QStringLiteral("desired") : QStringLiteral("initial");
  const int mergeBase = role == Role::Desired ? 100 : 200;
  const auto mergeId = [mergeBase](int field) { return mergeBase + field; };

  kind_ = new QComboBox(this);
  kind_->setObjectName(prefix + QStringLiteral("Kind"));
  for (ShapePreset preset : kAllShapePresets) kind_->addItem(presetName(preset), int(preset));
  kind_->setToolTip(
      tr("Square: the paper's square, a closed degree-1 B-spline through (a,0), (0,a), (-a,0), (0,-a)"));
  connect(kind_, &QComboBox::activated, this, [this](int index) {
    const auto preset = static_cast<ShapePreset>(kind_->itemData(index).toInt());
    emitEdit(convertToPreset(spec_, preset), tr("Change shape to %1").arg(presetName(preset)), -1);
  });

  const auto length = [&](const QString& name, const QString& tip) {
    auto* box = makeQuantityBox(this, prefix + name, QStringLiteral("mm"), 0.001, 10000.0, 1.0, tip);
    return box;
  };
  radius_ = length(QStringLiteral("Radius"), tr("Circle radius; star: mean radius"));
  a_ = length(QStringLiteral("A"), tr("Semi-axis along x"));
  b_ = length(QStringLiteral("B"), tr("Semi-axis along y"));
  squareA_ = length(QStringLiteral("SquareA"), tr("Distance of each vertex from the centre (half diagonal)"));
  exponent_ = makeQuantityBox(this, prefix + QStringLiteral("Exponent"), {}, kMinSuperellipseExponent,
                              kMaxSuperellipseExponent, 0.5, tr("|x/a|^n + |y/b|^n = 1"));
  amplitude_ = makeQuantityBox(this, prefix + QStringLiteral("Amplitude"), {}, 0.0, 0.99, 0.05,
                               tr("r(t) = radius (1 + amplitude cos(lobes t)), in [0, 1)"));
  lobes_ = new QSpinBox(this);
  lobes_->setObjectName(prefix + QStringLiteral("Lobes"));
  lobes_->setRange(2, kMaxStarLobes);
  lobes_->setKeyboardTracking(false);
  degree_ = new QSpinBox(this);
  degree_->setObjectName(prefix + QStringLiteral("Degree"));
  degree_->setRange(1, kMaxBSplineDegree);
  degree_->setKeyboardTracking(false);
  degree_->setToolTip(tr("1: the polygon through the control points; 3: a smooth cubic"));

  pointsLabel_ = new QLabel(this);
  pointButtons_ = new QWidget(this);
  auto* add = new QPushButton(tr("Add point"), pointButtons_);
  add->setToolTip(tr("Splits the longest edge of the control polygon"));
  auto* remove = new QPushButton(tr("Remove point"), pointButtons_);
  remove->setToolTip(tr("Removes the control point that changes the area least"));
  // The count above its two buttons: in one line the three overflowed the dock at its usual width.
  auto* pointColumn = new QVBoxLayout(pointButtons_);
  pointColumn->setContentsMargins(0, 0, 0, 0);
  pointColumn->addWidget(pointsLabel_);
  auto* pointRow = new QHBoxLayout;
  pointRow->addWidget(add);
  pointRow->addWidget(remove);
  pointColumn->addLayout(pointRow);
  connect(add, &QPushButton::clicked, this, &ShapeEditor::addPoint);
  connect(remove, &QPushButton::clicked, this, &ShapeEditor::removePoint);

  centerX_ = makeQuantityBox(this, prefix + QStringLiteral("CenterX"), QStringLiteral("mm"), -10000.0,
                             10000.0, 1.0, tr("Moves the shape"));
  centerY_ = makeQuantityBox(this, prefix + QStringLiteral("CenterY"), QStringLiteral("mm"), -10000.0,
                             10000.0, 1.0, tr("Moves the shape"));
  rotation_ = makeQuantityBox(this, prefix + QStringLiteral("Rotation"), QStringLiteral("\u00b0"),
                              -kMaxAngleDeg, kMaxAngleDeg, 5.0,
                              tr("Rotates the shape counter-clockwise about the origin of its definition"));
  scale_ =
      makeQuantityBox(this, prefix + QStringLiteral("Scale"), {}, 1e-3, 1e3, 0.05, tr("Scales the shape"));

  const auto bind = [&](ScientificSpinBox* box, int field, const QString& what, auto&& apply) {
    connect(box, &QDoubleSpinBox::valueChanged, this, [this, field, what, apply, mergeId](double v) {
      ShapeSpec next = spec_;
      apply(next, v);
      emitEdit(next, tr("Change %1").arg(what), mergeId(field));
    });
  };
  bind(radius_, kRadius, tr("radius"), [](ShapeSpec& s, double v) { s.radius = v * kMm; });
  bind(a_, kA, tr("semi-axis a"), [](ShapeSpec& s, double v) { s.a = v * kMm; });
  bind(b_, kB, tr("semi-axis b"), [](ShapeSpec& s, double v) { s.b = v * kMm; });
  bind(exponent_, kExponent, tr("exponent"), [](ShapeSpec& s, double v) { s.exponent = v; });
  bind(amplitude_, kAmplitude, tr("amplitude"), [](ShapeSpec& s, double v) { s.amplitude = v; });
  bind(squareA_, kSquare, tr("square size"), [](ShapeSpec& s, double v) {
    const ShapeSpec square = paperSquare(v * kMm);
    s.points = square.points;
  });
  bind(centerX_, kCx, tr("position"), [](ShapeSpec& s, double v) { s.center.x() = v * kMm; });
  bind(centerY_, kCy, tr("position"), [](ShapeSpec& s, double v) { s.center.y() = v * kMm; });
  bind(rotation_, kRot, tr("rotation"), [](ShapeSpec& s, double v) { s.rotation = v * M_PI / 180.0; });
  bind(scale_, kScale, tr("scale"), [](ShapeSpec& s, double v) { s.scale = v; });
  connect(lobes_, &QSpinBox::valueChanged, this, [this, mergeId](int v) {
    ShapeSpec next = spec_;
    next.lobes = v;
    emitEdit(next, tr("Change lobes"), mergeId(kLobes));
  });
  connect(degree_, &QSpinBox::valueChanged, this, [this, mergeId](int v) {
    ShapeSpec next = spec_;
    next.degree = v;
    emitEdit(next, tr("Change B-spline degree"), mergeId(kDegree));
  });

  auto* shapeBox =
      new QGroupBox(role == Role::Desired ? tr("Desired shape") : tr("Initial shape of the object"), this);
  form_ = new QFormLayout(shapeBox);
  form_->addRow(tr("Kind"), kind_);
  form_->addRow(tr("Radius"), radius_);
  form_->addRow(tr("Semi-axis a"), a_);
  form_->addRow(tr("Semi-axis b"), b_);
  form_->addRow(tr("Exponent n"), exponent_);
  form_->addRow(tr("Lobes"), lobes_);
  form_->addRow(tr("Amplitude"), amplitude_);
  form_->addRow(tr("Vertex distance a"), squareA_);
  form_->addRow(tr("Degree"), degree_);
  form_->addRow(tr("Control points"), pointButtons_);

  auto* poseBox = new QGroupBox(tr("Move, rotate, scale"), this);
  auto* pose = new QFormLayout(poseBox);
  pose->addRow(tr("Centre x"), centerX_);
  pose->addRow(tr("Centre y"), centerY_);
  pose->addRow(tr("Rotation"), rotation_);
  pose->addRow(tr("Scale"), scale_);

  area_ = new QLabel(this);
  area_->setObjectName(prefix + QStringLiteral("AreaLabel"));
  area_->setWordWrap(true);
  warning_ = new QLabel(this);
  warning_->setObjectName(prefix + QStringLiteral("AreaWarning"));
  warning_->setWordWrap(true);
  warning_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold;"));
  auto* match = new QPushButton(tr("Scale to the object's area"), this);
  match->setObjectName(prefix + QStringLiteral("MatchArea"));
  match->setToolTip(
      tr("The paper's desired shapes keep the dough's area (it is incompressible in the plane)"));
  match->setVisible(role == Role::Desired);
  connect(match, &QPushButton::clicked, this, &ShapeEditor::matchArea);

  auto* importButton = new QPushButton(tr("Import CSV..."), this);
  auto* exportButton = new QPushButton(tr("Export CSV..."), this);
  importButton->setToolTip(tr("Points x_m,y_m (metres), counter-clockwise; becomes a polygon (or B-spline)"));
  exportButton->setToolTip(tr("The control points, or 72 points on the curve, as x_m,y_m"));
  connect(importButton, &QPushButton::clicked, this, [this] {
    QSettings settings;
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Import shape points"), settings.value(QStringLiteral("folders/shapes")).toString(),
        tr("CSV files (*.csv);;All files (*)"));
    if (path.isEmpty()) return;
    settings.setValue(QStringLiteral("folders/shapes"), QFileInfo(path).absolutePath());
    if (const QString error = importCsv(path); !error.isEmpty())
      QMessageBox::warning(this, tr("Import shape"), tr("Cannot import %1:\n%2").arg(path, error));
  });
  connect(exportButton, &QPushButton::clicked, this, [this] {
    QSettings settings;
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export shape points"), settings.value(QStringLiteral("folders/shapes")).toString(),
        tr("CSV files (*.csv)"));
    if (path.isEmpty()) return;
    settings.setValue(QStringLiteral("folders/shapes"), QFileInfo(path).absolutePath());
    // The dialog adds no suffix where there is no native dialog (as under plain X11).
    if (const QString error =
            exportCsv(QFileInfo(path).suffix().isEmpty() ? path + QStringLiteral(".csv") : path);
        !error.isEmpty())
      QMessageBox::warning(this, tr("Export shape"), tr("Cannot export %1:\n%2").arg(path, error));
  });
  auto* files = new QHBoxLayout;
  files->addWidget(importButton);
  files->addWidget(exportButton);

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(shapeBox);
  layout->addWidget(poseBox);
  layout->addWidget(area_);
  layout->addWidget(warning_);
  layout->addWidget(match);
  layout->addLayout(files);
  layout->addStretch(1);
  setShape(role == Role::Desired ? paperEllipse() : paperCircle(), areaOf(paperCircle()));
}

void ShapeEditor::emitEdit(const ShapeSpec& spec, const QString& description, int mergeId) {
  emit shapeEdited(spec, description, mergeId);
}

void ShapeEditor::setShape(const ShapeSpec& spec, double objectArea) {
  spec_ = spec;
  objectArea_ = objectArea;
  const QSignalBlocker b0(kind_), b1(radius_), b2(a_), b3(b_), b4(exponent_), b5(lobes_), b6(amplitude_),
      b7(squareA_), b8(degree_), b9(centerX_), b10(centerY_), b11(rotation_), b12(scale_);
  kind_->setCurrentIndex(kind_->findData(int(presetOf(spec))));
  radius_->setValue(spec.radius / kMm);
  a_->setValue(spec.a / kMm);
  b_->setValue(spec.b / kMm);
  exponent_->setValue(spec.exponent);
  lobes_->setValue(spec.lobes);
  amplitude_->setValue(spec.amplitude);
  squareA_->setValue(squareHalfDiagonal(spec) / kMm);
  degree_->setValue(spec.degree);
  centerX_->setValue(spec.center.x() / kMm);
  centerY_->setValue(spec.center.y() / kMm);
  rotation_->setValue(spec.rotation * 180.0 / M_PI);
  scale_->setValue(spec.scale);
  pointsLabel_->setText(tr("%1 points").arg(spec.points.size()));
  updateRows();
  updateArea();
}

void ShapeEditor::updateRows() {
  const ShapePreset preset = presetOf(spec_);
  const auto show = [&](QWidget* w, bool on) { form_->setRowVisible(w, on); };
  show(radius_, preset == ShapePreset::Circle || preset == ShapePreset::Star);
  show(a_, preset == ShapePreset::Ellipse || preset == ShapePreset::Superellipse);
  show(b_, preset == ShapePreset::Ellipse || preset == ShapePreset::Superellipse);
  show(exponent_, preset == ShapePreset::Superellipse);
  show(lobes_, preset == ShapePreset::Star);
  show(amplitude_, preset == ShapePreset::Star);
  show(squareA_, preset == ShapePreset::Square);
  show(degree_, preset == ShapePreset::BSpline);
  show(pointButtons_, preset == ShapePreset::Polygon || preset == ShapePreset::BSpline);
}

double ShapeEditor::areaMismatch() const {
  const double area = areaOf(spec_);
  if (!std::isfinite(area) || !(objectArea_ > 0.0)) return 0.0;
  return (area - objectArea_) / objectArea_;
}

void ShapeEditor::updateArea() {
  // The scenario's own test: a polygon that crosses itself or lies 5 km away has an area, but the file
  // refuses it, and an area and its mismatch were shown as for a sound shape.
  try {
    checkShape(spec_, role_ == Role::Initial ? "object.shape" : "target");
  } catch (const std::exception& e) {
    area_->setText(tr("Area: (not a valid shape)"));
    warning_->setText(tr("This shape is not valid: %1").arg(QString::fromStdString(e.what())));
    return;
  }
  const double area = areaOf(spec_);
  if (role_ == Role::Initial) {
    area_->setText(tr("Area: %1 mm\u00b2 (the object's area)").arg(area * 1e6, 0, 'f', 1));
    warning_->clear();
    return;
  }
  const double mismatch = areaMismatch();
  // Rounded to the 0.1 % shown before its sign is chosen: a mismatch of -1e-6 reads "+0.0 %", not "-0.0 %".
  const double percent = std::round(mismatch * 1000.0) / 10.0 + 0.0;               // + 0.0: -0.0 becomes 0.0
  area_->setText(tr("Area: %1 mm\u00b2, the object's: %2 mm\u00b2 (%3%4\u00a0%)")  // no break before the %
                     .arg(area * 1e6, 0, 'f', 1)
                     .arg(objectArea_ * 1e6, 0, 'f', 1)
                     .arg(percent >= 0 ? QStringLiteral("+") : QString())
                     .arg(percent, 0, 'f', 1));
  warning_->setText(
      std::abs(mismatch) > kAreaWarningThreshold
          ? tr("The desired area differs from the object's by %1 %: the paper's shapes preserve "
               "area, so the object cannot take this shape exactly.")
                .arg(std::abs(mismatch) * 100.0, 0, 'f', 1)
          : QString());
}

void ShapeEditor::addPoint() {
  ShapeSpec next = spec_;
  if (next.points.size() < 3) return;
  std::size_t longest = 0;
  double best = -1.0;
  for (std::size_t i = 0; i < next.points.size(); ++i) {
    const double d = (next.points[(i + 1) % next.points.size()] - next.points[i]).norm();
    if (d > best) best = d, longest = i;
  }
  const Vec2 mid = 0.5 * (next.points[longest] + next.points[(longest + 1) % next.points.size()]);
  next.points.insert(next.points.begin() + static_cast<std::ptrdiff_t>(longest + 1), mid);
  emitEdit(next, tr("Add control point"), -1);
}

void ShapeEditor::removePoint() {
  ShapeSpec next = spec_;
  const std::size_t minimum =
      next.kind == ShapeKind::BSpline ? static_cast<std::size_t>(std::max(3, next.degree + 1)) : 3;
  if (next.points.size() <= minimum) return;
  const double area = polygonArea(next.points);
  std::size_t best = 0;
  double bestChange = 1e300;
  for (std::size_t i = 0; i < next.points.size(); ++i) {
    std::vector<Vec2> without = next.points;
    without.erase(without.begin() + static_cast<std::ptrdiff_t>(i));
    const double change = std::abs(polygonArea(without) - area);
    if (change < bestChange) bestChange = change, best = i;
  }
  next.points.erase(next.points.begin() + static_cast<std::ptrdiff_t>(best));
  emitEdit(next, tr("Remove control point"), -1);
}

void ShapeEditor::matchArea() {
  const double area = areaOf(spec_);
  if (!std::isfinite(area) || !(area > 0.0) || !(objectArea_ > 0.0)) return;
  ShapeSpec next = spec_;
  next.scale *= std::sqrt(objectArea_ / area);
  emitEdit(next, tr("Scale to the object's area"), -1);
}

QString ShapeEditor::importCsv(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return file.errorString();
  try {
    auto points = parseShapePointsCsv(file.readAll().toStdString());
    emitEdit(shapeFromImportedPoints(std::move(points), spec_.kind == ShapeKind::BSpline),
             tr("Import shape from %1").arg(QFileInfo(path).fileName()), -1);
    return {};
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
}

QString ShapeEditor::exportCsv(const QString& path) const {
  try {
    writeFileAtomically(path.toStdString(), shapePointsToCsv(exportPointsOf(spec_)));
    return {};
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
}

}  // namespace rheo::ui
