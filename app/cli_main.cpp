// rheoshape-cli: the headless runner. Runs a scenario and writes its results, runs every bundled
// paper scenario, or validates a file. Exit codes: 0 success, 1 the run failed (diverged,
// unreachable), 2 bad input or usage.
#include "core/output.h"
#include "core/scenario.h"
#include "core/simulation.h"
#include "rheoshape/version.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

constexpr int kOk = 0, kRunFailed = 1, kBadInput = 2;

void usage(std::ostream& out) {
  out << "usage: rheoshape-cli run SCENARIO.json --out DIR [--t-end S]\n"
         "       rheoshape-cli paper --out DIR [--t-end S]\n"
         "       rheoshape-cli validate SCENARIO.json\n"
         "       rheoshape-cli --version\n";
}

// The bundled scenarios: $RHEOSHAPE_SCENARIO_DIR, the installed share folder, or the source tree.
fs::path scenarioDir(const char* argv0) {
  if (const char* env = std::getenv("RHEOSHAPE_SCENARIO_DIR")) return env;
  std::error_code ec;
  const fs::path exe =
      fs::canonical(fs::path(argv0).is_absolute() ? fs::path(argv0) : fs::path("/proc/self/exe"), ec);
  const fs::path installed = exe.parent_path().parent_path() / "share" / "rheoshape" / "scenarios";
  if (!ec && fs::is_directory(installed)) return installed;
  return RHEOSHAPE_SOURCE_SCENARIOS;
}

