#include "ui/command_line.h"

#include <cmath>

namespace rheo::ui {

QString usageText() {
  return QStringLiteral(
      "Usage: rheoshape [FILE]\n"
      "       rheoshape --scenario FILE [--run-to SECONDS] [--export DIR]\n"
      "       rheoshape [--run-to SECONDS] [--export DIR] FILE1 FILE2 ...\n"
      "       rheoshape --version | --help\n"
      "\n"
      "  FILE, --scenario FILE  the scenario to open (default: the bundled default scenario); several files\n"
      "                         are run one after the other, earlier runs staying in the plots\n"
      "  --run-to SECONDS       run the scenario to this simulated time (default with --export: its end "
      "time)\n"
      "  --export DIR           headless: after the run write window.png, scene.png/.svg, "
      "rms.png/.svg/.pdf,\n"
      "                         forces.png/.svg/.pdf, area.png/.svg/.pdf and the CSV files into DIR, then "
      "exit\n"
      "                         (0: done, 1: the run failed or a file could not be written, 2: bad input)\n");
}

CommandLine parseCommandLine(const QStringList& args) {
  CommandLine cl;
  const auto fail = [&cl](const QString& message) {
    if (cl.error.isEmpty()) cl.error = message;
  };
  for (qsizetype i = 0; i < args.size(); ++i) {
    QString arg = args[i];
    QString value;
    bool hasInlineValue = false;
    if (arg.startsWith(QStringLiteral("--")) && arg.contains(QLatin1Char('='))) {
      value = arg.section(QLatin1Char('='), 1);
      arg = arg.section(QLatin1Char('='), 0, 0);
      hasInlineValue = true;
    }
    const auto takeValue = [&](QString* out) {
      if (hasInlineValue) {
        *out = value;
      } else if (i + 1 < args.size()) {
        *out = args[++i];
      } else {
        fail(QStringLiteral("%1 needs a value").arg(arg));
        return false;
      }
      if (out->isEmpty()) fail(QStringLiteral("%1 needs a value").arg(arg));
      return !out->isEmpty();
    };
    if (arg == QStringLiteral("--version") || arg == QStringLiteral("-v")) {
      cl.version = true;
    } else if (arg == QStringLiteral("--help") || arg == QStringLiteral("-h")) {
      cl.help = true;
    } else if (arg == QStringLiteral("--scenario")) {
      QString file;
      if (takeValue(&file)) cl.scenarios << file;
    } else if (arg == QStringLiteral("--export")) {
      takeValue(&cl.exportDir);
    } else if (arg == QStringLiteral("--run-to")) {
      QString text;
      if (!takeValue(&text)) continue;
      bool ok = false;
      const double t = text.toDouble(&ok);
      if (!ok || !std::isfinite(t) || t < 0.0)
        fail(QStringLiteral("--run-to wants a time in seconds >= 0, got '%1'").arg(text));
      else
        cl.runTo = t;
    } else if (arg.startsWith(QLatin1Char('-')) && arg != QStringLiteral("-")) {
      // Qt's own options (-platform, -style, ...) are left to QApplication.
      static const QStringList qtOptions = {QStringLiteral("-platform"),   QStringLiteral("-style"),
                                            QStringLiteral("-stylesheet"), QStringLiteral("-qwindowgeometry"),
                                            QStringLiteral("-reverse"),    QStringLiteral("-qwindowtitle")};
      if (qtOptions.contains(arg)) {
        if (arg != QStringLiteral("-reverse")) ++i;
      } else {
        fail(QStringLiteral("unknown option %1").arg(arg));
      }
    } else {
      cl.scenarios << arg;
    }
  }
  if (cl.exportMode() && cl.scenarios.isEmpty()) fail(QStringLiteral("--export needs --scenario FILE"));
  return cl;
}

}  // namespace rheo::ui
