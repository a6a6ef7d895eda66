#include "ui/run_controls.h"

#include <QAction>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QStyle>
#include <QToolButton>
#include <cmath>

namespace rheo::ui {

double RunControls::speedForPosition(int position) {
  if (position >= kFastest) return 0.0;
  return std::pow(10.0, (position - 40) / 20.0);  // 0 -> 0.01x, 40 -> 1x, 80 -> 100x
}

int RunControls::positionForSpeed(double speed) {
  if (!(speed > 0.0) || !std::isfinite(speed)) return kFastest;
  return std::clamp(static_cast<int>(std::lround(40.0 + 20.0 * std::log10(speed))), 0, kFastest - 1);
}

QString RunControls::factorText(double factor) {
  const int decimals = std::max(0, 1 - static_cast<int>(std::floor(std::log10(factor))));
  return QStringLiteral("%1\u00d7").arg(factor, 0, 'f', decimals);
}

QString RunControls::speedText(double speed) { return speed > 0.0 ? factorText(speed) : tr("fastest"); }

RunControls::RunControls(SimulationController* controller, QWidget* parent)
    : QWidget(parent), controller_(controller) {
  run_ = new QAction(style()->standardIcon(QStyle::SP_MediaPlay), tr("&Run"), this);
  run_->setObjectName(QStringLiteral("runAction"));
  run_->setShortcut(Qt::Key_F5);
  run_->setToolTip(tr("Run to the end time (F5)"));
  pause_ = new QAction(style()->standardIcon(QStyle::SP_MediaPause), tr("&Pause"), this);
  pause_->setObjectName(QStringLiteral("pauseAction"));
  pause_->setShortcut(Qt::Key_F6);
  pause_->setToolTip(tr("Pause the run; Run continues it (F6)"));
  step_ = new QAction(style()->standardIcon(QStyle::SP_MediaSkipForward), tr("&Step"), this);
  step_->setObjectName(QStringLiteral("stepAction"));
  step_->setShortcut(Qt::Key_F7);
  step_->setToolTip(tr("Advance one frame period and pause (F7)"));
  reset_ = new QAction(style()->standardIcon(QStyle::SP_MediaSkipBackward), tr("R&eset"), this);
  reset_->setObjectName(QStringLiteral("resetAction"));
  reset_->setShortcut(Qt::Key_F8);
  reset_->setToolTip(tr("Back to t = 0; this run stays in the plots as an earlier run (F8)"));
  connect(run_, &QAction::triggered, controller_, &SimulationController::play);
  connect(pause_, &QAction::triggered, controller_, &SimulationController::pause);
  connect(step_, &QAction::triggered, controller_, &SimulationController::step);
  // reset_ is connected by the window, which also keeps the finished run as an earlier one.

  speed_ = new QSlider(Qt::Horizontal, this);
  speed_->setObjectName(QStringLiteral("speedSlider"));
  speed_->setRange(0, kFastest);
  speed_->setFixedWidth(140);
  speed_->setToolTip(tr("Speed: slow motion (0.01x) to as fast as possible (right end)"));
  speedLabel_ = new QLabel(this);
  speedLabel_->setMinimumWidth(70);
  connect(speed_, &QSlider::valueChanged, this, [this](int position) {
    const double speed = speedForPosition(position);
    controller_->setSpeed(speed);
    speedLabel_->setText(speedText(speed));
  });
  speed_->setValue(positionForSpeed(controller_->speed()));
  speedLabel_->setText(speedText(controller_->speed()));

  time_ = new QLabel(this);
  time_->setObjectName(QStringLiteral("timeLabel"));
  time_->setMinimumWidth(150);
  factor_ = new QLabel(this);
  factor_->setObjectName(QStringLiteral("realTimeFactorLabel"));
  factor_->setMinimumWidth(110);
  factor_->setToolTip(tr("Achieved real-time factor: simulated seconds per wall-clock second"));
  status_ = new QLabel(this);
  status_->setObjectName(QStringLiteral("runStatusLabel"));
  status_->setMinimumWidth(90);

  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(4, 0, 4, 0);
  for (QAction* action : {run_, pause_, step_, reset_}) {
    auto* button = new QToolButton(this);
    button->setDefaultAction(action);
    button->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
    layout->addWidget(button);
  }
  layout->addSpacing(10);
  layout->addWidget(new QLabel(tr("Speed"), this));
  layout->addWidget(speed_);
  layout->addWidget(speedLabel_);
  layout->addSpacing(10);
  layout->addWidget(time_);
  layout->addWidget(factor_);
  layout->addWidget(status_);
  layout->addStretch(1);

  connect(controller_, &SimulationController::progressed, this, &RunControls::refresh);
  connect(controller_, &SimulationController::stateChanged, this, &RunControls::refresh);
  connect(controller_, &SimulationController::loadFailed, this, &RunControls::refresh);
  refresh();
}

void RunControls::refresh() {
  using State = SimulationController::State;
  const State state = controller_->state();
  const bool loading = controller_->isLoading();
  const bool canAdvance =
      state == State::Ready || state == State::Paused || (state == State::Empty && loading);
  run_->setEnabled(canAdvance);
  step_->setEnabled(canAdvance);
  pause_->setEnabled(state == State::Running);
  reset_->setEnabled(state != State::Empty || !controller_->message().isEmpty());
  time_->setText(
      tr("t = %1 s / %2 s").arg(controller_->time(), 0, 'f', 2).arg(controller_->endTime(), 0, 'g', 4));
  factor_->setText(controller_->realTimeFactor() > 0.0
                       ? tr("RTF %1").arg(factorText(controller_->realTimeFactor()))
                       : tr("RTF \u2013"));
  QString status;
  switch (state) {
    case State::Empty: status = loading ? tr("loading") : tr("cannot run"); break;
    case State::Ready: status = tr("ready"); break;
    case State::Running: status = tr("running"); break;
    case State::Paused: status = tr("paused"); break;
    case State::Finished: status = tr("finished"); break;
    case State::Failed: status = tr("failed"); break;
  }
  status_->setText(status);
  status_->setToolTip(controller_->message());
  status_->setStyleSheet(state == State::Failed || (state == State::Empty && !loading)
                             ? QStringLiteral("color: #b00000; font-weight: bold;")
                             : QString());
}

}  // namespace rheo::ui
