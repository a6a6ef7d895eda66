#pragma once
// A live time-series plot (Qt Charts): the current run's traces, earlier runs kept as overlaid,
// dashed traces, a linear or logarithmic y axis, rubber-band zoom (left drag), pan (middle or
// Shift+left drag), wheel zoom about the cursor, autoscale (double-click, A key, context menu), a
// hover read-out, a cursor line that follows the replay and Ctrl+click to seek the replay. Each trace keeps
// its full data; what is displayed is decimated to the plot's width (series_decimation.h), exports use the
// full data. Ticks fall on 1, 2 or 5 x 10^k (and on 0); a log axis shows at most kLogDecades decades
// below its top; the legend shortens or hides the earlier runs' entries before a current one is cut.
#include <QChartView>
#include <QLineSeries>
#include <QPointF>
#include <QString>
#include <QVector>
#include <optional>
#include <vector>

class QAbstractAxis;
class QValueAxis;

namespace rheo::ui {

class TimeSeriesPlot : public QChartView {
  Q_OBJECT

public:
  TimeSeriesPlot(const QString& title, const QString& yTitle, bool allowLog, QWidget* parent = nullptr);

  /// Creates or replaces the current run's trace `key` with its full data.
  void setTrace(const QString& key, const QString& name, const QColor& color, const QVector<QPointF>& data);
  /// Renames the current run's trace `key` (legend and read-out), keeping its data.
  void renameTrace(const QString& key, const QString& name);
  /// Appends to trace `key` (which must exist).
  void appendToTrace(const QString& key, const QVector<QPointF>& more);
  void removeTrace(const QString& key);
  /// Removes every trace of the current run (earlier runs stay).
  void clearTraces();
  QStringList traceKeys() const;
  bool hasTrace(const QString& key) const;
  /// The full data of a current trace (empty when there is none).
  QVector<QPointF> traceData(const QString& key) const;
  /// The points the chart currently displays for that trace (decimated).
  QVector<QPointF> displayedData(const QString& key) const;

  /// The current run's traces become an earlier run named runLabel (dashed, their own colour).
  void archiveTraces(const QString& runLabel);
  void clearArchive();
  int archivedRunCount() const { return archivedRuns_; }
  /// Names of the archived traces, e.g. "36 actuators: RMS error".
  QStringList archivedTraceNames() const;

  void setLogarithmic(bool on);
  bool isLogarithmic() const { return logarithmic_; }
  bool allowsLog() const { return allowLog_; }
  /// Fits both axes to the data and keeps doing so as data arrives, until the user zooms or pans.
  void autoscale();
  bool isAutoscaling() const { return autoscale_; }
  /// x range currently shown (s).
  QPair<double, double> xRange() const;

  /// The replay cursor at time t (s); nullopt hides it.
  void setCursorTime(std::optional<double> t);
  std::optional<double> cursorTime() const { return cursorTime_; }
  /// What the hover read-out shows for x = t (s), e.g. "t = 1.200 s   RMS error = 2.1e-03": every trace,
  /// earlier runs' too, whose data cover t (no farther than about a sample period from a sample).
  QString readoutAt(double t) const;
  /// The time (s) under the mouse while the read-out box and its dashed line are shown.
  std::optional<double> hoverTime() const { return hoverTime_; }

  /// The lowest a log axis goes, relative to the top of its data: below that the RMS error is rounding
  /// (the default run's reaches 1e-34 m), and 32 decades leave no room for a label.
  static constexpr double kLogDecades = 12.0;

  bool savePng(const QString& path, double scale = 2.0);
  bool saveSvg(const QString& path);
  bool savePdf(const QString& path);

  /// Redraws the decimated series now (normally coalesced to one redraw per event-loop turn).
  void refreshNow();

signals:
  void hoverReadoutChanged(const QString& text);
  /// Ctrl+click in the plot area at time t (s): the window seeks the replay there.
  void timeClicked(double t);
  void exportRequested(rheo::ui::TimeSeriesPlot* plot);
  void logarithmicChanged(bool on);

protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void leaveEvent(QEvent* event) override;
  void hideEvent(QHideEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void drawForeground(QPainter* painter, const QRectF& rect) override;

private:
  struct Trace {
    QString key;
    QString name;
    QLineSeries* series = nullptr;
    QVector<QPointF> data;  // full resolution
    bool archived = false;
    QString run;  // the earlier run's label ("#1 36 act. ellipse"); empty for the current run
    // What the displayed series was made from; an unchanged key skips the decimation.
    struct Key {
      qsizetype size = -1;
      double x0 = 0.0, x1 = 0.0, floor = 0.0;
      int buckets = 0;
      bool full = false, log = false;
      bool operator==(const Key&) const = default;
    } shown;
  };
  Trace* find(const QString& key);
  const Trace* find(const QString& key) const;
  void scheduleRefresh();
  void refreshSeries(Trace& trace, bool fullResolution);
  QVector<QPointF> forDisplay(const QVector<QPointF>& data) const;
  void applyAutoscale();
  double logFloor() const;
  /// The axes' tick spacing and label format for their range and the plot's size.
  void keepTicksNice(QValueAxis* axis, double pixelsPerTick);
  void updateValueTicks(QValueAxis* axis, double pixelsPerTick);
  void updateLogTicks();
  /// Shortens, then hides the earlier runs' legend entries when the legend cannot hold them whole;
  /// for an export, moves them whole into a column beside the plot instead.
  void fitLegend(bool exporting = false);
  /// Hides the read-out box: the mouse is gone (left, a menu or dialog took it, the plot hid).
  void clearHover();
  QStringList readoutParts(double t) const;
  template <class Paint>
  bool renderWith(Paint&& paint);

  QString yTitle_;
  bool allowLog_ = false;
  bool logarithmic_ = false;
  bool autoscale_ = true;
  bool refreshPending_ = false;
  bool fullResolution_ = false;
  std::vector<Trace> traces_;
  int archivedRuns_ = 0;
  QValueAxis* xAxis_ = nullptr;
  QAbstractAxis* yAxis_ = nullptr;
  QLineSeries* anchor_ = nullptr;  // empty, hidden: maps values to positions with no trace shown
  std::optional<double> cursorTime_;
  std::optional<double> hoverTime_;
  bool panning_ = false;
  QPointF lastPanPos_;
};

}  // namespace rheo::ui
