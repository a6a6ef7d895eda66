// Crash recovery: a real `rheoshape` is run offscreen with a short autosave interval, killed with
// SIGKILL once its recovery entry holds the run, and a window in this process restores the entry
// (scenario, plots, replay, export). Also: a clean close removes the entry, Discard deletes one,
// Later keeps one, an unreadable one can only be discarded, and a live instance's entry is never
// offered.
#include "core/recording_io.h"
#include "core/scenario.h"
#include "ui/autosave.h"
#include "ui/main_window.h"
#include "ui/plots_panel.h"
#include "ui/recovery_store.h"
#include "ui/replay_bar.h"
#include "ui/scenario_document.h"
#include "ui/simulation_controller.h"
#include "ui/time_series_plot.h"

#include <QAbstractButton>
#include <QDir>
#include <QElapsedTimer>
#include <QMessageBox>
#include <QProcess>
#include <QSlider>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <cstdlib>
#include <nlohmann/json.hpp>

using namespace rheo;
using namespace rheo::ui;

namespace {

// Entry folders are named by a UUID; other folders in the recovery folder are not the store's.
const QString kCrashedId = QStringLiteral("0b7e2a51-3c1d-4f7a-9a52-6e1f0c8d2b10");
const QString kJunkId = QStringLiteral("5d0c9f3e-8a24-4b6e-b1f7-2c93e4a0d6f8");
QString executable() {
  const QString fromEnvironment = qEnvironmentVariable("RHEOSHAPE_GUI");
  if (!fromEnvironment.isEmpty()) return fromEnvironment;
  return QDir(QCoreApplication::applicationDirPath()).absoluteFilePath(QStringLiteral("../app/rheoshape"));
}

QString scenarioPath(const QString& name) {
  return QDir(QStringLiteral(RHEOSHAPE_SOURCE_DIR))
      .absoluteFilePath(QStringLiteral("resources/scenarios/") + name);
}

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

// The entry folders under root (each holds an entry.json once written).
QStringList entries(const QString& root) { return QDir(root).entryList(QDir::Dirs | QDir::NoDotAndDotDot); }
QStringList lockFiles(const QString& root) {
  return QDir(root).entryList({QStringLiteral("*.lock")}, QDir::Files);
}

// Closes the window, answering "Discard" to the unsaved-changes prompt: a normal exit leaves no entry
// and no lock behind.
void closeDiscardingLeavesNothing(rheo::ui::MainWindow& w, const QString& root) {
  QTimer::singleShot(50, [] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget()))
      QTest::mouseClick(static_cast<QWidget*>(box->button(QMessageBox::Discard)), Qt::LeftButton);
  });
  QVERIFY(w.close());
  QCOMPARE(entries(root), QStringList());
  QCOMPARE(lockFiles(root), QStringList());
}

nlohmann::json entryJson(const QString& entryDir) {
  const QByteArray text = readAll(QDir(entryDir).filePath(QStringLiteral("entry.json")));
  return nlohmann::json::parse(text.constData(), text.constData() + text.size(), nullptr, false);
}

// An unsaved edit in w, written to its entry at once.
void makeDirtyAndSave(MainWindow& w, int actuators) {
  Scenario edited = w.document()->scenario();
  edited.actuators.count = actuators;
  w.document()->edit(edited, QStringLiteral("actuators"));
  QVERIFY(w.document()->isDirty());
  QCOMPARE(w.autosave()->saveNow(), QString());
}

// Copies an entry folder under a new name with no lock: what a crashed instance leaves.
void copyAsStale(const QString& from, const QString& to) {
  QVERIFY(QDir().mkpath(to));
  for (const QString& name : QDir(from).entryList(QDir::Files))
    QVERIFY(QFile::copy(QDir(from).filePath(name), QDir(to).filePath(name)));
}
}  // namespace

class RecoveryTest : public QObject {
  Q_OBJECT

