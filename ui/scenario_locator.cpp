#include "ui/scenario_locator.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>

namespace rheo::ui {

QStringList scenarioDirectoryCandidates() {
  QStringList candidates;
  const QString fromEnvironment = qEnvironmentVariable("RHEOSHAPE_SCENARIO_DIR");
  if (!fromEnvironment.isEmpty()) candidates << fromEnvironment;
  if (QCoreApplication::instance())
    candidates << QDir(QCoreApplication::applicationDirPath())
                      .absoluteFilePath(QStringLiteral("../share/rheoshape/scenarios"));
#ifdef RHEOSHAPE_SOURCE_SCENARIO_DIR
  candidates << QStringLiteral(RHEOSHAPE_SOURCE_SCENARIO_DIR);
#endif
  return candidates;
}

QString scenarioDirectory() {
  for (const QString& dir : scenarioDirectoryCandidates())
    if (QFileInfo(dir).isDir()) return QDir(dir).absolutePath();
  return {};
}

QStringList exampleScenarioFiles() {
  const QString dir = scenarioDirectory();
  if (dir.isEmpty()) return {};
  QStringList files;
  for (const QFileInfo& info : QDir(dir).entryInfoList({QStringLiteral("*.json")}, QDir::Files, QDir::Name))
    files << info.absoluteFilePath();
  return files;
}

QString defaultScenarioFile() {
  const QString dir = scenarioDirectory();
  if (dir.isEmpty()) return {};
  const QString path = QDir(dir).absoluteFilePath(QStringLiteral("default.json"));
  return QFileInfo::exists(path) ? path : QString();
}

}  // namespace rheo::ui
