// rheoshape-cli as a user runs it: every output file and column, the exit codes, and refusal of
// each kind of bad scenario with a message that names the field.
#include "core/mesh.h"
#include "core/shape.h"

#include <QtTest>

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTemporaryDir>

#include <sys/stat.h>

namespace {

QString cli() { return qEnvironmentVariable("RHEOSHAPE_CLI"); }
QString scenarioPath(const QString& name) {
  return QStringLiteral(RHEOSHAPE_SOURCE_DIR "/resources/scenarios/") + name;
}

struct Result {
  int exitCode;
  QString out, err;
};

Result runCli(const QStringList& args) {
  QProcess p;
  p.start(cli(), args);
  p.waitForFinished(600000);
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
          QString::fromUtf8(p.readAllStandardOutput()), QString::fromUtf8(p.readAllStandardError())};
}

QStringList readLines(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
}

QString writeScenario(QTemporaryDir& dir, const QString& name, const QByteArray& text) {
  const QString path = dir.filePath(name);
  QFile f(path);
  f.open(QIODevice::WriteOnly);
  f.write(text);
  return path;
}

}  // namespace

class TestCli : public QObject {
  Q_OBJECT
private slots:
  void initTestCase() { QVERIFY2(QFile::exists(cli()), "RHEOSHAPE_CLI must name the built rheoshape-cli"); }

  void versionAndUsage() {
    const Result v = runCli({"--version"});
    QCOMPARE(v.exitCode, 0);
    QVERIFY(v.out.startsWith("rheoshape-cli "));
    QCOMPARE(runCli({}).exitCode, 2);
    // Options that would be ignored or overridden are usage errors.
    for (const QStringList& args :
         {QStringList{"validate", scenarioPath("default.json"), "--out", "/tmp/x"},
          QStringList{"validate", scenarioPath("default.json"), "--t-end", "1"},
          QStringList{"run", scenarioPath("default.json"), "--out", "/tmp/a", "--out", "/tmp/b"},
          QStringList{"run", scenarioPath("default.json"), "--out", "/tmp/a", "--t-end", "1", "--t-end",
                      "2"}}) {
      const Result r = runCli(args);
      QVERIFY2(r.exitCode == 2 && r.err.contains("usage"), qPrintable(args.join(' ') + ": " + r.err));
    }
    QCOMPARE(runCli({"frobnicate"}).exitCode, 2);
    QCOMPARE(runCli({"run", scenarioPath("default.json")}).exitCode, 2);  // --out missing
    QCOMPARE(runCli({"run", scenarioPath("default.json"), "--out", "/tmp/x", "--t-end", "abc"}).exitCode, 2);
  }

  void runWritesEveryFileAndColumn() {
    QTemporaryDir out;
    const Result r = runCli({"run", scenarioPath("default.json"), "--out", out.path(), "--t-end", "1"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));

    const QStringList ts = readLines(out.filePath("timeseries.csv"));
    QVERIFY(ts.first().startsWith("t_s,rms_error_m,area_m2,area_error_m2,boundary_error_m"));
    QCOMPARE(ts.size(), 1 + 101);  // header + samples at 0, 0.01, ..., 1 s
    QCOMPARE(ts.last().split(',').first().toDouble(), 1.0);
    const QStringList firstRow = ts.at(1).split(',');
    QVERIFY(firstRow.at(1).toDouble() > 1e-3);  // the initial RMS error is millimetres

    const QStringList forces = readLines(out.filePath("forces.csv"));
    QCOMPARE(forces.first(), QString("t_s,contact,angle_deg,fx_N,fy_N,f_N"));
    QCOMPARE(forces.size(), 1 + 101 * 36);
    const QStringList row = forces.at(1 + 36 * 10 + 9).split(',');  // t = 0.1 s, contact 9 at 90 deg
    QCOMPARE(row.at(1).toInt(), 9);
    QVERIFY(std::abs(row.at(2).toDouble() - 90.0) < 1e-9);
    const double fx = row.at(3).toDouble(), fy = row.at(4).toDouble();
    QVERIFY(std::abs(std::hypot(fx, fy) - row.at(5).toDouble()) < 1e-9 * (1 + row.at(5).toDouble()));

    const QStringList shapes = readLines(out.filePath("shapes.csv"));
    QCOMPARE(shapes.first(), QString("kind,index,x_m,y_m"));
    QSet<QString> kinds;
    for (int k = 1; k < shapes.size(); ++k) kinds.insert(shapes[k].section(',', 0, 0));
    QCOMPARE(kinds, (QSet<QString>{"initial", "desired", "final", "contact_initial", "contact_target"}));

    QFile summaryFile(out.filePath("summary.json"));
    QVERIFY(summaryFile.open(QIODevice::ReadOnly));
    const QJsonObject summary = QJsonDocument::fromJson(summaryFile.readAll()).object();
    for (const char* key : {"scenario", "status", "message", "t_end_s", "steps", "wall_s",
                            "final_rms_error_m", "final_area_error_m2", "peak_force_N"})
      QVERIFY2(summary.contains(key), key);
    QCOMPARE(summary["status"].toString(), QString("ok"));
    QCOMPARE(summary["t_end_s"].toDouble(), 1.0);
    // The scenario's name, as the GUI's export writes it, and the file it came from.
    QCOMPARE(summary["scenario"].toString(), QString("Default: circle to ellipse, 36 actuators"));
    QVERIFY2(summary["scenario_file"].toString().endsWith("default.json"),
             qPrintable(summary["scenario_file"].toString()));
    QVERIFY(summary["final_rms_error_m"].toDouble() < 1e-6);
    QVERIFY(summary["peak_force_N"].toDouble() > 1.0);
  }

