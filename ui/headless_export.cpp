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
#include <memory>
#include <optional>

namespace rheo::ui {

namespace {
void printError(const QString& text) {
  std::fprintf(stderr, "rheoshape: %s\n", text.toLocal8Bit().constData());
}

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

namespace {
// Runs one opened scenario to `until` (its end time when unset); true unless it failed to start.
bool runOpened(MainWindow& window, std::optional<double> until, const QString& file) {
  SimulationController& controller = *window.controller();
  if (!waitForLoad(controller)) {
    printError(QStringLiteral("%1: the run cannot start: %2").arg(file, controller.message()));
    return false;
  }
  QEventLoop loop;
  QObject::connect(&controller, &SimulationController::targetReached, &loop, &QEventLoop::quit);
  QObject::connect(
      &controller, &SimulationController::stateChanged, &loop, [&loop](SimulationController::State s) {
        if (s == SimulationController::State::Failed || s == SimulationController::State::Finished)
          loop.quit();
      });
  controller.runTo(until.value_or(controller.endTime()));
  if (controller.state() == SimulationController::State::Running) loop.exec();
  if (controller.state() == SimulationController::State::Failed)
    printError(QStringLiteral("%1: the run stopped at t = %2 s: %3")
                   .arg(file)
                   .arg(controller.time())
                   .arg(controller.message()));
  return true;
}
}  // namespace

int runHeadlessExport(const CommandLine& commandLine) {
  MainWindow window;
  window.setInteractive(false);
  // Every file must parse before anything runs: bad input is reported before the work starts.
  for (const QString& file : commandLine.scenarios)
    if (!window.openFile(file, false)) return 2;  // the error is on stderr already
  window.resize(1600, 1000);
  window.show();
  QApplication::processEvents();
  window.controller()->setSpeed(0.0);  // as fast as possible

  bool failed = false;
  for (qsizetype i = 0; i < commandLine.scenarios.size(); ++i) {
    const QString& file = commandLine.scenarios[i];
    if (commandLine.scenarios.size() > 1 && !window.openFile(file, false)) return 2;
    if (!runOpened(window, commandLine.runTo, file)) return 2;
    failed = failed || window.controller()->state() == SimulationController::State::Failed;
  }
  // Let the last progress reach the plots and the scene, and the layout settle.
  for (int i = 0; i < 3; ++i) QApplication::processEvents();
  const QStringList errors = window.exportAll(commandLine.exportDir);
  for (const QString& e : errors) printError(e);
  std::fprintf(stdout, "rheoshape: ran %s to t = %g s, %s %s\n",
               commandLine.scenarios.join(QStringLiteral(", ")).toLocal8Bit().constData(),
               window.controller()->time(), errors.isEmpty() ? "wrote" : "could not write all of",
               QDir::toNativeSeparators(commandLine.exportDir).toLocal8Bit().constData());
  return errors.isEmpty() && !failed ? 0 : 1;
}

void applyInteractiveCommandLine(MainWindow& window, const CommandLine& commandLine) {
  const QStringList files = commandLine.scenarios;
  if (files.isEmpty() || !window.openFile(files.first(), false)) {
    window.openDefaultScenario();
    if (!files.isEmpty()) return;
  }
  if (!commandLine.runTo && files.size() < 2) return;
  // Run each file in turn; the next one opens when the previous one has reached its time.
  SimulationController* controller = window.controller();
  auto next = std::make_shared<qsizetype>(1);
  const std::optional<double> until = commandLine.runTo;
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = QObject::connect(controller, &SimulationController::targetReached, &window,
                                 [&window, controller, files, next, until, connection](double) {
                                   if (*next >= files.size()) {
                                     QObject::disconnect(*connection);
                                     return;
                                   }
                                   if (!window.openFile(files[(*next)++], false)) return;
                                   controller->runTo(until.value_or(controller->endTime()));
                                 });
  QTimer::singleShot(0, controller,
                     [controller, until] { controller->runTo(until.value_or(controller->endTime())); });
}

}  // namespace rheo::ui
