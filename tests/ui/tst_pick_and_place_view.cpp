// Pick and place in the window (issue 4): paper Set 2 run from the window into the carry and paused
// there. The scene, rendered by the export's paint function, is checked by pixels where the scenario
// and the engine put things: tray walls, fingertips (non-slip colour), contact-force arrows and the
// hand path; each check is also shown to fail on a picture without the thing (the shaping default,
// the replayed squeeze, the slipping grip). Then the plots against the recording and
// grasp.csv, the replay, the CSV export, and a grip of 0.8 f_n drawn slipping.
#include "core/scenario.h"
#include "core/simulation.h"
#include "ui/main_window.h"
#include "ui/plots_panel.h"
#include "ui/replay_bar.h"
#include "ui/scenario_document.h"
#include "ui/scene_painter.h"
#include "ui/scene_view.h"
#include "ui/simulation_controller.h"
#include "ui/time_series_plot.h"

#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QImage>
#include <QLabel>
#include <QPainter>
#include <QSlider>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>
#include <algorithm>
#include <cmath>
#include <functional>

using namespace rheo;
using namespace rheo::ui;

namespace {

QString scenarioPath(const char* name) {
  return QDir(QStringLiteral(RHEOSHAPE_SOURCE_DIR))
      .absoluteFilePath(QStringLiteral("resources/scenarios/%1").arg(QString::fromLatin1(name)));
}

using PixelTest = std::function<bool(QRgb)>;

bool near(QRgb c, int r, int g, int b, int tolerance) {
  return std::abs(qRed(c) - r) <= tolerance && std::abs(qGreen(c) - g) <= tolerance &&
         std::abs(qBlue(c) - b) <= tolerance;
}
// The colours of ui/scene_painter.cpp; the translucent fingertip fills as they come out over white.
bool wallFill(QRgb c) { return near(c, 205, 205, 210, 6); }
bool fingerFill(QRgb c) { return near(c, 188, 188, 195, 8); }  // (160, 160, 170) at alpha 180
bool slipFill(QRgb c) { return near(c, 255, 181, 181, 8); }    // (255, 150, 150) at alpha 180
bool arrowInk(QRgb c) { return qRed(c) > 200 && qGreen(c) > 80 && qGreen(c) < 170 && qBlue(c) < 90; }
bool pathInk(QRgb c) { return qGreen(c) > qRed(c) + 40 && qGreen(c) > qBlue(c) + 40; }

/// The number of pixels in the rectangle (px) that pass the test.
int countIn(const QImage& image, const QRectF& rect, const PixelTest& test) {
  int passing = 0;
  for (int y = int(std::floor(rect.top())); y < int(std::ceil(rect.bottom())); ++y)
    for (int x = int(std::floor(rect.left())); x < int(std::ceil(rect.right())); ++x)
      passing += image.valid(x, y) && test(image.pixel(x, y));
  return passing;
}

double rectFraction(const QImage& image, const QRectF& rect, const PixelTest& test) {
  const int pixels = countIn(image, rect, [](QRgb) { return true; });
  return pixels ? double(countIn(image, rect, test)) / pixels : 0.0;
}

QRectF widgetRect(const ViewTransform& view, const Vec2& a, const Vec2& b) {
  return QRectF(view.toWidget(a), view.toWidget(b)).normalized();
}

// ---- the checks, each usable on any picture (so each can be shown to fail) ------------------------

/// The inner part of every tray wall of the scenario (3 px in from its outline) is wall grey, and the
/// same part moved two wall thicknesses to either side is not. The part: the wall without two thicknesses
/// at each end (clear of the walls it meets), and of the side walls across the hand path (y = 0) only
/// what is below y = -30 mm.
bool wallsDrawn(const QImage& image, const ViewTransform& view, const GripperSpec& gripper, QString* why) {
  for (std::size_t k = 0; k < gripper.walls.size(); ++k) {
    const TrayWall& wall = gripper.walls[k];
    const Vec2 size = wall.upper - wall.lower;
    const bool vertical = size.y() > size.x();
    const double thickness = std::min(size.x(), size.y());
    const Vec2 trim = vertical ? Vec2(0.0, 2.0 * thickness) : Vec2(2.0 * thickness, 0.0);
    Vec2 lo = wall.lower + trim, hi = wall.upper - trim;
    if (vertical) hi.y() = std::min(hi.y(), -0.03);
    const QRectF inner = widgetRect(view, lo, hi).adjusted(3, 3, -3, -3);
    const Vec2 shift = vertical ? Vec2(2.0 * thickness, 0.0) : Vec2(0.0, 2.0 * thickness);
    const double inside = rectFraction(image, inner, wallFill);
    const double outside = std::max(
        rectFraction(image, widgetRect(view, lo - shift, hi - shift).adjusted(3, 3, -3, -3), wallFill),
        rectFraction(image, widgetRect(view, lo + shift, hi + shift).adjusted(3, 3, -3, -3), wallFill));
    if (inner.width() < 2 || inner.height() < 2 || inside < 0.9 || outside > 0.05) {
      *why = QStringLiteral("wall %1: %2 of its inside and %3 beside it in wall grey")
                 .arg(k)
                 .arg(inside)
                 .arg(outside);
      return false;
    }
  }
  return true;
}

/// The fraction of fingertip f's disc (px; its outer half, away from the fingers' centre, which the
/// picked-contact rings at the contacts do not cover) within 0.7 of its radius that passes the test.
double fingerFraction(const QImage& image, const ViewTransform& view, const std::vector<Vec2>& fingers,
                      std::size_t f, double radius, const PixelTest& test) {
  Vec2 hand = Vec2::Zero();
  for (const Vec2& p : fingers) hand += p / double(fingers.size());
  const QPointF centre = view.toWidget(fingers[f]);
  const QPointF outward = centre - view.toWidget(hand);
  const double r = 0.7 * radius * view.pixelsPerMetre;
  int inside = 0, passing = 0;
  for (int y = int(std::floor(centre.y() - r)); y <= int(std::ceil(centre.y() + r)); ++y)
    for (int x = int(std::floor(centre.x() - r)); x <= int(std::ceil(centre.x() + r)); ++x) {
      const QPointF d(x + 0.5 - centre.x(), y + 0.5 - centre.y());
      if (std::hypot(d.x(), d.y()) > r || QPointF::dotProduct(d, outward) <= 0.0 || !image.valid(x, y))
        continue;
      ++inside;
      passing += test(image.pixel(x, y));
    }
  return inside ? double(passing) / inside : 0.0;
}

/// Each of the 3 fingertips is drawn where the engine says it is, in the given fill.
bool fingersDrawn(const QImage& image, const ViewTransform& view, const std::vector<Vec2>& fingers,
                  double radius, const PixelTest& fill, QString* why) {
  if (fingers.size() != 3) {
    *why = QStringLiteral("%1 fingers").arg(fingers.size());
    return false;
  }
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    const double fraction = fingerFraction(image, view, fingers, f, radius, fill);
    if (fraction < 0.6) {
      *why = QStringLiteral("finger %1 at (%2, %3) m: %4 of its disc in the expected fill")
                 .arg(f)
                 .arg(fingers[f].x())
                 .arg(fingers[f].y())
                 .arg(fraction);
      return false;
    }
  }
  return true;
}

