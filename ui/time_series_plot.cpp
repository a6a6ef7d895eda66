#include "ui/time_series_plot.h"

#include "ui/series_decimation.h"

#include <QApplication>
#include <QContextMenuEvent>
#include <QGraphicsLayout>
#include <QGuiApplication>
#include <QLegend>
#include <QLegendMarker>
#include <QLogValueAxis>
#include <QMenu>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSaveFile>
#include <QSvgGenerator>
#include <QTimer>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>

namespace rheo::ui {

namespace {
// Earlier runs get these colours in turn (Tableau 10 without the current run's blue).
const QColor kRunPalette[] = {QColor(255, 127, 14), QColor(44, 160, 44),   QColor(148, 103, 189),
                              QColor(140, 86, 75),  QColor(227, 119, 194), QColor(127, 127, 127),
                              QColor(188, 189, 34), QColor(23, 190, 207)};
constexpr int kMaxArchivedRuns = 8;

// Tick spacing: at least this many pixels between two labels, so that they never overlap or elide.
constexpr double kPixelsPerXTick = 80.0;
constexpr double kPixelsPerYTick = 28.0;

// The smallest 1, 2 or 5 x 10^k that divides span into at most maxIntervals steps.
double niceStep(double span, double maxIntervals) {
  const double raw = span / std::max(1.0, maxIntervals);
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double mantissa : {1.0, 2.0, 5.0})
    if (mantissa * decade >= raw * (1.0 - 1e-9)) return mantissa * decade;
  return 10.0 * decade;
}

// A printf format that shows multiples of step up to largest (both > 0) with every digit that differs
// between two ticks and no more: "%.2g" for 0, 10, ..., 60; "%.6g" for 12.3452 in steps of 1e-4;
// "%.1g" for 2e-05 in steps of 1e-5.
QString tickLabelFormat(double step, double largest) {
  const int stepExponent = static_cast<int>(std::floor(std::log10(step)));
  const int largestExponent = static_cast<int>(std::floor(std::log10(std::max(largest, step))));
  int digits = std::max(1, largestExponent - stepExponent + 1);
  // "%g" writes 50 as 5e+01 with one digit: whole numbers up to 1e6 get all theirs.
  if (largestExponent >= 0 && largestExponent < 6) digits = std::max(digits, largestExponent + 1);
  return QStringLiteral("%.%1g").arg(std::min(digits, 12));
}

QString formatValue(double v) {
  if (v == 0.0) return QStringLiteral("0");
  const double a = std::abs(v);
  if (a >= 1e-2 && a < 1e4) return QString::number(v, 'g', 4);
  return QString::number(v, 'e', 3);
}
}  // namespace

TimeSeriesPlot::TimeSeriesPlot(const QString& title, const QString& yTitle, bool allowLog, QWidget* parent)
    : QChartView(new QChart, parent), yTitle_(yTitle), allowLog_(allowLog) {
  setRenderHint(QPainter::Antialiasing, true);
  setRubberBand(QChartView::RectangleRubberBand);
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(280, 180);
  chart()->setTitle(title);
  chart()->legend()->setAlignment(Qt::AlignBottom);
  QFont legendFont = chart()->legend()->font();
  legendFont.setPointSizeF(legendFont.pointSizeF() * 0.85);
  chart()->legend()->setFont(legendFont);
  chart()->setMargins(QMargins(4, 4, 4, 4));
  chart()->setAnimationOptions(QChart::NoAnimation);

  xAxis_ = new QValueAxis;
  xAxis_->setTitleText(tr("time (s)"));
  chart()->addAxis(xAxis_, Qt::AlignBottom);
  keepTicksNice(xAxis_, kPixelsPerXTick);
  auto* y = new QValueAxis;
  y->setTitleText(yTitle_);
  yAxis_ = y;
  chart()->addAxis(yAxis_, Qt::AlignLeft);
  keepTicksNice(y, kPixelsPerYTick);

  anchor_ = new QLineSeries;
  anchor_->setName(QStringLiteral("_anchor"));
  chart()->addSeries(anchor_);
  anchor_->attachAxis(xAxis_);
  anchor_->attachAxis(yAxis_);
  for (QLegendMarker* marker : chart()->legend()->markers(anchor_)) marker->setVisible(false);
  xAxis_->setRange(0.0, 1.0);
  y->setRange(0.0, 1.0);
}

