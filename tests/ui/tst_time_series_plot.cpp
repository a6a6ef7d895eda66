// The live plot widget driven offscreen, for the bugs a tester found by hand: the hover read-out stuck
// after the context menu, read-out values from outside a trace's data, an unreadable log RMS axis, odd
// tick values, and legends that cut their labels.
#include "ui/time_series_plot.h"

#include <QApplication>
#include <QContextMenuEvent>
#include <QGraphicsScene>
#include <QGraphicsTextItem>
#include <QLegend>
#include <QLegendMarker>
#include <QLogValueAxis>
#include <QMenu>
#include <QTemporaryDir>
#include <QTimer>
#include <QValueAxis>
#include <QtTest>
#include <cmath>

using namespace rheo;
using namespace rheo::ui;

namespace {

// A decaying trace from t0 to t1 (s), sampled every 10 ms as the recorder does.
QVector<QPointF> decay(double t0, double t1, double y0, double rate) {
  QVector<QPointF> points;
  for (int i = 0; t0 + 0.01 * i <= t1 + 1e-9; ++i) {
    const double t = t0 + 0.01 * i;
    points.push_back({t, y0 * std::exp(-rate * t)});
  }
  return points;
}

// Where the plot area's point at fraction (fx, fy) of its width and height is, in viewport pixels.
QPoint inPlotArea(TimeSeriesPlot& plot, double fx, double fy) {
  const QRectF area = plot.chart()->plotArea();
  const QPointF at(area.left() + fx * area.width(), area.top() + fy * area.height());
  return plot.mapFromScene(plot.chart()->mapToScene(at));
}

void moveMouse(TimeSeriesPlot& plot, const QPoint& at) {
  QMouseEvent move(QEvent::MouseMove, QPointF(at), plot.viewport()->mapToGlobal(QPointF(at)), Qt::NoButton,
                   Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(plot.viewport(), &move);
}

// The texts Qt Charts cut to fit ("#1 36 act. e..."), among the visible labels under `under` (the whole
// chart when null).
QStringList elidedLabels(TimeSeriesPlot& plot, const QGraphicsItem* under = nullptr) {
  QStringList cut;
  for (QGraphicsItem* item : plot.scene()->items()) {
    auto* text = dynamic_cast<QGraphicsTextItem*>(item);
    if (!text || !text->isVisible()) continue;
    if (under && !under->isAncestorOf(text)) continue;
    // Qt Charts cuts with "...".
    const QString shown = text->toPlainText();
    if (shown.contains(QChar(0x2026)) || shown.contains(QStringLiteral("..."))) cut << shown;
  }
  return cut;
}

bool isNiceStep(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  return std::abs(mantissa - 1.0) < 1e-9 || std::abs(mantissa - 2.0) < 1e-9 ||
         std::abs(mantissa - 5.0) < 1e-9;
}

// A plot the size of the RMS plot in a 1260 x 810 window.
class ShownPlot {
public:
  explicit ShownPlot(bool allowLog = true, QSize size = QSize(460, 240))
      : plot(QStringLiteral("RMS shape error"), QStringLiteral("error (m)"), allowLog) {
    plot.resize(size);
    plot.show();
    ok = QTest::qWaitForWindowExposed(&plot);
  }
  TimeSeriesPlot plot;
  bool ok = false;
};

}  // namespace

class TimeSeriesPlotTest : public QObject {
  Q_OBJECT

private slots:
  // Bug: after "Export plot..." from the context menu the read-out box and its dashed line stayed, as the
  // menu and the dialog took the mouse and no leave event came.
  void theReadoutGoesWhenTheContextMenuOpens() {
    ShownPlot shown;
    QVERIFY(shown.ok);
    TimeSeriesPlot& plot = shown.plot;
    plot.setTrace(QStringLiteral("rms"), QStringLiteral("RMS error"), Qt::blue, decay(0.0, 10.0, 6e-3, 0.5));
    plot.refreshNow();
    QSignalSpy readout(&plot, &TimeSeriesPlot::hoverReadoutChanged);
    const QPoint middle = inPlotArea(plot, 0.5, 0.5);
    moveMouse(plot, middle);
    QVERIFY(plot.hoverTime().has_value());

    // Whether the read-out was still shown when the menu was made: the first the plot knows of it (a
    // platform may send a leave event once the menu is up, X11 with the export dialog does not).
    struct MenuWatch : QObject {
      TimeSeriesPlot* plot = nullptr;
      std::optional<bool> readoutWithMenu;
      bool eventFilter(QObject*, QEvent* event) override {
        if (event->type() == QEvent::ChildPolished &&
            qobject_cast<QMenu*>(static_cast<QChildEvent*>(event)->child()) && !readoutWithMenu)
          readoutWithMenu = plot->hoverTime().has_value();
        return false;
      }
    } watch;
    watch.plot = &plot;
    plot.installEventFilter(&watch);
    bool shownWithMenu = true;
    bool menuOpened = false;
    QTimer::singleShot(0, &plot, [&] {
      QWidget* popup = QApplication::activePopupWidget();
      menuOpened = qobject_cast<QMenu*>(popup) != nullptr;
      shownWithMenu = plot.hoverTime().has_value();
      if (popup) popup->close();
    });
    QContextMenuEvent menu(QContextMenuEvent::Mouse, middle, plot.viewport()->mapToGlobal(middle));
    QApplication::sendEvent(plot.viewport(), &menu);
    QVERIFY(menuOpened);
    QCOMPARE(watch.readoutWithMenu, std::optional<bool>(false));
    QVERIFY(!shownWithMenu);
    QVERIFY(!plot.hoverTime().has_value());
    // The status bar's copy of the read-out is cleared too.
    QVERIFY(readout.count() >= 2);
    QVERIFY(readout.last().first().toString().isEmpty());
    // Back over the plot, the read-out returns.
    moveMouse(plot, middle);
    QVERIFY(plot.hoverTime().has_value());
  }

