// What one sweep case costs apart from the runner: the paper scene shortened to 10 s, run in
// process through the run API, in memory and with a sweep's summary outputs. tools/bench_sweep.sh
// subtracts the in-memory time from a sweep's wall time per case to give the runner's overhead.

#include <benchmark/benchmark.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "common/input_file.h"
#include "run/run_scene.h"
#include "scene/scene_loader.h"
#include "sweep/sweep_file.h"
#include "sweep/sweep_runner.h"

namespace formation {
namespace {

Scene TenSecondPaperScene() {
  return LoadSceneFile(std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square.yaml",
                       {ParseSetOption("time.duration=10")});
}

// Building the plant and simulating: what `formation run` does in process, minus writing.
void BM_RunSceneInMemory(benchmark::State& state) {
  const Scene scene = TenSecondPaperScene();
  for (auto _ : state) {
    RunRequest request;
    request.scene = &scene;
    benchmark::DoNotOptimize(RunScene(request).summary.steps);
  }
}
BENCHMARK(BM_RunSceneInMemory)
    ->Unit(benchmark::kMillisecond)
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime();

// Loading the scene text with a case's overrides, as each sweep case does.
void BM_ParseSceneWithOverrides(benchmark::State& state) {
  const std::string path = std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square.yaml";
  const std::string text = ReadInputFile(path, "scene file", 1 << 20);
  const std::vector<SceneOverride> overrides = {ParseSetOption("time.duration=10"),
                                                ParseSetOption("leader.start.x=4.2")};
  for (auto _ : state) benchmark::DoNotOptimize(ParseScene(text, path, overrides).robots.size());
}
BENCHMARK(BM_ParseSceneWithOverrides)
    ->Unit(benchmark::kMillisecond)
    ->Threads(1)
    ->Threads(2)
    ->UseRealTime();

// One sweep case end to end, as the runner does it: resolve the case, load the scene with its
// overrides, run, write summary.json, scene.yaml, timing and row files, rename the directory.
// Minus BM_RunSceneInMemory, the runner's overhead per case, measured in the same process.
void BM_SweepCase(benchmark::State& state) {
  static const Sweep sweep = [] {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "sweep_bench";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir / "cases");
    std::ofstream(dir / "bench.yaml")
        << "name: bench\nscene: " << FORMATION_SOURCE_DIR
        << "/scenes/paper_square.yaml\nset: {time.duration: 10}\nrandom:\n  samples: 900000\n"
           "  seed: 1\n  draw: {leader.start.x: {uniform: [3.5, 4.5]}}\n";
    return LoadSweepFile((dir / "bench.yaml").string());
  }();
  static std::atomic<long> next{0};
  const std::string cases =
      (std::filesystem::temp_directory_path() / "sweep_bench" / "cases").string();
  for (auto _ : state) {
    const CaseOutcome outcome = RunSweepCase(sweep, next.fetch_add(1) % sweep.cases, cases,
                                             static_cast<int>(state.thread_index()), nullptr);
    if (!outcome.error.empty()) state.SkipWithError(outcome.error.c_str());
  }
}
BENCHMARK(BM_SweepCase)->Unit(benchmark::kMillisecond)->Threads(1)->Threads(2)->UseRealTime();

}  // namespace
}  // namespace formation

BENCHMARK_MAIN();