TimeSeriesPlot::Trace* TimeSeriesPlot::find(const QString& key) {
  for (Trace& t : traces_)
    if (!t.archived && t.key == key) return &t;
  return nullptr;
}

const TimeSeriesPlot::Trace* TimeSeriesPlot::find(const QString& key) const {
  for (const Trace& t : traces_)
    if (!t.archived && t.key == key) return &t;
  return nullptr;
}

void TimeSeriesPlot::setTrace(const QString& key, const QString& name, const QColor& color,
                              const QVector<QPointF>& data) {
  Trace* trace = find(key);
  if (!trace) {
    Trace t;
    t.key = key;
    t.series = new QLineSeries;
    chart()->addSeries(t.series);
    t.series->attachAxis(xAxis_);
    t.series->attachAxis(yAxis_);
    traces_.push_back(t);
    trace = &traces_.back();
  }
  trace->name = name;
  trace->series->setName(name);
  QPen pen(color, 1.8);
  pen.setCosmetic(true);
  trace->series->setPen(pen);
  trace->data = data;
  scheduleRefresh();
}

void TimeSeriesPlot::renameTrace(const QString& key, const QString& name) {
  if (Trace* trace = find(key)) {
    trace->name = name;
    trace->series->setName(name);
    scheduleRefresh();
  }
}

void TimeSeriesPlot::appendToTrace(const QString& key, const QVector<QPointF>& more) {
  if (Trace* trace = find(key); trace && !more.isEmpty()) {
    trace->data += more;
    scheduleRefresh();
  }
}

void TimeSeriesPlot::removeTrace(const QString& key) {
  for (auto it = traces_.begin(); it != traces_.end(); ++it) {
    if (!it->archived && it->key == key) {
      chart()->removeSeries(it->series);
      delete it->series;
      traces_.erase(it);
      scheduleRefresh();
      return;
    }
  }
}

void TimeSeriesPlot::clearTraces() {
  for (auto it = traces_.begin(); it != traces_.end();) {
    if (it->archived) {
      ++it;
      continue;
    }
    chart()->removeSeries(it->series);
    delete it->series;
    it = traces_.erase(it);
  }
  scheduleRefresh();
}

QStringList TimeSeriesPlot::traceKeys() const {
  QStringList keys;
  for (const Trace& t : traces_)
    if (!t.archived) keys << t.key;
  return keys;
}

bool TimeSeriesPlot::hasTrace(const QString& key) const { return find(key) != nullptr; }

QVector<QPointF> TimeSeriesPlot::traceData(const QString& key) const {
  const Trace* t = find(key);
  return t ? t->data : QVector<QPointF>{};
}

QVector<QPointF> TimeSeriesPlot::displayedData(const QString& key) const {
  const Trace* t = find(key);
  return t ? t->series->points() : QVector<QPointF>{};
}

