#include "ui/recovery_store.h"

#include "core/json_messages.h"
#include "core/recording_io.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QUuid>
#include <algorithm>
#include <nlohmann/json.hpp>

namespace rheo::ui {

namespace {
constexpr const char* kFormat = "rheoshape-recovery";
constexpr int kVersion = 1;
constexpr qint64 kMaxEntryBytes = 16 * 1024 * 1024;  // entry.json holds a scenario and a few fields
const QString kEntryFile = QStringLiteral("entry.json");

std::string encoded(const QString& path) { return QFile::encodeName(path).toStdString(); }

std::unique_ptr<QLockFile> lockFor(const QString& entryDirectory) {
  auto lock = std::make_unique<QLockFile>(entryDirectory + QStringLiteral(".lock"));
  lock->setStaleLockTime(0);  // stale only when its process is gone: a live instance may run for days
  return lock;
}

std::string runStatusName(RunStatus s) {
  return s == RunStatus::Diverged ? "diverged" : s == RunStatus::Error ? "error" : "finished";
}
RunStatus runStatusOf(const std::string& name) {
  return name == "diverged" ? RunStatus::Diverged : name == "error" ? RunStatus::Error : RunStatus::Finished;
}
}  // namespace

// ---- stale entries ------------------------------------------------------------------------------

StaleRecoveryEntry::StaleRecoveryEntry(QString directory, std::unique_ptr<QLockFile> lock)
    : directory_(std::move(directory)), lock_(std::move(lock)) {}

bool StaleRecoveryEntry::read(RecoveredWork* work, QString* error) const {
  const QString entryPath = QDir(directory_).filePath(kEntryFile);
  QFile file(entryPath);
  if (!file.open(QIODevice::ReadOnly)) {
    *error = QStringLiteral("%1: cannot be read").arg(entryPath);
    return false;
  }
  if (file.size() > kMaxEntryBytes) {
    *error = QStringLiteral("%1: too large for a recovery entry").arg(entryPath);
    return false;
  }
  const QByteArray text = file.readAll();
  try {
    const nlohmann::json j = nlohmann::json::parse(text.constData(), text.constData() + text.size());
    if (!j.is_object() || j.value("format", std::string()) != kFormat)
      throw std::runtime_error("not a recovery entry");
    if (j.value("version", 0) != kVersion)
      throw std::runtime_error("unsupported recovery entry version " +
                               j.value("version", nlohmann::json()).dump());
    RecoveredWork w;
    w.originalPath = QString::fromStdString(j.at("original_path").get<std::string>());
    w.dirty = j.at("dirty").get<bool>();
    w.savedAt =
        QDateTime::fromString(QString::fromStdString(j.at("saved_at").get<std::string>()), Qt::ISODateWithMs);
    // Relative mesh files are taken from the original file's folder, as when it was opened.
    const QString baseDir =
        w.originalPath.isEmpty() ? QStringLiteral(".") : QFileInfo(w.originalPath).absolutePath();
    w.scenario = parseScenario(j.at("scenario").dump(), encoded(baseDir));
    const nlohmann::json& run = j.at("run");
    if (!run.is_null()) {
      const QString runFile = QString::fromStdString(run.at("file").get<std::string>());
      // Only a file of this entry: a tampered name must not read elsewhere.
      if (!QRegularExpression(QStringLiteral("^run-[0-9]+\\.rrec$")).match(runFile).hasMatch())
        throw std::runtime_error("bad run file name " + runFile.toStdString());
      auto recorded = std::make_shared<RecordedRun>();
      recorded->recording = loadRecording(encoded(QDir(directory_).filePath(runFile)));
      recorded->info.status = runStatusOf(run.at("status").get<std::string>());
      recorded->info.message = run.at("message").get<std::string>();
      recorded->info.steps = run.at("steps").get<long>();
      recorded->wallSeconds = run.at("wall_s").get<double>();
      w.run = std::move(recorded);
    }
    *work = std::move(w);
    return true;
  } catch (const nlohmann::json::exception& e) {
    // A missing key or a wrong type: the entry is damaged (say so, without nlohmann's prefix).
    *error = QStringLiteral("%1: a damaged recovery entry (%2)")
                 .arg(entryPath, QString::fromStdString(cleanJsonParserMessage(e.what())));
    return false;
  } catch (const std::exception& e) {
    *error = QStringLiteral("%1: %2").arg(entryPath, QString::fromStdString(e.what()));
    return false;
  }
}

void StaleRecoveryEntry::remove() {
  QDir(directory_).removeRecursively();
  if (lock_) lock_->unlock();  // removes the lock file
  lock_.reset();
}

void StaleRecoveryEntry::release() {
  if (lock_) lock_->unlock();
  lock_.reset();
}

// ---- this instance's entry ----------------------------------------------------------------------

QString RecoveryStore::defaultRoot() {
  const QString env = qEnvironmentVariable("RHEOSHAPE_RECOVERY_DIR");
  if (!env.isEmpty()) return env;
  return QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation))
      .filePath(QStringLiteral("recovery"));
}

