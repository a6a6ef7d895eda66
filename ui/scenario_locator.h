#pragma once
// Where the bundled scenarios are, for the Examples menu and the default scenario. In this order:
// $RHEOSHAPE_SCENARIO_DIR, <executable>/../share/rheoshape/scenarios (an installed tree), then the
// source tree's resources/scenarios (a build that was not installed; set at compile time).
#include <QString>
#include <QStringList>

namespace rheo::ui {

/// The first of the candidate folders that exists; empty when none does.
QString scenarioDirectory();
/// The candidate folders in search order (for messages and tests).
QStringList scenarioDirectoryCandidates();
/// Every *.json in the scenario folder, sorted by name (absolute paths).
QStringList exampleScenarioFiles();
/// The bundled default scenario (default.json in the scenario folder); empty when missing.
QString defaultScenarioFile();

}  // namespace rheo::ui