void TimeSeriesPlot::archiveTraces(const QString& runLabel) {
  int kept = 0;
  const QColor color = kRunPalette[archivedRuns_ % static_cast<int>(std::size(kRunPalette))];
  for (Trace& t : traces_) {
    if (t.archived || t.data.isEmpty()) continue;
    t.archived = true;
    t.run = runLabel;
    t.name = runLabel + QStringLiteral(": ") + t.name;
    t.series->setName(t.name);
    // Several traces of one run (forces at several contacts): one colour, lighter for each further
    // trace, and one legend entry for the run, so the legend stays readable with many runs.
    const QColor c = kept == 0 ? color : color.lighter(100 + 20 * kept);
    QPen pen(c, 1.4, Qt::DashLine);
    pen.setCosmetic(true);
    t.series->setPen(pen);
    for (QLegendMarker* marker : chart()->legend()->markers(t.series)) {
      marker->setVisible(kept == 0);
      marker->setLabel(runLabel);
    }
    ++kept;
  }
  // Traces of the current run with no data are dropped; they would only clutter the legend.
  clearTraces();
  if (kept == 0) return;
  ++archivedRuns_;
  // Keep the newest kMaxArchivedRuns runs: drop the oldest archived series beyond that.
  QStringList labels;
  for (const Trace& t : traces_)
    if (t.archived && !labels.contains(t.run)) labels << t.run;
  while (labels.size() > kMaxArchivedRuns) {
    const QString oldest = labels.takeFirst();
    for (auto it = traces_.begin(); it != traces_.end();) {
      if (it->archived && it->run == oldest) {
        chart()->removeSeries(it->series);
        delete it->series;
        it = traces_.erase(it);
      } else {
        ++it;
      }
    }
  }
  scheduleRefresh();
}

void TimeSeriesPlot::clearArchive() {
  for (auto it = traces_.begin(); it != traces_.end();) {
    if (!it->archived) {
      ++it;
      continue;
    }
    chart()->removeSeries(it->series);
    delete it->series;
    it = traces_.erase(it);
  }
  archivedRuns_ = 0;
  scheduleRefresh();
}

QStringList TimeSeriesPlot::archivedTraceNames() const {
  QStringList names;
  for (const Trace& t : traces_)
    if (t.archived) names << t.name;
  return names;
}

void TimeSeriesPlot::setLogarithmic(bool on) {
  on = on && allowLog_;
  if (on == logarithmic_) return;
  logarithmic_ = on;
  QAbstractAxis* old = yAxis_;
  if (on) {
    auto* axis = new QLogValueAxis;
    axis->setBase(10.0);
    axis->setLabelFormat(QStringLiteral("%.0e"));
    axis->setMinorTickCount(0);
    yAxis_ = axis;
    connect(axis, &QLogValueAxis::rangeChanged, this, [this] { updateLogTicks(); });
  } else {
    auto* axis = new QValueAxis;
    yAxis_ = axis;
    keepTicksNice(axis, kPixelsPerYTick);
  }
  yAxis_->setTitleText(yTitle_);
  chart()->addAxis(yAxis_, Qt::AlignLeft);
  anchor_->detachAxis(old);
  anchor_->attachAxis(yAxis_);
  for (Trace& t : traces_) {
    t.series->detachAxis(old);
    t.series->attachAxis(yAxis_);
  }
  chart()->removeAxis(old);
  delete old;
  autoscale_ = true;
  refreshNow();
  emit logarithmicChanged(on);
}

double TimeSeriesPlot::logFloor() const {
  // Non-positive values cannot be drawn on a log axis: show them at the bottom of the autoscaled axis
  // (a converged RMS error of exactly 0 then sits at the bottom, visibly). That is the decade below the
  // smallest positive value, but no more than kLogDecades below the largest's decade.
  double smallest = std::numeric_limits<double>::infinity();
  double largest = 0.0;
  for (const Trace& t : traces_)
    for (const QPointF& p : t.data)
      if (p.y() > 0.0 && std::isfinite(p.y()))
        smallest = std::min(smallest, p.y()), largest = std::max(largest, p.y());
  if (!std::isfinite(smallest)) return 1e-12;
  const double top = std::pow(10.0, std::ceil(std::log10(largest)));
  return std::max(std::pow(10.0, std::floor(std::log10(smallest))), top * std::pow(10.0, -kLogDecades));
}

QVector<QPointF> TimeSeriesPlot::forDisplay(const QVector<QPointF>& data) const {
  QVector<QPointF> shown;
  if (fullResolution_) {
    shown = data;
  } else {
    const auto range = xRange();
    const int buckets = std::max(50, static_cast<int>(chart()->plotArea().width()));
    shown = decimateMinMax(data, range.first, range.second, buckets);
  }
  if (logarithmic_) {
    const double floor = logFloor();
    for (QPointF& p : shown)
      if (!(p.y() > 0.0)) p.setY(floor);
  }
  for (QPointF& p : shown)
    if (!std::isfinite(p.y())) p.setY(0.0);
  return shown;
}

