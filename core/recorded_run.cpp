#include "core/recorded_run.h"

namespace rheo {
namespace {

class RecordedEngine : public Engine {
public:
  RecordedEngine(const Scenario& scenario, Recording recording, RecordedRunInfo info)
      : layout_(scenario, SetupMode::Preview), recording_(std::move(recording)), info_(std::move(info)) {
    if (info_.status != RunStatus::Diverged && info_.status != RunStatus::Error)
      info_.status = RunStatus::Finished;
  }

  const Scenario& scenario() const override { return layout_.scenario(); }
  const Mesh& mesh() const override { return layout_.mesh(); }
  const std::vector<Contact>& contacts() const override { return layout_.contacts(); }
  double desiredArea() const override { return layout_.desiredArea(); }
  const std::vector<Vec2>& desiredPolygon() const override { return layout_.desiredPolygon(); }
  const WorkCellGeometry* workCell() const override { return layout_.workCell(); }

  double time() const override { return recording_.samples.empty() ? 0.0 : recording_.samples.back().t; }
  RunStatus status() const override { return info_.status; }
  const std::string& message() const override { return info_.message; }
  long steps() const override { return info_.steps; }
  long rhsEvaluations() const override { return 0; }
  long jacobianEvaluations() const override { return 0; }
  std::string integratorStatistics() const override {
    return "recovered from a recording; not integrated in this session";
  }
  RunStatus advanceTo(double) override { return info_.status; }
  void requestStop() override {}
  const Recording& recording() const override { return recording_; }

  Snapshot snapshot() const override {
    Snapshot s;
    s.t = time();
    if (recording_.frames.empty()) {
      s.nodes = layout_.mesh().nodes;
      return s;
    }
    const Frame& f = recording_.frames.back();
    for (std::size_t i = 0; i + 1 < f.nodes.size(); i += 2) s.nodes.emplace_back(f.nodes[i], f.nodes[i + 1]);
    s.velocities.assign(s.nodes.size(), Vec2::Zero());
    s.tension.assign(f.tension.begin(), f.tension.end());
    for (std::size_t i = 0; i + 1 < f.armAngles.size(); i += 2)
      s.armAngles.emplace_back(f.armAngles[i], f.armAngles[i + 1]);
    for (std::size_t i = 0; i + 1 < f.fingers.size(); i += 2) {
      FingerSample finger;
      finger.position = Eigen::Vector2d(f.fingers[i], f.fingers[i + 1]);
      s.fingers.push_back(finger);
    }
    if (!recording_.samples.empty()) {
      const Sample& last = recording_.samples.back();
      s.contactForce = last.contactForce;
      for (std::size_t i = 0; i < s.fingers.size() && i < last.fingers.size(); ++i)
        s.fingers[i] = last.fingers[i];
    }
    return s;
  }

private:
  Simulation layout_;  // preview build: geometry only, never advanced
  Recording recording_;
  RecordedRunInfo info_;
};

}  // namespace

std::unique_ptr<Engine> makeRecordedEngine(const Scenario& scenario, Recording recording,
                                           RecordedRunInfo info) {
  return std::make_unique<RecordedEngine>(scenario, std::move(recording), std::move(info));
}

}  // namespace rheo