  // Bug: after a run to 60 s and Reset (only the t = 0 sample), hovering at 30 s showed the t = 0 value
  // for "this run", and the earlier run that does have data there was left out.
  void theReadoutShowsOnlyTracesWithDataAtTheTime() {
    ShownPlot shown;
    QVERIFY(shown.ok);
    TimeSeriesPlot& plot = shown.plot;
    plot.setTrace(QStringLiteral("rms"), QStringLiteral("RMS error"), Qt::blue,
                  decay(0.0, 60.0, 6.192e-3, 0.3));
    plot.archiveTraces(QStringLiteral("#1 12 act. ellipse"));
    plot.setTrace(QStringLiteral("rms"), QStringLiteral("12 act. ellipse (this run)"), Qt::blue,
                  {QPointF(0.0, 6.192e-3)});
    plot.refreshNow();
    QCOMPARE(plot.xRange().second, 60.0);

    const QString at30 = plot.readoutAt(30.0);
    QVERIFY2(!at30.contains(QStringLiteral("this run")), qPrintable(at30));
    QVERIFY2(!at30.contains(QStringLiteral("6.192e-03")), qPrintable(at30));
    const double earlier = 6.192e-3 * std::exp(-0.3 * 30.0);
    QVERIFY2(at30.contains(QStringLiteral("#1 12 act. ellipse: RMS error = %1").arg(earlier, 0, 'e', 3)),
             qPrintable(at30));
    // At t = 0 both have a value; past the earlier run's end (60 s) by more than a sample period, neither.
    const QString at0 = plot.readoutAt(0.0);
    QVERIFY2(at0.contains(QStringLiteral("12 act. ellipse (this run) = 6.192e-03")), qPrintable(at0));
    QVERIFY2(at0.contains(QStringLiteral("#1 12 act. ellipse")), qPrintable(at0));
    // The current run comes first (the box may have room for a few lines only).
    QVERIFY2(at0.indexOf(QStringLiteral("this run")) < at0.indexOf(QStringLiteral("#1 12 act.")),
             qPrintable(at0));
    QCOMPARE(plot.readoutAt(61.0), QStringLiteral("t = 61.000 s"));

    // What the mouse shows (and the status bar gets) is the same.
    QSignalSpy readout(&plot, &TimeSeriesPlot::hoverReadoutChanged);
    moveMouse(plot, inPlotArea(plot, 0.5, 0.5));
    QVERIFY(readout.count() == 1);
    const QString hovered = readout.last().first().toString();
    QVERIFY2(!hovered.contains(QStringLiteral("this run")), qPrintable(hovered));
    QVERIFY2(hovered.contains(QStringLiteral("#1 12 act. ellipse: RMS error = ")), qPrintable(hovered));
  }

