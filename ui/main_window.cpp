#include "ui/main_window.h"

#include "core/output.h"
#include "rheoshape/version.h"
#include "ui/actuator_panel.h"
#include "ui/autosave.h"
#include "ui/field_undo.h"
#include "ui/parameters_panel.h"
#include "ui/plots_panel.h"
#include "ui/recent_files.h"
#include "ui/recovery_store.h"
#include "ui/replay_bar.h"
#include "ui/run_controls.h"
#include "ui/run_series.h"
#include "ui/scenario_document.h"
#include "ui/scenario_edit_command.h"
#include "ui/scenario_edits.h"
#include "ui/scenario_locator.h"
#include "ui/scene_view.h"
#include "ui/shape_editor.h"
#include "ui/shape_presets.h"
#include "ui/simulation_controller.h"
#include "ui/time_series_plot.h"
#include "ui/wheel_guard.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QEventLoop>
#include <QFileDialog>
#include <QFileInfo>
#include <QIcon>
#include <QLabel>
#include <QLocale>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSaveFile>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <QToolBar>
#include <QUndoView>
#include <QVBoxLayout>
#include <cstdio>

namespace rheo::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setObjectName(QStringLiteral("mainWindow"));
  // The title bar, the task bar and the About box show it (resources/icons, a Qt resource of ui/).
  setWindowIcon(QIcon(QStringLiteral(":/icons/rheoshape.svg")));
  document_ = new ScenarioDocument(this);
  controller_ = new SimulationController(this);

  // Centre: the scene and the replay bar.
  scene_ = new SceneView;
  scene_->setObjectName(QStringLiteral("sceneView"));
  replay_ = new ReplayBar;
  auto* centre = new QWidget(this);
  auto* centreLayout = new QVBoxLayout(centre);
  centreLayout->setContentsMargins(0, 0, 0, 0);
  centreLayout->setSpacing(0);
  centreLayout->addWidget(scene_, 1);
  centreLayout->addWidget(replay_);
  setCentralWidget(centre);

  // Left: the editors.
  desiredEditor_ = new ShapeEditor(ShapeEditor::Role::Desired);
  initialEditor_ = new ShapeEditor(ShapeEditor::Role::Initial);
  actuators_ = new ActuatorPanel;
  parameters_ = new ParametersPanel;
  tabs_ = new QTabWidget;
  tabs_->setObjectName(QStringLiteral("editorTabs"));
  const auto scrolled = [](QWidget* w) {
    auto* scroll = new QScrollArea;
    scroll->setWidget(w);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    return scroll;
  };
  tabs_->addTab(scrolled(desiredEditor_), tr("Desired"));
  tabs_->addTab(scrolled(initialEditor_), tr("Initial"));
  tabs_->addTab(scrolled(actuators_), tr("Actuators"));
  tabs_->addTab(parameters_, tr("Parameters"));
  auto* editDock = new QDockWidget(tr("Scenario"), this);
  editDock->setObjectName(QStringLiteral("scenarioDock"));
  editDock->setWidget(tabs_);
  editDock->setMinimumWidth(330);
  addDockWidget(Qt::LeftDockWidgetArea, editDock);

  // Right: the plots.
  plots_ = new PlotsPanel;
  auto* plotDock = new QDockWidget(tr("Plots"), this);
  plotDock->setObjectName(QStringLiteral("plotsDock"));
  plotDock->setWidget(plots_);
  plotDock->setMinimumWidth(520);
  addDockWidget(Qt::RightDockWidgetArea, plotDock);

  // The editing history.
  auto* historyDock = new QDockWidget(tr("History"), this);
  historyDock->setObjectName(QStringLiteral("historyDock"));
  historyDock->setWidget(new QUndoView(document_->undoStack()));
  addDockWidget(Qt::LeftDockWidgetArea, historyDock);
  historyDock->hide();

  runControls_ = new RunControls(controller_);
  previewStatus_ = new QLabel;
  previewStatus_->setObjectName(QStringLiteral("previewStatus"));
  statusBar()->addPermanentWidget(previewStatus_);

  buildActions();
  buildMenus();
  wire();
  guardWheel(this);  // every panel's fields exist by now
  connectFieldsToUndo(this, document_);
  onScenarioChanged();
  updateTitle();
  // 1600 x 1000, or 90 % of a smaller screen's free area (a 1366 x 768 laptop); restoreSettings() then
  // puts back the size of the last session.
  QSize size(1600, 1000);
  if (const QScreen* where = screen()) size = size.boundedTo(where->availableGeometry().size() * 0.9);
  resize(size);

  autosave_ = new Autosave([this] { return unsavedWork(); }, this);
  autosave_->setEnabled(true);
}

void MainWindow::setInteractive(bool on) {
  interactive_ = on;
  autosave_->setEnabled(on);
}

MainWindow::~MainWindow() {
  // The children die after this body: their last signals must not reach a half-destroyed window.
  QObject::disconnect(document_, nullptr, this, nullptr);
  QObject::disconnect(controller_, nullptr, this, nullptr);
}

QMessageBox* MainWindow::errorBox() const { return errorBox_.data(); }