// Runs one scenario into dir. Returns the exit code.
int runOne(const std::string& path, const std::string& outDir, double tEnd, bool quiet = false) {
  rheo::Scenario scenario;
  try {
    scenario = rheo::loadScenario(path);
  } catch (const rheo::ScenarioError& e) {
    std::cerr << path << ": " << e.what() << "\n";
    return kBadInput;
  }
  try {
    if (tEnd > 0) rheo::setEndTime(scenario, tEnd);
  } catch (const rheo::ScenarioError& e) {
    std::cerr << path << " with --t-end " << tEnd << ": " << e.what() << "\n";
    return kBadInput;
  }
  std::unique_ptr<rheo::Simulation> sim;
  try {
    sim = std::make_unique<rheo::Simulation>(scenario, rheo::SetupMode::Batch);  // no frames: none is written
  } catch (const rheo::UnreachableError& e) {
    std::cerr << path << ": " << e.what() << "\n";
    return kRunFailed;
  } catch (const rheo::ScenarioError& e) {
    std::cerr << path << ": " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {  // the engine could not be set up for a reason not in the file
    std::cerr << path << ": cannot set up the run: " << e.what() << "\n";
    return kRunFailed;
  }
  // A folder that cannot be made is a usage error, found before the run rather than after it.
  std::error_code folderError;
  fs::create_directories(outDir, folderError);
  if (folderError || !fs::is_directory(outDir)) {
    std::cerr << "--out " << outDir << ": cannot make the folder"
              << (folderError ? ": " + folderError.message() : std::string(" (a file has that name)"))
              << "\n";
    return kBadInput;
  }
  // So is a folder this process cannot write into (read-only, another user's): a probe file, at once.
  std::string probe = (fs::path(outDir) / ".rheoshape-probe-XXXXXX").string();
  const int probeFd = ::mkstemp(probe.data());
  if (probeFd < 0) {
    std::cerr << "--out " << outDir << ": cannot write into the folder: " << std::strerror(errno) << "\n";
    return kBadInput;
  }
  ::close(probeFd);
  ::unlink(probe.c_str());
  const auto start = std::chrono::steady_clock::now();
  const rheo::RunStatus status = sim->run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rheo::RunInfo info;  // summary.json names the run by the scenario's name, as the GUI's export does
  info.scenarioFile = path;
  info.wallSeconds = wall;
  const std::string stem = fs::path(path).stem().string();  // for the one-line report below
  try {
    rheo::writeRunOutputs(*sim, info, outDir);
  } catch (const std::exception& e) {
    std::cerr << "cannot write results: " << e.what() << "\n";
    return kRunFailed;
  }
  const auto& last = sim->recording().samples.back();
  if (!quiet || status != rheo::RunStatus::Finished)
    std::printf(
        "%-36s %-8s t=%7.2f s  rms=%.3e m  area_err=%.3e m^2  boundary_err=%.3e m  steps=%ld  wall=%.3f s\n",
        stem.c_str(), rheo::toString(status).c_str(), sim->time(), last.rmsError, last.areaError,
        last.boundaryError, sim->steps(), wall);
  if (status != rheo::RunStatus::Finished) {
    std::cerr << stem << ": " << sim->message() << "\n";
    return kRunFailed;
  }
  std::printf("results in %s\n", outDir.c_str());
  return kOk;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    usage(std::cerr);
    return kBadInput;
  }
  const std::string command = args[0];
  if (command == "--version" || command == "-V") {
    std::printf("rheoshape-cli %s\n", rheo::kVersion);
    return kOk;
  }
  if (command == "--help" || command == "-h") {
    usage(std::cout);
    return kOk;
  }
  std::string out, file;
  double tEnd = -1.0;
  for (size_t k = 1; k < args.size(); ++k) {
    if ((args[k] == "--out" || args[k] == "--t-end") &&
        (command == "validate" || (args[k] == "--out" ? !out.empty() : tEnd > 0.0))) {
      // validate runs nothing; a second --out or --t-end would silently override the first.
      std::cerr << (command == "validate" ? "validate takes no " : "repeated ") << args[k] << "\n";
      usage(std::cerr);
      return kBadInput;
    }
    if (args[k] == "--out" && k + 1 < args.size()) {
      out = args[++k];
    } else if (args[k] == "--t-end" && k + 1 < args.size()) {
      char* end = nullptr;
      tEnd = std::strtod(args[++k].c_str(), &end);
      if (*end != '\0' || !(tEnd > 0.0) || tEnd > 1e5) {
        std::cerr << "--t-end: expected a number of seconds in (0, 1e5], got '" << args[k] << "'\n";
        return kBadInput;
      }
    } else if (file.empty() && args[k].rfind("--", 0) != 0) {
      file = args[k];
    } else {
      std::cerr << "unexpected argument '" << args[k] << "'\n";
      usage(std::cerr);
      return kBadInput;
    }
  }
  if (command == "validate") {
    if (file.empty()) return usage(std::cerr), kBadInput;
    try {
      const rheo::Scenario scenario = rheo::loadScenario(file);
      const rheo::Simulation sim(scenario);  // meshes, plans and checks every arm without running
      std::printf("%s: ok (%d nodes, %d elements, %zu actuators)\n", file.c_str(), sim.mesh().nodeCount(),
                  sim.mesh().elementCount(), sim.contacts().size());
      return kOk;
    } catch (const rheo::UnreachableError& e) {
      std::cerr << file << ": " << e.what() << "\n";
      return kRunFailed;
    } catch (const rheo::ScenarioError& e) {
      std::cerr << file << ": " << e.what() << "\n";
      return kBadInput;
    } catch (const std::exception& e) {
      std::cerr << file << ": cannot set up the run: " << e.what() << "\n";
      return kRunFailed;
    }
  }
  if (command == "run") {
    if (file.empty() || out.empty()) return usage(std::cerr), kBadInput;
    return runOne(file, out, tEnd);
  }
  if (command == "paper") {
    if (out.empty() || !file.empty()) return usage(std::cerr), kBadInput;
    const fs::path dir = scenarioDir(argv[0]);
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
      if (entry.path().extension() == ".json" && entry.path().filename().string().rfind("paper-", 0) == 0)
        files.push_back(entry.path());
    if (files.empty()) {
      std::cerr << "no paper scenarios in " << dir << "\n";
      return kBadInput;
    }
    std::sort(files.begin(), files.end());
    int worst = kOk;
    for (const fs::path& f : files)
      worst = std::max(worst, runOne(f.string(), (fs::path(out) / f.stem()).string(), tEnd));
    return worst;
  }
  std::cerr << "unknown command '" << command << "'\n";
  usage(std::cerr);
  return kBadInput;
}
