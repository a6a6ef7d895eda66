#pragma once
// Crash-recovery entries on disk. Each running window owns one entry:
//   <root>/<id>.lock      QLockFile, held while the instance lives (a crashed instance's lock is stale)
//   <root>/<id>/entry.json  what was unsaved: the scenario (as its JSON document), its original file,
//                           whether it had unsaved edits, and the recorded run's status
//   <root>/<id>/run-<n>.rrec the recorded run (core/recording_io.h), when there is one
// entry.json is written last and names the run file it goes with; a run file is new for each
// changed run and the previous one is removed only after entry.json points past it, so a crash in
// the middle of a write leaves the previous consistent entry. root: $RHEOSHAPE_RECOVERY_DIR, else
// QStandardPaths::AppDataLocation/recovery.
#include "core/scenario.h"
#include "ui/run_progress.h"

#include <QDateTime>
#include <QLockFile>
#include <QString>
#include <memory>
#include <vector>

namespace rheo::ui {

/// What one autosave writes: copies made on the GUI thread, written from a background thread.
struct RecoveryContent {
  std::string scenarioJson;                // scenarioToJson
  QString originalPath;                    // the scenario's file, empty when untitled
  bool dirty = false;                      // the scenario had unsaved edits
  std::shared_ptr<const RecordedRun> run;  // nullptr: no recorded run worth keeping
  quint64 runRevision = 0;                 // changes whenever the run's data changes
};

/// An entry found on disk, read back.
struct RecoveredWork {
  Scenario scenario;
  QString originalPath;
  bool dirty = false;
  QDateTime savedAt;
  std::shared_ptr<const RecordedRun> run;  // nullptr when the entry had no run
};

/// A stale entry (its instance is gone), locked by whoever found it until it is released.
class StaleRecoveryEntry {
public:
  StaleRecoveryEntry(QString directory, std::unique_ptr<QLockFile> lock);
  QString directory() const { return directory_; }
  /// Reads the entry; on failure returns false and sets *error (the entry can only be discarded).
  bool read(RecoveredWork* work, QString* error) const;
  /// Deletes the entry and its lock.
  void remove();
  /// Leaves the entry for a later start (unlocks it).
  void release();

private:
  QString directory_;
  std::unique_ptr<QLockFile> lock_;
};

class RecoveryStore {
public:
  /// $RHEOSHAPE_RECOVERY_DIR, else AppDataLocation/recovery.
  static QString defaultRoot();
  explicit RecoveryStore(QString root = defaultRoot());
  ~RecoveryStore();
  RecoveryStore(const RecoveryStore&) = delete;
  RecoveryStore& operator=(const RecoveryStore&) = delete;

  QString root() const { return root_; }
  /// This instance's entry folder (it exists once something was written).
  QString directory() const;
  /// Takes this instance's lock (once; later calls return the first answer). Call on the GUI thread.
  bool lock(QString* error);
  /// Writes content into this instance's entry. Thread-safe against nothing: the caller runs one
  /// write at a time and does not touch the store meanwhile. Returns the error text, or empty.
  QString write(const RecoveryContent& content);
  /// Deletes this instance's entry and lock (a normal exit, or nothing left unsaved).
  void remove();

  /// Entries of instances that are gone, newest first, each locked for the caller. Entries of
  /// running instances (their lock is held) and this instance's own are left alone.
  std::vector<StaleRecoveryEntry> findStale() const;

private:
  QString root_;
  QString id_;
  std::unique_ptr<QLockFile> lock_;
  bool lockTried_ = false;
  QString lockError_;
  quint64 writtenRunRevision_ = 0;
  QString writtenRunFile_;  // the run file entry.json points to
  int runFileSerial_ = 0;
};

}  // namespace rheo::ui