void TimeSeriesPlot::refreshSeries(Trace& trace, bool fullResolution) {
  const auto range = xRange();
  Trace::Key key;
  key.size = trace.data.size();
  key.x0 = range.first;
  key.x1 = range.second;
  key.buckets = static_cast<int>(chart()->plotArea().width());
  key.full = fullResolution;
  key.log = logarithmic_;
  key.floor = logarithmic_ ? logFloor() : 0.0;
  // Earlier runs do not change while a run is live: only redraw what did.
  if (key == trace.shown) return;
  const bool saved = fullResolution_;
  fullResolution_ = fullResolution;
  trace.series->replace(forDisplay(trace.data));
  fullResolution_ = saved;
  trace.shown = key;
}

void TimeSeriesPlot::scheduleRefresh() {
  if (refreshPending_) return;
  refreshPending_ = true;
  QTimer::singleShot(0, this, [this] {
    if (refreshPending_) refreshNow();
  });
}

void TimeSeriesPlot::refreshNow() {
  refreshPending_ = false;
  if (autoscale_) applyAutoscale();
  for (Trace& t : traces_) refreshSeries(t, fullResolution_);
  fitLegend();
  viewport()->update();
}

void TimeSeriesPlot::applyAutoscale() {
  double xMax = 0.0;
  double yMin = std::numeric_limits<double>::infinity();
  double yMax = -std::numeric_limits<double>::infinity();
  for (const Trace& t : traces_) {
    for (const QPointF& p : t.data) {
      if (!std::isfinite(p.y())) continue;
      xMax = std::max(xMax, p.x());
      if (logarithmic_ && !(p.y() > 0.0)) continue;
      yMin = std::min(yMin, p.y());
      yMax = std::max(yMax, p.y());
    }
  }
  if (!(xMax > 0.0)) xMax = 1.0;
  xAxis_->setRange(0.0, xMax);
  if (logarithmic_) {
    double lo = 1e-6, hi = 1.0;
    if (std::isfinite(yMin)) {
      lo = logFloor();
      hi = std::pow(10.0, std::ceil(std::log10(yMax)));
    }
    if (hi <= lo) hi = lo * 10.0;
    static_cast<QLogValueAxis*>(yAxis_)->setRange(lo, hi);
  } else {
    if (!std::isfinite(yMin)) yMin = 0.0, yMax = 1.0;
    // Plots of magnitudes start at zero, which is how the paper draws them.
    if (yMin > 0.0) yMin = 0.0;
    double pad = 0.05 * (yMax - yMin);
    if (!(pad > 0.0)) pad = std::max(std::abs(yMax) * 0.1, 1e-12);
    static_cast<QValueAxis*>(yAxis_)->setRange(yMin < 0.0 ? yMin - pad : yMin, yMax + pad);
  }
}

void TimeSeriesPlot::keepTicksNice(QValueAxis* axis, double pixelsPerTick) {
  // On minChanged and maxChanged, not rangeChanged: Qt lays the ticks out between the two, and an
  // interval left from a range 1e12 times smaller (all forces 0 at t = 0, then a series attached with
  // the default range) makes 1e12 ticks. Each end is the new one when its signal comes.
  const auto update = [this, axis, pixelsPerTick] { updateValueTicks(axis, pixelsPerTick); };
  connect(axis, &QValueAxis::minChanged, this, update);
  connect(axis, &QValueAxis::maxChanged, this, update);
}

