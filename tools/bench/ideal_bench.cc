// Throughput of the ideal backend: robot-steps per second (one robot advanced by one control
// step, law and RK4 plant included) for formations of N followers, with logging off and on.
// Run through tools/bench.sh, which prints the table recorded in tools/BENCHMARKS.md.

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "formation/formation_controller.h"
#include "plant/ideal_plant.h"
#include "run/run_scene.h"
#include "scene/scene_loader.h"
#include "sim/simulator.h"
#include "sim/trajectory_csv.h"

namespace formation {
namespace {

// The paper's leader, path, gains and disturbance, with N followers on rings of slots behind it.
std::string WideFormationYaml(int followers, double duration) {
  std::string yaml = "name: wide\ntime: {duration: " + std::to_string(duration) +
                     ", dt: 0.001, log_every: 0.01}\n"
                     "controller: {v_max: 3.0, omega_max: 20.0}\n"
                     "disturbance: {v: \"sin(t)\", theta: \"sin(t)\"}\n"
                     "leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0.7853981634},"
                     " path: {x: \"-5*sin(t/5)\", y: \"t/5\"}}\nfollowers:\n";
  for (int i = 0; i < followers; ++i) {
    const double distance = 1.0 + 0.5 * (i / 16);
    const double angle = -1.2 + 2.4 * (i % 16) / 15.0;
    yaml += "  - {name: f" + std::to_string(i) + ", distance: " + std::to_string(distance) +
            ", angle: " + std::to_string(angle) +
            ", start: {x: " + std::to_string(-distance * std::cos(angle) + 0.1) +
            ", y: " + std::to_string(-distance * std::sin(angle) - 0.1) +
            ", v: 0.3, theta: 0.5}}\n";
  }
  return yaml;
}

// Robot-steps per second of the wide formation of `followers`, with or without the CSV log,
// on a pool of `threads` (the caller and threads − 1 workers; 1 = none).
void MeasureRobotSteps(benchmark::State& state, int followers, bool logging, int threads) {
  // About 2e7 robot-steps per run, at least 100 steps.
  const double duration = std::max(0.1, std::round(2e7 / (followers + 1) / 1000.0) / 1000.0);
  const Scene scene = ParseScene(WideFormationYaml(followers, duration), "bench.yaml");
  const FormationController controller(scene);
  IdealPlant plant(scene);
  std::unique_ptr<WorkerPool> workers;
  if (threads > 1) workers = std::make_unique<WorkerPool>(threads);
  long robot_steps = 0;
  for (auto _ : state) {
    RunOptions options;
    options.workers = workers.get();
    std::unique_ptr<TrajectoryCsvWriter> log;
    if (logging) {
      log = std::make_unique<TrajectoryCsvWriter>(scene, "/tmp/formation_bench_trajectory.csv");
      options.sink = log.get();
    }
    const RunSummary summary = Simulate(scene, controller, plant, options);
    if (summary.status != RunStatus::kOk) state.SkipWithError(summary.message.c_str());
    robot_steps += (summary.steps) * static_cast<long>(scene.robots.size());
  }
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(static_cast<double>(robot_steps), benchmark::Counter::kIsRate);
  state.counters["robots"] = static_cast<double>(scene.robots.size());
  state.counters["threads"] = threads;
}

void BM_IdealRobotSteps(benchmark::State& state) {
  MeasureRobotSteps(state, static_cast<int>(state.range(0)), state.range(1) != 0, 1);
}
BENCHMARK(BM_IdealRobotSteps)
    ->ArgsProduct({{4, 100, 1000, 10000}, {0, 1}})
    ->ArgNames({"followers", "log"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The same formations on a pool of threads (the caller and threads − 1 workers), logging off:
// the target is ≥ 1.8x at 10 000 robots on two.
void BM_IdealThreads(benchmark::State& state) {
  MeasureRobotSteps(state, static_cast<int>(state.range(0)), false,
                    static_cast<int>(state.range(1)));
}
BENCHMARK(BM_IdealThreads)
    ->ArgsProduct({{1000, 10000}, {1, 2}})
    ->ArgNames({"followers", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What sensing and communication cost: the same 1 + 100 robot formation, logging off, with
// everything ideal (0), a periodic, delayed and lossy link on every follower (1), and that plus
// noisy sensors on every robot (2). The bound: at most 1.5x of (0) with both on.
void BM_IdealPerception(benchmark::State& state) {
  const char* extra[] = {"", "communication: {period: 0.02, delay: 0.05, loss: 0.1}\n",
                         "communication: {period: 0.02, delay: 0.05, loss: 0.1}\n"
                         "sensing: {position: 0.01, heading: 0.005, speed: 0.02, "
                         "heading_rate: 0.01}\n"};
  const Scene scene =
      ParseScene(extra[state.range(0)] + WideFormationYaml(100, 20.0), "bench.yaml");
  const FormationController controller(scene);
  IdealPlant plant(scene);
  long robot_steps = 0;
  for (auto _ : state) {
    const RunSummary summary = Simulate(scene, controller, plant, RunOptions{});
    if (summary.status != RunStatus::kOk) state.SkipWithError(summary.message.c_str());
    robot_steps += summary.steps * static_cast<long>(scene.robots.size());
  }
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(static_cast<double>(robot_steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IdealPerception)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("perception")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The run API in memory on the paper scene, collecting trajectory.csv's columns: what
// formation.run(scene) does from Python (tools/bench_python.py compares the two).
void BM_RunApiPaperInMemory(benchmark::State& state) {
  const Scene scene = LoadSceneFile(FORMATION_SOURCE_DIR "/scenes/paper_square.yaml");
  for (auto _ : state) {
    TrajectoryColumns columns(scene);
    RunRequest request;
    request.scene = &scene;
    request.sinks = {&columns};
    const RunResult result = RunScene(request);
    benchmark::DoNotOptimize(columns.x.data());
    if (result.summary.status != RunStatus::kOk) state.SkipWithError("not ok");
  }
}
BENCHMARK(BM_RunApiPaperInMemory)->Unit(benchmark::kMillisecond)->UseRealTime();

// The paper scene as `formation run` does it: load, simulate 60 s, write the CSV.
void BM_PaperScene(benchmark::State& state) {
  for (auto _ : state) {
    const Scene scene = LoadSceneFile(FORMATION_SOURCE_DIR "/scenes/paper_square.yaml");
    const FormationController controller(scene);
    IdealPlant plant(scene);
    TrajectoryCsvWriter log(scene, "/tmp/formation_bench_paper.csv");
    RunOptions options;
    options.sink = &log;
    const RunSummary summary = Simulate(scene, controller, plant, options);
    log.Close();
    benchmark::DoNotOptimize(summary.steps);
  }
}
BENCHMARK(BM_PaperScene)->Unit(benchmark::kMillisecond)->UseRealTime();

// From a 10 000-robot scene file to the first step, as `formation run` goes: read and check
// the scene, write the resolved scene.yaml, build the law and the plant (issue 24's start-up).
// Each part alone beside the whole, so that the table says where start-up goes.
void BM_StartUp(benchmark::State& state) {
  const std::string path = "/tmp/formation_bench_startup_10k.yaml";
  if (std::FILE* file = std::fopen(path.c_str(), "w")) {
    const std::string yaml = WideFormationYaml(9999, 2.0);
    std::fwrite(yaml.data(), 1, yaml.size(), file);
    std::fclose(file);
  }
  const int part = static_cast<int>(state.range(0));
  const Scene loaded = LoadSceneFile(path);
  for (auto _ : state) {
    if (part == 0 || part == 1) {
      const Scene scene = LoadSceneFile(path);
      benchmark::DoNotOptimize(scene.robots.data());
    }
    if (part == 0 || part == 2) benchmark::DoNotOptimize(ResolvedSceneYaml(loaded).size());
    if (part == 0 || part == 3) {
      const FormationController controller(loaded);
      IdealPlant plant(loaded);
      benchmark::DoNotOptimize(&plant);
    }
  }
  state.counters["part"] = part;
}
BENCHMARK(BM_StartUp)->DenseRange(0, 3)->ArgName("part")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace formation

BENCHMARK_MAIN();
