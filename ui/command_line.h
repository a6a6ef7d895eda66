#pragma once
// The application's command line:
//   rheoshape [FILE]                         open FILE (else the bundled default scenario)
//   rheoshape --scenario FILE [--run-to S]   open FILE and run it to S seconds in the window
//   rheoshape --scenario FILE --run-to S --export DIR
//                                            headless: run to S, write the pictures and CSV files, exit
//   rheoshape --run-to S FILE1 FILE2 ...     run each file in turn (the plots keep the earlier runs:
//                                            the paper's 12/18/24/36 comparison), with --export after the
//                                            last
//   rheoshape --version | --help
// Parsed without a QApplication, so --version and --help work with no display.
#include <QString>
#include <QStringList>
#include <optional>

namespace rheo::ui {

struct CommandLine {
  bool version = false;
  bool help = false;
  QStringList scenarios;        // files to open (and run in turn when there are several)
  std::optional<double> runTo;  // s
  QString exportDir;            // headless export when not empty
  QString error;                // why the arguments are bad (exit 2), empty when fine

  bool exportMode() const { return !exportDir.isEmpty(); }
  QString firstScenario() const { return scenarios.value(0); }
};

/// args without the program name.
CommandLine parseCommandLine(const QStringList& args);
QString usageText();

}  // namespace rheo::ui