void TimeSeriesPlot::updateValueTicks(QValueAxis* axis, double pixelsPerTick) {
  const double span = axis->max() - axis->min();
  if (!(span > 0.0) || !std::isfinite(span)) return;
  const bool horizontal = axis->orientation() == Qt::Horizontal;
  double pixels = horizontal ? chart()->plotArea().width() : chart()->plotArea().height();
  if (!(pixels > 0.0)) pixels = horizontal ? 400.0 : 200.0;  // before the first layout
  const double step = niceStep(span, pixels / pixelsPerTick);
  // Ticks at multiples of step counted from 0, so 0 is one of them whenever it is in range.
  axis->setTickType(QValueAxis::TicksDynamic);
  axis->setTickAnchor(0.0);
  axis->setTickInterval(step);
  axis->setLabelFormat(tickLabelFormat(step, std::max(std::abs(axis->min()), std::abs(axis->max()))));
}

void TimeSeriesPlot::updateLogTicks() {
  auto* axis = qobject_cast<QLogValueAxis*>(yAxis_);
  if (!axis || !(axis->min() > 0.0) || !(axis->max() > axis->min())) return;
  // A label at every decade only while they fit: otherwise every 2nd, 3rd, ... decade, which is a
  // QLogValueAxis with base 100, 1000, ... (it ticks at the base's integer powers).
  const double decades = std::log10(axis->max() / axis->min());
  double pixels = chart()->plotArea().height();
  if (!(pixels > 0.0)) pixels = 200.0;
  const double maxIntervals = std::max(1.0, pixels / kPixelsPerYTick);
  int decadesPerTick = 1;
  for (const int d : {1, 2, 3, 4, 5, 6, 10, 20, 50, 100}) {
    decadesPerTick = d;
    if (decades / d <= maxIntervals) break;
  }
  const double base = std::pow(10.0, decadesPerTick);
  if (axis->base() != base) axis->setBase(base);
  // The 2..9 lines in a decade only where they stay a few pixels apart.
  const int minor = decadesPerTick == 1 && pixels / std::max(decades, 1.0) >= 60.0 ? 8 : 0;
  if (axis->minorTickCount() != minor) axis->setMinorTickCount(minor);
}

void TimeSeriesPlot::fitLegend(bool exporting) {
  QLegend* legend = chart()->legend();
  const QFontMetricsF metrics(legend->font());
  // What Qt's legend gives an entry: the coloured square, spacing and margins round the label.
  const auto entryWidth = [&](const QString& label) {
    return metrics.horizontalAdvance(label) + 2.5 * metrics.height() + 8.0;
  };
  double current = 0.0;
  struct Run {
    QLegendMarker* marker;
    QString full, brief;
  };
  std::vector<Run> runs;
  QStringList tip;
  for (const Trace& t : traces_) {
    if (!t.archived) {
      current += entryWidth(t.name);
      tip << t.name;
      continue;
    }
    const auto markers = legend->markers(t.series);
    if (markers.isEmpty() ||
        std::any_of(runs.begin(), runs.end(), [&](const Run& r) { return r.full == t.run; }))
      continue;
    runs.push_back({markers.first(), t.run, t.run.section(QLatin1Char(' '), 0, 0)});
    tip << tr("%1 (dashed)").arg(t.run);
  }
  const double available = chart()->size().width() - 16.0;  // the chart's and legend's margins
  double full = current, brief = current;
  for (const Run& r : runs) full += entryWidth(r.full), brief += entryWidth(r.brief);
  // An exported plot has no tooltip to name the runs: when the names do not fit in one row below the
  // plot, they go in a column to its right, whole (a comparison of four runs read "#1 #2 #3").
  const bool column = exporting && full > available;
  legend->setAlignment(column ? Qt::AlignRight : Qt::AlignBottom);
  for (const Run& r : runs) {
    r.marker->setLabel(column || full <= available ? r.full : r.brief);
    r.marker->setVisible(column || brief <= available);
  }
  // Shown over the legend: every entry's whole name, also when the legend had to shorten them.
  legend->setToolTip(runs.empty() ? QString() : tip.join(QLatin1Char('\n')));
}

void TimeSeriesPlot::autoscale() {
  autoscale_ = true;
  refreshNow();
}