void MainWindow::buildActions() {
  auto* bar = addToolBar(tr("Run"));
  bar->setObjectName(QStringLiteral("runToolBar"));
  bar->setMovable(false);
  bar->addWidget(runControls_);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&New"), QKeySequence::New, this, &MainWindow::newDocument);
  file->addAction(tr("&Open..."), QKeySequence::Open, this, &MainWindow::openDialog);
  recentMenu_ = file->addMenu(tr("Open &Recent"));
  examplesMenu_ = file->addMenu(tr("&Examples"));
  examplesMenu_->setObjectName(QStringLiteral("examplesMenu"));
  file->addSeparator();
  file->addAction(tr("&Save"), QKeySequence::Save, this, &MainWindow::save);
  // QKeySequence::SaveAs has no binding outside GNOME and KDE: give the common one everywhere.
  file->addAction(tr("Save &As..."), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S), this,
                  &MainWindow::saveAs);
  file->addSeparator();
  QMenu* exportMenu = file->addMenu(tr("&Export"));
  exportMenu->addAction(tr("Scene (PNG, SVG)..."), this, &MainWindow::exportSceneDialog);
  exportMenu->addAction(tr("RMS error plot (PNG, SVG, PDF)..."), this,
                        [this] { exportPlotDialog(plots_->rmsPlot(), QStringLiteral("rms")); });
  exportMenu->addAction(tr("Forces plot (PNG, SVG, PDF)..."), this,
                        [this] { exportPlotDialog(plots_->forcesPlot(), QStringLiteral("forces")); });
  exportMenu->addAction(tr("Area plot (PNG, SVG, PDF)..."), this,
                        [this] { exportPlotDialog(plots_->areaPlot(), QStringLiteral("area")); });
  exportMenu->addAction(tr("Run data (CSV files)..."), this, &MainWindow::exportDataDialog);
  exportMenu->addSeparator();
  exportMenu->addAction(tr("Export &all into a folder..."), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E),
                        this, &MainWindow::exportAllDialog);
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);
  connect(recentMenu_, &QMenu::aboutToShow, this, &MainWindow::refreshRecentMenu);
  connect(examplesMenu_, &QMenu::aboutToShow, this, &MainWindow::refreshExamplesMenu);
  refreshRecentMenu();
  refreshExamplesMenu();

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = document_->undoStack()->createUndoAction(this, tr("&Undo"));
  undo->setShortcuts(QKeySequence::Undo);  // every binding of the platform, not only its first
  undo->setObjectName(QStringLiteral("undoAction"));
  QAction* redo = document_->undoStack()->createRedoAction(this, tr("&Redo"));
  redo->setShortcuts(QKeySequence::Redo);  // Ctrl+Y and Ctrl+Shift+Z on Linux
  redo->setObjectName(QStringLiteral("redoAction"));
  edit->addAction(undo);
  edit->addAction(redo);

  viewMenu_ = menuBar()->addMenu(tr("&View"));
  viewMenu_->addAction(tr("&Fit scene"), QKeySequence(Qt::Key_F), scene_, &SceneView::fitToView);
  viewMenu_->addAction(tr("Zoom &in"), QKeySequence::ZoomIn, scene_, &SceneView::zoomIn);
  viewMenu_->addAction(tr("Zoom &out"), QKeySequence::ZoomOut, scene_, &SceneView::zoomOut);
  viewMenu_->addSeparator();
  const auto layer = [this](const QString& text, bool SceneLayers::*member) {
    QAction* a = viewMenu_->addAction(text);
    a->setCheckable(true);
    a->setChecked(scene_->layers().*member);
    connect(a, &QAction::toggled, this, [this, member](bool on) {
      scene_->layers().*member = on;
      scene_->update();
    });
  };
  layer(tr("Mesh and tension"), &SceneLayers::mesh);
  layer(tr("Targets and assignment lines"), &SceneLayers::targets);
  layer(tr("Arms"), &SceneLayers::arms);
  layer(tr("Legend"), &SceneLayers::legend);
  layer(tr("Scale bar"), &SceneLayers::scaleBar);
  viewMenu_->addSeparator();
  for (QDockWidget* dock : findChildren<QDockWidget*>()) viewMenu_->addAction(dock->toggleViewAction());

  QMenu* run = menuBar()->addMenu(tr("&Run"));
  run->addAction(runControls_->runAction());
  run->addAction(runControls_->pauseAction());
  run->addAction(runControls_->stepAction());
  run->addAction(runControls_->resetAction());
  run->addSeparator();
  run->addAction(tr("Clear earlier runs from the plots"), plots_, &PlotsPanel::clearEarlierRuns);

  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("&About RheoShape"), this, [this] {
    QMessageBox::about(
        this, tr("About RheoShape"),
        tr("<h3>RheoShape %1</h3><p>Shape control of rheological (dough-like) objects by several "
           "planar 2-link robot arms: a three-element mass-spring-damper network, an optimisation "
           "planner for the contact targets and a computed-torque controller with an optional robust "
           "outer loop.</p>")
            .arg(QString::fromLatin1(rheo::kVersion)));
  });
}

