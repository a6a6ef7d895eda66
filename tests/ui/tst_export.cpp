// The offscreen export of the real executable: `rheoshape --scenario FILE --run-to 2 --export DIR`
// writes every picture non-empty and the CSV files byte for byte as rheo::writeRunOutputs writes
// them for the same scenario run standalone; bad input exits 2; --version prints the version.
#include "core/output.h"
#include "core/scenario.h"
#include "core/simulation.h"
#include "rheoshape/version.h"

#include <QDir>
#include <QFile>
#include <QFontInfo>
#include <QFontMetrics>
#include <QGuiApplication>
#include <QImage>
#include <QProcess>
#include <QSet>
#include <QTemporaryDir>
#include <QtTest>
#include <nlohmann/json.hpp>

using namespace rheo;

namespace {
QString executable() {
  const QString fromEnvironment = qEnvironmentVariable("RHEOSHAPE_GUI");
  if (!fromEnvironment.isEmpty()) return fromEnvironment;
  return QDir(QCoreApplication::applicationDirPath()).absoluteFilePath(QStringLiteral("../app/rheoshape"));
}

QString scenarioPath(const char* name) {
  return QDir(QStringLiteral(RHEOSHAPE_SOURCE_DIR))
      .absoluteFilePath(QStringLiteral("resources/scenarios/%1").arg(QString::fromLatin1(name)));
}

QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

struct Result {
  int exitCode = -1;
  QByteArray out, err;
};

Result run(const QStringList& args) {
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.insert(QStringLiteral("QT_QPA_PLATFORM"), QStringLiteral("offscreen"));
  p.setProcessEnvironment(env);
  p.start(executable(), args);
  if (!p.waitForFinished(600000)) return {};
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -2, p.readAllStandardOutput(),
          p.readAllStandardError()};
}
}  // namespace

class ExportTest : public QObject {
  Q_OBJECT

private slots:
  void initTestCase() { QVERIFY2(QFileInfo::exists(executable()), qPrintable(executable())); }

  void textRendersWithARealFont() {
    // Without fonts every label would be drawn as boxes, silently.
    const QFont font = QGuiApplication::font();
    QVERIFY(!QFontInfo(font).family().isEmpty());
    QVERIFY(QFontMetrics(font).inFontUcs4(U'm'));
    QVERIFY(QFontMetrics(font).inFontUcs4(U'\u00b2'));  // m² in the axis titles
  }

