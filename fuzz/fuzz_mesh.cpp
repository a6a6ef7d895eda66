// libFuzzer target: rheo::parseMeshJson on arbitrary bytes (fuzz_support.h says what counts as a bug).
// In strict mode, an accepted mesh must also survive meshToJson -> parseMeshJson unchanged.
#include "core/mesh.h"
#include "fuzz/fuzz_support.h"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

namespace {

constexpr const char* kTarget = "fuzz_mesh";

void checkRoundTrip(const rheo::Mesh& mesh) {
  const std::string written = rheo::meshToJson(mesh);
  std::string rewritten;
  try {
    rewritten = rheo::meshToJson(rheo::parseMeshJson(written));
  } catch (const std::exception& e) {
    rheo::fuzz::reportBug(kTarget, std::string("an accepted mesh, written back, is refused: ") + e.what());
  }
  if (rewritten != written) rheo::fuzz::reportBug(kTarget, "an accepted mesh reads back differently");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rheo::Mesh mesh = rheo::parseMeshJson(text);
    // The accessors the simulation calls first on a loaded mesh.
    if (!mesh.boundary.empty()) {
      const auto polygon = mesh.boundaryPolygon(mesh.nodes);
      static_cast<void>(rheo::polygonArea(polygon));
    }
    if (rheo::fuzz::strictMode()) checkRoundTrip(mesh);
  } catch (const rheo::ScenarioError&) {
    // The expected refusal, naming the field.
  } catch (const std::exception& e) {
    if (rheo::fuzz::strictMode()) {
      rheo::fuzz::reportBug(kTarget, std::string("refused without a ScenarioError: ") + e.what());
    }
  }
  return 0;
}