void MainWindow::wire() {
  connect(document_, &ScenarioDocument::scenarioChanged, this, &MainWindow::onScenarioChanged);
  connect(document_, &ScenarioDocument::dirtyChanged, this, &MainWindow::updateTitle);
  connect(document_, &ScenarioDocument::fileNameChanged, this, &MainWindow::updateTitle);

  const auto editShape = [this](bool desired) {
    return [this, desired](const ShapeSpec& spec, const QString& description, int mergeId) {
      Scenario next = document_->scenario();
      (desired ? next.target : next.initialShape) = spec;
      document_->edit(next, description, mergeId);
    };
  };
  connect(desiredEditor_, &ShapeEditor::shapeEdited, this, editShape(true));
  connect(initialEditor_, &ShapeEditor::shapeEdited, this, editShape(false));
  connect(actuators_, &ActuatorPanel::scenarioEdited, document_, &ScenarioDocument::edit);
  connect(parameters_, &ParametersPanel::scenarioEdited, document_, &ScenarioDocument::edit);
  connect(tabs_, &QTabWidget::currentChanged, this, &MainWindow::rebuildSceneContent);

  // Edits made in the scene.
  connect(scene_, &SceneView::controlPointMoved, this, [this](int index, const Vec2& position, int gesture) {
    const bool desired = tabs_->currentIndex() != 1;
    Scenario next = document_->scenario();
    ShapeSpec& spec = desired ? next.target : next.initialShape;
    spec = withControlPointMoved(spec, index, position);
    document_->edit(next, desired ? tr("Move desired control point") : tr("Move initial control point"),
                    gesture);
  });
  connect(scene_, &SceneView::actuatorMoved, this, [this](int contact, int node, int gesture) {
    const PlanPreview& preview = document_->preview();
    document_->edit(withActuatorMoved(document_->scenario(), preview.mesh, preview.contacts, contact, node),
                    tr("Move actuator %1").arg(contact), gesture);
  });
  connect(scene_, &SceneView::baseMoved, this, [this](int contact, const Vec2& position, int gesture) {
    document_->edit(withBaseMoved(document_->scenario(), document_->preview().contacts, contact, position),
                    tr("Move arm base %1").arg(contact), gesture);
  });
  connect(scene_, &SceneView::contactClicked, this,
          [this](int contact) { plots_->togglePick(contact, controller_->recording().samples); });
  connect(plots_, &PlotsPanel::pickedContactsChanged, this,
          [this] { scene_->setPickedContacts(plots_->pickedColors()); });
  connect(plots_, &PlotsPanel::exportPlotRequested, this, [this](TimeSeriesPlot* plot) {
    exportPlotDialog(plot, plot == plots_->rmsPlot()      ? QStringLiteral("rms")
                           : plot == plots_->forcesPlot() ? QStringLiteral("forces")
                                                          : QStringLiteral("area"));
  });
  for (TimeSeriesPlot* plot : {plots_->rmsPlot(), plots_->forcesPlot(), plots_->areaPlot()}) {
    connect(plot, &TimeSeriesPlot::hoverReadoutChanged, this,
            [this](const QString& text) { statusBar()->showMessage(text, 4000); });
    connect(plot, &TimeSeriesPlot::timeClicked, this, [this](double t) {
      if (controller_->isRunning()) return;  // the replay is for a run that is not advancing
      replay_->showFrame(frameNearestTime(controller_->recording().frames, t));
    });
  }

  // The run.
  connect(runControls_->resetAction(), &QAction::triggered, this, [this] {
    replay_->goLive();
    controller_->load(document_->scenario());
  });
  connect(controller_, &SimulationController::loaded, this, &MainWindow::onRunLoaded);
  connect(controller_, &SimulationController::loadFailed, this, [this](const QString& message) {
    if (plots_->startRun({}, tr("#%1 %2").arg(runCounter_ + 1).arg(currentRunLabel_))) ++runCounter_;
    statusBar()->showMessage(cannotStartPrefix() + message);
    if (document_->preview().error.isEmpty()) scene_->setError(cannotStartPrefix() + message);
    showState();
  });
  connect(controller_, &SimulationController::progressed, this, &MainWindow::onProgress);
  connect(controller_, &SimulationController::stateChanged, this, &MainWindow::onStateChanged);
  connect(replay_, &ReplayBar::frameSelected, this, &MainWindow::showFrame);
  connect(replay_, &ReplayBar::liveSelected, this, [this] {
    plots_->setCursorTime(std::nullopt);
    showState();
  });
}

void MainWindow::onScenarioChanged() {
  // A new name is not a new run: the run, finished or not, stays the current one under its new name
  // (renaming a finished run threw it away, and Export all then wrote the new run's t = 0 only).
  Scenario renamed = controller_->scenario();
  renamed.name = document_->scenario().name;
  const bool onlyRenamed = controller_->generation() > 0 && renamed.name != controller_->scenario().name &&
                           sameScenario(renamed, document_->scenario());  // (before any load: no run)
  // Shaping and pick and place have different scenes (a pick and place's tray and place pose lay off
  // the view fitted to a shaping scene): a change of kind fits the view again, as opening a file does.
  const bool otherKind = controller_->scenario().type != document_->scenario().type;
  if (onlyRenamed) {
    controller_->rename(renamed.name);
  } else {
    // A changed scenario is a new run; the old one stays in the plots (onRunLoaded). Loading it first
    // clears the old run's state, so the scene shows the new rest state: the last state of a pick and
    // place (its object at the place pose) widened the view fitted when the next file was opened.
    replay_->goLive();
    controller_->load(document_->scenario());
  }
  refreshEditors();
  rebuildSceneContent();
  if (otherKind) scene_->fitToView();
  updatePreviewStatus();
}

void MainWindow::refreshEditors() {
  const Scenario& s = document_->scenario();
  const PlanPreview& preview = document_->preview();
  desiredEditor_->setShape(s.target, preview.initialArea);
  // In pick and place the goal is the object's own shape at the place pose, not this target.
  const bool shaping = s.type == ScenarioType::Shaping;
  desiredEditor_->setEnabled(shaping);
  tabs_->setTabToolTip(0, shaping ? tr("The shape the arms should give the object")
                                  : tr("Pick and place keeps the object's initial shape; no target to edit"));
  initialEditor_->setShape(s.initialShape, preview.initialArea);
  actuators_->setScenario(s, preview);
  // The gripper's three fingers are set on the Parameters tab; the arms' placement does not apply.
  actuators_->setEnabled(shaping);
  tabs_->setTabToolTip(2, shaping ? tr("Where the arms hold the object, and their bases")
                                  : tr("Pick and place uses the gripper's three fingers (Parameters tab)"));
  parameters_->setScenario(s);
}

