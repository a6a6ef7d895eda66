// Reading, checking and writing scenario files (format: docs/scenario-format.md).
//
// Reading is two passes on purpose: the first turns JSON into a Scenario and only checks types
// and key names (so every message can name the exact JSON path), the second checks the values of
// the finished struct against the documented limits. Keeping the limits in one place, on the
// struct, keeps them in step with the format document.
#include "core/scenario.h"
#include "core/format_number.h"
#include "core/json_messages.h"

#include "core/mesh.h"
#include "core/recording.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <string_view>
#include <tuple>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace rheo {
namespace {

using json_text::describe;
using json_text::element;
using json_text::fail;
using json_text::keyName;
using json_text::quoteText;
using json_text::readFileLimited;

// ordered_json keeps the document order: messages name the first offending key as the user wrote
// it, and written files list the sections in the documented order.
using Json = nlohmann::ordered_json;

constexpr std::size_t kMaxScenarioBytes = 16u << 20;  // 16 MiB: scenarios are a few kB
constexpr const char* kFormatName = "rheoshape-scenario";

// Documented limits (docs/scenario-format.md, "Limits").
constexpr int kMinBoundaryNodes = 3;
constexpr int kMaxBoundaryNodes = 20000;
constexpr std::size_t kMaxShapePoints = 10000;
constexpr double kMaxEndTime = 1e5;  // s
// Upper limits of physical parameters, far beyond any dough, arm or controller (the paper's are 6 g,
// 460 N/m - 9000 N s/m, 0.5 kg and 1.5e-4 kg m^2 links, gains 500 1/s^2 and 50 1/s). Gains near the limit
// make runs slow, not wrong: at kp 1e8 1/s^2 Set 1 takes about 2 s per simulated second.
constexpr double kMaxMass = 1e6;                  // kg, a node or a link
constexpr double kMaxInertia = 1e6;               // kg m^2
constexpr double kMaxMaterialCoefficient = 1e12;  // N/m and N s/m
constexpr double kMaxStiffnessGain = 1e12;        // 1/s^2, kp and Q_s's position weight
constexpr double kMaxDampingGain = 1e6;           // 1/s, kd (and Q_s's velocity weight, 1)
constexpr double kMinSamplePeriod = 1e-5;         // s
constexpr double kMaxSamples = 1e7;               // time-series rows per run
constexpr double kMaxSampleBytes = 2e9;           // the time series in memory
constexpr double kMaxFrameBytes = 4e9;            // the frames in memory
constexpr double kMinMaxStep = 1e-6;              // s
constexpr double kMaxLeastSteps = 1e7;            // t_end / max_step
constexpr double kMinAbsTol = 1e-15;              // m, a few times the rounding of a position 1 m out
constexpr int kMaxSeedSamples = 100000;
constexpr std::size_t kMaxScenarioNesting = 64;  // levels of arrays and objects

// ---------------------------------------------------------------------------------------------
// Text for messages

std::string numberText(double x) { return Json(x).dump(); }

std::string child(const std::string& path, std::string_view key) {
  std::string out = path;
  if (!out.empty()) out += '.';
  out += keyName(key);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Unknown keys

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

using KeyList = std::vector<std::string_view>;

// Throws for the first key of `object` that is not in `known`, suggesting the closest known key.
// `otherKinds` holds keys that are valid elsewhere (a shape parameter of another kind), for a
// sharper message; `context` says what the object is ("a circle").
void rejectUnknownKeys(const Json& object, const std::string& path, const KeyList& known,
                       const std::string& context = {}, const KeyList& otherKinds = {}) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string message = "unknown key " + quoteText(key);
    if (!context.empty()) message += " for " + context;
    const auto closest = std::min_element(known.begin(), known.end(), [&key = key](auto x, auto y) {
      return editDistance(key, x) < editDistance(key, y);
    });
    const bool otherKind = std::find(otherKinds.begin(), otherKinds.end(), key) != otherKinds.end();
    if (!otherKind && closest != known.end() && editDistance(key, *closest) <= 2) {
      message += "; did you mean \"" + std::string(*closest) + "\"?";
    } else {
      message += " (known keys:";
      for (std::size_t k = 0; k < known.size(); ++k) message += (k ? ", " : " ") + std::string(known[k]);
      message += ")";
    }
    fail(child(path, key), message);
  }
}

// ---------------------------------------------------------------------------------------------
// Parsing JSON text, remembering where in the document the parser is, so that a duplicate key or
// an out-of-range number (1e999, which nlohmann refuses while lexing) can be reported by path.

class PathTracker {
public:
  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, Json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        // A scenario is 4 levels deep; refusing absurd nesting early keeps a hostile file cheap.
        if (frames_.size() >= kMaxScenarioNesting)
          fail(path(), "nested deeper than " + std::to_string(kMaxScenarioNesting) + " levels");
        frames_.emplace_back();
        frames_.back().isObject = (event == Event::object_start);
        break;
      case Event::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        frame.hasKey = true;
        if (!frame.seen.insert(frame.key).second) fail(path(), "duplicate key " + quoteText(frame.key));
        break;
      }
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        completeValue();
        break;
      case Event::value: completeValue(); break;
    }
    return true;
  }

  // The JSON path of the value being parsed, e.g. "material.plant.k1_N_per_m" or "target.points_m[3]".
  std::string path() const {
    std::string out;  // appended in place, so a deep path costs linear time
    for (const Frame& frame : frames_) {
      if (frame.isObject) {
        if (!frame.hasKey) continue;
        if (!out.empty()) out += '.';
        out += keyName(frame.key);
      } else {
        out += '[' + std::to_string(frame.index) + ']';
      }
    }
    return out;
  }

private:
  struct Frame {
    bool isObject = true;
    bool hasKey = false;
    std::string key;             // the latest key of an object
    std::size_t index = 0;       // elements of an array completed so far = index of the current one
    std::set<std::string> seen;  // keys of an object so far
  };
  void completeValue() {
    if (!frames_.empty() && !frames_.back().isObject) ++frames_.back().index;
  }
  std::vector<Frame> frames_;
};

Json parseDocument(const std::string& text) {
  if (text.size() > kMaxScenarioBytes)
    fail("", "too large (" + std::to_string(text.size()) + " bytes; a scenario may have at most 16 MiB)");
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    fail("", "the document is empty (expected a JSON object with \"format\": \"rheoshape-scenario\")");
  PathTracker tracker;
  try {
    return Json::parse(text, [&tracker](int depth, nlohmann::json::parse_event_t event, Json& parsed) {
      return tracker(depth, event, parsed);
    });
  } catch (const nlohmann::json::parse_error& e) {
    const std::string where = tracker.path();
    const std::string message = cleanJsonParserMessage(e.what());
    // The usual culprits: NaN, Infinity, 'single quotes' or bare words where a value goes.
    const std::string hint = message.find("invalid literal") != std::string::npos
                                 ? "; JSON values are numbers, \"strings\", true, false, null, arrays and "
                                   "objects (no NaN or Infinity)"
                                 : "";
    const std::string near = where.size() > 200 ? where.substr(0, 200) + "..." : where;
    fail("", "not JSON: " + message + " (byte " + std::to_string(e.byte) + ")" +
                 (near.empty() ? "" : ", near " + near) + hint);
  } catch (const nlohmann::json::out_of_range& e) {
    // The lexer refuses numbers beyond the double range (1e999 would be inf).
    fail(tracker.path(),
         "number out of range: " + cleanJsonParserMessage(e.what()) + "; numbers must be finite");
  } catch (const nlohmann::json::exception& e) {
    fail(tracker.path(), "not JSON: " + cleanJsonParserMessage(e.what()));
  }
}