/// Arrow ink along each finger force from the fingertip's rim (a quarter, half and three quarters of the
/// arrow's 10 mm per N), and none at the same distances on the far side of the fingertip.
bool arrowsDrawn(const QImage& image, const ViewTransform& view, const std::vector<FingerSample>& fingers,
                 double radius, QString* why) {
  for (std::size_t f = 0; f < fingers.size(); ++f) {
    const Vec2 force = fingers[f].force;
    if (!(force.norm() > 0.1)) {
      *why = QStringLiteral("finger %1: no force to draw (%2 N)").arg(f).arg(force.norm());
      return false;
    }
    const Vec2 u = force.normalized();
    const double length = 0.01 * force.norm();  // m
    for (double s : {0.25, 0.5, 0.75}) {
      const QPointF along = view.toWidget(fingers[f].position + (radius + s * length) * u);
      const QPointF behind = view.toWidget(fingers[f].position - (radius + s * length) * u);
      const int ink = countIn(image, QRectF(along - QPointF(3, 3), QSizeF(6, 6)), arrowInk);
      const int stray = countIn(image, QRectF(behind - QPointF(3, 3), QSizeF(6, 6)), arrowInk);
      if (ink < 3 || stray > 0) {
        *why = QStringLiteral(
                   "finger %1 force (%2, %3) N at %4 of the arrow: %5 arrow pixels, %6 behind the finger")
                   .arg(f)
                   .arg(force.x())
                   .arg(force.y())
                   .arg(s)
                   .arg(ink)
                   .arg(stray);
        return false;
      }
    }
  }
  return true;
}

