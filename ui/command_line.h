#pragma once
// The application's command line:
//   rheoshape [FILE]                         open FILE (else the bundled default scenario)
//   rheoshape --scenario FILE [--run-to S]   open FILE and run it to S seconds in the window
//   rheoshape --scenario FILE --run-to S --export DIR
//                                            headless: run to S, write the pictures and CSV files, exit
//   rheoshape --version | --help
// Parsed without a QApplication, so --version and --help work with no display.
#include <QString>
#include <QStringList>
#include <optional>

namespace rheo::ui {

struct CommandLine {
  bool version = false;
  bool help = false;
  QString scenario;               // file to open
  std::optional<double> runTo;    // s
  QString exportDir;              // headless export when not empty
  QString error;                  // why the arguments are bad (exit 2), empty when fine

  bool exportMode() const { return !exportDir.isEmpty(); }
};

/// args without the program name.
CommandLine parseCommandLine(const QStringList& args);
QString usageText();

}  // namespace rheo::ui
