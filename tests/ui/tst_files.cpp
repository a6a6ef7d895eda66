// Files from the window: a malformed scenario shows the ScenarioError (naming the field) and keeps
// the current scenario; open, save (atomic) and reopen round-trip; recent files; the Examples menu
// lists every bundled scenario.
#include "core/scenario.h"
#include "ui/main_window.h"
#include "ui/plots_panel.h"
#include "ui/recent_files.h"
#include "ui/scenario_document.h"
#include "ui/scenario_locator.h"
#include "ui/shape_presets.h"
#include "ui/simulation_controller.h"
#include "ui/time_series_plot.h"

#include <QAbstractButton>
#include <QAction>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QIcon>
#include <QImage>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QProcess>
#include <QScreen>
#include <QSettings>
#include <QSlider>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <numbers>

using namespace rheo;
using namespace rheo::ui;

namespace {
QString sourceScenario(const QString& name) {
  return QDir(QStringLiteral(RHEOSHAPE_SOURCE_DIR))
      .absoluteFilePath(QStringLiteral("resources/scenarios/") + name);
}
void write(const QString& path, const QByteArray& text) {
  QFile f(path);
  QVERIFY(f.open(QIODevice::WriteOnly));
  f.write(text);
}
// Answers the next question the window asks the way a user would: finds the message box, keeps its text
// in *question and presses button.
void answerNextQuestion(QMessageBox::StandardButton button, QString* question) {
  QTimer::singleShot(50, [button, question] {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box) return;
    *question = box->text();
    QTest::mouseClick(static_cast<QWidget*>(box->button(button)), Qt::LeftButton);
  });
}
}  // namespace

