#include "ui/headless_export.h"

#include "ui/main_window.h"
#include "ui/plots_panel.h"
#include "ui/simulation_controller.h"
#include "ui/time_series_plot.h"

#include <QApplication>
#include <QDir>
#include <QEventLoop>
#include <QTimer>
#include <cstdio>

namespace rheo::ui {

namespace {
void printError(const QString& text) { std::fprintf(stderr, "rheoshape: %s\n", text.toLocal8Bit().constData()); }

// Waits until the controller has answered its last load (loaded or failed).
bool waitForLoad(SimulationController& controller) {
  if (!controller.isLoading()) return controller.state() != SimulationController::State::Empty;
  QEventLoop loop;
  QObject::connect(&controller, &SimulationController::loaded, &loop, &QEventLoop::quit);
  QObject::connect(&controller, &SimulationController::loadFailed, &loop, &QEventLoop::quit);
  loop.exec();
  return controller.state() != SimulationController::State::Empty;
}
}  // namespace

int runHeadlessExport(const CommandLine& commandLine) {
  MainWindow window;
  window.setInteractive(false);
  if (!window.openFile(commandLine.scenario, false)) return 2;  // the error is on stderr already
  window.resize(1600, 1000);
  window.show();
  QApplication::processEvents();

  SimulationController& controller = *window.controller();
  if (!waitForLoad(controller)) {
    printError(QStringLiteral("the run cannot start: %1").arg(controller.message()));
    return 2;
  }
  const double until = commandLine.runTo.value_or(controller.endTime());
  controller.setSpeed(0.0);  // as fast as possible
  {
    QEventLoop loop;
    QObject::connect(&controller, &SimulationController::targetReached, &loop, &QEventLoop::quit);
    QObject::connect(&controller, &SimulationController::stateChanged, &loop, [&loop](SimulationController::State s) {
      if (s == SimulationController::State::Failed || s == SimulationController::State::Finished) loop.quit();
    });
    controller.runTo(until);
    if (controller.state() == SimulationController::State::Running) loop.exec();
  }
  // Let the last progress reach the plots and the scene, and the layout settle.
  for (int i = 0; i < 3; ++i) QApplication::processEvents();
  const QStringList errors = window.exportAll(commandLine.exportDir);
  for (const QString& e : errors) printError(e);
  if (controller.state() == SimulationController::State::Failed) {
    printError(QStringLiteral("the run stopped at t = %1 s: %2").arg(controller.time()).arg(controller.message()));
    return 1;
  }
  std::fprintf(stdout, "rheoshape: ran %s to t = %g s, wrote %s\n", commandLine.scenario.toLocal8Bit().constData(),
               controller.time(), QDir::toNativeSeparators(commandLine.exportDir).toLocal8Bit().constData());
  return errors.isEmpty() ? 0 : 1;
}

void applyInteractiveCommandLine(MainWindow& window, const CommandLine& commandLine) {
  if (commandLine.scenario.isEmpty() || !window.openFile(commandLine.scenario, false)) window.openDefaultScenario();
  if (commandLine.runTo) {
    const double until = *commandLine.runTo;
    SimulationController* controller = window.controller();
    // After the load the window queued for the opened scenario has been answered.
    QTimer::singleShot(0, controller, [controller, until] { controller->runTo(until); });
  }
}

}  // namespace rheo::ui
