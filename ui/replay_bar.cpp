#include "ui/replay_bar.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>

namespace rheo::ui {

ReplayBar::ReplayBar(QWidget* parent) : QWidget(parent) {
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setObjectName(QStringLiteral("replaySlider"));
  slider_->setToolTip(tr("Replay: drag to scrub the recorded frames"));
  slider_->setAccessibleName(tr("Replay"));
  // The scene's column is narrow at the window's smallest (about 370 px): a caption and a 190 px label left
  // the slider about 30 px. The label holds its longest usual text, so that scrubbing does not move it.
  label_ = new QLabel(this);
  label_->setMinimumWidth(label_->fontMetrics().horizontalAdvance(tr("replay 0000/0000, t = 00.00 s")));
  live_ = new QPushButton(tr("Live"), this);
  live_->setToolTip(tr("Show the latest state again"));
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 2, 6, 2);
  layout->addWidget(slider_, 1);
  layout->addWidget(label_);
  layout->addWidget(live_);
  connect(slider_, &QSlider::valueChanged, this, [this](int v) { showFrame(v); });
  connect(live_, &QPushButton::clicked, this, &ReplayBar::goLive);
  setFrames(nullptr, false);
}

void ReplayBar::setFrames(const std::vector<Frame>* frames, bool enabled) {
  frames_ = frames;
  const int n = frames ? static_cast<int>(frames->size()) : 0;
  const bool usable = enabled && n > 1;
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, std::max(0, n - 1));
    if (!current_) slider_->setValue(std::max(0, n - 1));
  }
  slider_->setEnabled(usable);
  if (!usable && current_) goLive();
  live_->setEnabled(current_.has_value());
  updateLabel();
}

void ReplayBar::goLive() {
  const bool was = current_.has_value();
  current_.reset();
  live_->setEnabled(false);
  if (frames_) {
    const QSignalBlocker block(slider_);
    slider_->setValue(slider_->maximum());
  }
  updateLabel();
  if (was) emit liveSelected();
}

void ReplayBar::showFrame(int index) {
  if (!frames_ || index < 0 || index >= static_cast<int>(frames_->size()) || !slider_->isEnabled()) return;
  current_ = index;
  if (slider_->value() != index) {
    const QSignalBlocker block(slider_);
    slider_->setValue(index);
  }
  live_->setEnabled(true);
  updateLabel();
  emit frameSelected(index);
}

void ReplayBar::updateLabel() {
  const int n = frames_ ? static_cast<int>(frames_->size()) : 0;
  if (current_ && frames_ && *current_ < n) {
    label_->setText(tr("replay %1/%2, t = %3 s")
                        .arg(*current_ + 1)
                        .arg(n)
                        .arg((*frames_)[static_cast<std::size_t>(*current_)].t, 0, 'f', 2));
  } else {
    label_->setText(n > 0 ? tr("live, %1 frames to replay").arg(n) : tr("no frames to replay yet"));
  }
}

}  // namespace rheo::ui
