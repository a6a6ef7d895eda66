// Entry point of the desktop application; the window lives in ui/ (issue 3).
//   rheoshape [FILE]  |  rheoshape --scenario FILE [--run-to S] [--export DIR]  |  --version, --help
#include "rheoshape/version.h"
#include "ui/command_line.h"
#include "ui/headless_export.h"
#include "ui/main_window.h"

#include <QApplication>
#include <QFontInfo>
#include <cstdio>

int main(int argc, char** argv) {
  QStringList args;
  for (int i = 1; i < argc; ++i) args << QString::fromLocal8Bit(argv[i]);
  const rheo::ui::CommandLine commandLine = rheo::ui::parseCommandLine(args);
  // --version, --help and bad arguments need no display.
  if (!commandLine.error.isEmpty()) {
    std::fprintf(stderr, "rheoshape: %s\n\n%s", commandLine.error.toLocal8Bit().constData(),
                 rheo::ui::usageText().toLocal8Bit().constData());
    return 2;
  }
  if (commandLine.version) {
    std::printf("rheoshape %s\n", rheo::kVersion);
    return 0;
  }
  if (commandLine.help) {
    std::printf("%s", rheo::ui::usageText().toLocal8Bit().constData());
    return 0;
  }
  // A headless export on a machine without a display uses the offscreen platform by itself.
  if (commandLine.exportMode() && qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") &&
      qEnvironmentVariableIsEmpty("DISPLAY") && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
    qputenv("QT_QPA_PLATFORM", "offscreen");

  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("RheoShape"));
  QApplication::setApplicationName(QStringLiteral("rheoshape"));
  QApplication::setApplicationVersion(QString::fromLatin1(rheo::kVersion));
  QApplication::setApplicationDisplayName(QStringLiteral("RheoShape"));
  QApplication::setDesktopFileName(QStringLiteral("org.rheoshape.RheoShape"));
  if (QFontInfo(QApplication::font()).family().isEmpty()) {
    // Without a font every label renders as boxes, silently (install fonts-dejavu-core).
    std::fprintf(stderr, "rheoshape: no usable font found; text would render as boxes\n");
    if (commandLine.exportMode()) return 1;
  }

  if (commandLine.exportMode()) return rheo::ui::runHeadlessExport(commandLine);

  rheo::ui::MainWindow window;
  window.restoreSettings();
  window.show();
  // Work left by a session that crashed comes first; restored, it replaces the command line's file.
  if (!window.offerRecovery()) rheo::ui::applyInteractiveCommandLine(window, commandLine);
  return app.exec();
}