/// The hand path pick -> place (a straight line here): green ink on the stretch [x0, x1] m of it and
/// none 12 px beside it.
bool pathDrawn(const QImage& image, const ViewTransform& view, const Vec2& pick, const Vec2& place, double x0,
               double x1, QString* why) {
  const auto at = [&](double x) { return pick + (place - pick) * ((x - pick.x()) / (place.x() - pick.x())); };
  const QRectF band = QRectF(view.toWidget(at(x0)), view.toWidget(at(x1))).normalized().adjusted(0, -3, 0, 3);
  const int ink = countIn(image, band, pathInk);
  const int beside =
      countIn(image, band.translated(0, -12), pathInk) + countIn(image, band.translated(0, 12), pathInk);
  if (ink < int(0.3 * band.width()) || beside > 0) {
    *why = QStringLiteral("path x %1..%2 m: %3 green pixels on it (%4 px long), %5 beside")
               .arg(x0)
               .arg(x1)
               .arg(ink)
               .arg(band.width())
               .arg(beside);
    return false;
  }
  return true;
}

std::vector<Vec2> positionsOf(const std::vector<FingerSample>& fingers) {
  std::vector<Vec2> out;
  for (const FingerSample& f : fingers) out.push_back(f.position);
  return out;
}

/// The scene as the PNG export renders it, at the widget's size (so with the widget's ViewTransform).
QImage renderScene(const SceneView* scene) {
  return scene->renderImage(scene->size(), 1.0).convertToFormat(QImage::Format_RGB32);
}

QList<QByteArrayList> csvRows(const QString& path, QByteArray* header) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) return {};
  QList<QByteArray> lines = file.readAll().split('\n');
  while (!lines.isEmpty() && lines.last().isEmpty()) lines.removeLast();
  if (lines.isEmpty()) return {};
  *header = lines.takeFirst();
  QList<QByteArrayList> rows;
  for (const QByteArray& line : lines) rows.push_back(line.split(','));
  return rows;
}

void setFastest(MainWindow& w) {
  QSlider* speed = w.findChild<QSlider*>(QStringLiteral("speedSlider"));
  QVERIFY(speed);
  speed->setFocus();
  QTest::keyClick(speed, Qt::Key_End);  // as fast as possible
  QCOMPARE(w.controller()->speed(), 0.0);
}

}  // namespace