  // Bug: the log RMS axis over 32 decades (the error reaches 1e-34 m and 0) showed "\u2026" for every label
  // and a dense grey grid, also at 11 decades.
  void theLogAxisShowsAFewReadableDecades() {
    for (const double smallest : {1e-34, 1e-13}) {
      ShownPlot shown;
      QVERIFY(shown.ok);
      TimeSeriesPlot& plot = shown.plot;
      QVector<QPointF> data;
      // 6e-3 m down to `smallest`, then exactly 0 (converged), over 60 s.
      const double rate = std::log(6e-3 / smallest) / 50.0;
      for (int i = 0; i <= 6000; ++i) {
        const double t = 0.01 * i;
        data.push_back({t, t <= 50.0 ? 6e-3 * std::exp(-rate * t) : 0.0});
      }
      plot.setTrace(QStringLiteral("rms"), QStringLiteral("RMS error"), Qt::blue, data);
      plot.setLogarithmic(true);
      plot.refreshNow();
      QTest::qWait(0);
      auto* axis = qobject_cast<QLogValueAxis*>(plot.chart()->axes(Qt::Vertical).value(0));
      QVERIFY(axis);
      QCOMPARE(axis->max(), 1e-2);
      const double decades = std::log10(axis->max() / axis->min());
      QVERIFY2(decades <= TimeSeriesPlot::kLogDecades + 1e-9, qPrintable(QString::number(decades)));
      QVERIFY(decades >= 10.0);  // still shows how far the error fell
      QCOMPARE(axis->labelFormat(), QStringLiteral("%.0e"));
      // Labels at least 24 px apart (twice their height), and so few grid lines.
      const double labels = decades / std::log10(axis->base()) + 1.0;
      QVERIFY2(labels <= plot.chart()->plotArea().height() / 24.0 + 1.0, qPrintable(QString::number(labels)));
      QVERIFY2(labels >= 3.0, qPrintable(QStringLiteral("%1 labels, %2 decades, %3 px")
                                             .arg(labels)
                                             .arg(decades)
                                             .arg(plot.chart()->plotArea().height())));
      QCOMPARE(axis->minorTickCount(), 0);
      QVERIFY2(elidedLabels(plot).isEmpty(), qPrintable(elidedLabels(plot).join(QStringLiteral(" | "))));
      // The export draws the same axis.
      const double bottom = axis->min();
      const double base = axis->base();
      QTemporaryDir dir;
      QVERIFY(plot.savePng(dir.filePath(QStringLiteral("rms.png"))));
      QCOMPARE(axis->min(), bottom);
      QCOMPARE(axis->base(), base);
      QVERIFY(elidedLabels(plot).isEmpty());
    }
  }

  // Bug: the |F| plot with pick-and-place overlays had y ticks at -10, 5, 20, 35, 50 (no 0), and after
  // "Clear earlier runs" the x ticks fell at 3.94, 7.87, 11.8, 15.7.
  void ticksFallOnNiceNumbersAndZero() {
    ShownPlot shown(false);
    QVERIFY(shown.ok);
    TimeSeriesPlot& plot = shown.plot;
    QVector<QPointF> force;
    for (int i = 0; i <= 1575; ++i) force.push_back({0.01 * i, -7.3 + 55.0 * std::sin(i * 0.002)});
    plot.setTrace(QStringLiteral("force:0"), QStringLiteral("normal 0"), Qt::red, force);
    plot.refreshNow();
    for (QValueAxis* axis : {qobject_cast<QValueAxis*>(plot.chart()->axes(Qt::Horizontal).value(0)),
                             qobject_cast<QValueAxis*>(plot.chart()->axes(Qt::Vertical).value(0))}) {
      QVERIFY(axis);
      QCOMPARE(axis->tickType(), QValueAxis::TicksDynamic);
      QCOMPARE(axis->tickAnchor(), 0.0);
      QVERIFY2(isNiceStep(axis->tickInterval()), qPrintable(QString::number(axis->tickInterval())));
      QVERIFY(axis->min() <= 0.0 && axis->max() > 0.0);  // so 0 is a tick
      const int ticks = int(std::floor(axis->max() / axis->tickInterval()) -
                            std::ceil(axis->min() / axis->tickInterval())) +
                        1;
      QVERIFY2(ticks >= 3 && ticks <= 12, qPrintable(QStringLiteral("%1 ticks over %2..%3, %4 px")
                                                         .arg(ticks)
                                                         .arg(axis->min())
                                                         .arg(axis->max())
                                                         .arg(plot.chart()->plotArea().height())));
      // Every tick's label is its value, whole: 0 is "0", 20 is "20", not 2e+01.
      for (int k = int(std::ceil(axis->min() / axis->tickInterval()));
           k * axis->tickInterval() <= axis->max(); ++k) {
        const double value = k * axis->tickInterval();
        const QString label = QString::asprintf(axis->labelFormat().toLatin1().constData(), value);
        QCOMPARE(label.toDouble(), std::abs(value) < 1e-12 ? 0.0 : value);
        QVERIFY2(!label.contains(QLatin1Char('e')), qPrintable(label));
      }
    }
    auto* y = qobject_cast<QValueAxis*>(plot.chart()->axes(Qt::Vertical).value(0));
    // The x range ends where the data do.
    QCOMPARE(plot.xRange().second, 15.75);

    // All forces 0 (the first sample of a run): a range of 1e-12 N, ticks 2e-13 apart. A trace added then
    // attaches with a range of about 1: the ticks must follow at once, not 1e12 of them be laid out.
    plot.clearTraces();
    plot.setTrace(QStringLiteral("force:0"), QStringLiteral("Fn 0"), Qt::red, {QPointF(0.0, 0.0)});
    plot.refreshNow();
    QVERIFY(y->max() - y->min() < 1e-9);
    plot.setTrace(QStringLiteral("force:1"), QStringLiteral("Fn 1"), Qt::red, {});
    plot.setTrace(QStringLiteral("force:2"), QStringLiteral("Fn 2"), Qt::red, decay(0.0, 5.0, 3.0, 1.0));
    plot.refreshNow();
    QVERIFY((y->max() - y->min()) / y->tickInterval() < 20.0);

    // Small values (areas in m^2) get labels such as 2e-05.
    plot.setTrace(QStringLiteral("force:0"), QStringLiteral("area"), Qt::red, decay(0.0, 15.0, 1.3e-5, 0.2));
    plot.refreshNow();
    QVERIFY(isNiceStep(y->tickInterval()));
    QCOMPARE(QString::asprintf(y->labelFormat().toLatin1().constData(), 2.0 * y->tickInterval()),
             QString::number(2.0 * y->tickInterval(), 'g', 6));
  }