class FilesTest : public QObject {
  Q_OBJECT

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("RheoShapeTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_files"));
    clearRecentFiles();
    qputenv("RHEOSHAPE_SCENARIO_DIR", QFile::encodeName(sourceScenario(QString())));
  }

  void malformedScenarioShowsTheFieldAndKeepsTheCurrentOne() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    // An unsaved edit, so "keeps the current one" means keeping unsaved work too.
    Scenario edited = doc->scenario();
    edited.actuators.count = 24;
    doc->edit(edited, QStringLiteral("24 actuators"));
    const std::string before = scenarioToJson(doc->scenario());
    const int steps = doc->undoStack()->count();

    QTemporaryDir dir;
    const QString bad = dir.filePath(QStringLiteral("bad.json"));
    QByteArray text;
    {
      QFile f(sourceScenario(QStringLiteral("default.json")));
      QVERIFY(f.open(QIODevice::ReadOnly));
      text = f.readAll();
    }
    text.replace("\"c2_Ns_per_m\": 4904", "\"c2_Ns_per_m\": \"lots\"");
    write(bad, text);

    QVERIFY(!w.openFile(bad));
    QMessageBox* box = w.errorBox();
    QVERIFY(box);
    QTRY_VERIFY(box->isVisible());
    QVERIFY2(box->text().contains(QStringLiteral("material.plant.c2_Ns_per_m")), qPrintable(box->text()));
    QVERIFY(box->text().contains(bad));
    QCOMPARE(scenarioToJson(doc->scenario()), before);
    QCOMPARE(doc->scenario().actuators.count, 24);
    QCOMPARE(doc->undoStack()->count(), steps);
    QVERIFY(doc->isDirty());
    QVERIFY(doc->fileName().isEmpty());
    QVERIFY(recentFiles().isEmpty());  // a file that failed is not "recent"
    box->close();

    // Broken JSON syntax and a missing file are refused the same way.
    write(bad, "{\"format\": \"rheoshape-scenario\", \"version\": 1, ");
    QVERIFY(!w.openFile(bad));
    QVERIFY(!w.lastError().isEmpty());
    QVERIFY(!w.openFile(dir.filePath(QStringLiteral("missing.json"))));
    QCOMPARE(scenarioToJson(doc->scenario()), before);
  }

  // The window's open path and `rheoshape-cli validate` report a bad file with the same text: the
  // ScenarioError's message, which names the field.
  void openErrorsMatchTheCommandLineValidator() {
    const QString cli = qEnvironmentVariable("RHEOSHAPE_CLI");
    QVERIFY2(QFileInfo::exists(cli), "RHEOSHAPE_CLI must name the built rheoshape-cli");
    QByteArray good;
    {
      QFile f(sourceScenario(QStringLiteral("default.json")));
      QVERIFY(f.open(QIODevice::ReadOnly));
      good = f.readAll();
    }
    const auto edited = [&good](const char* from, const char* to) {
      QByteArray text = good;
      text.replace(from, to);
      return text;
    };
    const std::pair<const char*, QByteArray> cases[] = {
        {"missing field", edited("\"version\": 1,", "")},
        {"wrong type", edited("\"c2_Ns_per_m\": 4904", "\"c2_Ns_per_m\": \"lots\"")},
        {"NaN", edited("\"c2_Ns_per_m\": 4904", "\"c2_Ns_per_m\": NaN")},
        {"infinite", edited("\"c2_Ns_per_m\": 4904", "\"c2_Ns_per_m\": 1e999")},
        {"unknown key", edited("\"version\": 1,", "\"version\": 1, \"colour\": \"red\",")},
        {"not JSON", "this is not a scenario"},
        {"empty file", ""},
        {"wrong version", edited("\"version\": 1,", "\"version\": 7,")},
    };
    QTemporaryDir dir;
    MainWindow w;
    for (const auto& [what, text] : cases) {
      QVERIFY2(text != good, what);  // the edit applied
      const QString path = dir.filePath(QStringLiteral("bad.json"));
      write(path, text);
      QProcess validate;
      validate.start(cli, {QStringLiteral("validate"), path});
      QVERIFY(validate.waitForFinished(30000));
      QCOMPARE(validate.exitCode(), 2);
      const QString printed = QString::fromLocal8Bit(validate.readAllStandardError()).trimmed();
      const QString prefix = path + QStringLiteral(": ");
      QVERIFY2(printed.startsWith(prefix) && printed.size() > prefix.size(), qPrintable(printed));
      const QString message = printed.mid(prefix.size());
      QVERIFY(!w.openFile(path, false));
      QVERIFY2(w.lastError().contains(message),
               qPrintable(QStringLiteral("%1: the window says\n%2\nthe CLI says\n%3")
                              .arg(QLatin1String(what), w.lastError(), message)));
      if (w.errorBox()) w.errorBox()->close();
    }
  }

  void openSaveReopenRoundTrips() {
    MainWindow w;
    ScenarioDocument* doc = w.document();
    QVERIFY(w.openFile(sourceScenario(QStringLiteral("paper-set1-square-n18.json"))));
    QCOMPARE(doc->scenario().actuators.count, 18);
    QVERIFY(!doc->isDirty());
    QVERIFY(w.windowTitle().contains(QStringLiteral("paper-set1-square-n18.json")));
    QCOMPARE(recentFiles().value(0), sourceScenario(QStringLiteral("paper-set1-square-n18.json")));

    Scenario edited = doc->scenario();
    edited.controller.kp = 321.0;
    doc->edit(edited, QStringLiteral("kp"));
    QVERIFY(doc->isDirty());
    QVERIFY(w.isWindowModified());
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("mine.json"));
    QVERIFY(w.saveTo(path));
    QVERIFY(!doc->isDirty());
    QCOMPARE(doc->fileName(), QFileInfo(path).absoluteFilePath());
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files),
             QStringList{QStringLiteral("mine.json")});  // no temp left

    MainWindow other;
    QVERIFY(other.openFile(path));
    QCOMPARE(scenarioToJson(other.document()->scenario()), scenarioToJson(doc->scenario()));
    QCOMPARE(other.document()->scenario().controller.kp, 321.0);
    QCOMPARE(recentFiles().value(0), QFileInfo(path).absoluteFilePath());
  }

  // An edit the file format refuses (a ring of 2 nodes) is saved only when confirmed: the file could not be
  // opened again until fixed by hand. Cancelled, nothing is written; confirmed, the work is kept.
  void aScenarioThatWillNotOpenIsSavedOnlyWhenConfirmed() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    Scenario edited = doc->scenario();
    edited.mesh.ringNodes = {2, 12};
    doc->edit(edited, QStringLiteral("rings"));
    QString question;
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("rings.json"));
    answerNextQuestion(QMessageBox::Cancel, &question);
    QVERIFY(!w.saveTo(path));
    QVERIFY2(question.contains(QStringLiteral("object.mesh.ring_nodes[0]")), qPrintable(question));
    QVERIFY(!QFile::exists(path));
    QVERIFY(doc->isDirty());
    question.clear();
    answerNextQuestion(QMessageBox::Save, &question);
    QVERIFY(w.saveTo(path));
    QVERIFY(!question.isEmpty());
    QVERIFY(!doc->isDirty());
    MainWindow other;
    other.setInteractive(false);
    QVERIFY(!other.openFile(path));  // as the question said
    QVERIFY(other.lastError().contains(QStringLiteral("ring_nodes")));
    // A valid scenario is saved without a question.
    question.clear();
    edited.mesh.ringNodes = {6, 12, 18, 36};
    doc->edit(edited, QStringLiteral("rings"));
    QVERIFY(w.saveTo(path));
    QVERIFY(question.isEmpty());
  }

  // Angles past a turn are valid in a file and the editors show them as they are (they showed 360,
  // their old limit, while the scene drew 450).
  void anglesPastATurnAreShownAsTheFileHasThem() {
    Scenario s;
    s.target.rotation = 450.0 * std::numbers::pi / 180.0;
    s.actuators.firstAngleDeg = 725.0;
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("turns.json"));
    saveScenario(s, QFile::encodeName(path).toStdString());
    MainWindow w;
    w.setInteractive(false);
    QVERIFY(w.openFile(path));
    auto* rotation = w.findChild<QDoubleSpinBox*>(QStringLiteral("desiredRotation"));
    auto* firstAngle = w.findChild<QDoubleSpinBox*>(QStringLiteral("firstAngle"));
    QVERIFY(rotation && firstAngle);
    QCOMPARE(rotation->value(), 450.0);
    QCOMPARE(firstAngle->value(), 725.0);
    QVERIFY(!w.document()->isDirty());
  }

  void examplesMenuListsEveryBundledScenario() {
    MainWindow w;
    const QStringList files = exampleScenarioFiles();
    QDir source(sourceScenario(QString()));
    QCOMPARE(files.size(), qsizetype(source.entryList({QStringLiteral("*.json")}, QDir::Files).size()));
    QVERIFY(files.size() >= 13);
    QMenu* examples = w.findChild<QMenu*>(QStringLiteral("examplesMenu"));
    QVERIFY(examples);
    emit examples->aboutToShow();
    QCOMPARE(examples->actions().size(), files.size());
    for (QAction* a : examples->actions())
      QVERIFY2(!a->text().contains(QStringLiteral("invalid")), qPrintable(a->text()));
    // Opening an example makes an untitled copy: saving must not write into the bundled folder.
    QAction* square36 = nullptr;
    for (QAction* a : examples->actions())
      if (a->text().contains(QStringLiteral("paper-set1-square-n36.json"))) square36 = a;
    QVERIFY(square36);
    square36->trigger();
    QCOMPARE(w.document()->scenario().actuators.count, 36);
    QCOMPARE(presetName(presetOf(w.document()->scenario().target)), QStringLiteral("Square"));
    QVERIFY(w.document()->fileName().isEmpty());
    QVERIFY(w.windowTitle().contains(QStringLiteral("example")));
  }

  void unsavedChangesArePromptedFor() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    ScenarioDocument* doc = w.document();
    Scenario edited = doc->scenario();
    edited.controller.kd = 77.0;
    doc->edit(edited, QStringLiteral("kd"));
    const QString unsaved = QStringLiteral("unsaved");
    QString question;
    answerNextQuestion(QMessageBox::Cancel, &question);
    w.newDocument();
    QVERIFY(question.contains(unsaved));
    QCOMPARE(doc->scenario().controller.kd, 77.0);  // cancelled: nothing lost
    QVERIFY(doc->isDirty());
    question.clear();
    answerNextQuestion(QMessageBox::Discard, &question);
    w.newDocument();
    QVERIFY(question.contains(unsaved));
    QCOMPARE(doc->scenario().controller.kd, Scenario{}.controller.kd);
    QVERIFY(!doc->isDirty());
    // A clean document is replaced without a question.
    question.clear();
    w.newDocument();
    QVERIFY(!question.contains(unsaved));
  }

  void windowLayoutAndChoicesPersist() {
    {
      MainWindow w;
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      w.resize(1234, 777);
      w.findChild<QDockWidget*>(QStringLiteral("historyDock"))->show();
      w.findChild<QSlider*>(QStringLiteral("speedSlider"))->setValue(40);  // 1x
      w.plots()->setRmsLogarithmic(true);
      QCoreApplication::processEvents();
      w.saveSettings();
    }
    MainWindow again;
    again.restoreSettings();
    again.show();
    QVERIFY(QTest::qWaitForWindowExposed(&again));
    QCOMPARE(again.size(), QSize(1234, 777));
    QVERIFY(again.findChild<QDockWidget*>(QStringLiteral("historyDock"))->isVisible());
    QCOMPARE(again.findChild<QSlider*>(QStringLiteral("speedSlider"))->value(), 40);
    QCOMPARE(again.controller()->speed(), 1.0);
    QVERIFY(again.plots()->rmsPlot()->isLogarithmic());
    QSettings().clear();
  }

  void defaultScenarioIsTheBundledOne() {
    MainWindow w;
    w.openDefaultScenario();
    const Scenario expected =
        loadScenario(QFile::encodeName(sourceScenario(QStringLiteral("default.json"))).toStdString());
    QCOMPARE(scenarioToJson(w.document()->scenario()), scenarioToJson(expected));
    QCOMPARE(defaultScenarioFile(), sourceScenario(QStringLiteral("default.json")));
  }

  // A new window fits the screen's free area (the offscreen platform's screen is 800 x 800; the window
  // was 1600 x 1000 whatever the screen).
  void newWindowFitsTheScreen() {
    QSettings().clear();
    MainWindow w;
    QVERIFY(w.screen());
    const QSize available = w.screen()->availableGeometry().size();
    QVERIFY2(w.width() <= available.width() && w.height() <= available.height(),
             qPrintable(QString("%1 x %2 on %3 x %4")
                            .arg(w.width())
                            .arg(w.height())
                            .arg(available.width())
                            .arg(available.height())));
  }

  // The window carries the bundled logo (a Qt resource drawn by the SVG icon engine): without the
  // resource or the engine the icon is null or its pixmap empty.
  void windowShowsTheApplicationIcon() {
    MainWindow w;
    const QIcon icon = w.windowIcon();
    QVERIFY(!icon.isNull());
    const QImage image = icon.pixmap(QSize(128, 128)).toImage().convertToFormat(QImage::Format_ARGB32);
    QCOMPARE(image.size(), QSize(128, 128));
    // Inside the dough blob, 12 units below its gradient's centre (52, 50): between its first two stops.
    const QColor dough = image.pixelColor(52, 62);
    QVERIFY2(dough.alpha() == 255 && dough.red() > dough.green() && dough.green() > dough.blue() &&
                 dough.blue() < 200,
             qPrintable(dough.name(QColor::HexArgb)));
    QCOMPARE(image.pixelColor(0, 0).alpha(), 0);  // the corners stay transparent
  }
};

QTEST_MAIN(FilesTest)
#include "tst_files.moc"
