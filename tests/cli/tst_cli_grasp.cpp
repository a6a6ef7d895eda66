// rheoshape-cli on a pick-and-place scenario: the usual files plus grasp.csv, one row per sample and
// finger, and the object's pose in timeseries.csv.
#include <QtTest>

#include <QFile>
#include <QProcess>
#include <QTemporaryDir>

namespace {

QString cli() { return qEnvironmentVariable("RHEOSHAPE_CLI"); }

QStringList readLines(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
}

}  // namespace

class TestCliGrasp : public QObject {
  Q_OBJECT
private slots:
  void initTestCase() { QVERIFY2(QFile::exists(cli()), "RHEOSHAPE_CLI must name the built rheoshape-cli"); }

  void pickAndPlaceRunWritesGraspCsv() {
    QTemporaryDir out;
    QVERIFY(out.isValid());
    QProcess p;
    p.start(cli(),
            {"run", QStringLiteral(RHEOSHAPE_SOURCE_DIR "/resources/scenarios/paper-set2-shape-off.json"),
             "--out", out.path()});
    QVERIFY(p.waitForFinished(600000));
    QVERIFY2(p.exitCode() == 0, qPrintable(QString::fromUtf8(p.readAllStandardError())));
    const QStringList grasp = readLines(out.filePath("grasp.csv"));
    QVERIFY(!grasp.isEmpty());
    QCOMPARE(grasp.front(), QString("t_s,finger,normal_N,tangential_N,slip"));
    // 10 s at the 10 ms sample period, the initial sample included, three fingers each.
    QCOMPARE(grasp.size() - 1, 3 * 1001);
    bool squeezed = false;
    for (qsizetype k = 1; k < grasp.size(); ++k) {
      const QStringList cells = grasp[k].split(',');
      QCOMPARE(cells.size(), 5);
      QVERIFY(cells[4] == "0" || cells[4] == "1");
      QVERIFY(cells[1] == "0" || cells[1] == "1" || cells[1] == "2");
      squeezed = squeezed || std::abs(cells[2].toDouble() - 1.78) < 1e-9;
    }
    QVERIFY(squeezed);  // the paper's grip force appears
    for (const char* file : {"timeseries.csv", "forces.csv", "shapes.csv", "summary.json"})
      QVERIFY2(QFile::exists(out.filePath(file)), file);
    // The pose: the last row of timeseries.csv has the object at the place position (0.3, 0) m.
    const QStringList series = readLines(out.filePath("timeseries.csv"));
    QVERIFY(series.front().endsWith("x_m,y_m,theta_rad"));
    const QStringList last = series.back().split(',');
    QVERIFY(std::abs(last[last.size() - 3].toDouble() - 0.3) < 1e-3);
  }
};

QTEST_APPLESS_MAIN(TestCliGrasp)
#include "tst_cli_grasp.moc"