// ---------------------------------------------------------------------------------------------
// Typed values

double toNumber(const Json& v, const std::string& path) {
  if (!v.is_number()) fail(path, "expected a number, got " + describe(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(path, "must be a finite number, got " + describe(v));
  return x;
}

// Integers may be written 72 or 72.0; 72.5 (or 1e30) is refused.
int toInt(const Json& v, const std::string& path) {
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      fail(path, "integer " + v.dump() + " is out of range");
    return static_cast<int>(v.get<std::uint64_t>());
  }
  if (v.is_number_integer()) {
    const std::int64_t x = v.get<std::int64_t>();
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      fail(path, "integer " + v.dump() + " is out of range");
    return static_cast<int>(x);
  }
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (!std::isfinite(x) || std::floor(x) != x) fail(path, "expected an integer, got " + describe(v));
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      fail(path, "integer " + v.dump() + " is out of range");
    return static_cast<int>(x);
  }
  fail(path, "expected an integer, got " + describe(v));
}

bool toBool(const Json& v, const std::string& path) {
  if (!v.is_boolean()) fail(path, "expected true or false, got " + describe(v));
  return v.get<bool>();
}

std::string toText(const Json& v, const std::string& path) {
  if (!v.is_string()) fail(path, "expected a string, got " + describe(v));
  return v.get<std::string>();
}

const Json& toArray(const Json& v, const std::string& path) {
  if (!v.is_array()) fail(path, "expected an array, got " + describe(v));
  return v;
}

Vec2 toVec2(const Json& v, const std::string& path) {
  if (v.is_array() && v.size() == 2)  // a pair with a coordinate that is no number: name that one
    for (std::size_t k = 0; k < 2; ++k)
      if (!v[k].is_number()) fail(element(path, k), "expected a number, got " + describe(v[k]));
  if (!v.is_array() || v.size() != 2)
    fail(path, "expected [x, y] (two numbers), got " +
                   (v.is_array()
                        ? "an array of " + std::to_string(v.size()) + (v.size() == 1 ? " value" : " values")
                        : describe(v)));
  return Vec2(toNumber(v[0], path), toNumber(v[1], path));
}

std::vector<Vec2> toVec2List(const Json& v, const std::string& path) {
  std::vector<Vec2> out;
  for (std::size_t k = 0; k < toArray(v, path).size(); ++k) out.push_back(toVec2(v[k], element(path, k)));
  return out;
}

std::vector<int> toIntList(const Json& v, const std::string& path) {
  std::vector<int> out;
  for (std::size_t k = 0; k < toArray(v, path).size(); ++k) out.push_back(toInt(v[k], element(path, k)));
  return out;
}

// One JSON object of the document: checks its keys once, then reads the optional fields present.
class Section {
public:
  Section(const Json& value, std::string path, const KeyList& known) : json_(value), path_(std::move(path)) {
    if (!json_.is_object()) fail(path_, "expected an object {...}, got " + describe(json_));
    rejectUnknownKeys(json_, path_, known);
  }

  const Json* find(std::string_view key) const {
    const auto it = json_.find(key);
    return it == json_.end() ? nullptr : &*it;
  }
  std::string path(std::string_view key) const { return child(path_, key); }

  void number(std::string_view key, double& out) const {
    if (const Json* v = find(key)) out = toNumber(*v, path(key));
  }
  void integer(std::string_view key, int& out) const {
    if (const Json* v = find(key)) out = toInt(*v, path(key));
  }
  void boolean(std::string_view key, bool& out) const {
    if (const Json* v = find(key)) out = toBool(*v, path(key));
  }
  void text(std::string_view key, std::string& out) const {
    if (const Json* v = find(key)) out = toText(*v, path(key));
  }
  void vec2(std::string_view key, Vec2& out) const {
    if (const Json* v = find(key)) out = toVec2(*v, path(key));
  }

private:
  const Json& json_;
  std::string path_;
};

// ---------------------------------------------------------------------------------------------
// Angles. ShapeSpec::rotation is in radians, the file in degrees. Writing must give back the very
// same double when read, so the written degrees are chosen among the doubles next to rad / k that
// map back exactly (the shortest such text wins, so 30 degrees is written as 30.0).

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

double radiansFromDegrees(double degrees) { return degrees * kRadiansPerDegree; }

double degreesFromRadians(double radians) {
  const double guess = radians / kRadiansPerDegree;
  if (!std::isfinite(guess)) return guess;
  double best = guess;
  bool found = radiansFromDegrees(guess) == radians;
  std::size_t bestLength = numberText(guess).size();
  double up = guess, down = guess;
  for (int step = 0; step < 8; ++step) {
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
    for (const double candidate : {down, up}) {
      if (radiansFromDegrees(candidate) != radians) continue;
      const std::size_t length = numberText(candidate).size();
      if (!found || length < bestLength) {
        best = candidate;
        bestLength = length;
        found = true;
      }
    }
  }
  return best;  // if nothing maps back exactly (a rotation not read from a file), the closest
}

// ---------------------------------------------------------------------------------------------
// Shapes

struct ShapeKeys {
  ShapeKind kind;
  KeyList parameters;
};
const std::vector<ShapeKeys>& shapeParameterKeys() {
  static const std::vector<ShapeKeys> keys = {
      {ShapeKind::Circle, {"radius_m"}},
      {ShapeKind::Ellipse, {"a_m", "b_m"}},
      {ShapeKind::Superellipse, {"a_m", "b_m", "exponent"}},
      {ShapeKind::Star, {"radius_m", "lobes", "amplitude"}},
      {ShapeKind::Polygon, {"points_m"}},
      {ShapeKind::BSpline, {"points_m", "degree"}},
  };
  return keys;
}
const KeyList& parametersOf(ShapeKind kind) {
  for (const ShapeKeys& k : shapeParameterKeys())
    if (k.kind == kind) return k.parameters;
  static const KeyList none;
  return none;
}

std::string article(const std::string& kindName) {
  return (kindName.empty() || std::string("aeiou").find(kindName[0]) == std::string::npos ? "a " : "an ") +
         kindName;
}

