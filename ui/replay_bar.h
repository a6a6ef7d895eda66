#pragma once
// The timeline under the scene: after (or during a pause of) a run it scrubs the recorded frames;
// the scene shows the frame and the plots' cursor follows. "Live" returns to the latest state.
#include "core/recording.h"

#include <QWidget>
#include <optional>
#include <vector>

class QLabel;
class QPushButton;
class QSlider;

namespace rheo::ui {

class ReplayBar : public QWidget {
  Q_OBJECT

public:
  explicit ReplayBar(QWidget* parent = nullptr);

  /// The frames that can be scrubbed; enabled says whether scrubbing is allowed (not while running).
  void setFrames(const std::vector<Frame>* frames, bool enabled);
  /// The frame shown, or nullopt when showing the live state.
  std::optional<int> currentFrame() const { return current_; }
  QSlider* slider() const { return slider_; }
  void goLive();
  void showFrame(int index);

signals:
  /// A recorded frame is to be shown (index into the frames).
  void frameSelected(int index);
  /// Back to the live state.
  void liveSelected();

private:
  void updateLabel();
  const std::vector<Frame>* frames_ = nullptr;
  std::optional<int> current_;
  QSlider* slider_ = nullptr;
  QLabel* label_ = nullptr;
  QPushButton* live_ = nullptr;
};

}  // namespace rheo::ui
