#pragma once
// Autosave for crash recovery: at a fixed interval, when the window has unsaved work, the work is
// written into this instance's recovery entry (ui/recovery_store.h); when nothing is unsaved the
// entry is removed. The content is copied on the GUI thread (from the copies the GUI already has:
// the document and the controller's recording mirror, never the worker's Simulation) and written
// by a background thread, so a long run's recording does not stall the window. One write at a time.
#include "ui/recovery_store.h"

#include <QObject>
#include <QTimer>
#include <functional>
#include <future>
#include <optional>

namespace rheo::ui {

class Autosave : public QObject {
  Q_OBJECT

public:
  /// What is unsaved now; nullopt when nothing is.
  using Provider = std::function<std::optional<RecoveryContent>()>;

  /// ms between autosaves: $RHEOSHAPE_AUTOSAVE_MS, else the setting "recovery/autosaveSeconds"
  /// (default 60 s). <= 0 turns autosave off.
  static int configuredIntervalMs();

  explicit Autosave(Provider provider, QObject* parent = nullptr);
  /// Waits for a write in flight and removes the entry: destruction is a normal exit.
  ~Autosave() override;

  RecoveryStore& store() { return store_; }
  /// Starts the timer at configuredIntervalMs() (on), or stops it (off: headless runs).
  void setEnabled(bool on);
  bool isEnabled() const { return timer_.isActive(); }
  int intervalMs() const { return timer_.interval(); }
  /// Writes now (or removes the entry when nothing is unsaved) and waits; the error text or empty.
  QString saveNow();
  /// A normal exit: stops, waits for a write in flight, removes the entry.
  void finish();
  QString lastError() const { return lastError_; }

signals:
  /// A write finished (error empty when it succeeded).
  void written(const QString& error);

private:
  void tick();
  /// Waits for a write in flight, then writes the current work (unless unchanged) or removes the entry.
  void start();
  void wait();

  Provider provider_;
  RecoveryStore store_;
  QTimer timer_;
  std::future<QString> pending_;
  std::string writtenKey_;  // what the entry on disk holds, to skip unchanged writes
  QString lastError_;
};

}  // namespace rheo::ui