// Reads a shape on top of `spec` (the slot's default: the paper's circle or ellipse).
void readShape(const Json& v, const std::string& path, ShapeSpec& spec) {
  if (!v.is_object()) fail(path, "expected a shape object {\"kind\": ...}, got " + describe(v));
  if (const auto it = v.find("kind"); it != v.end()) {
    const std::string name = toText(*it, child(path, "kind"));
    if (!shapeKindFromString(name, &spec.kind)) {
      std::string known;
      for (const ShapeKeys& k : shapeParameterKeys()) known += (known.empty() ? "" : ", ") + toString(k.kind);
      fail(child(path, "kind"), "unknown shape kind " + quoteText(name) + " (known kinds: " + known + ")");
    }
  }
  KeyList known = {"kind", "center_m", "rotation_deg", "scale"};
  const KeyList& own = parametersOf(spec.kind);
  known.insert(known.end(), own.begin(), own.end());
  KeyList others;
  for (const ShapeKeys& k : shapeParameterKeys())
    for (std::string_view key : k.parameters) others.push_back(key);
  std::string ownText;
  for (std::string_view key : own) ownText += (ownText.empty() ? "" : ", ") + std::string(key);
  const std::string kindName = toString(spec.kind);
  rejectUnknownKeys(v, path, known, article(kindName) + ", which takes " + ownText, others);

  const Section section(v, path, known);  // keys were checked just above, with the kind in the message
  section.number("radius_m", spec.radius);
  section.number("a_m", spec.a);
  section.number("b_m", spec.b);
  section.number("exponent", spec.exponent);
  section.integer("lobes", spec.lobes);
  section.number("amplitude", spec.amplitude);
  if (const Json* points = section.find("points_m"))
    spec.points = toVec2List(*points, section.path("points_m"));
  section.integer("degree", spec.degree);
  section.vec2("center_m", spec.center);
  if (const Json* rotation = section.find("rotation_deg"))
    spec.rotation = radiansFromDegrees(toNumber(*rotation, section.path("rotation_deg")));
  section.number("scale", spec.scale);
}

Json vec2ToJson(const Vec2& p) { return Json::array({p.x(), p.y()}); }
Json vec2ListToJson(const std::vector<Vec2>& points) {
  Json out = Json::array();
  for (const Vec2& p : points) out.push_back(vec2ToJson(p));
  return out;
}

Json shapeToJson(const ShapeSpec& spec) {
  Json out;
  out["kind"] = toString(spec.kind);
  switch (spec.kind) {
    case ShapeKind::Circle: out["radius_m"] = spec.radius; break;
    case ShapeKind::Ellipse:
      out["a_m"] = spec.a;
      out["b_m"] = spec.b;
      break;
    case ShapeKind::Superellipse:
      out["a_m"] = spec.a;
      out["b_m"] = spec.b;
      out["exponent"] = spec.exponent;
      break;
    case ShapeKind::Star:
      out["radius_m"] = spec.radius;
      out["lobes"] = spec.lobes;
      out["amplitude"] = spec.amplitude;
      break;
    case ShapeKind::Polygon: out["points_m"] = vec2ListToJson(spec.points); break;
    case ShapeKind::BSpline:
      out["points_m"] = vec2ListToJson(spec.points);
      out["degree"] = spec.degree;
      break;
  }
  out["center_m"] = vec2ToJson(spec.center);
  out["rotation_deg"] = degreesFromRadians(spec.rotation);
  out["scale"] = spec.scale;
  return out;
}

// ---------------------------------------------------------------------------------------------
// Sections

void readMaterial(const Json& v, const std::string& path, Material& m) {
  const Section s(v, path, {"node_mass_kg", "k1_N_per_m", "c1_Ns_per_m", "c2_Ns_per_m"});
  s.number("node_mass_kg", m.nodeMass);
  s.number("k1_N_per_m", m.k1);
  s.number("c1_Ns_per_m", m.c1);
  s.number("c2_Ns_per_m", m.c2);
}

Json materialToJson(const Material& m) {
  Json out;
  out["node_mass_kg"] = m.nodeMass;
  out["k1_N_per_m"] = m.k1;
  out["c1_Ns_per_m"] = m.c1;
  out["c2_Ns_per_m"] = m.c2;
  return out;
}

void readMesh(const Json& v, const std::string& path, MeshSpec& mesh) {
  const Section s(v, path, {"boundary_nodes", "ring_nodes", "file"});
  if (s.find("file") && (s.find("boundary_nodes") || s.find("ring_nodes")))
    fail(s.path("file"), "give either a mesh file or boundary_nodes/ring_nodes, not both");
  s.integer("boundary_nodes", mesh.boundaryNodes);
  if (const Json* rings = s.find("ring_nodes")) mesh.ringNodes = toIntList(*rings, s.path("ring_nodes"));
  s.text("file", mesh.file);
  if (s.find("file") && mesh.file.empty())
    fail(s.path("file"), "is empty (leave the key out to generate the mesh)");
}

void readArm(const Json& v, const std::string& path, ArmParameters& arm) {
  const Section s(v, path, {"l1_m", "l2_m", "m1_kg", "m2_kg", "lc1_m", "lc2_m", "I1_kg_m2", "I2_kg_m2"});
  s.number("l1_m", arm.l1);
  s.number("l2_m", arm.l2);
  s.number("m1_kg", arm.m1);
  s.number("m2_kg", arm.m2);
  s.number("lc1_m", arm.lc1);
  s.number("lc2_m", arm.lc2);
  s.number("I1_kg_m2", arm.I1);
  s.number("I2_kg_m2", arm.I2);
}

void readActuators(const Json& v, const std::string& path, ActuatorSpec& a) {
  const Section s(v, path, {"count", "first_angle_deg", "nodes", "base_radius_m", "bases", "elbow", "arm"});
  s.integer("count", a.count);
  s.number("first_angle_deg", a.firstAngleDeg);
  if (const Json* nodes = s.find("nodes")) {
    a.nodes = toIntList(*nodes, s.path("nodes"));
    // Explicit nodes set the count; a count that disagrees is a contradiction, not a preference.
    if (!a.nodes.empty()) {
      if (s.find("count") && a.count != static_cast<int>(a.nodes.size()))
        fail(s.path("count"), std::to_string(a.count) + " actuators but actuators.nodes lists " +
                                  std::to_string(a.nodes.size()) + " nodes");
      a.count = static_cast<int>(a.nodes.size());
    }
  }
  s.number("base_radius_m", a.baseRadius);
  if (const Json* bases = s.find("bases")) a.bases = toVec2List(*bases, s.path("bases"));
  s.integer("elbow", a.elbowSign);
  if (const Json* arm = s.find("arm")) readArm(*arm, s.path("arm"), a.arm);
}

void readController(const Json& v, const std::string& path, ControllerSpec& c) {
  const Section s(v, path, {"kp_per_s2", "kd_per_s", "robust"});
  s.number("kp_per_s2", c.kp);
  s.number("kd_per_s", c.kd);
  if (const Json* robust = s.find("robust")) {
    const Section r(*robust, s.path("robust"),
                    {"enabled", "q_position_per_s2", "q_velocity", "lambda", "mass_uncertainty",
                     "tension_uncertainty", "disturbance_floor_m_per_s2"});
    r.boolean("enabled", c.robust.enabled);
    r.number("q_position_per_s2", c.robust.qPosition);
    r.number("q_velocity", c.robust.qVelocity);
    r.number("lambda", c.robust.lambda);
    r.number("mass_uncertainty", c.robust.massUncertainty);
    r.number("tension_uncertainty", c.robust.tensionUncertainty);
    r.number("disturbance_floor_m_per_s2", c.robust.disturbanceFloor);
  }
}

void readPlanner(const Json& v, const std::string& path, PlannerOptions& p) {
  const Section s(v, path, {"weight", "seed_samples", "tolerance"});
  s.vec2("weight", p.weight);
  s.integer("seed_samples", p.seedSamples);
  s.number("tolerance", p.tolerance);
}