QPair<double, double> TimeSeriesPlot::xRange() const { return {xAxis_->min(), xAxis_->max()}; }

void TimeSeriesPlot::setCursorTime(std::optional<double> t) {
  cursorTime_ = t;
  viewport()->update();
}

QStringList TimeSeriesPlot::readoutParts(double t) const {
  QStringList parts;
  parts << QStringLiteral("t = %1 s").arg(t, 0, 'f', 3);
  // A trace has a value at t when its nearest sample is at most a sample period away, or, for a trace
  // of one sample, a few pixels: a run reset to t = 0 has no value at 30 s.
  const double plotWidth = chart()->plotArea().width();
  const double pixel = plotWidth > 0.0 ? (xAxis_->max() - xAxis_->min()) / plotWidth : 0.0;
  // The current run first: the box may have room for only a few lines.
  std::vector<const Trace*> order;
  for (const Trace& trace : traces_)
    if (!trace.archived) order.push_back(&trace);
  for (const Trace& trace : traces_)
    if (trace.archived) order.push_back(&trace);
  for (const Trace* shown : order) {
    const Trace& trace = *shown;
    if (trace.data.isEmpty()) continue;
    auto it = std::lower_bound(trace.data.begin(), trace.data.end(), t,
                               [](const QPointF& p, double x) { return p.x() < x; });
    if (it == trace.data.end()) --it;
    if (it != trace.data.begin() && std::abs((it - 1)->x() - t) < std::abs(it->x() - t)) --it;
    const double period = trace.data.size() > 1 ? (trace.data.back().x() - trace.data.front().x()) /
                                                      double(trace.data.size() - 1)
                                                : 0.0;
    if (std::abs(it->x() - t) > std::max(period, 3.0 * pixel)) continue;
    parts << QStringLiteral("%1 = %2").arg(trace.name, formatValue(it->y()));
  }
  return parts;
}

QString TimeSeriesPlot::readoutAt(double t) const { return readoutParts(t).join(QStringLiteral("   ")); }

void TimeSeriesPlot::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::MiddleButton ||
      (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier))) {
    panning_ = true;
    lastPanPos_ = event->position();
    setCursor(Qt::ClosedHandCursor);
    event->accept();
    return;
  }
  if (event->button() == Qt::RightButton) {
    event->accept();  // the context menu, not QChartView's zoom-out
    return;
  }
  if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ControlModifier)) {
    const QPointF at = chart()->mapFromScene(mapToScene(event->position().toPoint()));
    if (chart()->plotArea().contains(at)) emit timeClicked(chart()->mapToValue(at, anchor_).x());
    event->accept();
    return;
  }
  QChartView::mousePressEvent(event);
}

void TimeSeriesPlot::mouseMoveEvent(QMouseEvent* event) {
  if (panning_) {
    const QPointF delta = event->position() - lastPanPos_;
    lastPanPos_ = event->position();
    chart()->scroll(-delta.x(), delta.y());
    autoscale_ = false;
    scheduleRefresh();
    event->accept();
    return;
  }
  const QPointF chartPos = chart()->mapFromScene(mapToScene(event->position().toPoint()));
  if (chart()->plotArea().contains(chartPos)) {
    hoverTime_ = chart()->mapToValue(chartPos, anchor_).x();
    emit hoverReadoutChanged(readoutAt(*hoverTime_));
    viewport()->update();
  } else {
    clearHover();
  }
  QChartView::mouseMoveEvent(event);
}

void TimeSeriesPlot::mouseReleaseEvent(QMouseEvent* event) {
  if (panning_) {
    panning_ = false;
    unsetCursor();
    event->accept();
    return;
  }
  if (event->button() == Qt::RightButton || (event->modifiers() & Qt::ControlModifier)) {
    event->accept();
    return;
  }
  const bool wasRubberBand = event->button() == Qt::LeftButton;
  QChartView::mouseReleaseEvent(event);
  if (wasRubberBand) {
    // A rubber-band zoom changes the axes: the user now owns the view.
    autoscale_ = false;
    scheduleRefresh();
  }
}