class PickAndPlaceViewTest : public QObject {
  Q_OBJECT

private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("RheoShapeTest"));
    QCoreApplication::setApplicationName(QStringLiteral("tst_pick_and_place_view"));
  }

  // The fingertip pads are chosen on the parameters panel: one undoable edit of the document.
  void padsAreChosenOnTheParametersPanel() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openFile(scenarioPath("paper-set2-shape-off.json"), false));
    auto* pads = w.findChild<QComboBox*>(QStringLiteral("gripperPad"));
    QVERIFY(pads);
    QCOMPARE(pads->currentData().toInt(), int(PadType::Friction));
    const int attached = pads->findData(int(PadType::Attached));
    QVERIFY(attached >= 0);
    pads->setCurrentIndex(attached);
    emit pads->activated(attached);
    QVERIFY(w.document()->scenario().gripper.pad == PadType::Attached);
    // The arms' placement does not apply to the gripper (its Count read 36 with 3 fingers).
    QVERIFY(!w.findChild<QSpinBox*>(QStringLiteral("actuatorCount"))->isEnabled());
    QVERIFY(w.document()->isDirty());
    w.document()->undoStack()->undo();
    QVERIFY(w.document()->scenario().gripper.pad == PadType::Friction);
    QCOMPARE(pads->currentData().toInt(), int(PadType::Friction));  // the panel follows the document
  }

  // Opening a shaping scenario after a pick and place fits the view to the new scenario: the old run's
  // last state (the object at the place pose, 0.3 m away) used to be drawn and framed with it.
  void aFileOpenedAfterAPickAndPlaceIsFittedToItself() {
    MainWindow fresh;
    fresh.resize(1300, 850);
    fresh.show();
    QVERIFY(QTest::qWaitForWindowExposed(&fresh));
    QVERIFY(fresh.openFile(scenarioPath("default.json"), false));
    const ViewTransform expected = fresh.sceneView()->view();

    MainWindow w;
    w.resize(1300, 850);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openFile(scenarioPath("paper-set2-shape-off.json"), false));
    QTRY_COMPARE(w.controller()->state(), SimulationController::State::Ready);
    setFastest(w);
    w.controller()->runTo(9.0);  // the object set down at the place pose
    QTRY_VERIFY_WITH_TIMEOUT(w.controller()->state() == SimulationController::State::Paused, 120000);
    QVERIFY(w.openFile(scenarioPath("default.json"), false));
    QCOMPARE(w.sceneView()->view().pixelsPerMetre, expected.pixelsPerMetre);
    QCOMPARE(w.sceneView()->view().origin, expected.origin);
  }

  // A shaping scenario turned into a pick and place on the Parameters tab: the view fits the new scene
  // (the tray and the place pose lay outside the shaping view), and the toolbar's end is the operation's
  // 10 s, not t_end_s's 60 s.
  void changingTheKindFitsTheViewAndTheEnd() {
    MainWindow w;
    w.resize(1300, 850);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openFile(scenarioPath("default.json"), false));
    const ViewTransform shaping = w.sceneView()->view();
    auto* type = w.findChild<QComboBox*>(QStringLiteral("scenarioType"));
    QVERIFY(type);
    const int pickAndPlace = type->findData(int(ScenarioType::PickAndPlace));
    type->setCurrentIndex(pickAndPlace);
    emit type->activated(pickAndPlace);
    QCOMPARE(w.document()->scenario().type, ScenarioType::PickAndPlace);
    QTRY_COMPARE_WITH_TIMEOUT(w.controller()->state(), SimulationController::State::Ready, 60000);
    const ViewTransform fitted = w.sceneView()->view();
    QVERIFY(fitted.pixelsPerMetre != shaping.pixelsPerMetre);
    w.sceneView()->fitToView();  // already fitted: no change
    QCOMPARE(w.sceneView()->view().pixelsPerMetre, fitted.pixelsPerMetre);
    QCOMPARE(w.sceneView()->view().origin, fitted.origin);
    QCOMPARE(w.controller()->endTime(), w.document()->scenario().gripper.duration);
    auto* time = w.findChild<QLabel*>(QStringLiteral("timeLabel"));
    QVERIFY(time);
    QTRY_COMPARE(time->text(), QStringLiteral("t = 0.00 s / 10 s"));
  }

  void carryIsDrawnPlottedReplayedAndExported() {
    MainWindow w;
    w.resize(1500, 950);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    w.openDefaultScenario();
    const SceneContent shapingContent = w.sceneView()->content();  // for the checks' failing cases
    QVERIFY(!shapingContent.hasWorkCell);

    const QString file = scenarioPath("set2-shape-on-friction-pads.json");
    const Scenario scenario = loadScenario(QFile::encodeName(file).toStdString());
    const GripperSpec& g = scenario.gripper;
    QVERIFY(w.openFile(file, false));
    QTRY_COMPARE(w.controller()->state(), SimulationController::State::Ready);

    // Into the carry (3.5 s to 7.5 s in this file) and paused there, as `--run-to` does: 0.45 of the way,
    // where the object is past the initial outline and the fingers short of the first tray wall.
    const double carryStart = g.approachTime + g.closeTime + g.squeezeTime + g.liftTime;
    const double tPause = carryStart + 0.45 * g.carryTime;
    setFastest(w);
    w.controller()->runTo(tPause);
    QTRY_VERIFY_WITH_TIMEOUT(w.controller()->state() == SimulationController::State::Paused, 120000);
    QCoreApplication::processEvents();
    QCOMPARE(w.controller()->time(), tPause);

    const SceneView* sceneView = w.sceneView();
    const ViewTransform view = sceneView->view();
    const Snapshot snapshot = w.controller()->snapshot();
    QCOMPARE(snapshot.t, tPause);
    QCOMPARE(snapshot.fingers.size(), std::size_t(3));
    const std::vector<Vec2> carryFingers = positionsOf(snapshot.fingers);
    // The object is on its way: the hand more than 0.1 m from both the pick and the place.
    const Vec2 hand = (carryFingers[0] + carryFingers[1] + carryFingers[2]) / 3.0;
    QVERIFY2(hand.x() > g.pickPosition.x() + 0.1 && hand.x() < g.placePosition.x() - 0.1,
             qPrintable(QString::number(hand.x())));
    for (const FingerSample& f : snapshot.fingers) {
      QVERIFY(!f.slip);
      QVERIFY(f.normal > 0.5 * g.gripForce);
    }
    QCOMPARE(sceneView->content().fingers, carryFingers);
    const QImage carry = renderScene(sceneView);
    QImage shaping(carry.size(), QImage::Format_RGB32);
    {
      QPainter painter(&shaping);
      painter.setFont(sceneView->font());
      paintScene(painter, shapingContent, view, QRectF(QPointF(0, 0), QSizeF(carry.size())),
                 w.sceneView()->layers());
    }

    QString why;
    QVERIFY2(wallsDrawn(carry, view, g, &why), qPrintable(why));
    QVERIFY(!wallsDrawn(shaping, view, g, &why));
    QVERIFY2(fingersDrawn(carry, view, carryFingers, g.fingertipRadius, fingerFill, &why), qPrintable(why));
    QVERIFY(!fingersDrawn(carry, view, carryFingers, g.fingertipRadius, slipFill, &why));
    QVERIFY(!fingersDrawn(shaping, view, carryFingers, g.fingertipRadius, fingerFill, &why));
    QVERIFY2(arrowsDrawn(carry, view, snapshot.fingers, g.fingertipRadius, &why), qPrintable(why));
    QVERIFY(!arrowsDrawn(shaping, view, snapshot.fingers, g.fingertipRadius, &why));
    // The path ahead of the object (past the leading finger, short of the first wall) and inside the tray.
    const double ahead = hand.x() + 0.065, wall = g.walls[0].lower.x() - 0.005,
                 inTray = g.walls[0].upper.x() + 0.01;
    QVERIFY(wall - ahead > 0.01);
    QVERIFY2(pathDrawn(carry, view, g.pickPosition, g.placePosition, ahead, wall, &why), qPrintable(why));
    QVERIFY2(pathDrawn(carry, view, g.pickPosition, g.placePosition, inTray, inTray + 0.015, &why),
             qPrintable(why));
    QVERIFY(!pathDrawn(shaping, view, g.pickPosition, g.placePosition, ahead, wall, &why));

    // Plots: the RMS error up to the paused time; each finger's normal and tangential force as recorded.
    const std::vector<Sample>& samples = w.controller()->recording().samples;
    QCOMPARE(samples.back().t, tPause);
    const QVector<QPointF> rms = w.plots()->rmsPlot()->traceData(QStringLiteral("rms"));
    QCOMPARE(rms.size(), qsizetype(samples.size()));
    QCOMPARE(rms.last().x(), tPause);
    QCOMPARE(rms.last().y(), samples.back().rmsError);
    QVERIFY(rms.last().y() > 0.0);
    const TimeSeriesPlot* forces = w.plots()->forcesPlot();
    for (int f = 0; f < 3; ++f) {
      const QVector<QPointF> normal = forces->traceData(QStringLiteral("normal:%1").arg(f));
      const QVector<QPointF> tangential = forces->traceData(QStringLiteral("tangential:%1").arg(f));
      QCOMPARE(normal.size(), qsizetype(samples.size()));
      QCOMPARE(tangential.size(), qsizetype(samples.size()));
      for (std::size_t i = 0; i < samples.size(); ++i) {
        QCOMPARE(normal[qsizetype(i)].x(), samples[i].t);
        QCOMPARE(normal[qsizetype(i)].y(), samples[i].fingers[std::size_t(f)].normal);
        QCOMPARE(tangential[qsizetype(i)].y(), samples[i].fingers[std::size_t(f)].tangential);
      }
    }
    QCOMPARE(forces->traceKeys().size(), 6);

    // Export: grasp.csv holds the same forces, row by row up to the paused time; timeseries.csv the pose.
    QTemporaryDir dir;
    const QString exportError = w.exportRunData(dir.path());
    QVERIFY2(exportError.isEmpty(), qPrintable(exportError));
    QByteArray header;
    const QList<QByteArrayList> grasp = csvRows(dir.filePath(QStringLiteral("grasp.csv")), &header);
    QCOMPARE(header, QByteArray("t_s,finger,normal_N,tangential_N,slip"));
    QCOMPARE(grasp.size(), qsizetype(3 * samples.size()));
    for (qsizetype r = 0; r < grasp.size(); ++r) {
      const Sample& s = samples[std::size_t(r / 3)];
      const FingerSample& finger = s.fingers[std::size_t(r % 3)];
      QCOMPARE(grasp[r].size(), qsizetype(5));
      QCOMPARE(grasp[r][0].toDouble(), s.t);
      QCOMPARE(grasp[r][1].toInt(), int(r % 3));
      QCOMPARE(grasp[r][2].toDouble(), forces->traceData(QStringLiteral("normal:%1").arg(r % 3))[r / 3].y());
      QCOMPARE(grasp[r][3].toDouble(), finger.tangential);
      QCOMPARE(grasp[r][4], QByteArray(finger.slip ? "1" : "0"));
    }
    QCOMPARE(grasp.last()[0].toDouble(), tPause);
    const QList<QByteArrayList> series = csvRows(dir.filePath(QStringLiteral("timeseries.csv")), &header);
    QVERIFY2(header.endsWith(",x_m,y_m,theta_rad"), header.constData());
    QCOMPARE(series.size(), qsizetype(samples.size()));
    QCOMPARE(series.last()[0].toDouble(), tPause);
    QCOMPARE(series.last()[series.last().size() - 3].toDouble(), samples.back().pose.x());
    QVERIFY(samples.back().pose.x() > 0.1);  // carried

    // Replay: back to the squeeze (2 s); the fingers are drawn where they were then, not at the carry.
    const auto& frames = w.controller()->recording().frames;
    const double tBack = g.approachTime + g.closeTime + 0.5 * g.squeezeTime;
    QSlider* slider = w.replayBar()->slider();
    QVERIFY(slider->isEnabled());
    slider->setFocus();
    QTest::keyClick(slider, Qt::Key_Home);
    int index = 0;
    while (frames[std::size_t(index)].t < tBack - 1e-9) {
      QTest::keyClick(slider, Qt::Key_Right);
      ++index;
    }
    QCOMPARE(w.replayBar()->currentFrame().value_or(-1), index);
    const Frame& frame = frames[std::size_t(index)];
    QVERIFY(std::abs(frame.t - tBack) < 1e-9);
    std::vector<Vec2> backFingers;
    for (std::size_t k = 0; k + 1 < frame.fingers.size(); k += 2)
      backFingers.emplace_back(frame.fingers[k], frame.fingers[k + 1]);
    QCOMPARE(sceneView->content().fingers, backFingers);
    QCOMPARE(sceneView->view().origin, view.origin);  // same framing, so the same pixel mapping
    const QImage squeeze = renderScene(sceneView);
    QVERIFY(squeeze != carry);
    QVERIFY2(fingersDrawn(squeeze, view, backFingers, g.fingertipRadius, fingerFill, &why), qPrintable(why));
    QVERIFY(!fingersDrawn(squeeze, view, carryFingers, g.fingertipRadius, fingerFill, &why));
    QVERIFY(!fingersDrawn(carry, view, backFingers, g.fingertipRadius, fingerFill, &why));
    // The squeeze's forces (the grip ramping in) drawn from the fingers of that time.
    const auto at =
        std::find_if(samples.begin(), samples.end(), [&](const Sample& s) { return s.t >= frame.t - 1e-12; });
    QVERIFY(at != samples.end());
    std::vector<FingerSample> backForces = at->fingers;
    for (std::size_t f = 0; f < backForces.size(); ++f) backForces[f].position = backFingers[f];
    QVERIFY2(arrowsDrawn(squeeze, view, backForces, g.fingertipRadius, &why), qPrintable(why));
    QCOMPARE(w.plots()->rmsPlot()->cursorTime().value_or(-1.0), frame.t);
  }

  void aWeakGripIsDrawnSlipping() {
    // 0.8 f_n: mu N < M g / 3 during the lift, the fingers slip and the object slides out (about 3.2 s).
    Scenario scenario =
        loadScenario(QFile::encodeName(scenarioPath("set2-shape-on-friction-pads.json")).toStdString());
    scenario.gripper.gripForce *= 0.8;
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("weak-grip.json"));
    saveScenario(scenario, QFile::encodeName(file).toStdString());

    MainWindow w;
    w.resize(1500, 950);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.openFile(file, false));
    QTRY_COMPARE(w.controller()->state(), SimulationController::State::Ready);
    setFastest(w);
    QTest::keyClick(&w, Qt::Key_F5);  // Run
    QCOMPARE(w.controller()->state(), SimulationController::State::Running);
    QTRY_VERIFY_WITH_TIMEOUT(!w.controller()->isRunning(), 120000);
    QCoreApplication::processEvents();
    QCOMPARE(w.controller()->state(), SimulationController::State::Failed);  // the object fell
    QVERIFY2(w.controller()->message().contains(QStringLiteral("slipped")),
             qPrintable(w.controller()->message()));
    const double liftStart =
        scenario.gripper.approachTime + scenario.gripper.closeTime + scenario.gripper.squeezeTime;
    QVERIFY(w.controller()->time() > liftStart &&
            w.controller()->time() < liftStart + scenario.gripper.liftTime);

    const Snapshot snapshot = w.controller()->snapshot();
    QVERIFY(std::any_of(snapshot.fingers.begin(), snapshot.fingers.end(),
                        [](const FingerSample& f) { return f.slip; }));
    std::vector<bool> slips;
    for (const FingerSample& f : snapshot.fingers) slips.push_back(f.slip);
    QCOMPARE(w.sceneView()->content().fingerSlip, slips);
    const QImage image = renderScene(w.sceneView());
    const ViewTransform view = w.sceneView()->view();
    const double r = scenario.gripper.fingertipRadius;
    const std::vector<Vec2> fingers = positionsOf(snapshot.fingers);
    for (std::size_t f = 0; f < fingers.size(); ++f) {
      const double pink = fingerFraction(image, view, fingers, f, r, slipFill);
      const double grey = fingerFraction(image, view, fingers, f, r, fingerFill);
      const QString what = QStringLiteral("finger %1 (slip %2): %3 slip fill, %4 grip fill")
                               .arg(f)
                               .arg(snapshot.fingers[f].slip)
                               .arg(pink)
                               .arg(grey);
      QVERIFY2(snapshot.fingers[f].slip ? pink > 0.6 && grey < 0.1 : grey > 0.6 && pink < 0.1,
               qPrintable(what));
    }
  }
};

QTEST_MAIN(PickAndPlaceViewTest)
#include "tst_pick_and_place_view.moc"
