#include "ui/plots_panel.h"

#include "ui/time_series_plot.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSplitter>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

namespace rheo::ui {

namespace {
const QColor kPickPalette[] = {QColor(31, 119, 180),  QColor(214, 39, 40),  QColor(44, 160, 44),
                               QColor(148, 103, 189), QColor(255, 127, 14), QColor(23, 190, 207),
                               QColor(140, 86, 75),   QColor(227, 119, 194)};
const QColor kRmsColor(31, 119, 180);
const QColor kAreaColor(44, 120, 44);
QString shapingRmsTitle() { return PlotsPanel::tr("RMS shape error at the actuation points"); }
QString forceKey(int c) { return QStringLiteral("force:%1").arg(c); }
QString fingerForceKey(int finger, FingerForce which) {
  return (which == FingerForce::Normal ? QStringLiteral("normal:%1") : QStringLiteral("tangential:%1"))
      .arg(finger);
}
}  // namespace

PlotsPanel::PlotsPanel(QWidget* parent) : QWidget(parent) {
  // The title says what the error is; a longer axis title is cut off in a short plot.
  rms_ = new TimeSeriesPlot(shapingRmsTitle(), tr("error (m)"), true, this);
  forces_ = new TimeSeriesPlot(tr("Contact forces"), tr("force (N)"), false, this);
  area_ = new TimeSeriesPlot(tr("Area dissimilarity |A \u2212 A_d|"), tr("area (m\u00b2)"), false, this);
  rms_->setObjectName(QStringLiteral("rmsPlot"));
  forces_->setObjectName(QStringLiteral("forcesPlot"));
  area_->setObjectName(QStringLiteral("areaPlot"));
  for (TimeSeriesPlot* plot : {rms_, forces_, area_})
    connect(plot, &TimeSeriesPlot::exportRequested, this, &PlotsPanel::exportPlotRequested);

  logBox_ = new QCheckBox(tr("Log RMS axis"), this);
  logBox_->setObjectName(QStringLiteral("rmsLogBox"));
  logBox_->setToolTip(tr("Show the RMS error on a logarithmic axis (L in the plot)"));
  connect(logBox_, &QCheckBox::toggled, rms_, &TimeSeriesPlot::setLogarithmic);
  connect(rms_, &TimeSeriesPlot::logarithmicChanged, logBox_, [this](bool on) {
    const QSignalBlocker block(logBox_);
    logBox_->setChecked(on);
  });
  componentBox_ = new QComboBox(this);
  componentBox_->setObjectName(QStringLiteral("forceComponentBox"));
  componentBox_->addItem(tr("|F|"), int(ForceComponent::Magnitude));
  componentBox_->addItem(tr("Fx"), int(ForceComponent::X));
  componentBox_->addItem(tr("Fy"), int(ForceComponent::Y));
  componentBox_->setToolTip(tr("Which force of the picked contacts to plot"));
  connect(componentBox_, &QComboBox::currentIndexChanged, this, [this](int) {
    static const std::vector<Sample> none;
    setForceComponent(static_cast<ForceComponent>(componentBox_->currentData().toInt()),
                      lastSamples_ ? *lastSamples_ : none);
  });
  auto* autoscaleAll = new QPushButton(tr("Autoscale"), this);
  autoscaleAll->setToolTip(tr("Fit every plot to its data (or double-click a plot)"));
  connect(autoscaleAll, &QPushButton::clicked, this, [this] {
    for (TimeSeriesPlot* plot : {rms_, forces_, area_}) plot->autoscale();
  });
  auto* clear = new QPushButton(tr("Clear earlier runs"), this);
  clear->setObjectName(QStringLiteral("clearRunsButton"));
  connect(clear, &QPushButton::clicked, this, &PlotsPanel::clearEarlierRuns);

  auto* bar = new QHBoxLayout;
  bar->addWidget(logBox_);
  bar->addWidget(new QLabel(tr("Force:"), this));
  bar->addWidget(componentBox_);
  bar->addStretch(1);
  bar->addWidget(autoscaleAll);
  bar->addWidget(clear);

  auto* split = new QSplitter(Qt::Vertical, this);
  split->addWidget(rms_);
  split->addWidget(forces_);
  split->addWidget(area_);
  split->setChildrenCollapsible(false);

  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  layout->addLayout(bar);
  layout->addWidget(split, 1);

  rmsName_ = tr("RMS error");
  areaName_ = tr("|A \u2212 A_d|");
  rms_->setTrace(QStringLiteral("rms"), rmsName_, kRmsColor, {});
  area_->setTrace(QStringLiteral("area"), areaName_, kAreaColor, {});
}

bool PlotsPanel::startRun(const std::vector<Contact>& contacts, const QString& previousLabel,
                          const QString& currentLabel) {
  const bool hadData = rms_->traceData(QStringLiteral("rms")).size() > 1;
  if (hadData) {
    // The kept run is named by its label ("#1 36 act. ellipse: RMS error"): "(this run)" would be wrong.
    rms_->renameTrace(QStringLiteral("rms"), tr("RMS error"));
    area_->renameTrace(QStringLiteral("area"), tr("|A \u2212 A_d|"));
  }
  for (TimeSeriesPlot* plot : {rms_, forces_, area_}) {
    if (hadData)
      plot->archiveTraces(previousLabel);
    else
      plot->clearTraces();
  }
  contacts_ = contacts;
  shownSamples_ = 0;
  lastSamples_ = nullptr;
  fingerForces_ = false;  // until this run's samples show fingertips
  componentBox_->setEnabled(true);
  forces_->chart()->setTitle(tr("Contact forces"));
  rms_->chart()->setTitle(shapingRmsTitle());
  rmsName_ = currentLabel.isEmpty() ? tr("RMS error") : currentLabel;
  areaName_ = currentLabel.isEmpty() ? tr("|A \u2212 A_d|") : currentLabel;
  rms_->setTrace(QStringLiteral("rms"), rmsName_, kRmsColor, {});
  area_->setTrace(QStringLiteral("area"), areaName_, kAreaColor, {});
  // The paper's Figs. 12-13 show the contacts at 0, 50 and 90 degrees; a gripper's few fingers all.
  if (contacts_.size() <= 3) {
    picked_.clear();
    for (std::size_t c = 0; c < contacts_.size(); ++c) picked_.push_back(static_cast<int>(c));
  } else {
    picked_ = contactsNearestAngles(contacts_, {0.0, 50.0, 90.0});
  }
  static const std::vector<Sample> none;
  rebuildForces(none);
  for (TimeSeriesPlot* plot : {rms_, forces_, area_}) plot->autoscale();
  emit pickedContactsChanged();
  return hadData;
}

void PlotsPanel::update(const std::vector<Sample>& samples) {
  lastSamples_ = &samples;
  if (samples.size() < shownSamples_) {  // a different recording: start over
    shownSamples_ = 0;
    rms_->setTrace(QStringLiteral("rms"), rmsName_, kRmsColor, {});
    area_->setTrace(QStringLiteral("area"), areaName_, kAreaColor, {});
    rebuildForces({});  // empty: the appends below fill them, as they do the RMS and area traces
  }
  if (samples.size() == shownSamples_) return;
  if (const bool fingers = !samples.back().fingers.empty(); fingers != fingerForces_) {
    fingerForces_ = fingers;
    componentBox_->setEnabled(!fingers);  // a finger's forces are its normal and tangential ones
    forces_->chart()->setTitle(fingers ? tr("Finger forces: normal Fn and tangential Ft")
                                       : tr("Contact forces"));
    // Pick and place measures its error over every boundary node (core/pick_and_place.h).
    rms_->chart()->setTitle(fingers ? tr("RMS shape error over the boundary nodes") : shapingRmsTitle());
    rebuildForces(
        std::vector<Sample>(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(shownSamples_)));
  }
  rms_->appendToTrace(QStringLiteral("rms"), rmsSeries(samples, shownSamples_));
  area_->appendToTrace(QStringLiteral("area"), areaErrorSeries(samples, shownSamples_));
  for (int c : picked_) {
    if (fingerForces_) {
      for (FingerForce which : {FingerForce::Normal, FingerForce::Tangential})
        forces_->appendToTrace(fingerForceKey(c, which), fingerForceSeries(samples, c, which, shownSamples_));
    } else {
      forces_->appendToTrace(forceKey(c), forceSeries(samples, c, component_, shownSamples_));
    }
  }
  shownSamples_ = samples.size();
}

QString PlotsPanel::contactName(int c) const {
  const double angle = c >= 0 && c < static_cast<int>(contacts_.size())
                           ? contacts_[static_cast<std::size_t>(c)].angleDeg
                           : 0.0;
  const QString component = component_ == ForceComponent::X   ? QStringLiteral("Fx")
                            : component_ == ForceComponent::Y ? QStringLiteral("Fy")
                                                              : QStringLiteral("|F|");
  // 359.99999 degrees is the contact at 0 degrees: round first, then wrap.
  return tr("%1 at %2\u00b0").arg(component).arg(std::fmod(std::round(angle), 360.0), 0, 'f', 0);
}

QColor PlotsPanel::pickColor(int order) const {
  return kPickPalette[order % static_cast<int>(std::size(kPickPalette))];
}

std::map<int, QColor> PlotsPanel::pickedColors() const {
  std::map<int, QColor> colors;
  for (std::size_t i = 0; i < picked_.size(); ++i) colors[picked_[i]] = pickColor(static_cast<int>(i));
  return colors;
}

void PlotsPanel::rebuildForces(const std::vector<Sample>& samples) {
  forces_->clearTraces();
  for (std::size_t i = 0; i < picked_.size(); ++i) {
    const int c = picked_[i];
    const QColor color = pickColor(static_cast<int>(i));
    // Numbered from 0, as in grasp.csv and the engine's messages. Short names (the title says what Fn and
    // Ft are): six entries of the current run and the earlier runs' must fit in one legend line.
    if (fingerForces_) {
      forces_->setTrace(fingerForceKey(c, FingerForce::Normal), tr("Fn %1").arg(c), color,
                        fingerForceSeries(samples, c, FingerForce::Normal, 0));
      forces_->setTrace(fingerForceKey(c, FingerForce::Tangential), tr("Ft %1").arg(c), color.lighter(150),
                        fingerForceSeries(samples, c, FingerForce::Tangential, 0));
    } else {
      forces_->setTrace(forceKey(c), contactName(c), color, forceSeries(samples, c, component_, 0));
    }
  }
}

void PlotsPanel::togglePick(int contact, const std::vector<Sample>& samples) {
  if (contact < 0 || contact >= static_cast<int>(contacts_.size())) return;
  const auto it = std::find(picked_.begin(), picked_.end(), contact);
  if (it == picked_.end())
    picked_.push_back(contact);
  else
    picked_.erase(it);
  rebuildForces(std::vector<Sample>(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(std::min(
                                                                           shownSamples_, samples.size()))));
  emit pickedContactsChanged();
}

void PlotsPanel::setForceComponent(ForceComponent component, const std::vector<Sample>& samples) {
  component_ = component;
  rebuildForces(std::vector<Sample>(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(std::min(
                                                                           shownSamples_, samples.size()))));
  forces_->autoscale();
  if (componentBox_->currentData().toInt() != int(component)) {
    const QSignalBlocker block(componentBox_);
    componentBox_->setCurrentIndex(componentBox_->findData(int(component)));
  }
}

void PlotsPanel::setCursorTime(std::optional<double> t) {
  for (TimeSeriesPlot* plot : {rms_, forces_, area_}) plot->setCursorTime(t);
}

void PlotsPanel::clearEarlierRuns() {
  for (TimeSeriesPlot* plot : {rms_, forces_, area_}) plot->clearArchive();
}

void PlotsPanel::setRmsLogarithmic(bool on) { logBox_->setChecked(on); }

}  // namespace rheo::ui