void TimeSeriesPlot::mouseDoubleClickEvent(QMouseEvent* event) {
  autoscale();
  event->accept();
}

void TimeSeriesPlot::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps == 0.0) return;
  const double factor = std::pow(1.2, steps);
  const QRectF area = chart()->plotArea();
  const QPointF at = chart()->mapFromScene(mapToScene(event->position().toPoint()));
  const QPointF c = area.contains(at) ? at : area.center();
  const QRectF zoomed(c + (area.topLeft() - c) / factor, c + (area.bottomRight() - c) / factor);
  chart()->zoomIn(zoomed);
  autoscale_ = false;
  scheduleRefresh();
  event->accept();
}

void TimeSeriesPlot::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_A: autoscale(); break;
    case Qt::Key_L:
      if (allowLog_) setLogarithmic(!logarithmic_);
      break;
    case Qt::Key_Plus: chart()->zoom(1.25), autoscale_ = false, scheduleRefresh(); break;
    case Qt::Key_Minus: chart()->zoom(0.8), autoscale_ = false, scheduleRefresh(); break;
    default: QChartView::keyPressEvent(event); return;
  }
  event->accept();
}

void TimeSeriesPlot::clearHover() {
  if (!hoverTime_) return;
  hoverTime_.reset();
  viewport()->update();
  emit hoverReadoutChanged(QString());
}

void TimeSeriesPlot::leaveEvent(QEvent* event) {
  clearHover();
  QChartView::leaveEvent(event);
}

void TimeSeriesPlot::hideEvent(QHideEvent* event) {
  // No signal: a plot hides as its window is destroyed, when the status bar that shows the read-out
  // may be gone (its message times out by itself).
  hoverTime_.reset();
  QChartView::hideEvent(event);
}

void TimeSeriesPlot::contextMenuEvent(QContextMenuEvent* event) {
  // The menu, and the export dialog it may open, take the mouse: no leave event reaches the plot, and
  // the read-out would stay, covering the traces. The next mouse move over the plot brings it back.
  clearHover();
  QMenu menu(this);
  menu.addAction(tr("Autoscale"), this, [this] { autoscale(); });
  if (allowLog_) {
    QAction* log = menu.addAction(tr("Logarithmic axis"), this, [this](bool on) { setLogarithmic(on); });
    log->setCheckable(true);
    log->setChecked(logarithmic_);
  }
  QAction* clear = menu.addAction(tr("Clear earlier runs"), this, [this] { clearArchive(); });
  clear->setEnabled(archivedRuns_ > 0);
  menu.addSeparator();
  menu.addAction(tr("Export plot..."), this, [this] { emit exportRequested(this); });
  menu.exec(event->globalPos());
}

void TimeSeriesPlot::resizeEvent(QResizeEvent* event) {
  QChartView::resizeEvent(event);
  scheduleRefresh();  // the decimation and the legend follow the plot's width
  // The tick spacing follows the plot's size.
  updateValueTicks(xAxis_, kPixelsPerXTick);
  if (auto* axis = qobject_cast<QValueAxis*>(yAxis_))
    updateValueTicks(axis, kPixelsPerYTick);
  else
    updateLogTicks();
}