  QTemporaryDir tmp_;
  int round_ = 0;

  // A fresh recovery folder for each test, set before any window is made.
  QString freshRoot() {
    const QString root = tmp_.filePath(QStringLiteral("recovery-%1").arg(++round_));
    qputenv("RHEOSHAPE_RECOVERY_DIR", QFile::encodeName(root));
    return root;
  }

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("RheoShapeTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_recovery"));
    QVERIFY(tmp_.isValid());
    QVERIFY2(QFileInfo::exists(executable()), qPrintable(executable()));
    qunsetenv("RHEOSHAPE_AUTOSAVE_MS");  // this process's windows write only when told (saveNow)
    QSettings().setValue(QStringLiteral("recovery/autosaveSeconds"), 0);
  }

  void cleanupTestCase() { QSettings().clear(); }

  void killedInstanceIsRestored() {
    const QString root = freshRoot();
    const QString file = scenarioPath(QStringLiteral("paper-set1-ellipse-n12.json"));
    constexpr double kRunTo = 0.2;  // s
    QProcess child;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
    env.insert(QStringLiteral("RHEOSHAPE_AUTOSAVE_MS"), QStringLiteral("100"));
    env.insert(QStringLiteral("RHEOSHAPE_RECOVERY_DIR"), root);
    env.insert(QStringLiteral("XDG_CONFIG_HOME"),
               tmp_.filePath(QStringLiteral("child-config")));  // not the user's settings
    child.setProcessEnvironment(env);
    child.start(executable(),
                {QStringLiteral("--scenario"), file, QStringLiteral("--run-to"), QString::number(kRunTo)});
    QVERIFY(child.waitForStarted());

    // Wait until the entry holds the run at its target time.
    QString entryDir;
    nlohmann::json entry;
    QElapsedTimer clock;
    clock.start();
    while (clock.elapsed() < 30000) {
      QTest::qWait(50);
      QVERIFY2(child.state() == QProcess::Running, child.readAllStandardError().constData());
      for (const QString& id : entries(root)) {
        entry = entryJson(QDir(root).filePath(id));
        if (entry.is_object() && entry["run"].is_object() &&
            entry["run"]["last_t_s"].get<double>() > kRunTo - 0.011)
          entryDir = QDir(root).filePath(id);
      }
      if (!entryDir.isEmpty()) break;
    }
    QVERIFY2(!entryDir.isEmpty(), "the child never autosaved its run");
    QCOMPARE(QString::fromStdString(entry["original_path"].get<std::string>()), file);
    QCOMPARE(entry["dirty"].get<bool>(), false);  // only the run is unsaved
    child.kill();                                 // SIGKILL: no destructor, no clean-up
    QVERIFY(child.waitForFinished());
    QCOMPARE(child.exitStatus(), QProcess::CrashExit);
    QCOMPARE(lockFiles(root).size(), 1);  // left behind by the dead process

    // What the entry holds now (the child may have written once more before it died).
    entry = entryJson(entryDir);
    Recording written;
    try {
      written = loadRecording(QFile::encodeName(QDir(entryDir).filePath(QString::fromStdString(
                                                    entry["run"]["file"].get<std::string>())))
                                  .toStdString());
    } catch (const std::exception& e) {
      QFAIL(e.what());
    }
    QVERIFY(written.samples.size() > 10);
    QCOMPARE(written.samples.size(), entry["run"]["samples"].get<std::size_t>());

    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    int offers = 0;
    w.setRecoveryChooser([&](const RecoveryOffer& offer) {
      ++offers;
      [&] {
        QVERIFY(offer.work);
        QVERIFY2(offer.text.contains(QStringLiteral("paper-set1-ellipse-n12.json")), qPrintable(offer.text));
      }();
      return RecoveryChoice::Restore;
    });
    QVERIFY(w.offerRecovery());
    QCOMPARE(offers, 1);

    // The scenario, as a modified document that keeps its file.
    ScenarioDocument* doc = w.document();
    QCOMPARE(scenarioToJson(doc->scenario()),
             scenarioToJson(loadScenario(QFile::encodeName(file).toStdString())));
    QVERIFY(doc->isDirty());
    QVERIFY(doc->isRecovered());
    QCOMPARE(doc->fileName(), file);
    QVERIFY2(w.windowTitle().contains(QStringLiteral("(recovered)")), qPrintable(w.windowTitle()));

    // The run, finished, with the samples as written.
    SimulationController* controller = w.controller();
    QTRY_COMPARE(controller->state(), SimulationController::State::Finished);
    const Recording& restored = controller->recording();
    QCOMPARE(restored.samples.size(), written.samples.size());
    QCOMPARE(restored.samples.back().t, written.samples.back().t);
    QCOMPARE(restored.samples.back().rmsError, written.samples.back().rmsError);
    QCOMPARE(restored.frames.size(), written.frames.size());
    QCOMPARE(controller->time(), written.samples.back().t);
    QCOMPARE(w.plots()->rmsPlot()->traceData(QStringLiteral("rms")).size(),
             qsizetype(written.samples.size()));
    QVERIFY(w.replayBar()->slider()->isEnabled());
    QCOMPARE(w.replayBar()->slider()->maximum(), int(written.frames.size()) - 1);

    // The export writes the restored rows.
    const QString out = tmp_.filePath(QStringLiteral("restored-export"));
    QCOMPARE(w.exportRunData(out), QString());
    const QList<QByteArray> rows =
        readAll(QDir(out).filePath(QStringLiteral("timeseries.csv"))).trimmed().split('\n');
    QCOMPARE(rows.size(), qsizetype(written.samples.size()) + 1);  // and the header
    const QList<QByteArray> last = rows.back().split(',');
    QCOMPARE(std::strtod(last[0].constData(), nullptr), written.samples.back().t);
    QCOMPARE(std::strtod(last[1].constData(), nullptr), written.samples.back().rmsError);

    // The crashed instance's entry is gone; this window's own holds the work now.
    QVERIFY(!QFileInfo::exists(entryDir));
    QCOMPARE(entries(root), QStringList{QFileInfo(w.autosave()->store().directory()).fileName()});
    QVERIFY(entryJson(w.autosave()->store().directory())["dirty"].get<bool>());

    // Closing normally (discarding the recovered changes) leaves nothing behind.
    closeDiscardingLeavesNothing(w, root);
    if (QTest::currentTestFailed()) return;
  }

  void cleanCloseRemovesTheEntry() {
    const QString root = freshRoot();
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    makeDirtyAndSave(w, 18);
    QCOMPARE(entries(root).size(), 1);
    QCOMPARE(lockFiles(root).size(), 1);
    const nlohmann::json entry = entryJson(w.autosave()->store().directory());
    QVERIFY(entry["dirty"].get<bool>());
    QVERIFY(entry["run"].is_null());  // nothing ran
    QCOMPARE(entry["scenario"]["actuators"]["count"].get<int>(), 18);
    // Nothing unsaved any more (undone): the next autosave removes the entry.
    w.document()->undoStack()->undo();
    QCOMPARE(w.autosave()->saveNow(), QString());
    QCOMPARE(entries(root), QStringList());
    makeDirtyAndSave(w, 24);
    closeDiscardingLeavesNothing(w, root);
    if (QTest::currentTestFailed()) return;
  }

  void discardDeletesAndLaterKeeps() {
    const QString root = freshRoot();
    const QString stale = QDir(root).filePath(kCrashedId);
    {
      MainWindow crashed;
      makeDirtyAndSave(crashed, 24);
      copyAsStale(crashed.autosave()->store().directory(), stale);
    }
    QCOMPARE(entries(root), QStringList{kCrashedId});

    for (RecoveryChoice choice : {RecoveryChoice::Later, RecoveryChoice::Later, RecoveryChoice::Discard}) {
      MainWindow w;
      const std::string before = scenarioToJson(w.document()->scenario());
      int offers = 0;
      w.setRecoveryChooser([&](const RecoveryOffer& offer) {
        ++offers;
        if (offer.work) [&] { QCOMPARE(offer.work->scenario.actuators.count, 24); }();
        return choice;
      });
      QVERIFY(!w.offerRecovery());
      QCOMPARE(offers, 1);
      QCOMPARE(scenarioToJson(w.document()->scenario()), before);  // nothing was loaded
      QCOMPARE(lockFiles(root), QStringList());                    // Later unlocks what it looked at
      QCOMPARE(QFileInfo::exists(stale), choice == RecoveryChoice::Later);
    }
  }

  void liveInstanceIsNotOffered() {
    const QString root = freshRoot();
    MainWindow live;
    makeDirtyAndSave(live, 12);
    MainWindow second;
    int offers = 0;
    second.setRecoveryChooser([&](const RecoveryOffer&) {
      ++offers;
      return RecoveryChoice::Discard;
    });
    QVERIFY(!second.offerRecovery());
    QCOMPARE(offers, 0);
    QVERIFY(
        QFileInfo::exists(QDir(live.autosave()->store().directory()).filePath(QStringLiteral("entry.json"))));
  }

  void unreadableEntryCanOnlyBeDiscarded() {
    const QString root = freshRoot();
    const QString junk = QDir(root).filePath(kJunkId);
    QVERIFY(QDir().mkpath(junk));
    {
      QFile f(QDir(junk).filePath(QStringLiteral("entry.json")));
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(R"({"format": "rheoshape-recovery", "version": 1, "original_path": "", "dirty": true,)");
    }
    MainWindow w;
    QString text;
    w.setRecoveryChooser([&](const RecoveryOffer& offer) {
      text = offer.text;
      return offer.work ? RecoveryChoice::Restore : RecoveryChoice::Discard;
    });
    QVERIFY(!w.offerRecovery());
    QVERIFY2(text.contains(QStringLiteral("cannot be read")), qPrintable(text));
    QCOMPARE(entries(root), QStringList());
    // Whole JSON with a key missing: said in words, without the JSON library's own prefix.
    QVERIFY(QDir().mkpath(junk));
    {
      QFile f(QDir(junk).filePath(QStringLiteral("entry.json")));
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(R"({"format": "rheoshape-recovery", "version": 1, "dirty": true})");
    }
    text.clear();
    QVERIFY(!w.offerRecovery());
    QVERIFY2(text.contains(QStringLiteral("a damaged recovery entry (key 'original_path' not found)")),
             qPrintable(text));
    QVERIFY2(!text.contains(QStringLiteral("json.exception")), qPrintable(text));
    QCOMPARE(entries(root), QStringList());
  }

  // A recovery folder that also holds other folders (RHEOSHAPE_RECOVERY_DIR pointed at a shared place):
  // a folder not named like an entry is never offered or deleted, even without entry.json.
  void foldersNotNamedLikeAnEntryAreLeftAlone() {
    const QString root = freshRoot();
    const QString other = QDir(root).filePath(QStringLiteral("my-notes"));
    QVERIFY(QDir().mkpath(other));
    {
      QFile f(QDir(other).filePath(QStringLiteral("notes.txt")));
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("keep me");
    }
    MainWindow w;
    int offers = 0;
    w.setRecoveryChooser([&](const RecoveryOffer&) {
      ++offers;
      return RecoveryChoice::Discard;
    });
    QVERIFY(!w.offerRecovery());
    QCOMPARE(offers, 0);
    QVERIFY(QFileInfo::exists(QDir(other).filePath(QStringLiteral("notes.txt"))));
  }
};

QTEST_MAIN(RecoveryTest)
#include "tst_recovery.moc"