void readIntegrator(const Json& v, const std::string& path, IntegratorSpec& i) {
  const Section s(v, path,
                  {"t_end_s", "sample_period_s", "frame_period_s", "rel_tol", "abs_tol_m", "max_step_s"});
  s.number("t_end_s", i.tEnd);
  s.number("sample_period_s", i.samplePeriod);
  s.number("frame_period_s", i.framePeriod);
  s.number("rel_tol", i.relTol);
  s.number("abs_tol_m", i.absTolPosition);
  s.number("max_step_s", i.maxStep);
}

void readGripper(const Json& v, const std::string& path, GripperSpec& g) {
  const Section s(v, path,
                  {"pad",
                   "friction_coefficient",
                   "grip_force_N",
                   "gravity_m_per_s2",
                   "fingertip_radius_m",
                   "shape_control",
                   "pick_position_m",
                   "place_position_m",
                   "duration_s",
                   "open_radius_m",
                   "waypoints_m",
                   "approach_s",
                   "close_s",
                   "squeeze_s",
                   "lift_s",
                   "carry_s",
                   "lower_s",
                   "open_s",
                   "walls_m",
                   "penetration_tolerance_m",
                   "shape_kp_N_per_m",
                   "shape_kd_Ns_per_m",
                   "stick_stiffness_N_per_m",
                   "macro_step_s"});
  if (const Json* pad = s.find("pad")) {
    const std::string name = toText(*pad, s.path("pad"));
    if (name == "friction")
      g.pad = PadType::Friction;
    else if (name == "attached")
      g.pad = PadType::Attached;
    else
      fail(s.path("pad"), "unknown pad " + quoteText(name) + " (known pads: friction, attached)");
  }
  s.number("friction_coefficient", g.frictionCoefficient);
  s.number("grip_force_N", g.gripForce);
  s.number("gravity_m_per_s2", g.gravity);
  s.number("fingertip_radius_m", g.fingertipRadius);
  s.boolean("shape_control", g.shapeControl);
  s.vec2("pick_position_m", g.pickPosition);
  s.vec2("place_position_m", g.placePosition);
  s.number("duration_s", g.duration);
  s.number("open_radius_m", g.openRadius);
  if (const Json* w = s.find("waypoints_m")) g.waypoints = toVec2List(*w, s.path("waypoints_m"));
  s.number("approach_s", g.approachTime);
  s.number("close_s", g.closeTime);
  s.number("squeeze_s", g.squeezeTime);
  s.number("lift_s", g.liftTime);
  s.number("carry_s", g.carryTime);
  s.number("lower_s", g.lowerTime);
  s.number("open_s", g.openTime);
  if (const Json* walls = s.find("walls_m")) {
    // Each wall is [[x_min, y_min], [x_max, y_max]].
    const std::string wallsPath = s.path("walls_m");
    if (!walls->is_array())
      fail(wallsPath, "expected an array of walls [[x_min, y_min], [x_max, y_max]], got " + describe(*walls));
    g.walls.clear();
    for (std::size_t k = 0; k < walls->size(); ++k) {
      const std::string wallPath = element(wallsPath, k);
      const std::vector<Vec2> corners = toVec2List((*walls)[k], wallPath);
      if (corners.size() != 2)
        fail(wallPath,
             "expected two corners [[x_min, y_min], [x_max, y_max]], got " + std::to_string(corners.size()));
      g.walls.push_back(TrayWall{corners[0], corners[1]});
    }
  }
  s.number("penetration_tolerance_m", g.penetrationTolerance);
  s.number("shape_kp_N_per_m", g.shapeKp);
  s.number("shape_kd_Ns_per_m", g.shapeKd);
  s.number("stick_stiffness_N_per_m", g.stickStiffness);
  s.number("macro_step_s", g.macroStep);
}

std::string typeName(ScenarioType type) {
  return type == ScenarioType::PickAndPlace ? "pick_and_place" : "shaping";
}

// ---------------------------------------------------------------------------------------------
// Value checks on the finished struct. Comparisons are written so that NaN fails them.

void require(bool ok, const std::string& path, const std::string& message) {
  if (!ok) fail(path, message);
}
void requirePositive(double x, const std::string& path) {
  require(x > 0.0, path, "must be > 0, got " + numberText(x));
}
// Positive and at most `max`: far beyond any physical value, a number (1e300) would pass to the engine and
// fail its first step with the integrator's message only.
void requirePositive(double x, const std::string& path, double max) {
  require(x > 0.0 && x <= max, path, "must be in (0, " + formatNumber(max) + "], got " + numberText(x));
}
void requireFinite(double x, const std::string& path) {
  require(std::isfinite(x), path, "must be a finite number");
}
void requireFinite(const Vec2& p, const std::string& path) {
  require(p.allFinite(), path, "must be finite numbers");
}
// An angle, deg. Ten turns either way is more than any shape or placement needs; beyond, a value is a slip
// of the pen (and an editor's field could not show it).
void requireAngle(double degrees, const std::string& path) {
  requireFinite(degrees, path);
  require(std::abs(degrees) <= kMaxAngleDeg * (1.0 + 1e-12), path,
          "must be within -3600 and 3600 degrees (ten turns), got " + numberText(degrees));
}
// A place in the scene. A laboratory's places are metres apart; 1 km out a value is a slip of the pen, and
// far enough out (1e155 m) the gripper's path length overflows and the hand becomes NaN.
void requireInScene(const Vec2& p, const std::string& path) {
  requireFinite(p, path);
  require(p.cwiseAbs().maxCoeff() <= kMaxSceneCoordinate, path,
          "must lie within 1000 m of the origin in x and y, got [" + numberText(p.x()) + ", " +
              numberText(p.y()) + "]");
}

void validateShape(const ShapeSpec& spec, const std::string& path) {
  if (spec.points.size() > kMaxShapePoints)
    fail(child(path, "points_m"),
         std::to_string(spec.points.size()) + " points; at most " + std::to_string(kMaxShapePoints));
  for (std::size_t k = 0; k < spec.points.size(); ++k)
    requireInScene(spec.points[k], element(child(path, "points_m"), k));
  requireInScene(spec.center, child(path, "center_m"));
  requireAngle(spec.rotation * 180.0 / std::numbers::pi, child(path, "rotation_deg"));
  std::unique_ptr<ClosedCurve> curve;
  try {
    curve = makeCurve(spec);
  } catch (const std::invalid_argument& e) {
    fail(path, e.what());  // makeCurve's message starts with the parameter's name
  }
  if (curve->selfIntersects()) fail(path, "the " + toString(spec.kind) + " crosses itself");
  // Zero relative to the size: a flat polygon's shoelace area is round-off, not exactly 0.
  const double area = curve->area();
  const double perimeter = curve->perimeter();
  require(std::isfinite(area) && std::isfinite(perimeter), path, "the shape's area is not finite");
  if (std::abs(area) <= 1e-9 * perimeter * perimeter)
    fail(path, "the " + toString(spec.kind) + " encloses no area (" + numberText(area) + " m^2)");
  if (area < 0.0)
    fail(path, "the " + toString(spec.kind) + " runs clockwise (area " + numberText(area) +
                   " m^2); list the points counter-clockwise");
}

