// Plot data preparation without widgets: display decimation, the series taken from samples, the
// contacts picked by angle, the replay frame lookup, the tension colours and the scale bar.
#include "ui/run_series.h"
#include "ui/series_decimation.h"
#include "ui/tension_colors.h"
#include "ui/view_transform.h"

#include <QtTest>
#include <cmath>

using namespace rheo;
using namespace rheo::ui;

class PlotDataTest : public QObject {
  Q_OBJECT

private slots:
  void decimationKeepsEveryExtremeOfEachBucket() {
    // 20 000 samples of a noisy decay with one spike; 100 buckets.
    QVector<QPointF> points;
    for (int i = 0; i < 20000; ++i) {
      const double t = i * 0.01;
      points.push_back({t, std::exp(-t / 50.0) * (1.0 + 0.1 * std::sin(i * 1.3))});
    }
    points[12345].setY(7.5);  // the peak must survive
    const QVector<QPointF> shown = decimateMinMax(points, 0.0, 200.0, 100);
    QVERIFY(shown.size() <= 4 * 100 + 4);
    QVERIFY(shown.size() >= 100);
    QVERIFY(std::is_sorted(shown.begin(), shown.end(), [](auto& a, auto& b) { return a.x() < b.x(); }));
    QVERIFY(std::find(shown.begin(), shown.end(), points[12345]) != shown.end());
    QCOMPARE(shown.front(), points.front());
    QCOMPARE(shown.back(), points.back());
    // Every bucket's min and max over the input appear in the output.
    for (int b = 0; b < 100; ++b) {
      double lo = 1e300, hi = -1e300, shownLo = 1e300, shownHi = -1e300;
      for (const QPointF& p : points)
        if (int(p.x() / 2.0) == b) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
      for (const QPointF& p : shown)
        if (int(p.x() / 2.0) == b) shownLo = std::min(shownLo, p.y()), shownHi = std::max(shownHi, p.y());
      QCOMPARE(shownLo, lo);
      QCOMPARE(shownHi, hi);
    }
  }

  void shortSeriesAreNotDecimated() {
    QVector<QPointF> points;
    for (int i = 0; i < 50; ++i) points.push_back({double(i), double(i * i)});
    QCOMPARE(decimateMinMax(points, 0.0, 49.0, 100), points);
  }

  void decimationOfAZoomedViewKeepsNeighboursOutside() {
    QVector<QPointF> points;
    for (int i = 0; i < 10000; ++i) points.push_back({double(i), std::sin(i * 0.01)});
    const QVector<QPointF> shown = decimateMinMax(points, 4000.0, 5000.0, 50);
    QCOMPARE(shown.front().x(), 3999.0);
    QCOMPARE(shown.back().x(), 5000.0);
  }

  void seriesComeFromTheSamples() {
    std::vector<Sample> samples(3);
    for (int i = 0; i < 3; ++i) {
      samples[i].t = 0.1 * i;
      samples[i].rmsError = 1.0 / (i + 1);
      samples[i].areaError = 1e-5 * i;
      samples[i].contactForce = {Eigen::Vector2d(3.0 * i, 4.0 * i), Eigen::Vector2d(-1.0, 0.5)};
    }
    const auto rms = rmsSeries(samples);
    QCOMPARE(rms.size(), 3);
    QCOMPARE(rms[2], QPointF(0.2, 1.0 / 3.0));
    QCOMPARE(rmsSeries(samples, 2).size(), 1);
    QCOMPARE(areaErrorSeries(samples)[1].y(), 1e-5);
    QCOMPARE(forceSeries(samples, 0, ForceComponent::Magnitude)[2].y(), 10.0);  // |(6, 8)|
    QCOMPARE(forceSeries(samples, 1, ForceComponent::X)[0].y(), -1.0);
    QCOMPARE(forceSeries(samples, 1, ForceComponent::Y)[0].y(), 0.5);
    QVERIFY(forceSeries(samples, 2, ForceComponent::Magnitude).isEmpty());
  }