  // Bug: with earlier runs kept the legends cut their labels ("#1 36 act. e\u2026", "nor\u2026", "|F| at
  // \u2026").
  void legendsKeepTheCurrentRunsLabelsWhole() {
    ShownPlot shown(false, QSize(460, 240));
    QVERIFY(shown.ok);
    TimeSeriesPlot& plot = shown.plot;
    const QStringList current = {QStringLiteral("|F| at 0\u00b0"), QStringLiteral("|F| at 50\u00b0"),
                                 QStringLiteral("|F| at 90\u00b0")};
    QStringList runs;
    for (int run = 1; run <= 4; ++run) {
      for (int c = 0; c < 3; ++c)
        plot.setTrace(QStringLiteral("force:%1").arg(c), current[c], Qt::red,
                      decay(0.0, 10.0, 10.0 * run, 0.1));
      runs << QStringLiteral("#%1 36 act. ellipse robust").arg(run);
      plot.archiveTraces(runs.last());
    }
    for (int c = 0; c < 3; ++c)
      plot.setTrace(QStringLiteral("force:%1").arg(c), current[c], Qt::red, decay(0.0, 5.0, 50.0, 0.1));
    plot.refreshNow();
    QTest::qWait(0);
    QLegend* legend = plot.chart()->legend();
    QVERIFY2(elidedLabels(plot, legend).isEmpty(),
             qPrintable(elidedLabels(plot, legend).join(QStringLiteral(" | "))));
    QStringList shownLabels;
    for (QLegendMarker* marker : legend->markers())
      if (marker->isVisible()) shownLabels << marker->label();
    for (const QString& name : current)
      QVERIFY2(shownLabels.contains(name), qPrintable(shownLabels.join(", ")));
    // Every earlier run's whole name is in the legend's tooltip.
    for (const QString& run : runs) QVERIFY2(legend->toolTip().contains(run), qPrintable(legend->toolTip()));

    // An export has no tooltip: it names every run whole, in a column beside the plot (it read "#1 #2
    // #3 #4"), and the plot on screen keeps its row of short names below.
    QTemporaryDir dir;
    const QString svg = dir.filePath(QStringLiteral("forces.svg"));
    QVERIFY(plot.saveSvg(svg));
    QFile file(svg);
    QVERIFY(file.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(file.readAll());
    for (const QString& run : runs)
      QVERIFY2(text.contains(QStringLiteral(">%1</text>").arg(run)), qPrintable(run));
    QCOMPARE(legend->alignment(), Qt::Alignment(Qt::AlignBottom));
    QVERIFY(elidedLabels(plot, legend).isEmpty());
    QVERIFY(!legend->markers().isEmpty());
    for (QLegendMarker* marker : legend->markers())
      if (marker->isVisible()) QVERIFY2(!runs.contains(marker->label()), qPrintable(marker->label()));

    // A wide plot has room for the whole names.
    plot.resize(1400, 240);
    plot.refreshNow();
    QTest::qWait(0);
    QVERIFY(elidedLabels(plot, legend).isEmpty());
    shownLabels.clear();
    for (QLegendMarker* marker : legend->markers())
      if (marker->isVisible()) shownLabels << marker->label();
    for (const QString& run : runs) QVERIFY2(shownLabels.contains(run), qPrintable(shownLabels.join(", ")));
  }
};

QTEST_MAIN(TimeSeriesPlotTest)
#include "tst_time_series_plot.moc"
