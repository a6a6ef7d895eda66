#pragma once
// The result files a run writes (the CLI's and the GUI's export share them): timeseries.csv,
// forces.csv, shapes.csv and summary.json, and grasp.csv for a pick and place (a shaping run removes an
// earlier run's). Every write is atomic.
#include "core/scenario.h"
#include "core/simulation.h"

#include <string>

namespace rheo {

struct RunInfo {
  std::string scenarioName;  // as in summary.json "scenario"; empty: the scenario's own name
  double wallSeconds = 0.0;  // s, wall time of the run
  std::string scenarioFile;  // the file the scenario came from (summary.json "scenario_file"), if any
};

/// The CSV text; with a sink it is handed to the sink in pieces instead and the result is empty.
std::string timeseriesCsv(const Simulation& sim, const TextSink* sink = nullptr);
std::string forcesCsv(const Simulation& sim, const TextSink* sink = nullptr);
std::string shapesCsv(const Simulation& sim);
std::string summaryJson(const Simulation& sim, const RunInfo& info);
/// Writes the four files into dir (created if missing). Throws std::runtime_error.
void writeRunOutputs(const Simulation& sim, const RunInfo& info, const std::string& dir);

}  // namespace rheo