void TimeSeriesPlot::drawForeground(QPainter* painter, const QRectF& rect) {
  QChartView::drawForeground(painter, rect);
  const QRectF area = chart()->mapRectToScene(chart()->plotArea());
  const auto xOf = [&](double t) {
    return chart()->mapToScene(chart()->mapToPosition(QPointF(t, 1.0), anchor_)).x();
  };
  painter->save();
  if (cursorTime_) {
    const double x = xOf(*cursorTime_);
    if (x >= area.left() - 0.5 && x <= area.right() + 0.5) {
      painter->setPen(QPen(QColor(220, 0, 0), 1.5));
      painter->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
    }
  }
  if (hoverTime_) {
    const double x = xOf(*hoverTime_);
    painter->setPen(QPen(QColor(0, 0, 0, 90), 1.0, Qt::DashLine));
    painter->drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
    // One line a trace, in the top corner away from the cursor, so that it does not cover the traces
    // being read, and over at most half the plot's height: the status bar has the whole read-out.
    QStringList lines = readoutParts(*hoverTime_);
    const int fit = std::max(2, int(0.5 * area.height() / painter->fontMetrics().lineSpacing()));
    if (lines.size() > fit) {
      const qsizetype more = lines.size() - (fit - 1);
      lines.resize(fit - 1);
      lines << tr("and %1 more (in the status bar)").arg(more);
    }
    const QString text = lines.join(QLatin1Char('\n'));
    const QRectF box = painter->fontMetrics()
                           .boundingRect(QRect(0, 0, 10000, 10000), Qt::AlignLeft, text)
                           .adjusted(-4, -2, 4, 2);
    const bool right = x < area.center().x();
    const QRectF placed(right ? area.right() - 6.0 - box.width() : area.left() + 6.0, area.top() + 6.0,
                        box.width(), box.height());
    painter->setPen(Qt::NoPen);
    painter->setBrush(QColor(255, 255, 255, 220));
    painter->drawRect(placed);
    painter->setPen(Qt::black);
    painter->drawText(placed.adjusted(4, 2, -4, -2), Qt::AlignLeft | Qt::AlignTop, text);
  }
  painter->restore();
}

template <class Paint>
bool TimeSeriesPlot::renderWith(Paint&& paint) {
  // Exports draw every recorded point, not the display decimation, and no hover read-out.
  const auto hover = hoverTime_;
  hoverTime_.reset();
  fullResolution_ = true;
  for (Trace& t : traces_) refreshSeries(t, true);
  fitLegend(true);
  if (chart()->layout()) chart()->layout()->activate();  // the legend's new place before painting
  const bool ok = paint();
  fullResolution_ = false;
  hoverTime_ = hover;
  for (Trace& t : traces_) refreshSeries(t, false);
  fitLegend();
  return ok;
}

bool TimeSeriesPlot::savePng(const QString& path, double scale) {
  return renderWith([&] {
    QImage image((QSizeF(viewport()->size()) * scale).toSize(), QImage::Format_ARGB32_Premultiplied);
    image.fill(Qt::white);
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing, true);
    render(&painter, QRectF(QPointF(0, 0), QSizeF(image.size())), viewport()->rect());
    painter.end();
    QSaveFile file(path);  // atomic: the old file stays until the new one is complete
    return file.open(QIODevice::WriteOnly) && image.save(&file, "PNG") && file.commit();
  });
}

bool TimeSeriesPlot::saveSvg(const QString& path) {
  return renderWith([&] {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly)) return false;
    QSvgGenerator generator;
    generator.setOutputDevice(&file);
    generator.setSize(viewport()->size());
    generator.setViewBox(viewport()->rect());
    generator.setTitle(chart()->title());
    QPainter painter;
    if (!painter.begin(&generator)) return false;
    render(&painter, QRectF(viewport()->rect()), viewport()->rect());
    return painter.end() && file.commit();
  });
}

bool TimeSeriesPlot::savePdf(const QString& path) {
  return renderWith([&] {
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly)) return false;
    QPdfWriter writer(&file);
    writer.setPageSize(QPageSize(QSizeF(viewport()->size()) * 0.75, QPageSize::Point));  // 96 dpi px -> pt
    writer.setPageMargins(QMarginsF(0, 0, 0, 0));
    writer.setResolution(192);
    writer.setTitle(chart()->title());
    writer.setCreator(QStringLiteral("RheoShape"));
    QPainter painter;
    if (!painter.begin(&writer)) return false;
    render(&painter, QRectF(0, 0, writer.width(), writer.height()), viewport()->rect());
    return painter.end() && file.commit();
  });
}

}  // namespace rheo::ui