void validateMaterial(const Material& m, const std::string& path) {
  requirePositive(m.nodeMass, child(path, "node_mass_kg"), kMaxMass);
  requirePositive(m.k1, child(path, "k1_N_per_m"), kMaxMaterialCoefficient);
  requirePositive(m.c1, child(path, "c1_Ns_per_m"), kMaxMaterialCoefficient);
  requirePositive(m.c2, child(path, "c2_Ns_per_m"), kMaxMaterialCoefficient);
}

// Checks the generated mesh's counts; returns the number of nodes.
long long validateMeshCounts(const MeshSpec& mesh) {
  const std::string path = "object.mesh";
  require(mesh.boundaryNodes >= kMinBoundaryNodes && mesh.boundaryNodes <= kMaxBoundaryNodes,
          child(path, "boundary_nodes"),
          "must be in [" + std::to_string(kMinBoundaryNodes) + ", " + std::to_string(kMaxBoundaryNodes) +
              "], got " + std::to_string(mesh.boundaryNodes));
  long long total = 1 + static_cast<long long>(mesh.boundaryNodes);  // the centre node and the boundary
  for (std::size_t r = 0; r < mesh.ringNodes.size(); ++r) {
    const std::string ringPath = element(child(path, "ring_nodes"), r);
    require(mesh.ringNodes[r] >= 3, ringPath,
            "a ring needs at least 3 nodes, got " + std::to_string(mesh.ringNodes[r]));
    total += mesh.ringNodes[r];
    if (total > kMaxMeshNodes)
      fail(child(path, "ring_nodes"),
           "the mesh would have more than " + std::to_string(kMaxMeshNodes) + " nodes");
  }
  return total;
}

void validateArm(const ArmParameters& arm, const std::string& path) {
  requirePositive(arm.l1, child(path, "l1_m"), kMaxSceneCoordinate);
  requirePositive(arm.l2, child(path, "l2_m"), kMaxSceneCoordinate);
  requirePositive(arm.m1, child(path, "m1_kg"), kMaxMass);
  requirePositive(arm.m2, child(path, "m2_kg"), kMaxMass);
  require(arm.lc1 >= 0.0 && arm.lc1 <= arm.l1, child(path, "lc1_m"),
          "must lie on the link, in [0, l1_m = " + numberText(arm.l1) + " m], got " + numberText(arm.lc1));
  require(arm.lc2 >= 0.0 && arm.lc2 <= arm.l2, child(path, "lc2_m"),
          "must lie on the link, in [0, l2_m = " + numberText(arm.l2) + " m], got " + numberText(arm.lc2));
  requirePositive(arm.I1, child(path, "I1_kg_m2"), kMaxInertia);
  requirePositive(arm.I2, child(path, "I2_kg_m2"), kMaxInertia);
}

void validateActuators(const ActuatorSpec& a, int boundaryNodes) {
  const std::string path = "actuators";
  require(a.count >= 1, child(path, "count"), "needs at least 1 actuator, got " + std::to_string(a.count));
  require(a.count <= boundaryNodes, child(path, "count"),
          std::to_string(a.count) + " actuators but the boundary has " + std::to_string(boundaryNodes) +
              " nodes");
  requireAngle(a.firstAngleDeg, child(path, "first_angle_deg"));
  if (!a.nodes.empty()) {
    require(static_cast<int>(a.nodes.size()) == a.count, child(path, "count"),
            std::to_string(a.count) + " actuators but actuators.nodes lists " +
                std::to_string(a.nodes.size()) + " nodes");
    std::vector<int> firstUse(static_cast<std::size_t>(boundaryNodes), -1);
    for (std::size_t k = 0; k < a.nodes.size(); ++k) {
      const std::string nodePath = element(child(path, "nodes"), k);
      const int node = a.nodes[k];
      require(node >= 0 && node < boundaryNodes, nodePath,
              "boundary node " + std::to_string(node) + " out of range (the boundary has " +
                  std::to_string(boundaryNodes) + " nodes, 0 to " + std::to_string(boundaryNodes - 1) + ")");
      int& first = firstUse[static_cast<std::size_t>(node)];
      require(first < 0, nodePath,
              "boundary node " + std::to_string(node) + " is already held by actuators.nodes[" +
                  std::to_string(first) + "]");
      first = static_cast<int>(k);
    }
  }
  requirePositive(a.baseRadius, child(path, "base_radius_m"));
  require(a.baseRadius <= kMaxSceneCoordinate, child(path, "base_radius_m"),
          "must be <= 1000 m, got " + numberText(a.baseRadius));
  if (!a.bases.empty()) {
    require(static_cast<int>(a.bases.size()) == a.count, child(path, "bases"),
            std::to_string(a.bases.size()) + " bases for " + std::to_string(a.count) + " actuators");
    for (std::size_t k = 0; k < a.bases.size(); ++k)
      requireInScene(a.bases[k], element(child(path, "bases"), k));
  }
  require(a.elbowSign == 1 || a.elbowSign == -1, child(path, "elbow"),
          "must be 1 or -1, got " + std::to_string(a.elbowSign));
  validateArm(a.arm, child(path, "arm"));
}

void validateController(const ControllerSpec& c) {
  requirePositive(c.kp, "controller.kp_per_s2", kMaxStiffnessGain);
  requirePositive(c.kd, "controller.kd_per_s", kMaxDampingGain);
  const RobustSpec& r = c.robust;
  requirePositive(r.qPosition, "controller.robust.q_position_per_s2", kMaxStiffnessGain);
  requirePositive(r.qVelocity, "controller.robust.q_velocity", kMaxDampingGain);
  requirePositive(r.lambda, "controller.robust.lambda");
  require(r.massUncertainty >= 0.0 && r.massUncertainty < kMaxMassUncertainty,
          "controller.robust.mass_uncertainty",
          "must be in [0, 0.5), so that 1 - delta2 > 0 for any arm (paper eq. 35), got " +
              numberText(r.massUncertainty));
  require(r.tensionUncertainty >= 0.0 && r.tensionUncertainty <= 10.0,
          "controller.robust.tension_uncertainty",
          "must be in [0, 10], got " + numberText(r.tensionUncertainty));
  require(r.disturbanceFloor >= 0.0, "controller.robust.disturbance_floor_m_per_s2",
          "must be >= 0, got " + numberText(r.disturbanceFloor));
}

void validatePlanner(const PlannerOptions& p) {
  require(p.weight.x() > 0.0 && p.weight.y() > 0.0, "planner.weight", "both weights must be > 0");
  require(p.seedSamples >= 1 && p.seedSamples <= kMaxSeedSamples, "planner.seed_samples",
          "must be in [1, " + std::to_string(kMaxSeedSamples) + "], got " + std::to_string(p.seedSamples));
  require(p.tolerance > 0.0 && p.tolerance <= 1e-2, "planner.tolerance",
          "must be in (0, 1e-2], got " + numberText(p.tolerance));
}

// What a run records, for the limits below: how long it runs (s; a pick and place ends with its operation)
// and what each sample and frame holds.
struct RecordSize {
  double end = 0.0;
  long long nodes = 0, elements = 0;
  int contacts = 0, arms = 0, fingers = 0;
};

