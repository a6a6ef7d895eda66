// libFuzzer target: rheo::parseScenario on arbitrary bytes (fuzz_support.h says what counts as a bug).
// In strict mode, an accepted scenario must also survive scenarioToJson -> parseScenario unchanged:
// what the application saves, it must be able to open again.
#include "core/scenario.h"
#include "fuzz/fuzz_support.h"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <string>

namespace {

constexpr const char* kTarget = "fuzz_scenario";

void checkRoundTrip(const rheo::Scenario& scenario) {
  const std::string written = rheo::scenarioToJson(scenario);
  std::string rewritten;
  try {
    rewritten = rheo::scenarioToJson(rheo::parseScenario(written, rheo::fuzz::emptyBaseDir()));
  } catch (const std::exception& e) {
    rheo::fuzz::reportBug(kTarget, std::string("an accepted scenario, written back, is refused: ") +
                                       e.what() + "\n---- written:\n" + written);
  }
  if (rewritten != written) {
    rheo::fuzz::reportBug(kTarget, "an accepted scenario reads back differently:\n---- written:\n" + written +
                                       "\n---- read back and written again:\n" + rewritten);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const rheo::Scenario scenario = rheo::parseScenario(text, rheo::fuzz::emptyBaseDir());
    if (rheo::fuzz::strictMode()) checkRoundTrip(scenario);
  } catch (const rheo::ScenarioError&) {
    // The expected refusal, naming the field.
  } catch (const std::exception& e) {
    if (rheo::fuzz::strictMode()) {
      rheo::fuzz::reportBug(kTarget, std::string("refused without a ScenarioError: ") + e.what());
    }
  }
  return 0;
}
