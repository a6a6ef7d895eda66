#include "core/output.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace rheo {
namespace {

// The longest text std::to_chars gives a double ("-2.2250738585072014e-308") and a long.
constexpr std::size_t kDoubleChars = 24;
constexpr std::size_t kLongChars = 20;

// Streamed CSV text is handed on in pieces of about this size (bytes).
constexpr std::size_t kPiece = std::size_t{1} << 18;

// CSV text built by appending to a string: forces.csv of Set 1 is 20 MB (216 000 rows), of a 200 s run
// 66 MB. With a sink, the text goes to it in pieces, so that a file is written from one small buffer
// (fresh memory costs a page fault per 4 kB, which is slow on virtual machines); without one, the
// string reserves the longest possible text at once (growing by doubling copied it twice over; only
// the pages written are touched).
class CsvText {
public:
  CsvText(const char* header, std::size_t rows, std::size_t doublesPerRow, std::size_t otherCharsPerRow,
          const TextSink* sink)
      : sink_(sink) {
    const std::size_t longestRow = doublesPerRow * (kDoubleChars + 1) + otherCharsPerRow + 1;
    text_.reserve(sink_ ? kPiece + longestRow : rows * longestRow + 256);
    text_ += header;
    text_ += '\n';
  }
  // The shortest text that reads back as the same double.
  CsvText& num(double v) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    text_.append(buffer, result.ptr);
    return *this;
  }
  CsvText& integer(long v) {
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    text_.append(buffer, result.ptr);
    return *this;
  }
  CsvText& text(const char* t) {
    text_ += t;
    return *this;
  }
  CsvText& comma() {
    text_ += ',';
    return *this;
  }
  void endRow() {
    text_ += '\n';
    if (sink_ && text_.size() >= kPiece) flush();
  }
  /// The text, or with a sink the rest of it handed on (and an empty string).
  std::string take() {
    if (!sink_) return std::move(text_);
    flush();
    return {};
  }

private:
  void flush() {
    (*sink_)(text_);
    text_.clear();
  }
  const TextSink* sink_;
  std::string text_;
};

constexpr int kDesiredShapePoints = 512;  // divides the 4096-point polygon: keeps polygon corners

}  // namespace

std::string timeseriesCsv(const Simulation& sim, const TextSink* sink) {
  const auto& samples = sim.recording().samples;
  CsvText out("t_s,rms_error_m,area_m2,area_error_m2,boundary_error_m,x_m,y_m,theta_rad", samples.size(), 8,
              0, sink);
  for (const Sample& s : samples) {
    out.num(s.t)
        .comma()
        .num(s.rmsError)
        .comma()
        .num(s.area)
        .comma()
        .num(s.areaError)
        .comma()
        .num(s.boundaryError);
    out.comma().num(s.pose.x()).comma().num(s.pose.y()).comma().num(s.pose.z()).endRow();
  }
  return out.take();
}

std::string forcesCsv(const Simulation& sim, const TextSink* sink) {
  const auto& contacts = sim.contacts();
  const auto& samples = sim.recording().samples;
  CsvText out("t_s,contact,angle_deg,fx_N,fy_N,f_N", samples.size() * contacts.size(), 5, kLongChars + 1,
              sink);
  for (const Sample& s : samples)
    for (size_t c = 0; c < s.contactForce.size() && c < contacts.size(); ++c) {
      const Vec2& f = s.contactForce[c];
      out.num(s.t).comma().integer(static_cast<long>(c)).comma().num(contacts[c].angleDeg).comma();
      out.num(f.x()).comma().num(f.y()).comma().num(f.norm()).endRow();
    }
  return out.take();
}

std::string shapesCsv(const Simulation& sim) {
  const Mesh& mesh = sim.mesh();
  CsvText out("kind,index,x_m,y_m",
              3 * mesh.boundary.size() + kDesiredShapePoints + 2 * sim.contacts().size(), 2,
              std::strlen("contact_initial") + kLongChars + 2, nullptr);
  auto write = [&out](const char* kind, const std::vector<Vec2>& points) {
    for (size_t k = 0; k < points.size(); ++k)
      out.text(kind)
          .comma()
          .integer(static_cast<long>(k))
          .comma()
          .num(points[k].x())
          .comma()
          .num(points[k].y())
          .endRow();
  };
  write("initial", mesh.boundaryPolygon(mesh.nodes));
  const auto& dense = sim.desiredPolygon();
  std::vector<Vec2> desired;
  const size_t stride = std::max<size_t>(1, dense.size() / kDesiredShapePoints);
  for (size_t k = 0; k < dense.size(); k += stride) desired.push_back(dense[k]);
  write("desired", desired);
  write("final", mesh.boundaryPolygon(sim.snapshot().nodes));
  std::vector<Vec2> initial, target;
  for (const Contact& c : sim.contacts()) initial.push_back(c.initial), target.push_back(c.target);
  write("contact_initial", initial);
  write("contact_target", target);
  return out.take();
}