RecoveryStore::RecoveryStore(QString root)
    : root_(std::move(root)), id_(QUuid::createUuid().toString(QUuid::WithoutBraces)) {}

RecoveryStore::~RecoveryStore() = default;

QString RecoveryStore::directory() const { return QDir(root_).filePath(id_); }

bool RecoveryStore::lock(QString* error) {
  if (!lockTried_) {
    lockTried_ = true;
    if (!QDir().mkpath(root_)) {
      lockError_ = QStringLiteral("cannot create the recovery folder %1").arg(root_);
    } else {
      lock_ = lockFor(directory());
      if (!lock_->tryLock(0)) {
        lockError_ = QStringLiteral("cannot lock %1 (error %2)").arg(directory()).arg(int(lock_->error()));
        lock_.reset();
      }
    }
  }
  if (error) *error = lockError_;
  return lock_ != nullptr;
}

QString RecoveryStore::write(const RecoveryContent& content) {
  if (!lock_) return QStringLiteral("the recovery entry is not locked");
  const QDir dir(directory());
  if (!QDir().mkpath(dir.path())) return QStringLiteral("cannot create %1").arg(dir.path());
  try {
    const QString previousRunFile = writtenRunFile_;
    nlohmann::ordered_json j;
    j["format"] = kFormat;
    j["version"] = kVersion;
    j["saved_at"] = QDateTime::currentDateTime().toString(Qt::ISODateWithMs).toStdString();
    j["original_path"] = content.originalPath.toStdString();
    j["dirty"] = content.dirty;
    j["scenario"] = nlohmann::ordered_json::parse(content.scenarioJson);
    if (content.run) {
      if (writtenRunFile_.isEmpty() || content.runRevision != writtenRunRevision_) {
        const QString name = QStringLiteral("run-%1.rrec").arg(++runFileSerial_);
        saveRecording(content.run->recording, encoded(dir.filePath(name)));
        writtenRunFile_ = name;
        writtenRunRevision_ = content.runRevision;
      }
      const auto& samples = content.run->recording.samples;
      j["run"] = {{"file", writtenRunFile_.toStdString()},
                  {"status", runStatusName(content.run->info.status)},
                  {"message", content.run->info.message},
                  {"steps", content.run->info.steps},
                  {"wall_s", content.run->wallSeconds},
                  {"samples", samples.size()},
                  {"last_t_s", samples.empty() ? 0.0 : samples.back().t}};
    } else {
      j["run"] = nullptr;
      writtenRunFile_.clear();
    }
    writeFileAtomically(encoded(dir.filePath(kEntryFile)), j.dump(1) + "\n");
    // Only now is the previous run file no longer named by entry.json.
    if (!previousRunFile.isEmpty() && previousRunFile != writtenRunFile_)
      QFile::remove(dir.filePath(previousRunFile));
  } catch (const std::exception& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

void RecoveryStore::remove() {
  if (!lockTried_) return;  // nothing was ever written
  QDir(directory()).removeRecursively();
  if (lock_) lock_->unlock();
  lock_.reset();
  lockTried_ = false;
  lockError_.clear();
  writtenRunFile_.clear();
  writtenRunRevision_ = 0;
}

std::vector<StaleRecoveryEntry> RecoveryStore::findStale() const {
  std::vector<std::pair<QDateTime, StaleRecoveryEntry>> found;
  const QDir root(root_);
  for (const QFileInfo& info : root.entryInfoList(QDir::Dirs | QDir::NoDotAndDotDot)) {
    if (info.fileName() == id_) continue;
    // Only folders named like an entry: a recovery folder pointed at a shared place keeps its other folders.
    if (QUuid::fromString(info.fileName()).isNull()) continue;
    auto lock = lockFor(info.absoluteFilePath());
    if (!lock->tryLock(0)) continue;  // its instance is running
    const QFileInfo entry(QDir(info.absoluteFilePath()).filePath(kEntryFile));
    StaleRecoveryEntry stale(info.absoluteFilePath(), std::move(lock));
    if (!entry.exists()) {
      stale.remove();  // the instance died before its first entry was complete: nothing to offer
      continue;
    }
    found.emplace_back(entry.lastModified(), std::move(stale));
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<StaleRecoveryEntry> entries;
  for (auto& f : found) entries.push_back(std::move(f.second));
  return entries;
}

}  // namespace rheo::ui
