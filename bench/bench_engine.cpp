// Engine speed on the bundled paper scenarios (issue 2's goals):
//  - whole runs on the batch path: Set 1 ellipse n36 (60 s) and Task 2 robust (200 s);
//  - wall time per simulated second on finer meshes of the same disc (145 ... 20 000 nodes);
//  - the interactive path: fixed 1/60 s slices of simulated time as the GUI advances them;
//  - the accuracy of each tolerance against a tight reference (how the default was chosen).
#include "core/scenario.h"
#include "core/simulation.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

rheo::Scenario bundled(const std::string& name) {
  return rheo::loadScenario(std::string(RHEOSHAPE_SOURCE_DIR "/resources/scenarios/") + name);
}

// The same disc on a finer hexagonal ring mesh of about `nodes` nodes: R rings of 6 k nodes and a
// boundary of 6 R, 1 + 3 R (R + 1) nodes in all (R = 18: 1 027, R = 40: 4 921, R = 81: 19 927). The
// object keeps its 0.87 kg, so each node weighs 0.87 kg / N (the plant's and the controller's); the
// elements keep k1, c1 and c2, which in a planar network keeps the material's moduli. (Until session 10
// every node kept 0.006 kg: a 120 kg disc at 19 927 nodes, which took 414 steps for the first 2 s
// instead of about 190.)
void fineDisc(rheo::Scenario& s, int nodes) {
  if (nodes <= 145) return;  // the paper's 145-node mesh
  int R = 1;
  while (1 + 3 * (R + 1) * (R + 2) <= nodes) ++R;
  s.mesh.ringNodes.clear();
  for (int k = 1; k < R; ++k) s.mesh.ringNodes.push_back(6 * k);
  s.mesh.boundaryNodes = 6 * R;
  const double mass = 145 * s.plant.nodeMass;  // kg, the paper's object
  s.plant.nodeMass = s.model.nodeMass = mass / (1 + 3 * R * (R + 1));
}

// A tolerance as toleranceAccuracy and the speed goal vary it: rel_tol, and abs_tol 1e-3 of it (m).
void setTolerance(rheo::Scenario& s, double relTol) {
  s.integrator.relTol = relTol;
  s.integrator.absTolPosition = relTol * 1e-3;
}