void MainWindow::rebuildSceneContent() {
  const Scenario& s = document_->scenario();
  const PlanPreview& preview = document_->preview();
  SceneContent content;
  content.mesh = preview.mesh;
  content.contacts = preview.contacts;
  content.arm = s.actuators.arm;
  content.elbowSign = s.actuators.elbowSign;
  content.nodes = preview.rest.nodes;
  content.tension = preview.rest.tension;
  content.armAngles = preview.rest.armAngles;
  content.initialOutline = outlineOf(s.initialShape, 360);
  // The engine's own desired curve when there is one (for pick and place it is the object's shape
  // at the place pose, not the shaping target); else the target as edited.
  if (preview.simulation && !preview.simulation->desiredPolygon().empty()) {
    const auto& dense = preview.simulation->desiredPolygon();
    const std::size_t stride = std::max<std::size_t>(1, dense.size() / 1024);
    for (std::size_t k = 0; k < dense.size(); k += stride) content.desiredOutline.push_back(dense[k]);
  } else {
    content.desiredOutline = outlineOf(s.target, 720);
  }
  const int tab = tabs_->currentIndex();
  if (tab == 0) content.controlPoints = posedControlPoints(s.target);
  if (tab == 1) content.controlPoints = posedControlPoints(s.initialShape);
  content.editingDesired = tab != 1;
  content.pickedContacts = scene_->content().pickedContacts;
  content.caption = QStringLiteral("%1   t = 0 s").arg(QString::fromStdString(s.name));
  content.error = preview.error;
  if (preview.simulation && preview.simulation->workCell()) {
    content.hasWorkCell = true;
    content.workCell = *preview.simulation->workCell();
  }
  for (const FingerSample& f : preview.rest.fingers) {
    content.fingers.push_back(f.position);
    content.fingerSlip.push_back(f.slip);
  }
  scene_->setContent(std::move(content));
  // The moving parts: the replayed frame, or the run's latest state (the rest state before it runs).
  if (const auto frame = replay_->currentFrame())
    showFrame(*frame);
  else
    showState();
}

QString MainWindow::runLabel() const {
  const Scenario& s = controller_->scenario();
  if (s.type == ScenarioType::PickAndPlace) {
    const QString pads = s.gripper.pad == PadType::Attached ? tr(", attached pads") : QString();
    return (s.gripper.shapeControl ? tr("pick and place, shape control on")
                                   : tr("pick and place, shape control off")) +
           pads;
  }
  const int count =
      s.actuators.nodes.empty() ? s.actuators.count : static_cast<int>(s.actuators.nodes.size());
  QString label = tr("%1 act. %2").arg(count).arg(presetName(presetOf(s.target)).toLower());
  if (s.controller.robust.enabled) label += tr(" robust");
  if (!(s.plant == s.model)) label += tr(" mismatch");
  return label;
}

void MainWindow::onRunLoaded() {
  // The run that ends here stays in the plots, numbered in the order runs were kept.
  const QString label = runLabel();
  if (plots_->startRun(document_->preview().contacts, tr("#%1 %2").arg(runCounter_ + 1).arg(currentRunLabel_),
                       tr("%1 (this run)").arg(label)))
    ++runCounter_;
  currentRunLabel_ = label;
  scene_->setPickedContacts(plots_->pickedColors());
  // The scenario runs now: an earlier "cannot start" or "run stopped" is out of date (it stayed, even
  // after a run).
  for (const QString& prefix : {cannotStartPrefix(), runStoppedPrefix()})
    if (statusBar()->currentMessage().startsWith(prefix)) statusBar()->clearMessage();
  if (scene_->content().error.startsWith(runStoppedPrefix())) scene_->setError(document_->preview().error);
}

void MainWindow::onProgress() {
  plots_->update(controller_->recording().samples);
  replay_->setFrames(&controller_->recording().frames, !controller_->isRunning());
  if (!replay_->currentFrame()) showState();
}

void MainWindow::onStateChanged() {
  const bool running = controller_->isRunning();
  if (running) replay_->goLive();
  replay_->setFrames(&controller_->recording().frames, !running);
  scene_->setEditingEnabled(!running);
  if (controller_->state() == SimulationController::State::Failed && !controller_->message().isEmpty()) {
    // In the scene as well: the status bar cuts a long message, and a menu's hints erase it.
    statusBar()->showMessage(runStoppedPrefix() + controller_->message());
    scene_->setError(runStoppedPrefix() + controller_->message());
  }
}

namespace {
SceneState stateOf(const Snapshot& snapshot, const QString& caption) {
  SceneState state;
  state.nodes = snapshot.nodes;
  state.tension = snapshot.tension;
  state.armAngles = snapshot.armAngles;
  for (const FingerSample& f : snapshot.fingers) {
    state.fingers.push_back(f.position);
    state.fingerSlip.push_back(f.slip);
    state.fingerForces.push_back(f.force);
  }
  state.time = snapshot.t;
  state.caption = caption;
  return state;
}
}  // namespace

void MainWindow::showState() {
  const Snapshot& snapshot = controller_->snapshot();
  const QString caption = QStringLiteral("%1   t = %2 s")
                              .arg(QString::fromStdString(controller_->scenario().name))
                              .arg(snapshot.t, 0, 'f', 2);
  scene_->setState(stateOf(snapshot.nodes.empty() ? document_->preview().rest : snapshot, caption));
}