void validateIntegrator(const IntegratorSpec& i, const RecordSize& size) {
  require(i.tEnd > 0.0 && i.tEnd <= kMaxEndTime, "integrator.t_end_s",
          "must be in (0, 1e5] s, got " + numberText(i.tEnd));
  require(i.samplePeriod >= kMinSamplePeriod && i.samplePeriod <= i.tEnd, "integrator.sample_period_s",
          "must be in [1e-5 s, t_end_s = " + numberText(i.tEnd) + " s], got " + numberText(i.samplePeriod));
  require(i.tEnd / i.samplePeriod <= kMaxSamples, "integrator.sample_period_s",
          "would record " + numberText(std::floor(i.tEnd / i.samplePeriod)) +
              " samples; at most 1e7 (raise the period)");
  require(
      i.framePeriod >= i.samplePeriod, "integrator.frame_period_s",
      "must be >= sample_period_s = " + numberText(i.samplePeriod) + " s, got " + numberText(i.framePeriod));
  // Each sample and frame in memory: the struct, its vectors' contents and about 16 bytes of heap per vector.
  const auto gigabytes = [](double bytes) { return formatNumber(bytes * 1e-9, 2) + " GB"; };
  const double samples = std::floor(size.end / i.samplePeriod) + 2.0;
  const double sampleBytes = static_cast<double>(sizeof(Sample)) + 32.0 +
                             static_cast<double>(size.contacts) * sizeof(Eigen::Vector2d) +
                             static_cast<double>(size.fingers) * sizeof(FingerSample);
  require(samples * sampleBytes <= kMaxSampleBytes, "integrator.sample_period_s",
          std::to_string(static_cast<long long>(samples)) + " samples would take about " +
              gigabytes(samples * sampleBytes) + " of memory, more than 2 GB; raise the period");
  const double frames = std::floor(size.end / i.framePeriod) + 2.0;
  const double frameBytes = static_cast<double>(sizeof(Frame)) + 64.0 +
                            8.0 * static_cast<double>(size.nodes) + 4.0 * static_cast<double>(size.elements) +
                            8.0 * size.arms + 8.0 * size.fingers;
  require(frames * frameBytes <= kMaxFrameBytes, "integrator.frame_period_s",
          "frames of " + std::to_string(size.nodes) + " nodes every " + numberText(i.framePeriod) +
              " s would take about " + gigabytes(frames * frameBytes) +
              " of memory, more than 4 GB; raise the period");
  require(i.relTol >= 1e-12 && i.relTol <= 1e-2, "integrator.rel_tol",
          "must be in [1e-12, 1e-2], got " + numberText(i.relTol));
  require(i.absTolPosition >= kMinAbsTol && i.absTolPosition <= 1e-3, "integrator.abs_tol_m",
          "must be in [1e-15, 1e-3] m, got " + numberText(i.absTolPosition));
  require(i.maxStep >= kMinMaxStep, "integrator.max_step_s",
          "must be >= 1e-6 s, got " + numberText(i.maxStep));
  require(size.end / i.maxStep <= kMaxLeastSteps, "integrator.max_step_s",
          "the run takes " + std::to_string(static_cast<long long>(std::ceil(size.end / i.maxStep))) +
              " steps at least (its length / max_step_s); at most 1e7 (raise max_step_s)");
}

void validateGripper(const GripperSpec& g) {
  requirePositive(g.frictionCoefficient, "gripper.friction_coefficient");
  require(g.gripForce >= 0.0, "gripper.grip_force_N", "must be >= 0, got " + numberText(g.gripForce));
  require(g.gravity >= 0.0, "gripper.gravity_m_per_s2", "must be >= 0, got " + numberText(g.gravity));
  requirePositive(g.fingertipRadius, "gripper.fingertip_radius_m");
  requireInScene(g.pickPosition, "gripper.pick_position_m");
  requireInScene(g.placePosition, "gripper.place_position_m");
  require(g.duration > 0.0 && g.duration <= kMaxEndTime, "gripper.duration_s",
          "must be in (0, 1e5] s, got " + numberText(g.duration));
  require(g.openRadius > g.fingertipRadius, "gripper.open_radius_m",
          "must be larger than fingertip_radius_m (" + numberText(g.fingertipRadius) + "), got " +
              numberText(g.openRadius));
  for (std::size_t k = 0; k < g.waypoints.size(); ++k)
    requireInScene(g.waypoints[k], element("gripper.waypoints_m", k));
  const std::pair<const char*, double> phases[] = {
      {"gripper.approach_s", g.approachTime}, {"gripper.close_s", g.closeTime},
      {"gripper.squeeze_s", g.squeezeTime},   {"gripper.lift_s", g.liftTime},
      {"gripper.carry_s", g.carryTime},       {"gripper.lower_s", g.lowerTime},
      {"gripper.open_s", g.openTime}};
  double total = 0.0;
  for (const auto& [name, time] : phases) {
    requirePositive(time, name);
    total += time;
  }
  require(total <= g.duration, "gripper.duration_s",
          "the phases approach_s .. open_s take " + numberText(total) + " s, longer than " +
              numberText(g.duration) + " s");
  for (std::size_t k = 0; k < g.walls.size(); ++k) {
    const std::string path = element("gripper.walls_m", k);
    requireInScene(g.walls[k].lower, path);
    requireInScene(g.walls[k].upper, path);
    require(g.walls[k].upper.x() > g.walls[k].lower.x() && g.walls[k].upper.y() > g.walls[k].lower.y(), path,
            "the second corner must be above and right of the first");
  }
  requirePositive(g.penetrationTolerance, "gripper.penetration_tolerance_m");
  require(g.shapeKp >= 0.0, "gripper.shape_kp_N_per_m", "must be >= 0, got " + numberText(g.shapeKp));
  require(g.shapeKd >= 0.0, "gripper.shape_kd_Ns_per_m", "must be >= 0, got " + numberText(g.shapeKd));
  requirePositive(g.stickStiffness, "gripper.stick_stiffness_N_per_m");
  require(g.macroStep >= 1e-5 && g.macroStep <= 0.01, "gripper.macro_step_s",
          "must be in [1e-5, 0.01] s, got " + numberText(g.macroStep));
}

// A ScenarioError's message without its "field: " prefix.
std::string messageOf(const ScenarioError& e) {
  const std::string what = e.what();
  return e.field().empty() ? what : what.substr(e.field().size() + 2);
}

struct MeshCounts {
  int boundary = 0;
  long long nodes = 0, elements = 0;
};

MeshCounts countsOf(const Mesh& mesh) {
  return {static_cast<int>(mesh.boundary.size()), mesh.nodeCount(),
          static_cast<long long>(mesh.elements.size())};
}

// Loads the mesh file to check it and to learn its counts.
MeshCounts checkMeshFile(const std::string& resolved) {
  try {
    return countsOf(loadMeshFile(resolved));
  } catch (const ScenarioError& e) {
    if (e.field() == "file") fail("object.mesh.file", messageOf(e));
    fail("object.mesh.file", "in " + resolved + ": " + e.what());
  }
}

// The mesh's counts, from its file or the generated mesh's (a planar triangulation of N nodes has at most
// 3 N elements).
MeshCounts meshCounts(const MeshSpec& mesh) {
  if (!mesh.file.empty()) return checkMeshFile(mesh.file);
  const long long nodes = validateMeshCounts(mesh);
  return {mesh.boundaryNodes, nodes, 3 * nodes};
}

