#include "ui/recent_files.h"

#include <QFileInfo>
#include <QSettings>

namespace rheo::ui {

namespace {
const QString kKey = QStringLiteral("files/recent");
}

QStringList recentFiles() { return QSettings().value(kKey).toStringList(); }

void addRecentFile(const QString& path) {
  const QString absolute = QFileInfo(path).absoluteFilePath();
  QStringList files = recentFiles();
  files.removeAll(absolute);
  files.prepend(absolute);
  while (files.size() > kMaxRecent) files.removeLast();
  QSettings().setValue(kKey, files);
}

void clearRecentFiles() { QSettings().remove(kKey); }

}  // namespace rheo::ui
