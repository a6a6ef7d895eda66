// libFuzzer target: a ShapeSpec built from arbitrary bytes (format in fuzz_shape_input.h) through
// rheo::makeCurve, then what the shape editor and the mesher ask of every curve it accepts: area,
// self-intersection, a point and a tangent. makeCurve refusing a spec with std::invalid_argument is
// expected; a crash, a hang or a sanitizer report is a bug. Strict mode also holds makeCurve to its
// contract: any other exception type is a bug.
#include "core/shape.h"
#include "fuzz/fuzz_shape_input.h"
#include "fuzz/fuzz_support.h"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

namespace {
constexpr const char* kTarget = "fuzz_shape";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  double sigma = 0.0;
  const rheo::ShapeSpec spec = rheo::fuzz::decodeShape(data, size, &sigma);
  std::unique_ptr<rheo::ClosedCurve> curve;
  try {
    curve = rheo::makeCurve(spec);
  } catch (const std::invalid_argument&) {
    return 0;  // the expected refusal, naming the parameter
  } catch (const std::exception& e) {
    if (rheo::fuzz::strictMode()) {
      rheo::fuzz::reportBug(kTarget,
                            std::string("makeCurve refused without std::invalid_argument: ") + e.what());
    }
    return 0;
  }
  if (!curve) rheo::fuzz::reportBug(kTarget, "makeCurve returned no curve and threw nothing");
  try {
    static_cast<void>(curve->area());
    static_cast<void>(curve->selfIntersects());
    static_cast<void>(curve->point(sigma));
    static_cast<void>(curve->tangent(sigma));
  } catch (const std::exception& e) {
    // The curve was accepted, so questions about it should have answers; but an exception with a
    // message is not a memory-safety bug, so only strict mode holds it against the code.
    if (rheo::fuzz::strictMode()) {
      rheo::fuzz::reportBug(kTarget, std::string("an accepted curve threw: ") + e.what());
    }
  }
  return 0;
}