void validateIntegrator(const Scenario& s, const MeshCounts& mesh) {
  if (s.type == ScenarioType::PickAndPlace) {
    // The run ends with the operation; the fingers are recorded, and the dough steps at most a macro step.
    const double end = runEnd(s);
    validateIntegrator(s.integrator, {end, mesh.nodes, mesh.elements, 3, 0, 3});
    require(end / s.gripper.macroStep <= kMaxLeastSteps, "gripper.macro_step_s",
            "the operation takes " +
                std::to_string(static_cast<long long>(std::ceil(end / s.gripper.macroStep))) +
                " macro steps; at most 1e7 (raise macro_step_s or shorten the run)");
    return;
  }
  validateIntegrator(s.integrator,
                     {s.integrator.tEnd, mesh.nodes, mesh.elements, s.actuators.count, s.actuators.count, 0});
}

// Every value check after the object's shape and mesh, in the order of the document.
void validateBeyondTheObject(const Scenario& s, const MeshCounts& mesh) {
  validateMaterial(s.plant, "material.plant");
  validateMaterial(s.model, "material.model");
  validateShape(s.target, "target");
  validateActuators(s.actuators, mesh.boundary);
  validateController(s.controller);
  validatePlanner(s.planner);
  validateIntegrator(s, mesh);
  validateGripper(s.gripper);
}

std::string resolvePath(const std::string& baseDir, const std::string& file) {
  namespace fs = std::filesystem;
  fs::path p(file);
  if (p.is_relative()) p = fs::path(baseDir.empty() ? "." : baseDir) / p;
  std::error_code ec;
  const fs::path absolute = fs::absolute(p, ec);
  return (ec ? p : absolute).lexically_normal().string();
}

// The permission bits a newly created file would get (0666 minus the umask), read without
// changing the process umask (umask() would race with other threads creating files).
mode_t newFileMode() {
  mode_t mask = 022;
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Umask:", 0) == 0) {
      mask = static_cast<mode_t>(std::strtoul(line.c_str() + 6, nullptr, 8));
      break;
    }
  }
  return static_cast<mode_t>(0666 & ~mask);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Scenario parseScenario(const std::string& jsonText, const std::string& baseDir) {
  const Json doc = parseDocument(jsonText);
  if (!doc.is_object()) fail("", "expected a JSON object {...} at the top level, got " + describe(doc));

  // Format and version first: a newer file may have keys this version does not know.
  const auto format = doc.find("format");
  if (format == doc.end())
    fail("format", "missing; a scenario file starts with \"format\": \"rheoshape-scenario\"");
  if (!format->is_string() || format->get<std::string>() != kFormatName)
    fail("format", describe(*format) + " is not a RheoShape scenario (expected \"rheoshape-scenario\")");
  const auto version = doc.find("version");
  if (version == doc.end())
    fail("version", "missing; this RheoShape reads version " + std::to_string(kScenarioFormatVersion));
  if (const int v = toInt(*version, "version"); v != kScenarioFormatVersion)
    fail("version", "this file is format version " + std::to_string(v) + "; this RheoShape reads version " +
                        std::to_string(kScenarioFormatVersion));

  const Section top(doc, "",
                    {"format", "version", "name", "type", "object", "material", "target", "actuators",
                     "controller", "planner", "integrator", "gripper"});
  Scenario s;
  top.text("name", s.name);
  if (const Json* type = top.find("type")) {
    const std::string name = toText(*type, "type");
    if (name == "shaping") {
      s.type = ScenarioType::Shaping;
    } else if (name == "pick_and_place") {
      s.type = ScenarioType::PickAndPlace;
    } else {
      fail("type", "unknown scenario type " + quoteText(name) + " (known types: shaping, pick_and_place)");
    }
  }
  if (const Json* object = top.find("object")) {
    const Section o(*object, "object", {"shape", "mesh"});
    if (const Json* shape = o.find("shape")) readShape(*shape, "object.shape", s.initialShape);
    if (const Json* mesh = o.find("mesh")) readMesh(*mesh, "object.mesh", s.mesh);
  }
  if (const Json* material = top.find("material")) {
    const Section m(*material, "material", {"plant", "model"});
    if (const Json* plant = m.find("plant")) readMaterial(*plant, "material.plant", s.plant);
    // An absent model is the exact model: the controller knows the plant.
    s.model = s.plant;
    if (const Json* model = m.find("model")) readMaterial(*model, "material.model", s.model);
  }
  if (const Json* target = top.find("target")) readShape(*target, "target", s.target);
  if (const Json* actuators = top.find("actuators")) readActuators(*actuators, "actuators", s.actuators);
  if (const Json* controller = top.find("controller"))
    readController(*controller, "controller", s.controller);
  if (const Json* planner = top.find("planner")) readPlanner(*planner, "planner", s.planner);
  if (const Json* integrator = top.find("integrator"))
    readIntegrator(*integrator, "integrator", s.integrator);
  if (const Json* gripper = top.find("gripper")) readGripper(*gripper, "gripper", s.gripper);

  // Values.
  validateShape(s.initialShape, "object.shape");
  if (!s.mesh.file.empty()) s.mesh.file = resolvePath(baseDir, s.mesh.file);
  const MeshCounts mesh = meshCounts(s.mesh);
  s.mesh.boundaryNodes = mesh.boundary;  // for a file: what it holds, for whoever reads the spec next
  validateBeyondTheObject(s, mesh);
  return s;
}

void checkShape(const ShapeSpec& spec, const std::string& path) { validateShape(spec, path); }

void checkScenario(const Scenario& scenario, const Mesh* mesh) {
  validateShape(scenario.initialShape, "object.shape");
  validateBeyondTheObject(scenario, mesh ? countsOf(*mesh) : meshCounts(scenario.mesh));
}

void setEndTime(Scenario& scenario, double tEnd) {
  scenario.integrator.tEnd = tEnd;
  validateIntegrator(scenario, meshCounts(scenario.mesh));
}

Scenario loadScenario(const std::string& path) {
  const std::string text = readFileLimited(path, kMaxScenarioBytes, "scenario");
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return parseScenario(text, folder.empty() ? "." : folder);
}