  void exportWritesEveryFileAndTheCliCsv() {
    QTemporaryDir dir;
    const QString out = dir.filePath(QStringLiteral("export"));
    const QString scenario = scenarioPath("default.json");
    const Result r = run({QStringLiteral("--scenario"), scenario, QStringLiteral("--run-to"),
                          QStringLiteral("2"), QStringLiteral("--export"), out});
    QVERIFY2(r.exitCode == 0, r.err.constData());

    for (const char* name : {"window.png", "scene.png", "scene.svg", "rms.png", "rms.svg", "forces.png",
                             "forces.svg", "rms.pdf", "forces.pdf", "area.png", "area.svg", "area.pdf",
                             "timeseries.csv", "forces.csv", "shapes.csv", "summary.json"}) {
      const QFileInfo info(QDir(out).filePath(QString::fromLatin1(name)));
      QVERIFY2(info.exists() && info.size() > 0, name);
    }
    // The pictures are what they claim to be.
    const QImage window(QDir(out).filePath(QStringLiteral("window.png")));
    QCOMPARE(window.size(), QSize(1600, 1000));
    QSet<QRgb> colours;
    for (int y = 0; y < window.height(); y += 7)
      for (int x = 0; x < window.width(); x += 7) colours.insert(window.pixel(x, y));
    QVERIFY2(colours.size() > 50, "the window picture looks blank");
    for (const char* name : {"scene.png", "rms.png", "forces.png"})
      QVERIFY(!QImage(QDir(out).filePath(QString::fromLatin1(name))).isNull());
    for (const char* name : {"scene.svg", "rms.svg", "forces.svg"}) {
      const QByteArray svg = readAll(QDir(out).filePath(QString::fromLatin1(name)));
      QVERIFY(svg.contains("<svg"));
      QVERIFY2(svg.contains("<text"), name);  // labels are text, not paths or boxes
    }
    QVERIFY(readAll(QDir(out).filePath(QStringLiteral("scene.svg"))).contains("20 mm"));  // the scale bar
    QVERIFY(readAll(QDir(out).filePath(QStringLiteral("rms.pdf"))).startsWith("%PDF"));

    // The same scenario run standalone to the same time, written by the CLI's writer.
    Simulation reference(loadScenario(QFile::encodeName(scenario).toStdString()));
    reference.advanceTo(2.0);
    QCOMPARE(reference.time(), 2.0);
    QCOMPARE(readAll(QDir(out).filePath(QStringLiteral("timeseries.csv"))),
             QByteArray::fromStdString(timeseriesCsv(reference)));
    QCOMPARE(readAll(QDir(out).filePath(QStringLiteral("forces.csv"))),
             QByteArray::fromStdString(forcesCsv(reference)));
    QCOMPARE(readAll(QDir(out).filePath(QStringLiteral("shapes.csv"))),
             QByteArray::fromStdString(shapesCsv(reference)));
    auto summary =
        nlohmann::json::parse(readAll(QDir(out).filePath(QStringLiteral("summary.json"))).toStdString());
    auto expected =
        nlohmann::json::parse(summaryJson(reference, RunInfo{reference.scenario().name, 0.0, {}}));
    QVERIFY(summary["wall_s"].get<double>() > 0.0);
    summary.erase("wall_s");
    expected.erase("wall_s");
    QVERIFY2(summary == expected, summary.dump(2).c_str());
    // 201 samples: t = 0 to 2 s every 10 ms.
    QCOMPARE(readAll(QDir(out).filePath(QStringLiteral("timeseries.csv"))).count('\n'), 202);
  }

  void badInputExitsTwo() {
    QTemporaryDir dir;
    const Result missing =
        run({QStringLiteral("--scenario"), dir.filePath(QStringLiteral("nope.json")),
             QStringLiteral("--run-to"), QStringLiteral("1"), QStringLiteral("--export"), dir.path()});
    QCOMPARE(missing.exitCode, 2);
    QVERIFY(!missing.err.isEmpty());

    QFile bad(dir.filePath(QStringLiteral("bad.json")));
    QVERIFY(bad.open(QIODevice::WriteOnly));
    QByteArray text = readAll(scenarioPath("default.json"));
    text.replace("\"k1_N_per_m\": 460", "\"k1_N_per_m\": -460");
    bad.write(text);
    bad.close();
    const Result invalid =
        run({QStringLiteral("--scenario"), bad.fileName(), QStringLiteral("--run-to"), QStringLiteral("1"),
             QStringLiteral("--export"), dir.filePath(QStringLiteral("o"))});
    QCOMPARE(invalid.exitCode, 2);
    QVERIFY2(invalid.err.contains("k1_N_per_m"), invalid.err.constData());  // names the field
    QVERIFY(!QFileInfo::exists(dir.filePath(QStringLiteral("o/window.png"))));

    QCOMPARE(run({QStringLiteral("--scenario"), scenarioPath("default.json"), QStringLiteral("--run-to"),
                  QStringLiteral("soon"), QStringLiteral("--export"), dir.path()})
                 .exitCode,
             2);
    QCOMPARE(run({QStringLiteral("--export"), dir.path()}).exitCode, 2);
    QCOMPARE(run({QStringLiteral("--frobnicate")}).exitCode, 2);
  }

  void versionPrintsTheVersion() {
    const Result r = run({QStringLiteral("--version")});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(r.out.trimmed(), QByteArray("rheoshape ") + rheo::kVersion);
  }
};

QTEST_MAIN(ExportTest)
#include "tst_export.moc"