// The batch path as rheoshape-cli runs it: the samples, no frames (SetupMode::Batch). One Set 1 run
// records its frames too, as the GUI does (SetupMode::Run). relTol > 0 replaces the file's tolerances
// (setTolerance).
void wholeRun(benchmark::State& state, const char* file, rheo::SetupMode mode, double relTol = 0.0) {
  rheo::Scenario s = bundled(file);
  if (relTol > 0.0) setTolerance(s, relTol);
  long steps = 0;
  for (auto _ : state) {
    rheo::Simulation sim(s, mode);
    sim.run();
    steps = sim.steps();
    benchmark::DoNotOptimize(sim.recording().samples.back().rmsError);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["sim_s"] = s.integrator.tEnd;
}
constexpr rheo::SetupMode kBatch = rheo::SetupMode::Batch, kRun = rheo::SetupMode::Run;
BENCHMARK_CAPTURE(wholeRun, set1_ellipse_n36_60s, "paper-set1-ellipse-n36.json", kBatch)
    ->Unit(benchmark::kMillisecond);
// The speed goal is set at its accuracy, the final boundary within 1e-6 m of a tight reference:
// rel_tol 2e-3 is the loosest that stays within it (toleranceAccuracy/2/3/0; 3e-3 is over).
BENCHMARK_CAPTURE(wholeRun, set1_ellipse_n36_60s_within_1um, "paper-set1-ellipse-n36.json", kBatch, 2e-3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(wholeRun, set1_ellipse_n36_60s_with_frames, "paper-set1-ellipse-n36.json",
                  rheo::SetupMode::Run)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(wholeRun, set1_square_n36_60s, "paper-set1-square-n36.json", kBatch)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(wholeRun, task2_ellipse_robust_200s, "paper-task2-ellipse-robust.json", kBatch)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(wholeRun, task2_square_robust_200s, "paper-task2-square-robust.json", kBatch)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(wholeRun, task2_ellipse_nominal_200s, "paper-task2-ellipse-nominal.json", kBatch)
    ->Unit(benchmark::kMillisecond);

// Wall time per simulated second on finer meshes of the paper's disc (Set 1 ellipse, 36 points):
//  - over the first 2 s, the transient, the hardest part of a run (steps of 1e-4 ... 1e-2 s);
//  - over the whole 60 s run, as a user running the scenario sees it.
// direct: the reduced Newton systems by LU on every mesh (EngineChecks::directK), for comparison with
// the multigrid that large meshes get by default.
void perSimulatedSecond(benchmark::State& state, double tEnd, bool direct = false) {
  rheo::Scenario s = bundled("paper-set1-ellipse-n36.json");
  fineDisc(s, static_cast<int>(state.range(0)));
  s.integrator.tEnd = tEnd;
  int nodes = 0;
  long steps = 0;
  std::string statistics;
  for (auto _ : state) {
    rheo::EngineChecks checks;
    checks.directK = direct;
    rheo::Simulation sim(s, kBatch, checks);
    nodes = sim.mesh().nodeCount();
    sim.run();
    steps = sim.steps();
    statistics = sim.integratorStatistics();
    benchmark::DoNotOptimize(sim.recording().samples.back().rmsError);
  }
  // CVODE's counters: the setups (each a factorisation of K) and the convergence failures that cost
  // some of them are what grows with N besides the cost of one factorisation (docs/performance.md).
  state.SetLabel(statistics);
  state.counters["nodes"] = nodes;
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["wall_per_sim_s"] =
      benchmark::Counter(tEnd, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void meshSizes(benchmark::internal::Benchmark* b) {
  for (int nodes : {145, 1000, 2000, 5000, 10000, 20000}) b->Arg(nodes);
  // Real time: on large meshes the factorisations run on two threads (core/split_lu.h), and the
  // rates would otherwise come from the main thread's CPU time.
  b->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
}
BENCHMARK_CAPTURE(perSimulatedSecond, transient_2s, 2.0)->Apply(meshSizes);
BENCHMARK_CAPTURE(perSimulatedSecond, whole_run_60s, 60.0)->Apply(meshSizes);
BENCHMARK_CAPTURE(perSimulatedSecond, transient_2s_lu, 2.0, true)->Apply(meshSizes);
BENCHMARK_CAPTURE(perSimulatedSecond, whole_run_60s_lu, 60.0, true)->Apply(meshSizes);

// The GUI's path: advance by a fixed 1/60 s of simulated time per frame (real-time playback).
void interactiveFrame(benchmark::State& state) {
  rheo::Scenario s = bundled("paper-set1-ellipse-n36.json");
  s.integrator.tEnd = 1e5;
  rheo::Simulation sim(s);
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 60.0;
    sim.advanceTo(t);
    benchmark::DoNotOptimize(sim.snapshot().nodes.front());
    if (t > 10.0) {  // the first 10 s, transient included, over and over
      state.PauseTiming();
      sim.~Simulation();
      new (&sim) rheo::Simulation(s);
      t = 0.0;
      state.ResumeTiming();
    }
  }
}
BENCHMARK(interactiveFrame)->Unit(benchmark::kMicrosecond);

// Final-shape error of a tolerance against a rel_tol 1e-10 reference at the scenario's step limit, m
// (reported, not timed).
void toleranceAccuracy(benchmark::State& state) {
  rheo::Scenario s = bundled("paper-set1-ellipse-n36.json");
  // Arguments: rel_tol = range(0) x 10^-range(1); range(2) > 0 sets the step limit in tenths of a second.
  const double relTol =
      static_cast<double>(state.range(0)) * std::pow(10.0, -static_cast<double>(state.range(1)));
  // The reference's final nodes, once for all the arguments, at the scenario's step limit.
  static const auto reference = [&s] {
    rheo::Scenario ref = s;
    ref.integrator.relTol = 1e-10;
    ref.integrator.absTolPosition = 1e-13;
    rheo::Simulation sim(ref, kBatch);
    sim.run();
    return sim.snapshot().nodes;
  }();
  if (state.range(2) > 0) s.integrator.maxStep = 0.1 * static_cast<double>(state.range(2));
  double worst = 0.0;
  long steps = 0;
  for (auto _ : state) {
    setTolerance(s, relTol);
    rheo::Simulation sim(s, kBatch);
    sim.run();
    steps = sim.steps();
    const auto a = sim.snapshot().nodes;
    const auto& b = reference;
    worst = 0.0;
    for (size_t k = 0; k < a.size(); ++k) worst = std::max(worst, (a[k] - b[k]).norm());
  }
  state.counters["rel_tol"] = relTol;
  state.counters["max_step_s"] = s.integrator.maxStep;
  state.counters["final_error_m"] = worst;
  state.counters["steps"] = static_cast<double>(steps);
}
// Decades at the scenario's step limit (2 s) and at 0.5 s (the default of sessions 1-8), and the loose end
// near the 1e-6 m in finer steps.
BENCHMARK(toleranceAccuracy)
    ->ArgsProduct({{1}, benchmark::CreateDenseRange(2, 8, 1), {0, 5}})
    ->Args({2, 3, 0})
    ->Args({3, 3, 0})
    ->Args({5, 3, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
