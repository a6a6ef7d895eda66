#pragma once
// `rheoshape --scenario FILE --run-to SECONDS --export DIR`: the real window, shown (offscreen
// platform), runs the scenario through the same controller a user drives, then writes what
// MainWindow::exportAll writes. Needs a QApplication.
#include "ui/command_line.h"

namespace rheo::ui {

/// 0: every file written; 1: the run failed or a file could not be written; 2: bad input
/// (unreadable or invalid scenario, a run that cannot start). Messages go to stderr.
int runHeadlessExport(const CommandLine& commandLine);

/// Opens the window interactively as the command line asks (a file, optionally run to a time).
class MainWindow;
void applyInteractiveCommandLine(MainWindow& window, const CommandLine& commandLine);

}  // namespace rheo::ui