void MainWindow::showFrame(int index) {
  const auto& frames = controller_->recording().frames;
  if (index < 0 || index >= static_cast<int>(frames.size())) return;
  const Frame& frame = frames[static_cast<std::size_t>(index)];
  SceneState state;
  state.nodes.resize(frame.nodes.size() / 2);
  for (std::size_t i = 0; i < state.nodes.size(); ++i)
    state.nodes[i] = Vec2(frame.nodes[2 * i], frame.nodes[2 * i + 1]);
  state.tension.assign(frame.tension.begin(), frame.tension.end());
  state.armAngles.resize(frame.armAngles.size() / 2);
  for (std::size_t i = 0; i < state.armAngles.size(); ++i)
    state.armAngles[i] = Eigen::Vector2d(frame.armAngles[2 * i], frame.armAngles[2 * i + 1]);
  for (std::size_t i = 0; i + 1 < frame.fingers.size(); i += 2)
    state.fingers.emplace_back(frame.fingers[i], frame.fingers[i + 1]);
  // Slip and forces are recorded per sample, not per frame: take them from the sample at the frame's time.
  const auto& samples = controller_->recording().samples;
  if (!samples.empty() && !state.fingers.empty()) {
    const auto it = std::lower_bound(samples.begin(), samples.end(), frame.t - 1e-12,
                                     [](const Sample& s, double t) { return s.t < t; });
    if (it != samples.end())
      for (const FingerSample& f : it->fingers) {
        state.fingerSlip.push_back(f.slip);
        state.fingerForces.push_back(f.force);
      }
  }
  state.time = frame.t;
  state.caption = tr("%1   replay t = %2 s")
                      .arg(QString::fromStdString(controller_->scenario().name))
                      .arg(frame.t, 0, 'f', 2);
  scene_->setState(state);
  plots_->setCursorTime(frame.t);
}

void MainWindow::updatePreviewStatus() {
  const PlanPreview& preview = document_->preview();
  if (!preview.valid()) {
    previewStatus_->setStyleSheet(QStringLiteral("color: #b00000;"));
    previewStatus_->setText(tr("Cannot build this scenario: %1").arg(preview.error));
    return;
  }
  previewStatus_->setStyleSheet(preview.unreachableCount ? QStringLiteral("color: #b00000;") : QString());
  previewStatus_->setText(
      tr("%1 nodes, %2 elements, %3 contacts%4; desired area %5 mm\u00b2, object %6 mm\u00b2")
          .arg(preview.mesh.nodeCount())
          .arg(preview.mesh.elementCount())
          .arg(preview.contacts.size())
          .arg(preview.unreachableCount ? tr(" (%1 unreachable)").arg(preview.unreachableCount) : QString())
          .arg(preview.desiredArea * 1e6, 0, 'f', 1)
          .arg(preview.initialArea * 1e6, 0, 'f', 1));
}

void MainWindow::updateTitle() {
  const QString name =
      document_->fileName().isEmpty()
          ? (exampleDocument_ ? tr("%1 (example)").arg(QString::fromStdString(document_->scenario().name))
                              : tr("Untitled"))
          : QFileInfo(document_->fileName()).fileName();
  setWindowTitle(document_->isRecovered() ? tr("%1 (recovered)[*] - RheoShape").arg(name)
                                          : tr("%1[*] - RheoShape").arg(name));
  setWindowModified(document_->isDirty());
}

// ---- files --------------------------------------------------------------------------------------

bool MainWindow::maybeSave() {
  if (!document_->isDirty() || !interactive_) return true;
  const auto answer = QMessageBox::warning(this, tr("Unsaved changes"),
                                           tr("The scenario has unsaved changes. Save them first?"),
                                           QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Save) return save();
  return answer == QMessageBox::Discard;
}

void MainWindow::showError(const QString& title, const QString& text) {
  lastError_ = text;
  if (!interactive_) {
    std::fprintf(stderr, "rheoshape: %s\n", text.toLocal8Bit().constData());
    return;
  }
  // Not modal: the window stays usable, and tests can read the box.
  if (errorBox_) errorBox_->deleteLater();
  errorBox_ = new QMessageBox(QMessageBox::Critical, title, text, QMessageBox::Ok, this);
  errorBox_->setObjectName(QStringLiteral("errorBox"));
  errorBox_->setAttribute(Qt::WA_DeleteOnClose);
  errorBox_->open();
}

bool MainWindow::openFile(const QString& path, bool askToSave) {
  Scenario scenario;
  try {
    // Parse first: a broken file must not cost the user the current scenario, nor a prompt.
    scenario = loadScenario(QFile::encodeName(path).toStdString());
  } catch (const ScenarioError& e) {
    showError(tr("Cannot open scenario"),
              tr("%1\n\n%2").arg(QDir::toNativeSeparators(path), QString::fromStdString(e.what())));
    return false;
  } catch (const std::exception& e) {
    showError(tr("Cannot open scenario"),
              tr("%1\n\n%2").arg(QDir::toNativeSeparators(path), QString::fromStdString(e.what())));
    return false;
  }
  if (askToSave && !maybeSave()) return false;
  exampleDocument_ = false;
  document_->reset(scenario, QFileInfo(path).absoluteFilePath());
  addRecentFile(path);
  QSettings().setValue(QStringLiteral("folders/scenarios"), QFileInfo(path).absolutePath());
  scene_->fitToView();
  statusBar()->showMessage(tr("Opened %1").arg(QDir::toNativeSeparators(path)), 4000);
  return true;
}

bool MainWindow::openExample(const QString& path) {
  if (!openFile(path)) return false;
  // An example is a template: saving asks for a new file instead of writing into the install.
  exampleDocument_ = true;
  document_->markSaved(QString());
  updateTitle();
  return true;
}

void MainWindow::openDefaultScenario() {
  const QString path = defaultScenarioFile();
  if (!path.isEmpty() && openExample(path)) return;
  exampleDocument_ = false;
  document_->reset(Scenario{}, QString());
  scene_->fitToView();
}

void MainWindow::newDocument() {
  if (!maybeSave()) return;
  exampleDocument_ = false;
  document_->reset(Scenario{}, QString());
  scene_->fitToView();
}

