#pragma once
// The application window: the scene in the centre with the replay bar under it, the editors
// (desired shape, initial shape, actuators, parameters) docked left, the live plots docked right,
// run controls in the tool bar. It owns the document and the run, and wires them: every editor
// emits an edit -> the document pushes an undoable command -> scenarioChanged -> the editors, the
// scene and a fresh run (the previous one is kept in the plots) follow.
#include "core/scenario.h"

#include <QMainWindow>
#include <QPointer>
#include <QStringList>
#include <functional>
#include <memory>
#include <optional>

class QMenu;
class QMessageBox;
class QTabWidget;
class QLabel;

namespace rheo::ui {

class ActuatorPanel;
class Autosave;
struct RecordedRun;
struct RecoveredWork;
struct RecoveryContent;
class ParametersPanel;
class PlotsPanel;
class ReplayBar;
class RunControls;
class ScenarioDocument;
class SceneView;
class ShapeEditor;
class SimulationController;
class TimeSeriesPlot;

/// The answer to "unsaved work from a session that crashed was found".
enum class RecoveryChoice { Restore, Discard, Later };
/// What the question shows: the text of the box, and the work (nullptr when the entry is unreadable,
/// which can only be discarded or left).
struct RecoveryOffer {
  QString text;
  const RecoveredWork* work = nullptr;
};

class MainWindow : public QMainWindow {
  Q_OBJECT

public:
  /// How the status bar begins when the scenario cannot run (it goes once the scenario runs again).
  static QString cannotStartPrefix() { return tr("The run cannot start: "); }
  /// How the status bar and the scene begin when a run failed (diverged) on the way.
  static QString runStoppedPrefix() { return tr("Run stopped: "); }
  using RecoveryChooser = std::function<RecoveryChoice(const RecoveryOffer&)>;

  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  ScenarioDocument* document() const { return document_; }
  SimulationController* controller() const { return controller_; }
  SceneView* sceneView() const { return scene_; }
  PlotsPanel* plots() const { return plots_; }
  ShapeEditor* desiredEditor() const { return desiredEditor_; }
  ShapeEditor* initialEditor() const { return initialEditor_; }
  ActuatorPanel* actuatorPanel() const { return actuators_; }
  ParametersPanel* parametersPanel() const { return parameters_; }
  RunControls* runControls() const { return runControls_; }
  ReplayBar* replayBar() const { return replay_; }
  QTabWidget* editorTabs() const { return tabs_; }

  /// Opens a scenario file. A file that cannot be read or parsed shows the ScenarioError message
  /// (which names the field) and leaves the current scenario as it was. askToSave: prompt first
  /// when the current one has unsaved changes.
  bool openFile(const QString& path, bool askToSave = true);
  /// Opens a bundled example as a new, untitled document.
  bool openExample(const QString& path);
  /// Saves the scenario to path atomically; false (and an error shown) on failure. A scenario the file
  /// format refuses (checkScenario) is saved only when the user confirms it.
  bool saveTo(const QString& path);
  void newDocument();
  /// Starts the window on the bundled default scenario (a default-constructed one if missing).
  void openDefaultScenario();

  /// The last error shown to the user (empty if none) and the box it is shown in.
  QString lastError() const { return lastError_; }
  QMessageBox* errorBox() const;
  /// Without interaction (headless export): errors go to stderr, no dialogs or prompts, no autosave.
  void setInteractive(bool on);

  /// Crash recovery. Autosave writes the unsaved work (scenario, recorded run) at an interval into
  /// this window's recovery entry and removes it when the window closes (ui/autosave.h).
  Autosave* autosave() const { return autosave_; }
  /// At start: offers each entry left by a session that did not exit normally (its lock is free),
  /// newest first, with a Restore / Discard / Later question. True when one was restored.
  bool offerRecovery();
  /// Replaces the question box (tests). The default shows a QMessageBox.
  void setRecoveryChooser(RecoveryChooser chooser) { recoveryChooser_ = std::move(chooser); }
  /// Loads recovered work: the scenario as a modified document that keeps its original file, and
  /// its recorded run as a finished run in the plots, replay bar and exports.
  void restoreRecoveredWork(const RecoveredWork& work);
  /// The unsaved work now (nullopt when there is none): what autosave writes.
  std::optional<RecoveryContent> unsavedWork() const;

  /// Writes the run's CSV files (rheo::writeRunOutputs) into dir; the error text or empty.
  QString exportRunData(const QString& dir);
  /// Writes window.png, scene.png/.svg, rms/forces/area .png/.svg/.pdf and the CSV files into dir.
  /// Returns the errors (empty when everything was written).
  QStringList exportAll(const QString& dir);
  /// The files exportAll writes, besides the CSV files of writeRunOutputs.
  static QStringList exportedPictureNames();

  void restoreSettings();
  void saveSettings() const;

protected:
  void closeEvent(QCloseEvent* event) override;

private:
  void buildActions();
  void buildMenus();
  void wire();
  void onScenarioChanged();
  void refreshEditors();
  void rebuildSceneContent();
  void onRunLoaded();
  void onProgress();
  void onStateChanged();
  void showState();
  void showFrame(int index);
  void refreshRecentMenu();
  void refreshExamplesMenu();
  void updateTitle();
  void updatePreviewStatus();
  bool maybeSave();
  bool save();
  bool saveAs();
  void openDialog();
  void exportSceneDialog();
  void exportPlotDialog(TimeSeriesPlot* plot, const QString& baseName);
  void exportDataDialog();
  void exportAllDialog();
  void showError(const QString& title, const QString& text);
  QString runLabel() const;
  QString exportFolder() const;
  RecoveryChoice askAboutRecovery(const RecoveryOffer& offer);
  /// Identifies the run's data now (generation and how much is recorded).
  quint64 runRevision() const;
  void rememberExportFolder(const QString& dir) const;

  ScenarioDocument* document_ = nullptr;
  SimulationController* controller_ = nullptr;
  SceneView* scene_ = nullptr;
  ReplayBar* replay_ = nullptr;
  PlotsPanel* plots_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  ShapeEditor* desiredEditor_ = nullptr;
  ShapeEditor* initialEditor_ = nullptr;
  ActuatorPanel* actuators_ = nullptr;
  ParametersPanel* parameters_ = nullptr;
  RunControls* runControls_ = nullptr;
  QLabel* previewStatus_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  QMenu* examplesMenu_ = nullptr;
  QMenu* viewMenu_ = nullptr;
  QPointer<QMessageBox> errorBox_;
  QString lastError_;
  QString currentRunLabel_;
  int runCounter_ = 0;
  bool interactive_ = true;
  bool exampleDocument_ = false;
  Autosave* autosave_ = nullptr;
  RecoveryChooser recoveryChooser_;
  std::optional<quint64> exportedRunRevision_;          // the run as last exported: it is saved
  mutable std::shared_ptr<const RecordedRun> runCopy_;  // autosave's copy of the recording, per revision
  mutable quint64 runCopyRevision_ = 0;
};

}  // namespace rheo::ui
