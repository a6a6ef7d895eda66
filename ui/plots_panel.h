#pragma once
// The live plots of a run, fed from the controller's recording mirror: RMS shape error (Figs. 9-10,
// linear or log), forces at the picked contacts (Figs. 12-13; for a pick-and-place run each picked
// finger's normal and tangential force) and the area dissimilarity (Fig. 11).
// Starting a new run moves the previous one into the plots as an earlier run, so runs with 12, 18,
// 24 and 36 actuators can be compared in one picture.
#include "core/recording.h"
#include "core/simulation.h"
#include "ui/run_series.h"

#include <QColor>
#include <QWidget>
#include <map>
#include <optional>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;

namespace rheo::ui {

class TimeSeriesPlot;

class PlotsPanel : public QWidget {
  Q_OBJECT

public:
  explicit PlotsPanel(QWidget* parent = nullptr);

  TimeSeriesPlot* rmsPlot() const { return rms_; }
  TimeSeriesPlot* forcesPlot() const { return forces_; }
  TimeSeriesPlot* areaPlot() const { return area_; }

  /// A new run begins: the previous run's traces (if any data) become the earlier run
  /// `previousLabel`; the picks go back to the contacts nearest 0, 50 and 90 degrees.
  /// currentLabel names the new run's RMS and area traces in the legends.
  /// Returns whether the previous run was kept (it had data).
  bool startRun(const std::vector<Contact>& contacts, const QString& previousLabel,
                const QString& currentLabel = {});
  /// Appends whatever samples arrived since the last call (samples is the full recording so far).
  void update(const std::vector<Sample>& samples);

  const std::vector<int>& pickedContacts() const { return picked_; }
  /// Contact -> colour of its force trace, for the scene's highlight.
  std::map<int, QColor> pickedColors() const;
  void togglePick(int contact, const std::vector<Sample>& samples);
  void setForceComponent(ForceComponent component, const std::vector<Sample>& samples);
  void setCursorTime(std::optional<double> t);
  void clearEarlierRuns();
  void setRmsLogarithmic(bool on);

signals:
  void pickedContactsChanged();
  void exportPlotRequested(rheo::ui::TimeSeriesPlot* plot);

private:
  void rebuildForces(const std::vector<Sample>& samples);
  QString contactName(int c) const;
  QColor pickColor(int order) const;

  TimeSeriesPlot* rms_ = nullptr;
  TimeSeriesPlot* forces_ = nullptr;
  TimeSeriesPlot* area_ = nullptr;
  QCheckBox* logBox_ = nullptr;
  QComboBox* componentBox_ = nullptr;
  QString rmsName_;
  QString areaName_;
  std::vector<Contact> contacts_;
  std::vector<int> picked_;
  ForceComponent component_ = ForceComponent::Magnitude;
  bool fingerForces_ = false;  // the samples carry fingertips: plot their normal and tangential forces
  std::size_t shownSamples_ = 0;
  const std::vector<Sample>* lastSamples_ = nullptr;
};

}  // namespace rheo::ui
