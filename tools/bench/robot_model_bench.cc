// What real robots cost outside the step loop: reading a model (a model file, a URDF with its
// meshes; uncached), the four responses behind a scene's lag warnings (per model and backend,
// once per process in a run), and a whole `formation identify` ladder. Run through tools/bench.sh.

#include <benchmark/benchmark.h>

#include <string>

#include "model/robot_model.h"
#include "run/backends.h"
#include "run/identify.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

const char* const kModels[] = {"diffbot.yaml", "turtlebot3_burger/turtlebot3_burger.urdf",
                               "turtlebot3_waffle_pi/turtlebot3_waffle_pi.urdf",
                               "pioneer3dx/pioneer3dx.urdf"};

std::string ModelPath(int index) {
  return std::string(FORMATION_SOURCE_DIR) + "/models/" + kModels[index];
}

void BM_LoadRobotModel(benchmark::State& state) {
  const std::string path = ModelPath(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(LoadRobotModel(path));
  state.SetLabel(kModels[state.range(0)]);
}
BENCHMARK(BM_LoadRobotModel)->ArgNames({"model"})->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// The paper scene's robots (one model, one lag set) on Bullet (0) and ODE (1).
void BM_SceneLagCheck(benchmark::State& state) {
  const Scene scene = LoadSceneFile(FORMATION_SOURCE_DIR "/scenes/paper_square_limited.yaml");
  const RobotModel model = LoadRobotModel(scene.robots[0].model);
  const Backend& backend = FindBackend(state.range(0) == 0 ? "bullet" : "ode", "bench");
  for (auto _ : state) {
    benchmark::DoNotOptimize(CheckRealisedLags(scene.robots[0], model, scene, backend));
  }
}
BENCHMARK(BM_SceneLagCheck)->ArgNames({"engine"})->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

// `formation identify` of the Burger under Bullet (0) and ODE (1): the ladder and every step.
void BM_IdentifyBurger(benchmark::State& state) {
  IdentifyRequest request;
  request.model = ModelPath(1);
  request.backend = state.range(0) == 0 ? "bullet" : "ode";
  for (auto _ : state) benchmark::DoNotOptimize(IdentifyRobot(request));
}
BENCHMARK(BM_IdentifyBurger)
    ->ArgNames({"engine"})
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace formation

BENCHMARK_MAIN();
