// Tests of core/recording_io: an exact round trip of every field (NaN and -0 included), and every
// kind of bad file refused with a RecordingFormatError: truncated at each byte, corrupt counts,
// wrong magic or version, trailing bytes, a missing file.
#include <QtTest>

#include <QTemporaryDir>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>

#include "core/recording_io.h"

using namespace rheo;

namespace {

// A small recording with contact forces, fingers and frames, and awkward values.
Recording smallRecording() {
  Recording r;
  for (int i = 0; i < 3; ++i) {
    Sample s;
    s.t = 0.001 * i;
    s.rmsError = 1e-3 / (i + 1);
    s.area = 0.00314159 + i * 1e-9;
    s.areaError = i == 1 ? -0.0 : 1e-7 * i;
    s.boundaryError = i == 2 ? std::numeric_limits<double>::quiet_NaN() : 2e-4;
    s.pose = Eigen::Vector3d(0.01 * i, -0.02, 0.1 * i);
    s.contactForce = {Eigen::Vector2d(1.5, -2.25),
                      Eigen::Vector2d(1e-300, std::numeric_limits<double>::infinity())};
    if (i == 1) {
      FingerSample f;
      f.position = Eigen::Vector2d(0.1, 0.2);
      f.force = Eigen::Vector2d(-3.0, 4.0);
      f.normal = 5.0;
      f.tangential = 0.5;
      f.slip = true;
      s.fingers = {f, FingerSample{}};
    }
    r.samples.push_back(s);
  }
  Frame f;
  f.t = 0.002;
  f.nodes = {0.1f, 0.2f, -0.3f, 0.4f};
  f.tension = {1.0f, -2.0f, 3.5f};
  f.armAngles = {0.5f, -0.25f};
  r.frames.push_back(f);
  f.fingers = {0.01f, 0.02f};
  r.frames.push_back(f);
  return r;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void compareRecordings(const Recording& a, const Recording& b) {
  QCOMPARE(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const Sample& x = a.samples[i];
    const Sample& y = b.samples[i];
    for (auto [p, q] : {std::pair{x.t, y.t},
                        {x.rmsError, y.rmsError},
                        {x.area, y.area},
                        {x.areaError, y.areaError},
                        {x.boundaryError, y.boundaryError},
                        {x.pose.x(), y.pose.x()},
                        {x.pose.y(), y.pose.y()},
                        {x.pose.z(), y.pose.z()}})
      QVERIFY(sameBits(p, q));
    QCOMPARE(x.contactForce.size(), y.contactForce.size());
    for (std::size_t c = 0; c < x.contactForce.size(); ++c) {
      QVERIFY(sameBits(x.contactForce[c].x(), y.contactForce[c].x()));
      QVERIFY(sameBits(x.contactForce[c].y(), y.contactForce[c].y()));
    }
    QCOMPARE(x.fingers.size(), y.fingers.size());
    for (std::size_t f = 0; f < x.fingers.size(); ++f) {
      for (int k = 0; k < 2; ++k) {
        QVERIFY(sameBits(x.fingers[f].position[k], y.fingers[f].position[k]));
        QVERIFY(sameBits(x.fingers[f].force[k], y.fingers[f].force[k]));
      }
      QVERIFY(sameBits(x.fingers[f].normal, y.fingers[f].normal));
      QVERIFY(sameBits(x.fingers[f].tangential, y.fingers[f].tangential));
      QCOMPARE(x.fingers[f].slip, y.fingers[f].slip);
    }
  }
  QCOMPARE(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    QCOMPARE(a.frames[i].t, b.frames[i].t);
    QCOMPARE(a.frames[i].nodes, b.frames[i].nodes);
    QCOMPARE(a.frames[i].tension, b.frames[i].tension);
    QCOMPARE(a.frames[i].armAngles, b.frames[i].armAngles);
    QCOMPARE(a.frames[i].fingers, b.frames[i].fingers);
  }
}

void putU32(std::string& bytes, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    bytes[at + static_cast<std::size_t>(i)] = static_cast<char>((v >> (8 * i)) & 0xff);
}

template <typename F>
QString refusal(F&& f) {
  try {
    f();
  } catch (const RecordingFormatError& e) {
    return QString::fromStdString(e.what());
  }
  return {};
}

}  // namespace

class RecordingIoTest : public QObject {
  Q_OBJECT

private slots:
  void roundTripIsExact() {
    const Recording original = smallRecording();
    compareRecordings(decodeRecording(encodeRecording(original)), original);
    compareRecordings(decodeRecording(encodeRecording(Recording{})), Recording{});

    QTemporaryDir dir;
    const std::string path = dir.filePath(QStringLiteral("run.rrec")).toStdString();
    saveRecording(original, path);
    compareRecordings(loadRecording(path), original);
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files),
             QStringList{QStringLiteral("run.rrec")});  // no temporary left
  }

  void truncatedFileIsRefusedAtEveryLength() {
    const std::string bytes = encodeRecording(smallRecording());
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const QString message = refusal([&] { decodeRecording(std::string_view(bytes).substr(0, n)); });
      QVERIFY2(!message.isEmpty(), qPrintable(QStringLiteral("a file cut at byte %1 was accepted").arg(n)));
    }
    QVERIFY(refusal([&] { decodeRecording(bytes + "x"); }).contains(QStringLiteral("unexpected bytes")));
  }

  void corruptCountIsRefusedWithoutAllocating() {
    const std::string good = encodeRecording(smallRecording());
    // The sample count follows the 8-byte magic and the 4-byte version.
    std::string bad = good;
    for (int i = 0; i < 8; ++i) bad[12 + static_cast<std::size_t>(i)] = static_cast<char>(0xff);
    QVERIFY(refusal([&] { decodeRecording(bad); }).contains(QStringLiteral("corrupt sample count")));
    // The first sample's contact-force count follows its 8 doubles.
    bad = good;
    putU32(bad, 20 + 64, 0x7fffffff);
    QVERIFY(refusal([&] { decodeRecording(bad); }).contains(QStringLiteral("corrupt contact force count")));
    // A count that fits in the file but reads the rest wrongly is still refused, not accepted.
    bad = good;
    putU32(bad, 20 + 64, 3);
    QVERIFY(!refusal([&] { decodeRecording(bad); }).isEmpty());
  }

  void wrongHeaderOrVersionIsRefused() {
    std::string bytes = encodeRecording(smallRecording());
    std::string bad = bytes;
    bad[0] = 'X';
    QVERIFY(refusal([&] { decodeRecording(bad); }).contains(QStringLiteral("not a RheoShape recording")));
    bad = bytes;
    putU32(bad, 8, 2);
    QVERIFY(refusal([&] { decodeRecording(bad); }).contains(QStringLiteral("unsupported version 2")));
    QVERIFY(refusal([] {
              decodeRecording("{\"format\": \"rheoshape-scenario\"}");
            }).contains(QStringLiteral("bad header")));

    QTemporaryDir dir;
    const std::string missing = dir.filePath(QStringLiteral("missing.rrec")).toStdString();
    QVERIFY(refusal([&] { loadRecording(missing); }).startsWith(QString::fromStdString(missing)));
  }
};

QTEST_APPLESS_MAIN(RecordingIoTest)
#include "tst_recording_io.moc"
