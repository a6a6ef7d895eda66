#pragma once
// Shared by the tests that check the paper's claims on the bundled scenario files.
#include "core/scenario.h"
#include "core/simulation.h"

#include <QString>
#include <limits>

namespace paper_runs {

inline rheo::Scenario bundled(const QString& name) {
  return rheo::loadScenario(
      (QStringLiteral(RHEOSHAPE_SOURCE_DIR "/resources/scenarios/") + name).toStdString());
}

// First time after which the RMS error stays below the threshold to the end of the run, s
// (infinity if it never does).
inline double settlingTime(const rheo::Recording& r, double threshold) {
  double t = std::numeric_limits<double>::infinity();
  for (auto it = r.samples.rbegin(); it != r.samples.rend(); ++it) {
    if (it->rmsError >= threshold) break;
    t = it->t;
  }
  return t;
}

inline QString status(rheo::RunStatus s) { return QString::fromStdString(rheo::toString(s)); }

}  // namespace paper_runs
