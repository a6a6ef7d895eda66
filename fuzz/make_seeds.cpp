// Writes seed inputs for fuzz_mesh and fuzz_shape from scenario files, so that the fuzzers start from
// the bundled scenarios' meshes and shapes rather than from nothing (fuzz_scenario takes the scenario
// files themselves; run.sh copies them).
//
//   make_seeds MESH_DIR SHAPE_DIR SCENARIO.json...
#include "core/mesh.h"
#include "core/scenario.h"
#include "core/shape.h"
#include "fuzz/fuzz_shape_input.h"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

void writeBytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void writeShape(const std::filesystem::path& path, const rheo::ShapeSpec& spec) {
  const std::vector<std::uint8_t> bytes = rheo::fuzz::encodeShape(spec, 0.3);
  writeBytes(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s MESH_DIR SHAPE_DIR SCENARIO.json...\n", argv[0]);
    return 2;
  }
  const std::filesystem::path meshDir = argv[1];
  const std::filesystem::path shapeDir = argv[2];
  int written = 0;
  try {
    std::filesystem::create_directories(meshDir);
    std::filesystem::create_directories(shapeDir);
    // A small mesh as well: mutations of a short input reach more of the checks per second.
    rheo::MeshSpec small;
    small.boundaryNodes = 6;
    small.ringNodes = {};
    writeBytes(meshDir / "small-hexagon.json",
               rheo::meshToJson(rheo::generateMesh(*rheo::makeCurve(rheo::paperCircle()), small)));
    ++written;
    for (int k = 3; k < argc; ++k) {
      const std::filesystem::path file = argv[k];
      const std::string stem = file.stem().string();
      const rheo::Scenario scenario = rheo::loadScenario(file.string());
      const auto curve = rheo::makeCurve(scenario.initialShape);
      writeBytes(meshDir / (stem + ".json"), rheo::meshToJson(rheo::generateMesh(*curve, scenario.mesh)));
      writeShape(shapeDir / (stem + "-initial.bin"), scenario.initialShape);
      writeShape(shapeDir / (stem + "-target.bin"), scenario.target);
      written += 3;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 1;
  }
  std::printf("make_seeds: %d seed files\n", written);
  return 0;
}