void MainWindow::openDialog() {
  QSettings settings;
  const QString start = settings.value(QStringLiteral("folders/scenarios"), scenarioDirectory()).toString();
  const QString path = QFileDialog::getOpenFileName(this, tr("Open scenario"), start,
                                                    tr("Scenario files (*.json);;All files (*)"));
  if (!path.isEmpty()) openFile(path);
}

bool MainWindow::saveTo(const QString& path) {
  if (interactive_) {
    // A file the format refuses cannot be opened again, here or by rheoshape-cli, until it is fixed by
    // hand: save it only when asked to (it may be the only copy of an unfinished edit).
    try {
      checkScenario(document_->scenario());
    } catch (const ScenarioError& e) {
      QMessageBox box(QMessageBox::Warning, tr("Save a scenario that will not open?"),
                      tr("This scenario has an error, and RheoShape and rheoshape-cli will refuse the file "
                         "until it is fixed:\n\n%1\n\nSave it anyway?")
                          .arg(QString::fromStdString(e.what())),
                      QMessageBox::Save | QMessageBox::Cancel, this);
      box.button(QMessageBox::Save)->setText(tr("Save Anyway"));
      box.setDefaultButton(QMessageBox::Cancel);
      if (box.exec() != QMessageBox::Save) return false;
    }
  }
  try {
    saveScenario(document_->scenario(), QFile::encodeName(path).toStdString());
  } catch (const std::exception& e) {
    showError(tr("Cannot save scenario"),
              tr("%1\n\n%2").arg(QDir::toNativeSeparators(path), QString::fromStdString(e.what())));
    return false;
  }
  exampleDocument_ = false;
  document_->markSaved(QFileInfo(path).absoluteFilePath());
  addRecentFile(path);
  QSettings().setValue(QStringLiteral("folders/scenarios"), QFileInfo(path).absolutePath());
  statusBar()->showMessage(tr("Saved %1").arg(QDir::toNativeSeparators(path)), 4000);
  updateTitle();
  return true;
}

bool MainWindow::save() {
  if (document_->fileName().isEmpty()) return saveAs();
  if (document_->isRecovered() && interactive_) {
    // The original file may have changed since the crash: overwrite it only when asked to.
    QMessageBox box(QMessageBox::Question, tr("Save recovered scenario"),
                    tr("This scenario was recovered after RheoShape did not close normally. Save it over %1?")
                        .arg(QDir::toNativeSeparators(document_->fileName())),
                    QMessageBox::NoButton, this);
    QPushButton* overwrite = box.addButton(tr("Save over it"), QMessageBox::AcceptRole);
    QPushButton* elsewhere = box.addButton(tr("Save As..."), QMessageBox::ActionRole);
    box.addButton(QMessageBox::Cancel);
    box.setDefaultButton(elsewhere);
    box.exec();
    if (box.clickedButton() == elsewhere) return saveAs();
    if (box.clickedButton() != overwrite) return false;
  }
  return saveTo(document_->fileName());
}

bool MainWindow::saveAs() {
  QSettings settings;
  QString path = QFileDialog::getSaveFileName(
      this, tr("Save scenario"),
      settings.value(QStringLiteral("folders/scenarios"), QDir::homePath()).toString(),
      tr("Scenario files (*.json)"));
  if (path.isEmpty()) return false;
  if (QFileInfo(path).suffix().isEmpty()) path += QStringLiteral(".json");
  return saveTo(path);
}

void MainWindow::refreshRecentMenu() {
  recentMenu_->clear();
  const QStringList files = recentFiles();
  for (const QString& path : files) {
    QAction* a = recentMenu_->addAction(QFileInfo(path).fileName(), this, [this, path] { openFile(path); });
    a->setToolTip(path);
    a->setEnabled(QFileInfo::exists(path));
  }
  if (files.isEmpty()) recentMenu_->addAction(tr("(none)"))->setEnabled(false);
  recentMenu_->addSeparator();
  recentMenu_->addAction(tr("Clear list"), this, [] { clearRecentFiles(); });
}

void MainWindow::refreshExamplesMenu() {
  examplesMenu_->clear();
  const QStringList files = exampleScenarioFiles();
  for (const QString& path : files) {
    QString title = QFileInfo(path).completeBaseName();
    try {
      title = QStringLiteral("%1  (%2)")
                  .arg(QString::fromStdString(loadScenario(QFile::encodeName(path).toStdString()).name),
                       QFileInfo(path).fileName());
    } catch (const std::exception&) {
      title += tr("  (invalid)");
    }
    examplesMenu_->addAction(title, this, [this, path] { openExample(path); });
  }
  if (files.isEmpty())
    examplesMenu_->addAction(tr("(no scenario folder: set RHEOSHAPE_SCENARIO_DIR)"))->setEnabled(false);
}

// ---- export -------------------------------------------------------------------------------------

QString MainWindow::exportFolder() const {
  return QSettings().value(QStringLiteral("folders/export"), QDir::homePath()).toString();
}

void MainWindow::rememberExportFolder(const QString& dir) const {
  QSettings().setValue(QStringLiteral("folders/export"), dir);
}

QString MainWindow::exportRunData(const QString& dir) {
  QString error;
  const RunInfo info = controller_->runInfo();
  const bool have = controller_->withSimulation([&](const Simulation& sim) {
    try {
      writeRunOutputs(sim, info, QFile::encodeName(dir).toStdString());
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
    }
  });
  if (!have) return tr("there is no run to export (%1)").arg(controller_->message());
  if (error.isEmpty()) exportedRunRevision_ = runRevision();  // this run's data is saved now
  return error;
}

QStringList MainWindow::exportedPictureNames() {
  return {QStringLiteral("window.png"), QStringLiteral("scene.png"),  QStringLiteral("scene.svg"),
          QStringLiteral("rms.png"),    QStringLiteral("rms.svg"),    QStringLiteral("rms.pdf"),
          QStringLiteral("forces.png"), QStringLiteral("forces.svg"), QStringLiteral("forces.pdf"),
          QStringLiteral("area.png"),   QStringLiteral("area.svg"),   QStringLiteral("area.pdf")};
}

