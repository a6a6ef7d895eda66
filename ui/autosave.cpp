#include "ui/autosave.h"

#include <QSettings>
#include <cstdio>

namespace rheo::ui {

int Autosave::configuredIntervalMs() {
  bool ok = false;
  const int env = qEnvironmentVariableIntValue("RHEOSHAPE_AUTOSAVE_MS", &ok);
  if (ok) return env;
  return static_cast<int>(QSettings().value(QStringLiteral("recovery/autosaveSeconds"), 60).toDouble() *
                          1000.0);
}

Autosave::Autosave(Provider provider, QObject* parent) : QObject(parent), provider_(std::move(provider)) {
  connect(&timer_, &QTimer::timeout, this, &Autosave::tick);
}

Autosave::~Autosave() { finish(); }

void Autosave::setEnabled(bool on) {
  const int interval = configuredIntervalMs();
  if (on && interval > 0)
    timer_.start(interval);
  else
    timer_.stop();
}

void Autosave::tick() {
  // The previous write is still going (a slow disk): skip this round rather than queue up.
  if (pending_.valid() && pending_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  start();
}

void Autosave::start() {
  wait();
  const std::optional<RecoveryContent> content = provider_();
  if (!content) {
    store_.remove();
    writtenKey_.clear();
    return;
  }
  std::string key = content->scenarioJson;
  key += '\n' + content->originalPath.toStdString() + (content->dirty ? "\n1\n" : "\n0\n");
  key += content->run ? std::to_string(content->runRevision) : std::string("-");
  if (key == writtenKey_) return;
  QString error;
  if (!store_.lock(&error)) {
    if (error != lastError_)
      std::fprintf(stderr, "rheoshape: autosave is off: %s\n", error.toLocal8Bit().constData());
    lastError_ = error;
    emit written(error);
    return;
  }
  writtenKey_ = std::move(key);
  pending_ = std::async(std::launch::async, [this, content = *content] {
    QString result = store_.write(content);
    // Queued to this object: dropped if it is destroyed first (the destructor waits for this thread).
    QMetaObject::invokeMethod(
        this,
        [this, result] {
          if (!result.isEmpty())
            std::fprintf(stderr, "rheoshape: autosave: %s\n", result.toLocal8Bit().constData());
          emit written(result);
        },
        Qt::QueuedConnection);
    return result;
  });
}

void Autosave::wait() {
  if (!pending_.valid()) return;
  lastError_ = pending_.get();
  if (!lastError_.isEmpty()) writtenKey_.clear();  // try again next time
}

QString Autosave::saveNow() {
  start();
  wait();
  return lastError_;
}

void Autosave::finish() {
  timer_.stop();
  wait();
  store_.remove();
  writtenKey_.clear();
}

}  // namespace rheo::ui