namespace {

Json scenarioDocument(const Scenario& s, const std::string& meshFile) {
  Json doc;
  doc["format"] = kFormatName;
  doc["version"] = kScenarioFormatVersion;
  doc["name"] = s.name;
  doc["type"] = typeName(s.type);

  Json mesh;
  if (meshFile.empty()) {
    mesh["boundary_nodes"] = s.mesh.boundaryNodes;
    mesh["ring_nodes"] = s.mesh.ringNodes;
  } else {
    mesh["file"] = meshFile;
  }
  doc["object"] = {{"shape", shapeToJson(s.initialShape)}, {"mesh", mesh}};
  doc["material"] = {{"plant", materialToJson(s.plant)}, {"model", materialToJson(s.model)}};
  doc["target"] = shapeToJson(s.target);

  const ActuatorSpec& a = s.actuators;
  Json actuators;
  actuators["count"] = a.count;
  actuators["first_angle_deg"] = a.firstAngleDeg;
  actuators["nodes"] = a.nodes;
  actuators["base_radius_m"] = a.baseRadius;
  actuators["bases"] = vec2ListToJson(a.bases);
  actuators["elbow"] = a.elbowSign;
  Json arm;
  arm["l1_m"] = a.arm.l1;
  arm["l2_m"] = a.arm.l2;
  arm["m1_kg"] = a.arm.m1;
  arm["m2_kg"] = a.arm.m2;
  arm["lc1_m"] = a.arm.lc1;
  arm["lc2_m"] = a.arm.lc2;
  arm["I1_kg_m2"] = a.arm.I1;
  arm["I2_kg_m2"] = a.arm.I2;
  actuators["arm"] = arm;
  doc["actuators"] = actuators;

  const ControllerSpec& c = s.controller;
  Json robust;
  robust["enabled"] = c.robust.enabled;
  robust["q_position_per_s2"] = c.robust.qPosition;
  robust["q_velocity"] = c.robust.qVelocity;
  robust["lambda"] = c.robust.lambda;
  robust["mass_uncertainty"] = c.robust.massUncertainty;
  robust["tension_uncertainty"] = c.robust.tensionUncertainty;
  robust["disturbance_floor_m_per_s2"] = c.robust.disturbanceFloor;
  Json controller;
  controller["kp_per_s2"] = c.kp;
  controller["kd_per_s"] = c.kd;
  controller["robust"] = robust;
  doc["controller"] = controller;

  Json planner;
  planner["weight"] = vec2ToJson(s.planner.weight);
  planner["seed_samples"] = s.planner.seedSamples;
  planner["tolerance"] = s.planner.tolerance;
  doc["planner"] = planner;

  const IntegratorSpec& i = s.integrator;
  Json integrator;
  integrator["t_end_s"] = i.tEnd;
  integrator["sample_period_s"] = i.samplePeriod;
  integrator["frame_period_s"] = i.framePeriod;
  integrator["rel_tol"] = i.relTol;
  integrator["abs_tol_m"] = i.absTolPosition;
  integrator["max_step_s"] = i.maxStep;
  doc["integrator"] = integrator;

  const GripperSpec& g = s.gripper;
  Json gripper;
  gripper["friction_coefficient"] = g.frictionCoefficient;
  gripper["grip_force_N"] = g.gripForce;
  gripper["gravity_m_per_s2"] = g.gravity;
  gripper["fingertip_radius_m"] = g.fingertipRadius;
  gripper["pad"] = g.pad == PadType::Attached ? "attached" : "friction";
  gripper["shape_control"] = g.shapeControl;
  gripper["pick_position_m"] = vec2ToJson(g.pickPosition);
  gripper["place_position_m"] = vec2ToJson(g.placePosition);
  gripper["duration_s"] = g.duration;
  gripper["open_radius_m"] = g.openRadius;
  gripper["waypoints_m"] = vec2ListToJson(g.waypoints);
  gripper["approach_s"] = g.approachTime;
  gripper["close_s"] = g.closeTime;
  gripper["squeeze_s"] = g.squeezeTime;
  gripper["lift_s"] = g.liftTime;
  gripper["carry_s"] = g.carryTime;
  gripper["lower_s"] = g.lowerTime;
  gripper["open_s"] = g.openTime;
  Json walls = Json::array();
  for (const TrayWall& w : g.walls) walls.push_back(vec2ListToJson({w.lower, w.upper}));
  gripper["walls_m"] = walls;
  gripper["penetration_tolerance_m"] = g.penetrationTolerance;
  gripper["shape_kp_N_per_m"] = g.shapeKp;
  gripper["shape_kd_Ns_per_m"] = g.shapeKd;
  gripper["stick_stiffness_N_per_m"] = g.stickStiffness;
  gripper["macro_step_s"] = g.macroStep;
  doc["gripper"] = gripper;
  return doc;
}

}  // namespace

std::string scenarioToJson(const Scenario& scenario) {
  return scenarioDocument(scenario, scenario.mesh.file).dump(2, ' ', false, Json::error_handler_t::replace) +
         "\n";
}

void saveScenario(const Scenario& scenario, const std::string& path) {
  // A mesh file next to (or below) the scenario is written relative to it, so the pair can be
  // moved together; loadScenario resolves it back to the same absolute path.
  std::string meshFile = scenario.mesh.file;
  if (!meshFile.empty()) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path folder = fs::absolute(fs::path(path), ec).parent_path().lexically_normal();
    const fs::path mesh = fs::absolute(fs::path(meshFile), ec).lexically_normal();
    const fs::path relative = mesh.lexically_relative(folder);
    if (!ec && !relative.empty() && *relative.begin() != "..") meshFile = relative.string();
  }
  // Invalid UTF-8 (a name pasted from elsewhere) becomes U+FFFD rather than failing the save.
  writeFileAtomically(
      path, scenarioDocument(scenario, meshFile).dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  writeFileAtomically(path, [&text](const TextSink& write) { write(text); });
}

void writeFileAtomically(const std::string& requestedPath,
                         const std::function<void(const TextSink&)>& produce) {
  // Saving through a symbolic link replaces the file it points to, not the link.
  std::string path = requestedPath;
  std::error_code linkError;
  if (std::filesystem::is_symlink(requestedPath, linkError)) {
    const auto target = std::filesystem::weakly_canonical(requestedPath, linkError);
    if (!linkError) path = target.string();
  }
  std::string temporary = path + ".tmp-XXXXXX";
  const int fd = ::mkstemp(temporary.data());
  if (fd < 0)
    throw std::runtime_error("cannot save " + path +
                             ": cannot create a temporary file next to it: " + std::strerror(errno));

  bool open = true;
  bool abandoned = false;
  auto abandon = [&](const std::string& what) {
    const int error = errno;
    abandoned = true;
    if (open) ::close(fd);
    open = false;
    ::unlink(temporary.c_str());
    throw std::runtime_error("cannot save " + path + ": " + what + ": " + std::strerror(error));
  };

  // Keep the permissions of the file being replaced; a new file gets the usual 0666 minus umask
  // (mkstemp creates 0600).
  struct stat old {};
  const mode_t mode = ::stat(path.c_str(), &old) == 0 ? (old.st_mode & 07777) : newFileMode();
  if (::fchmod(fd, mode) != 0) abandon("cannot set the permissions of " + temporary);

  try {
    const TextSink write = [&](std::string_view text) {
      if (abandoned) throw std::runtime_error("cannot save " + path + ": an earlier write failed");
      std::size_t written = 0;
      while (written < text.size()) {
        const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
        if (n < 0) {
          if (errno == EINTR) continue;
          abandon("cannot write " + temporary);
        }
        written += static_cast<std::size_t>(n);
      }
    };
    produce(write);
    if (abandoned) throw std::runtime_error("cannot save " + path + ": a write failed");  // and was caught
  } catch (...) {
    if (!abandoned) {  // the producer failed: nothing of it may replace the file
      ::close(fd);
      ::unlink(temporary.c_str());
    }
    throw;
  }
  // The data must be on disk before the rename makes it the file: otherwise a crash could leave
  // an empty file under the old name.
  if (::fsync(fd) != 0) abandon("cannot flush " + temporary + " to disk");
  open = false;
  if (::close(fd) != 0) abandon("cannot close " + temporary);
  if (::rename(temporary.c_str(), path.c_str()) != 0) abandon("cannot rename " + temporary + " to " + path);

  // Make the rename itself durable. Best effort: some file systems refuse fsync on a folder.
  const std::string folder = std::filesystem::path(path).parent_path().string();
  const int dir = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace rheo