  void contactsNearestThePapersAngles() {
    std::vector<Contact> contacts(36);
    for (int i = 0; i < 36; ++i) contacts[i].angleDeg = 10.0 * i;
    // 0, 50 and 90 degrees are contacts 0, 5 and 9 of 36 equidistant ones (Figs. 12-13).
    QCOMPARE(contactsNearestAngles(contacts, {0.0, 50.0, 90.0}), (std::vector<int>{0, 5, 9}));
    // 12 contacts are 30 degrees apart: 50 is nearest to 60; 359 wraps round to 0.
    std::vector<Contact> twelve(12);
    for (int i = 0; i < 12; ++i) twelve[i].angleDeg = 30.0 * i;
    QCOMPARE(contactsNearestAngles(twelve, {359.0, 50.0, 90.0}), (std::vector<int>{0, 2, 3}));
    QCOMPARE(contactsNearestAngles(twelve, {0.0, 1.0}), (std::vector<int>{0}));  // no duplicates
  }

  void frameNearestTime() {
    std::vector<Frame> frames(5);
    for (int i = 0; i < 5; ++i) frames[i].t = 0.05 * i;
    QCOMPARE(rheo::ui::frameNearestTime(frames, -1.0), 0);
    QCOMPARE(rheo::ui::frameNearestTime(frames, 0.07), 1);
    QCOMPARE(rheo::ui::frameNearestTime(frames, 0.08), 2);
    QCOMPARE(rheo::ui::frameNearestTime(frames, 9.0), 4);
    QCOMPARE(rheo::ui::frameNearestTime({}, 1.0), -1);
  }

  void tensionColoursAreSymmetricAndClamped() {
    QCOMPARE(tensionColor(0.0, 1.0), QColor(200, 200, 200));
    QCOMPARE(tensionColor(2.0, 1.0), tensionColor(1.0, 1.0));  // clamped
    QVERIFY(tensionColor(1.0, 1.0).red() > tensionColor(1.0, 1.0).blue());
    QVERIFY(tensionColor(-1.0, 1.0).blue() > tensionColor(-1.0, 1.0).red());
    QCOMPARE(tensionLegendRange({0.3, -0.42}), 0.5);
    QCOMPARE(tensionLegendRange({12.0}), 20.0);
    QCOMPARE(tensionLegendRange({1.0}), 1.0);
    QCOMPARE(tensionLegendRange({}), 1e-3);
  }

  void viewTransformRoundTripsAndFits() {
    ViewTransform view;
    view.pixelsPerMetre = 5000.0;
    view.origin = QPointF(400.0, 300.0);
    const Vec2 p(0.012, -0.034);
    QVERIFY((view.toWorld(view.toWidget(p)) - p).norm() < 1e-15);
    QCOMPARE(view.toWidget(Vec2(0.0, 0.01)), QPointF(400.0, 250.0));  // y up in the world
    // Zooming about a point keeps that point fixed.
    const QPointF cursor(123.0, 456.0);
    const Vec2 under = view.toWorld(cursor);
    view.zoomAbout(cursor, 1.7);
    QVERIFY((view.toWorld(cursor) - under).norm() < 1e-15);
    // A 0.2 m x 0.1 m box in a 824 x 424 widget with 12 px margins: 4000 px/m, centred.
    const ViewTransform fit = ViewTransform::fit(QRectF(-0.1, -0.05, 0.2, 0.1), QSizeF(824, 424), 12.0);
    QCOMPARE(fit.pixelsPerMetre, 4000.0);
    QCOMPARE(fit.toWidget(Vec2(0, 0)), QPointF(412.0, 212.0));
  }

  void scaleBarLengthsAreRoundMillimetres() {
    QCOMPARE(niceScaleBarLength(4000.0, 110.0), 0.02);    // 110 px = 27.5 mm -> 20 mm
    QCOMPARE(niceScaleBarLength(1000.0, 110.0), 0.1);     // 110 mm -> 100 mm
    QCOMPARE(niceScaleBarLength(25000.0, 110.0), 0.002);  // 4.4 mm -> 2 mm
    QCOMPARE(niceScaleBarLength(8000.0, 110.0), 0.01);    // 13.75 mm -> 10 mm
  }
};

QTEST_APPLESS_MAIN(PlotDataTest)
#include "tst_plot_data.moc"