QStringList MainWindow::exportAll(const QString& dir) {
  QStringList errors;
  if (!QDir().mkpath(dir)) return {tr("cannot create the folder %1").arg(dir)};
  const QDir out(dir);
  const auto check = [&](bool ok, const QString& name) {
    if (!ok) errors << tr("cannot write %1").arg(out.filePath(name));
  };
  for (TimeSeriesPlot* plot : {plots_->rmsPlot(), plots_->forcesPlot(), plots_->areaPlot()})
    plot->refreshNow();
  {
    const QPixmap window = grab();
    QSaveFile file(out.filePath(QStringLiteral("window.png")));
    check(file.open(QIODevice::WriteOnly) && window.save(&file, "PNG") && file.commit(),
          QStringLiteral("window.png"));
  }
  const QSize sceneSize = scene_->size();
  check(scene_->savePng(out.filePath(QStringLiteral("scene.png")), sceneSize), QStringLiteral("scene.png"));
  check(scene_->saveSvg(out.filePath(QStringLiteral("scene.svg")), sceneSize), QStringLiteral("scene.svg"));
  const std::pair<TimeSeriesPlot*, QString> plots[] = {{plots_->rmsPlot(), QStringLiteral("rms")},
                                                       {plots_->forcesPlot(), QStringLiteral("forces")},
                                                       {plots_->areaPlot(), QStringLiteral("area")}};
  for (const auto& [plot, base] : plots) {
    check(plot->savePng(out.filePath(base + QStringLiteral(".png"))), base + QStringLiteral(".png"));
    check(plot->saveSvg(out.filePath(base + QStringLiteral(".svg"))), base + QStringLiteral(".svg"));
    check(plot->savePdf(out.filePath(base + QStringLiteral(".pdf"))), base + QStringLiteral(".pdf"));
  }
  if (const QString error = exportRunData(dir); !error.isEmpty()) errors << error;
  return errors;
}

void MainWindow::exportSceneDialog() {
  QString path = QFileDialog::getSaveFileName(this, tr("Export scene"),
                                              QDir(exportFolder()).filePath(QStringLiteral("scene.png")),
                                              tr("PNG image (*.png);;SVG drawing (*.svg)"));
  if (path.isEmpty()) return;
  rememberExportFolder(QFileInfo(path).absolutePath());
  const bool svg = path.endsWith(QStringLiteral(".svg"), Qt::CaseInsensitive);
  if (!svg && !path.endsWith(QStringLiteral(".png"), Qt::CaseInsensitive)) path += QStringLiteral(".png");
  const bool ok = svg ? scene_->saveSvg(path, scene_->size()) : scene_->savePng(path, scene_->size());
  if (!ok) showError(tr("Export scene"), tr("Cannot write %1").arg(path));
}

void MainWindow::exportPlotDialog(TimeSeriesPlot* plot, const QString& baseName) {
  QString path = QFileDialog::getSaveFileName(
      this, tr("Export plot"), QDir(exportFolder()).filePath(baseName + QStringLiteral(".png")),
      tr("PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)"));
  if (path.isEmpty()) return;
  rememberExportFolder(QFileInfo(path).absolutePath());
  const QString suffix = QFileInfo(path).suffix().toLower();
  bool ok = false;
  if (suffix == QStringLiteral("svg"))
    ok = plot->saveSvg(path);
  else if (suffix == QStringLiteral("pdf"))
    ok = plot->savePdf(path);
  else
    ok = plot->savePng(suffix == QStringLiteral("png") ? path : path + QStringLiteral(".png"));
  if (!ok) showError(tr("Export plot"), tr("Cannot write %1").arg(path));
}

void MainWindow::exportDataDialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Export run data into"), exportFolder());
  if (dir.isEmpty()) return;
  rememberExportFolder(dir);
  if (const QString error = exportRunData(dir); !error.isEmpty())
    showError(tr("Export run data"), error);
  else
    statusBar()->showMessage(
        tr("Wrote timeseries.csv, forces.csv, shapes.csv and summary.json into %1").arg(dir), 5000);
}

void MainWindow::exportAllDialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Export everything into"), exportFolder());
  if (dir.isEmpty()) return;
  rememberExportFolder(dir);
  const QStringList errors = exportAll(dir);
  if (!errors.isEmpty())
    showError(tr("Export all"), errors.join(QLatin1Char('\n')));
  else
    statusBar()->showMessage(tr("Exported pictures and data into %1").arg(dir), 5000);
}

// ---- settings -----------------------------------------------------------------------------------

void MainWindow::restoreSettings() {
  QSettings settings;
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  const QVariant speed = settings.value(QStringLiteral("run/speedPosition"));
  if (speed.isValid()) runControls_->speedSlider()->setValue(speed.toInt());
  plots_->setRmsLogarithmic(settings.value(QStringLiteral("plots/rmsLog"), false).toBool());
}

void MainWindow::saveSettings() const {
  QSettings settings;
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  settings.setValue(QStringLiteral("run/speedPosition"), runControls_->speedSlider()->value());
  settings.setValue(QStringLiteral("plots/rmsLog"), plots_->rmsPlot()->isLogarithmic());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!maybeSave()) {
    event->ignore();
    return;
  }
  controller_->pause();
  if (interactive_) saveSettings();
  autosave_->finish();  // a normal exit, saved or discarded: nothing to recover
  event->accept();
}

// ---- crash recovery -----------------------------------------------------------------------------

