#pragma once
// Run, pause, single step and reset, the speed (slow motion to as fast as possible), and what the
// run is doing: simulated time, achieved real-time factor, integrator steps, status. The actions
// are shared with the Run menu; the widget sits in the main tool bar.
#include "ui/simulation_controller.h"

#include <QWidget>

class QAction;
class QLabel;
class QSlider;

namespace rheo::ui {

class RunControls : public QWidget {
  Q_OBJECT

public:
  RunControls(SimulationController* controller, QWidget* parent = nullptr);

  QAction* runAction() const { return run_; }
  QAction* pauseAction() const { return pause_; }
  QAction* stepAction() const { return step_; }
  QAction* resetAction() const { return reset_; }
  QSlider* speedSlider() const { return speed_; }

  /// Slider position <-> speed factor (simulated s per wall s; 0 = as fast as possible).
  static double speedForPosition(int position);
  static int positionForSpeed(double speed);
  /// A speed or real-time factor, > 0: two significant digits written out ("0.032×", "3.2×", "316×").
  static QString factorText(double factor);
  /// The speed label: "fastest" for 0, else factorText.
  static QString speedText(double speed);
  static constexpr int kFastest = 100;

  /// Refreshes the time, real-time factor and status read-outs.
  void refresh();

private:
  SimulationController* controller_;
  QAction* run_ = nullptr;
  QAction* pause_ = nullptr;
  QAction* step_ = nullptr;
  QAction* reset_ = nullptr;
  QSlider* speed_ = nullptr;
  QLabel* speedLabel_ = nullptr;
  QLabel* time_ = nullptr;
  QLabel* factor_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace rheo::ui
