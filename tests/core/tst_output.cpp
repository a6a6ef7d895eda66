// core/output: the result files writeRunOutputs streams in 256 kB pieces are, byte for byte, the text
// the string functions give (what the GUI's export test compares against, and what a reader of the
// CSV gets), also when a file spans several pieces.
#include "core/output.h"
#include "core/scenario.h"
#include "core/simulation.h"

#include <QtTest>

#include <QTemporaryDir>

#include <fstream>
#include <sstream>
#include <string>

using namespace rheo;

namespace {

std::string readAll(const QString& path) {
  std::ifstream in(path.toStdString(), std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Scenario bundled(const char* name) {
  return loadScenario(std::string(RHEOSHAPE_SOURCE_DIR "/resources/scenarios/") + name);
}

}  // namespace

class TestOutput : public QObject {
  Q_OBJECT

private slots:
  void streamedFilesAreTheText() {
    Simulation sim(bundled("paper-set1-ellipse-n36.json"));
    QVERIFY(sim.advanceTo(2.0) == RunStatus::Ready);
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    writeRunOutputs(sim, RunInfo{"set1", 0.5, {}}, dir.path().toStdString());
    const std::string forces = forcesCsv(sim);
    QVERIFY2(forces.size() > 2 * (std::size_t{1} << 18), "forces.csv spans several pieces");
    QCOMPARE(readAll(dir.filePath("forces.csv")), forces);
    QCOMPARE(readAll(dir.filePath("timeseries.csv")), timeseriesCsv(sim));
    QCOMPARE(readAll(dir.filePath("shapes.csv")), shapesCsv(sim));
    QCOMPARE(readAll(dir.filePath("summary.json")), summaryJson(sim, RunInfo{"set1", 0.5, {}}));
    // 36 contacts, 201 samples (t = 0 ... 2 s), and the header.
    QCOMPARE(std::count(forces.begin(), forces.end(), '\n'), 36L * 201 + 1);
  }

  void graspFileHasARowPerSampleAndFinger() {
    Simulation sim(bundled("paper-set2-shape-on.json"));
    sim.advanceTo(1.0);
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    writeRunOutputs(sim, RunInfo{}, dir.path().toStdString());
    const std::string grasp = readAll(dir.filePath("grasp.csv"));
    QVERIFY(grasp.rfind("t_s,finger,normal_N,tangential_N,slip\n", 0) == 0);
    long rows = 0;
    for (const Sample& s : sim.recording().samples) rows += static_cast<long>(s.fingers.size());
    QVERIFY(rows > 0);
    QCOMPARE(std::count(grasp.begin(), grasp.end(), '\n'), rows + 1);
    QVERIFY(grasp.back() == '\n');
  }

  void aShapingRunInAPickAndPlaceFolderLeavesNoGraspFile() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    Simulation pickAndPlace(bundled("paper-set2-shape-on.json"));
    pickAndPlace.advanceTo(0.1);
    writeRunOutputs(pickAndPlace, RunInfo{}, dir.path().toStdString());
    QVERIFY(QFile::exists(dir.filePath("grasp.csv")));
    Simulation shaping(bundled("paper-set1-ellipse-n12.json"));
    QVERIFY(shaping.advanceTo(0.1) == RunStatus::Ready);
    writeRunOutputs(shaping, RunInfo{}, dir.path().toStdString());
    QVERIFY2(!QFile::exists(dir.filePath("grasp.csv")), "the pick and place's grasp.csv is not this run's");
    QCOMPARE(readAll(dir.filePath("summary.json")), summaryJson(shaping, RunInfo{}));
  }
};

QTEST_APPLESS_MAIN(TestOutput)
#include "tst_output.moc"
