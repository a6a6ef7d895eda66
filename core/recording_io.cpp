#include "core/recording_io.h"

#include "core/scenario.h"  // writeFileAtomically

#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

namespace rheo {
namespace {

constexpr std::string_view kMagic = "RHEOREC\n";
constexpr std::string_view kTrailer = "END\n";
// Smallest encoded sizes, used to bound every count by the bytes that are left.
constexpr std::size_t kMinSampleBytes = 8 * 8 + 4 + 4;
constexpr std::size_t kFingerBytes = 6 * 8 + 1;
constexpr std::size_t kMinFrameBytes = 8 + 4 * 4;

class Writer {
public:
  void bytes(std::string_view b) { out_ += b; }
  void u8(std::uint8_t v) { out_ += static_cast<char>(v); }
  void u32(std::uint32_t v) { little(v, 4); }
  void u64(std::uint64_t v) { little(v, 8); }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void f32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u32(bits);
  }
  void count(std::size_t n) {
    if (n > UINT32_MAX) throw std::runtime_error("recording: a vector has more than 2^32 entries");
    u32(static_cast<std::uint32_t>(n));
  }
  void floats(const std::vector<float>& v) {
    count(v.size());
    for (float x : v) f32(x);
  }
  std::string take() { return std::move(out_); }

private:
  void little(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_ += static_cast<char>((v >> (8 * i)) & 0xff);
  }
  std::string out_;
};

class Reader {
public:
  explicit Reader(std::string_view in) : in_(in) {}
  std::size_t left() const { return in_.size() - pos_; }
  std::string_view bytes(std::size_t n, const char* what) {
    need(n, what);
    const std::string_view b = in_.substr(pos_, n);
    pos_ += n;
    return b;
  }
  std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(bytes(1, what)[0]); }
  std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(little(4, what)); }
  std::uint64_t u64(const char* what) { return little(8, what); }
  double f64(const char* what) {
    const std::uint64_t bits = u64(what);
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  float f32(const char* what) {
    const std::uint32_t bits = u32(what);
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  /// A count of items of at least itemBytes each, refused when the rest of the file cannot hold them.
  std::size_t count(std::uint64_t n, std::size_t itemBytes, const char* what) {
    if (n > left() / itemBytes)
      throw RecordingFormatError("recording: corrupt " + std::string(what) + " count " + std::to_string(n) +
                                 " at byte " + std::to_string(pos_) + " (only " + std::to_string(left()) +
                                 " bytes left)");
    return static_cast<std::size_t>(n);
  }
  std::vector<float> floats(const char* what) {
    std::vector<float> v(count(u32(what), 4, what));
    for (float& x : v) x = f32(what);
    return v;
  }

private:
  void need(std::size_t n, const char* what) {
    if (n > left())
      throw RecordingFormatError("recording: truncated: " + std::string(what) + " at byte " +
                                 std::to_string(pos_) + " needs " + std::to_string(n) +
                                 " bytes, the file has " + std::to_string(in_.size()));
  }
  std::uint64_t little(int n, const char* what) {
    const std::string_view b = bytes(static_cast<std::size_t>(n), what);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i)
      v |= std::uint64_t(static_cast<unsigned char>(b[static_cast<std::size_t>(i)])) << (8 * i);
    return v;
  }
  std::string_view in_;
  std::size_t pos_ = 0;
};

void writeSample(Writer& w, const Sample& s) {
  for (double v : {s.t, s.rmsError, s.area, s.areaError, s.boundaryError, s.pose.x(), s.pose.y(), s.pose.z()})
    w.f64(v);
  w.count(s.contactForce.size());
  for (const auto& f : s.contactForce) w.f64(f.x()), w.f64(f.y());
  w.count(s.fingers.size());
  for (const FingerSample& f : s.fingers) {
    for (double v : {f.position.x(), f.position.y(), f.force.x(), f.force.y(), f.normal, f.tangential})
      w.f64(v);
    w.u8(f.slip ? 1 : 0);
  }
}

Sample readSample(Reader& r) {
  Sample s;
  s.t = r.f64("sample");
  s.rmsError = r.f64("sample");
  s.area = r.f64("sample");
  s.areaError = r.f64("sample");
  s.boundaryError = r.f64("sample");
  for (int i = 0; i < 3; ++i) s.pose[i] = r.f64("sample pose");
  s.contactForce.resize(r.count(r.u32("contact forces"), 16, "contact force"));
  for (auto& f : s.contactForce) {
    f.x() = r.f64("contact force");
    f.y() = r.f64("contact force");
  }
  s.fingers.resize(r.count(r.u32("fingers"), kFingerBytes, "finger"));
  for (FingerSample& f : s.fingers) {
    f.position.x() = r.f64("finger");
    f.position.y() = r.f64("finger");
    f.force.x() = r.f64("finger");
    f.force.y() = r.f64("finger");
    f.normal = r.f64("finger");
    f.tangential = r.f64("finger");
    const std::uint8_t slip = r.u8("finger slip");
    if (slip > 1) throw RecordingFormatError("recording: corrupt finger slip flag " + std::to_string(slip));
    f.slip = slip == 1;
  }
  return s;
}

}  // namespace

std::string encodeRecording(const Recording& recording) {
  Writer w;
  w.bytes(kMagic);
  w.u32(kRecordingFormatVersion);
  w.u64(recording.samples.size());
  for (const Sample& s : recording.samples) writeSample(w, s);
  w.u64(recording.frames.size());
  for (const Frame& f : recording.frames) {
    w.f64(f.t);
    w.floats(f.nodes);
    w.floats(f.tension);
    w.floats(f.armAngles);
    w.floats(f.fingers);
  }
  w.bytes(kTrailer);
  return w.take();
}

Recording decodeRecording(std::string_view bytes) {
  Reader r(bytes);
  if (r.left() < kMagic.size() || r.bytes(kMagic.size(), "header") != kMagic)
    throw RecordingFormatError("recording: not a RheoShape recording (bad header)");
  const std::uint32_t version = r.u32("version");
  if (version != kRecordingFormatVersion)
    throw RecordingFormatError("recording: unsupported version " + std::to_string(version) +
                               " (this build reads version " + std::to_string(kRecordingFormatVersion) + ")");
  Recording recording;
  recording.samples.resize(r.count(r.u64("sample count"), kMinSampleBytes, "sample"));
  for (Sample& s : recording.samples) s = readSample(r);
  recording.frames.resize(r.count(r.u64("frame count"), kMinFrameBytes, "frame"));
  for (Frame& f : recording.frames) {
    f.t = r.f64("frame");
    f.nodes = r.floats("frame nodes");
    f.tension = r.floats("frame tension");
    f.armAngles = r.floats("frame arm angles");
    f.fingers = r.floats("frame fingers");
  }
  if (r.bytes(kTrailer.size(), "end marker") != kTrailer)
    throw RecordingFormatError("recording: corrupt end marker");
  if (r.left() != 0)
    throw RecordingFormatError("recording: " + std::to_string(r.left()) + " unexpected bytes after the end");
  return recording;
}

void saveRecording(const Recording& recording, const std::string& path) {
  writeFileAtomically(path, encodeRecording(recording));
}

Recording loadRecording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RecordingFormatError(path + ": cannot open the recording");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw RecordingFormatError(path + ": cannot read the recording");
  try {
    return decodeRecording(text.str());
  } catch (const RecordingFormatError& e) {
    throw RecordingFormatError(path + ": " + e.what());
  }
}

}  // namespace rheo
