#pragma once
// The Open Recent list, kept in QSettings ("files/recent"), newest first, at most kMaxRecent.
#include <QStringList>

namespace rheo::ui {

inline constexpr int kMaxRecent = 8;
QStringList recentFiles();
/// Puts path first (absolute), drops duplicates and files beyond kMaxRecent.
void addRecentFile(const QString& path);
void clearRecentFiles();

}  // namespace rheo::ui