namespace {
// Pick and place: one row per sample and finger (issue 4).
std::string graspCsv(const Simulation& sim, const TextSink* sink) {
  const auto& samples = sim.recording().samples;
  CsvText out("t_s,finger,normal_N,tangential_N,slip", samples.size() * 3, 3, kLongChars + 1 + 2, sink);
  for (const Sample& s : samples)
    for (std::size_t f = 0; f < s.fingers.size(); ++f) {
      const FingerSample& g = s.fingers[f];
      out.num(s.t)
          .comma()
          .integer(static_cast<long>(f))
          .comma()
          .num(g.normal)
          .comma()
          .num(g.tangential)
          .comma();
      out.text(g.slip ? "1" : "0").endRow();
    }
  return out.take();
}
}  // namespace

std::string summaryJson(const Simulation& sim, const RunInfo& info) {
  nlohmann::ordered_json j;
  const auto& samples = sim.recording().samples;
  double peak = 0.0;
  for (const Sample& s : samples)
    for (const Vec2& f : s.contactForce) peak = std::max(peak, f.norm());
  j["scenario"] = info.scenarioName.empty() ? sim.scenario().name : info.scenarioName;
  if (!info.scenarioFile.empty()) j["scenario_file"] = info.scenarioFile;
  // Whether the recorded run is sound: a run stopped before its end time (--run-to, a pause) is "ok".
  const RunStatus status = sim.status();
  j["status"] = (status == RunStatus::Diverged || status == RunStatus::Error) ? toString(status) : "ok";
  j["message"] = sim.message();
  j["t_end_s"] = sim.time();
  j["steps"] = sim.steps();
  j["rhs_evaluations"] = sim.rhsEvaluations();
  j["jacobian_evaluations"] = sim.jacobianEvaluations();
  j["wall_s"] = info.wallSeconds;
  j["integrator"] = sim.integratorStatistics();
  j["nodes"] = sim.mesh().nodeCount();
  j["elements"] = sim.mesh().elementCount();
  j["contacts"] = sim.contacts().size();
  j["final_rms_error_m"] = samples.empty() ? 0.0 : samples.back().rmsError;
  j["final_area_error_m2"] = samples.empty() ? 0.0 : samples.back().areaError;
  j["final_boundary_error_m"] = samples.empty() ? 0.0 : samples.back().boundaryError;
  j["desired_area_m2"] = sim.desiredArea();
  j["peak_force_N"] = peak;
  // Invalid UTF-8 (a scenario name or file name from elsewhere) becomes U+FFFD rather than losing the
  // summary.
  return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

void writeRunOutputs(const Simulation& sim, const RunInfo& info, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create folder " + dir + ": " + ec.message());
  const std::filesystem::path d(dir);
  // The folder holds one run's files. The earlier run's go first (their summary before anything else),
  // with any temporary file an earlier writing left when it was killed (writeFileAtomically's
  // "<name>.tmp-XXXXXX"), and summary.json is written last: a writing cut short or failed leaves no
  // summary, so nothing vouches for files of two runs (the four were replaced one by one).
  const std::array<const char*, 5> names{"summary.json", "timeseries.csv", "forces.csv", "shapes.csv",
                                         "grasp.csv"};
  const auto removeEarlier = [](const std::filesystem::path& file) {
    std::error_code removeError;
    std::filesystem::remove(file, removeError);
    if (removeError)
      throw std::runtime_error("cannot remove the earlier run's " + file.string() + ": " +
                               removeError.message());
  };
  removeEarlier(d / names[0]);  // first, whatever else cannot be removed
  for (const auto& entry : std::filesystem::directory_iterator(d, ec)) {
    const std::string file = entry.path().filename().string();
    for (const std::string name : names)
      if (file == name || (file.rfind(name + ".tmp-", 0) == 0 && file.size() == name.size() + 11))
        removeEarlier(entry.path());
  }
  if (ec) throw std::runtime_error("cannot read folder " + dir + ": " + ec.message());
  const auto streamed = [&sim](std::string (*csv)(const Simulation&, const TextSink*)) {
    return [&sim, csv](const TextSink& write) { csv(sim, &write); };
  };
  writeFileAtomically((d / "timeseries.csv").string(), streamed(&timeseriesCsv));
  writeFileAtomically((d / "forces.csv").string(), streamed(&forcesCsv));
  writeFileAtomically((d / "shapes.csv").string(), shapesCsv(sim));
  if (sim.scenario().type == ScenarioType::PickAndPlace)
    writeFileAtomically((d / "grasp.csv").string(), streamed(&graspCsv));
  writeFileAtomically((d / "summary.json").string(), summaryJson(sim, info));
}

}  // namespace rheo