quint64 MainWindow::runRevision() const {
  // Within a generation the recording only grows, so generation and size identify its data.
  const Recording& r = controller_->recording();
  return (controller_->generation() << 40) | quint64(r.samples.size() + r.frames.size());
}

std::optional<RecoveryContent> MainWindow::unsavedWork() const {
  const Recording& recording = controller_->recording();
  const std::string scenarioJson = scenarioToJson(document_->scenario());
  // A run is worth keeping once it has advanced, until it is exported; it must be of this scenario
  // (right after an edit the controller may still hold the previous one's).
  const bool runUnsaved = !recording.samples.empty() && recording.samples.back().t > 0.0 &&
                          exportedRunRevision_ != runRevision() &&
                          scenarioToJson(controller_->scenario()) == scenarioJson;
  if (!document_->isDirty() && !runUnsaved) return std::nullopt;
  RecoveryContent content;
  content.scenarioJson = scenarioJson;
  content.originalPath = document_->fileName();
  content.dirty = document_->isDirty();
  if (runUnsaved) {
    const quint64 revision = runRevision();
    if (!runCopy_ || runCopyRevision_ != revision) {
      auto run = std::make_shared<RecordedRun>();
      run->recording = recording;  // the GUI's own mirror: no lock on the worker's Simulation
      run->info.status = controller_->state() == SimulationController::State::Failed ? RunStatus::Error
                                                                                     : RunStatus::Finished;
      run->info.message = controller_->message().toStdString();
      run->info.steps = controller_->steps();
      run->wallSeconds = controller_->runInfo().wallSeconds;
      runCopy_ = std::move(run);
      runCopyRevision_ = revision;
    }
    content.run = runCopy_;
    content.runRevision = revision;
  }
  return content;
}

RecoveryChoice MainWindow::askAboutRecovery(const RecoveryOffer& offer) {
  QMessageBox box(QMessageBox::Question, tr("Recover unsaved work"), offer.text, QMessageBox::NoButton, this);
  box.setObjectName(QStringLiteral("recoveryBox"));
  QPushButton* restore = offer.work ? box.addButton(tr("Restore"), QMessageBox::AcceptRole) : nullptr;
  QPushButton* discard = box.addButton(tr("Discard"), QMessageBox::DestructiveRole);
  QPushButton* later = box.addButton(tr("Later"), QMessageBox::RejectRole);
  box.setDefaultButton(restore ? restore : later);
  box.setEscapeButton(later);
  box.exec();
  if (restore && box.clickedButton() == restore) return RecoveryChoice::Restore;
  if (box.clickedButton() == discard) return RecoveryChoice::Discard;
  return RecoveryChoice::Later;
}

namespace {
QString describe(const RecoveredWork& work) {
  const QString file =
      work.originalPath.isEmpty() ? MainWindow::tr("untitled") : QDir::toNativeSeparators(work.originalPath);
  QString text = MainWindow::tr(
                     "RheoShape did not close normally. This unsaved work was kept:\n\n"
                     "Scenario \"%1\" (%2)%3\n")
                     .arg(QString::fromStdString(work.scenario.name), file,
                          work.dirty ? MainWindow::tr(", with unsaved changes") : QString());
  if (work.run && !work.run->recording.samples.empty())
    text += MainWindow::tr("A recorded run: %1 samples, to t = %2 s\n")
                .arg(work.run->recording.samples.size())
                .arg(work.run->recording.samples.back().t, 0, 'f', 2);
  text += MainWindow::tr("Kept at %1\n\nRestore it, discard it, or decide later (it is kept until then)?")
              .arg(QLocale().toString(work.savedAt, QLocale::ShortFormat));
  return text;
}
}  // namespace

bool MainWindow::offerRecovery() {
  if (!interactive_) return false;
  bool restored = false;
  for (StaleRecoveryEntry& entry : autosave_->store().findStale()) {
    if (restored) {  // one document per window: the others wait for a later start
      entry.release();
      continue;
    }
    RecoveredWork work;
    QString error;
    RecoveryOffer offer;
    if (entry.read(&work, &error)) {
      offer.work = &work;
      offer.text = describe(work);
    } else {
      offer.text = tr("RheoShape did not close normally, and the work it kept cannot be read:\n\n%1\n\n"
                      "Discard it, or keep it for later?")
                       .arg(error);
    }
    const RecoveryChoice choice = recoveryChooser_ ? recoveryChooser_(offer) : askAboutRecovery(offer);
    if (choice == RecoveryChoice::Restore && offer.work) {
      restoreRecoveredWork(work);
      restored = true;
      // The old entry goes only once this window's own entry holds the same work.
      if (controller_->isLoading()) {
        QEventLoop loop;
        connect(controller_, &SimulationController::loaded, &loop, &QEventLoop::quit);
        connect(controller_, &SimulationController::loadFailed, &loop, &QEventLoop::quit);
        loop.exec();
      }
      const bool runBack =
          !work.run || controller_->recording().samples.size() == work.run->recording.samples.size();
      if (runBack && autosave_->saveNow().isEmpty())
        entry.remove();
      else
        entry.release();
    } else if (choice == RecoveryChoice::Discard) {
      entry.remove();
    } else {
      entry.release();
    }
  }
  return restored;
}

void MainWindow::restoreRecoveredWork(const RecoveredWork& work) {
  exampleDocument_ = false;
  document_->resetRecovered(work.scenario, work.originalPath);       // a fresh run of it is queued ...
  if (work.run) controller_->loadRecorded(work.scenario, work.run);  // ... and replaced by the recorded one
  exportedRunRevision_.reset();
  scene_->fitToView();
  updateTitle();
  statusBar()->showMessage(
      tr("Recovered unsaved work from %1").arg(QLocale().toString(work.savedAt, QLocale::ShortFormat)), 8000);
}

}  // namespace rheo::ui