  void validateAcceptsEveryBundledScenario() {
    const QStringList files =
        QDir(QStringLiteral(RHEOSHAPE_SOURCE_DIR "/resources/scenarios")).entryList({"*.json"});
    QVERIFY(files.size() >= 13);
    for (const QString& f : files) {
      const Result r = runCli({"validate", scenarioPath(f)});
      QVERIFY2(r.exitCode == 0, qPrintable(f + ": " + r.err));
    }
  }

  void badScenarioIsRefusedNamingTheField_data() {
    QTest::addColumn<QByteArray>("json");
    QTest::addColumn<QString>("field");
    const QByteArray head = R"({"format": "rheoshape-scenario", "version": 1, )";
    QTest::newRow("not JSON") << QByteArray("{ this is not json") << "";
    QTest::newRow("empty file") << QByteArray("") << "";
    QTest::newRow("missing format") << QByteArray(R"({"version": 1})") << "format";
    QTest::newRow("other version") << QByteArray(R"({"format": "rheoshape-scenario", "version": 7})")
                                   << "version";
    QTest::newRow("wrong type") << head + R"("material": {"plant": {"k1_N_per_m": "stiff"}}})"
                                << "material.plant.k1_N_per_m";
    QTest::newRow("infinite number") << head + R"("material": {"plant": {"c1_Ns_per_m": 1e999}}})"
                                     << "material.plant.c1_Ns_per_m";
    QTest::newRow("negative mass") << head + R"("material": {"plant": {"node_mass_kg": -0.006}}})"
                                   << "material.plant.node_mass_kg";
    QTest::newRow("zero-area shape")
        << head + R"("target": {"kind": "polygon", "points_m": [[0,0],[0.01,0],[0.02,0]]}})"
        << "target";
    QTest::newRow("self-intersecting curve")
        << head + R"("target": {"kind": "polygon", "points_m": [[0,0],[0.05,0.05],[0.05,0],[0,0.05]]}})"
        << "target";
    QTest::newRow("more actuators than boundary nodes") << head + R"("actuators": {"count": 80}})"
                                                        << "actuators.count";
    QTest::newRow("unknown key") << head + R"("controler": {}})"
                                 << "controler";
  }
  void badScenarioIsRefusedNamingTheField() {
    QFETCH(QByteArray, json);
    QFETCH(QString, field);
    QTemporaryDir dir;
    const QString path = writeScenario(dir, "bad.json", json);
    for (const QStringList& args :
         {QStringList{"validate", path}, QStringList{"run", path, "--out", dir.filePath("o")}}) {
      const Result r = runCli(args);
      QVERIFY2(r.exitCode == 2, qPrintable(QString("exit %1, stderr: %2").arg(r.exitCode).arg(r.err)));
      QVERIFY2(r.err.contains(field), qPrintable("stderr does not name '" + field + "': " + r.err));
      QVERIFY(!r.err.contains("terminate called"));
    }
    QVERIFY(!QFile::exists(dir.filePath("o/summary.json")));
  }

