// The application's command line, parsed without a display; and where the bundled scenarios are
// looked for ($RHEOSHAPE_SCENARIO_DIR first).
#include "ui/command_line.h"
#include "ui/scenario_locator.h"

#include <QTemporaryDir>
#include <QtTest>

using namespace rheo::ui;

class CommandLineTest : public QObject {
  Q_OBJECT

private slots:
  void parsesTheExportCommand() {
    const CommandLine cl =
        parseCommandLine({QStringLiteral("--scenario"), QStringLiteral("a.json"), QStringLiteral("--run-to"),
                          QStringLiteral("2.5"), QStringLiteral("--export"), QStringLiteral("out")});
    QVERIFY(cl.error.isEmpty());
    QCOMPARE(cl.scenarios, QStringList{QStringLiteral("a.json")});
    QCOMPARE(cl.runTo.value_or(-1.0), 2.5);
    QCOMPARE(cl.exportDir, QStringLiteral("out"));
    QVERIFY(cl.exportMode());
    const CommandLine inlineValues =
        parseCommandLine({QStringLiteral("--scenario=b.json"), QStringLiteral("--run-to=0")});
    QCOMPARE(inlineValues.firstScenario(), QStringLiteral("b.json"));
    QCOMPARE(inlineValues.runTo.value_or(-1.0), 0.0);
    QVERIFY(!inlineValues.exportMode());
    QCOMPARE(parseCommandLine({QStringLiteral("c.json")}).firstScenario(), QStringLiteral("c.json"));
    QCOMPARE(
        parseCommandLine({QStringLiteral("a.json"), QStringLiteral("--scenario"), QStringLiteral("b.json")})
            .scenarios.size(),
        2);
    QVERIFY(parseCommandLine({QStringLiteral("--version")}).version);
    QVERIFY(parseCommandLine({QStringLiteral("-platform"), QStringLiteral("offscreen")}).error.isEmpty());
  }

  void rejectsBadInput() {
    QVERIFY(!parseCommandLine({QStringLiteral("--run-to")}).error.isEmpty());
    QVERIFY(parseCommandLine({QStringLiteral("--run-to"), QStringLiteral("-1")})
                .error.contains(QStringLiteral("seconds")));
    QVERIFY(!parseCommandLine({QStringLiteral("--run-to"), QStringLiteral("inf")}).error.isEmpty());
    QVERIFY(parseCommandLine({QStringLiteral("--export"), QStringLiteral("d")})
                .error.contains(QStringLiteral("--scenario")));
    QVERIFY(parseCommandLine({QStringLiteral("--bogus")}).error.contains(QStringLiteral("--bogus")));
  }

  void scenarioFolderFromTheEnvironmentComesFirst() {
    QTemporaryDir dir;
    QFile(dir.filePath(QStringLiteral("b.json"))).open(QIODevice::WriteOnly);
    QFile(dir.filePath(QStringLiteral("a.json"))).open(QIODevice::WriteOnly);
    QFile(dir.filePath(QStringLiteral("notes.txt"))).open(QIODevice::WriteOnly);
    qputenv("RHEOSHAPE_SCENARIO_DIR", QFile::encodeName(dir.path()));
    QCOMPARE(scenarioDirectoryCandidates().first(), dir.path());
    QCOMPARE(scenarioDirectory(), QDir(dir.path()).absolutePath());
    QCOMPARE(exampleScenarioFiles(),
             (QStringList{dir.filePath(QStringLiteral("a.json")), dir.filePath(QStringLiteral("b.json"))}));
    QVERIFY(defaultScenarioFile().isEmpty());
    // Without it: the source tree's resources/scenarios (this build is not installed).
    qunsetenv("RHEOSHAPE_SCENARIO_DIR");
    QCOMPARE(scenarioDirectory(),
             QDir(QStringLiteral(RHEOSHAPE_SOURCE_DIR "/resources/scenarios")).absolutePath());
    QVERIFY(defaultScenarioFile().endsWith(QStringLiteral("default.json")));
  }
};

QTEST_GUILESS_MAIN(CommandLineTest)
#include "tst_command_line.moc"