  void unreachableArmIsARunThatFails() {
    // Well formed, but an arm cannot reach: exit 1 (the run failed), as the usage text promises, not 2.
    QTemporaryDir dir;
    const QString path = writeScenario(dir, "far.json", R"({"format": "rheoshape-scenario", "version": 1,
        "actuators": {"base_radius_m": 0.5}})");
    for (const QStringList& args :
         {QStringList{"validate", path}, QStringList{"run", path, "--out", dir.filePath("o")}}) {
      const Result r = runCli(args);
      QVERIFY2(r.exitCode == 1, qPrintable(QString("exit %1, stderr: %2").arg(r.exitCode).arg(r.err)));
      QVERIFY2(r.err.contains("actuators") && r.err.contains("cannot reach"), qPrintable(r.err));
      // The arm by its contact's angle, without round-off noise (it read "at 7.414e-16 deg").
      QVERIFY2(r.err.contains("arm 0 (contact at 0 deg)"), qPrintable(r.err));
    }
    QVERIFY(!QFile::exists(dir.filePath("o/summary.json")));
  }

  void runsOnAMeshFile() {
    // A mesh from a JSON file: the paper's disc written out, then read back by a scenario.
    QTemporaryDir dir;
    const rheo::Mesh mesh = rheo::generateMesh(*rheo::makeCurve(rheo::paperCircle()), rheo::MeshSpec{});
    writeScenario(dir, "disc.json", QByteArray::fromStdString(rheo::meshToJson(mesh)));
    const QString path = writeScenario(dir, "s.json", R"({"format": "rheoshape-scenario", "version": 1,
        "object": {"mesh": {"file": "disc.json"}}, "integrator": {"t_end_s": 0.5}})");
    const Result r = runCli({"run", path, "--out", dir.filePath("o")});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    QFile summaryFile(dir.filePath("o/summary.json"));
    QVERIFY(summaryFile.open(QIODevice::ReadOnly));
    const QJsonObject summary = QJsonDocument::fromJson(summaryFile.readAll()).object();
    QCOMPARE(summary["nodes"].toInt(), 145);
    QCOMPARE(summary["elements"].toInt(), 360);
    // A mesh file with a bad index is refused naming it.
    writeScenario(
        dir, "disc.json",
        R"({"nodes": [[0,0],[0.01,0],[0,0.01]], "elements": [[0,1],[1,7],[2,0]], "boundary": [0,1,2]})");
    const Result bad = runCli({"validate", path});
    QCOMPARE(bad.exitCode, 2);
    QVERIFY2(bad.err.contains("elements[1]"), qPrintable(bad.err));
  }

  void endBetweenTwoSamplesIsSampled() {
    // 0.015 s is not a whole number of 0.01 s periods: the last sample is at 0.015 s, and the run is ok.
    QTemporaryDir out;
    const Result r = runCli({"run", scenarioPath("default.json"), "--out", out.path(), "--t-end", "0.015"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    const QStringList ts = readLines(out.filePath("timeseries.csv"));
    QCOMPARE(ts.size(), 1 + 3);  // header, 0, 0.01, 0.015 s
    QCOMPARE(ts.last().split(',').first().toDouble(), 0.015);
  }

  void tEndIsCheckedAsTheFileWouldBe() {
    // A 0.1 s run sampled every 10 us is fine; at --t-end 1e5 it would be 1e10 samples.
    QTemporaryDir dir;
    const QString path = writeScenario(dir, "fine.json", R"({"format": "rheoshape-scenario", "version": 1,
        "integrator": {"t_end_s": 0.1, "sample_period_s": 1e-5, "frame_period_s": 0.01}})");
    QCOMPARE(runCli({"validate", path}).exitCode, 0);
    const Result r = runCli({"run", path, "--out", dir.filePath("o"), "--t-end", "100000"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--t-end") && r.err.contains("integrator.sample_period_s"), qPrintable(r.err));
    QVERIFY(!QFile::exists(dir.filePath("o/summary.json")));
  }

  void outFolderThatCannotBeMadeIsAUsageError() {
    QTemporaryDir dir;
    const QString blocker = writeScenario(dir, "a-file", "x");  // a file where the folder should go
    const Result r =
        runCli({"run", scenarioPath("default.json"), "--out", blocker + "/o", "--t-end", "0.01"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--out"), qPrintable(r.err));
  }

  // A folder that exists but takes no file (as root, /proc/self): refused before the run, not after it.
  void outFolderThatTakesNoFileIsAUsageError() {
    const Result r = runCli({"run", scenarioPath("default.json"), "--out", "/proc/self", "--t-end", "0.01"});
    QCOMPARE(r.exitCode, 2);
    QVERIFY2(r.err.contains("--out") && r.err.contains("cannot write"), qPrintable(r.err));
  }

  // A pipe as the scenario would block the reader for ever; it is refused at once.
  void aPipeIsNotAScenarioFile() {
    QTemporaryDir dir;
    const QString fifo = dir.filePath("fifo.json");
    QCOMPARE(::mkfifo(fifo.toLocal8Bit().constData(), 0600), 0);
    QProcess p;
    p.start(cli(), {"validate", fifo});
    QVERIFY2(p.waitForFinished(20000), "validate blocked on a pipe");
    QCOMPARE(p.exitCode(), 2);
    QVERIFY2(QString::fromUtf8(p.readAllStandardError()).contains("not a plain file"), "");
  }

  // The folder holds one run's files, summary.json last. An earlier run's files and a killed writing's
  // temporary file go first; when this writing fails (forces.csv cannot be replaced: a non-empty folder
  // has its name), the folder holds no summary, so nothing vouches for files of two runs.
  void aRunReplacesTheFoldersEarlierRun() {
    QTemporaryDir dir;
    const QString out = dir.filePath("o");
    QCOMPARE(runCli({"run", scenarioPath("default.json"), "--out", out, "--t-end", "0.05"}).exitCode, 0);
    QVERIFY(QFile::exists(out + "/summary.json"));
    const QString stale = out + "/forces.csv.tmp-AbC123";
    writeScenario(dir, "o/forces.csv.tmp-AbC123", "half a file");
    writeScenario(dir, "o/notes.txt", "the user's own");
    QCOMPARE(runCli({"run", scenarioPath("default.json"), "--out", out, "--t-end", "0.02"}).exitCode, 0);
    QVERIFY(!QFile::exists(stale));
    QVERIFY(QFile::exists(out + "/notes.txt"));  // only the run's own files are replaced
    QCOMPARE(readLines(out + "/timeseries.csv").last().split(',').first().toDouble(), 0.02);

    QVERIFY(QFile::remove(out + "/forces.csv"));
    QVERIFY(QDir(out).mkdir("forces.csv"));
    writeScenario(dir, "o/forces.csv/x", "blocks the rename");
    const Result r = runCli({"run", scenarioPath("default.json"), "--out", out, "--t-end", "0.03"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("forces.csv"), qPrintable(r.err));
    QVERIFY(!QFile::exists(out + "/summary.json"));
  }

  // A file name that is not UTF-8 is in the summary with U+FFFD; the summary is not lost.
  void aNonUtf8FileNameKeepsTheSummary() {
    QTemporaryDir dir;
    QFile original(scenarioPath("default.json"));
    QVERIFY(original.open(QIODevice::ReadOnly));
    const QByteArray name = dir.path().toLocal8Bit() + "/caf\xe9.json";
    QFile copy(QFile::decodeName(name));
    QVERIFY(copy.open(QIODevice::WriteOnly));
    copy.write(original.readAll());
    copy.close();
    QProcess p;
    p.start(cli(), {"run", QFile::decodeName(name), "--out", dir.filePath("o"), "--t-end", "0.02"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 0);
    QFile summaryFile(dir.filePath("o/summary.json"));
    QVERIFY(summaryFile.open(QIODevice::ReadOnly));
    const QJsonObject summary = QJsonDocument::fromJson(summaryFile.readAll()).object();
    QVERIFY2(summary["scenario_file"].toString().endsWith(QStringLiteral("caf\ufffd.json")),
             qPrintable(summary["scenario_file"].toString()));
  }

  void divergingRunStopsAndKeepsItsRecord() {
    // Gains far beyond what the loose tolerances resolve: the integrator fails within milliseconds;
    // the run must stop with status diverged (exit 1), say why, and keep what it recorded.
    QTemporaryDir dir;
    const QString path = writeScenario(dir, "wild.json", R"({"format": "rheoshape-scenario", "version": 1,
        "controller": {"kp_per_s2": 1e12, "kd_per_s": 1e-3},
        "integrator": {"t_end_s": 5, "rel_tol": 1e-2, "abs_tol_m": 1e-3, "max_step_s": 0.5}})");
    const Result r = runCli({"run", path, "--out", dir.filePath("o")});
    QFile summaryFile(dir.filePath("o/summary.json"));
    QVERIFY2(summaryFile.open(QIODevice::ReadOnly), qPrintable(r.err));
    const QJsonObject summary = QJsonDocument::fromJson(summaryFile.readAll()).object();
    QCOMPARE(r.exitCode, 1);
    QCOMPARE(summary["status"].toString(), QString("diverged"));
    QVERIFY(!summary["message"].toString().isEmpty());
    QVERIFY(readLines(dir.filePath("o/timeseries.csv")).size() >= 2);
  }
};

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
