// Real-time factor of the physics backends, Bullet and ODE side by side (simulated seconds per
// wall second, the whole step loop: formation layer, tracker, physics) for the limited paper
// scene and for formations of 100 and 1000 robots. Run through tools/bench.sh.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/worker_pool.h"
#include "formation/formation_controller.h"
#include "lattice_scene.h"
#include "model/robot_model.h"
#include "physics/bullet_plant.h"
#include "physics/mujoco_plant.h"
#include "physics/ode_plant.h"
#include "physics/wheel_replay.h"
#include "scene/scene_loader.h"
#include "sim/simulator.h"

namespace formation {
namespace {

// Engine 0 is Bullet, 1 ODE, 2 MuJoCo.
std::unique_ptr<RigidBodyPlant> MakePlant(int engine, const Scene& scene, int worlds = 0) {
  if (engine == 1) return std::make_unique<OdePlant>(scene, worlds);
  if (engine == 2) return std::make_unique<MujocoPlant>(scene, worlds);
  return std::make_unique<BulletPlant>(scene, worlds);
}

// The whole step loop of `engine` on `threads` (the formation layer's and the worlds'), with
// `worlds` worlds (0: the plant's default).
void Run(benchmark::State& state, int engine, const Scene& scene, int threads, int worlds = 0) {
  const FormationController controller(scene);
  const std::unique_ptr<RigidBodyPlant> built = MakePlant(engine, scene, worlds);
  RigidBodyPlant& plant = *built;
  WorkerPool workers(threads);
  RunOptions options;
  options.workers = &workers;
  double simulated = 0.0, wall = 0.0;
  for (auto _ : state) {
    const RunSummary summary = Simulate(scene, controller, plant, options);
    if (summary.status != RunStatus::kOk) state.SkipWithError(summary.message.c_str());
    simulated += summary.simulated_time;
    wall += summary.wall_time;
  }
  state.counters["real_time_factor"] = simulated / wall;
  state.counters["robots"] = static_cast<double>(scene.robots.size());
  state.counters["physics_hz"] = plant.physics_rate();
  state.counters["threads"] = threads;
  state.counters["engine"] = engine;
  state.counters["worlds"] = *std::max_element(plant.robot_worlds().begin(), plant.robot_worlds().end()) + 1;
}

void BM_BulletPaperSceneLimited(benchmark::State& state) {
  Scene scene = LoadSceneFile(FORMATION_SOURCE_DIR "/scenes/paper_square_limited.yaml");
  TimeConfig time = scene.time;
  time.duration = 10.0;
  OverrideTime(time, "benchmark", &scene);
  Run(state, static_cast<int>(state.range(0)), scene, static_cast<int>(state.range(1)),
      static_cast<int>(state.range(2)));
}
// Rows: one world on one thread (the physics before worlds were split), the default worlds
// on one thread, and on two.
void WorldRows(benchmark::internal::Benchmark* benchmark, std::vector<int64_t> before) {
  for (const auto& [threads, worlds] : {std::pair{1, 1}, {1, 0}, {2, 0}}) {
    std::vector<int64_t> args = before;
    args.push_back(threads);
    args.push_back(worlds);
    benchmark->Args(args);
  }
}

BENCHMARK(BM_BulletPaperSceneLimited)
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (const int engine : {0, 1, 2}) WorldRows(b, {engine});
    })
    ->ArgNames({"engine", "threads", "worlds"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_BulletLattice(benchmark::State& state) {
  const int followers = static_cast<int>(state.range(1));
  const double duration = followers >= 999 ? 0.5 : 2.0;
  Run(state, static_cast<int>(state.range(0)),
      ParseScene(LatticeYaml(followers, duration, 0.01), "lattice.yaml"),
      static_cast<int>(state.range(2)), static_cast<int>(state.range(3)));
}
BENCHMARK(BM_BulletLattice)
    ->Apply([](benchmark::internal::Benchmark* b) {
      for (const int engine : {0, 1, 2}) {
        for (const int followers : {3, 99, 999}) {
          // MuJoCo cannot hold 1000 robots in one world: 2.2.2's constraint matrices would
          // take some 10 GB (physics/mujoco_world.cc).
          if (engine == 2 && followers == 999) {
            b->Args({engine, followers, 1, 0});
            b->Args({engine, followers, 2, 0});
            continue;
          }
          WorldRows(b, {engine, followers});
        }
      }
    })
    ->ArgNames({"engine", "followers", "threads", "worlds"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// The cost of the physics rate and the solver iterations (`physics_envelope --rate-table`
// gives their accuracy): the 100-robot lattice in one world on one thread, control every
// 10 ms; and the 1000-robot lattice at 300 Hz, the rate the target was set at, on two
// threads.
void BM_BulletLatticeRate(benchmark::State& state) {
  const int followers = static_cast<int>(state.range(0));
  Scene scene =
      ParseScene(LatticeYaml(followers, followers >= 999 ? 0.5 : 2.0, 0.01), "lattice.yaml");
  scene.physics.rate = static_cast<double>(state.range(1));
  scene.physics.set_param("bullet", "solver_iterations", static_cast<double>(state.range(2)));
  const int threads = static_cast<int>(state.range(3));
  Run(state, 0, scene, threads, threads == 1 ? 1 : 0);
  state.counters["solver_iterations"] = scene.physics.param("bullet", "solver_iterations");
}
BENCHMARK(BM_BulletLatticeRate)
    ->ArgsProduct({{99}, {100, 300}, {10, 20}, {1}})
    ->Args({999, 300, 20, 2})
    ->ArgNames({"followers", "rate", "iterations", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// What a robot's physics step costs in each engine: two robots, one driven on the replay's
// S-curve for 12 s at 1000 Hz and one parked, with the tracker and no formation layer, in
// Bullet, ODE and MuJoCo (engine 0, 1, 2), and in ODE replaying Bullet's record of both robots'
// wheel targets without a tracker (engine 3, RigidBodyPlant::ReplayWheelTargets: the parked
// robot's wheels are held still).
void BM_EngineRobotStep(benchmark::State& state) {
  const int engine = static_cast<int>(state.range(0));
  const bool replay = engine == 3;
  constexpr double kDt = 0.001, kDuration = 12.0;
  const Scene scene = ParseScene(
      "name: two\ntime: {duration: 20.0, dt: 0.001, log_every: 0.01}\n"
      "leader: {name: a, start: {x: 0, y: 0, v: 1, theta: 0}, path: {x: \"t\", y: \"0\"}}\n"
      "followers:\n  - {name: b, distance: 1, angle: 0, start: {x: -10, y: 10, v: 0, theta: 0}}\n",
      "two.yaml");
  const long steps = std::lround(kDuration / kDt);
  std::string fault;
  BulletPlant recorder(scene);
  const RecordedDrive driven =
      DriveAndRecord(recorder, 1.0, ReplayDrives()[2].heading, kDt, steps, &fault);
  double wall = 0.0;
  long runs = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    if (replay) {
      OdePlant replayer(scene);
      double x = 0.0, y = 0.0, theta = 0.0;
      replayer.ReplayWheelTargets(driven, &x, &y, &theta, &fault);
      benchmark::DoNotOptimize(x + y + theta);
    } else {
      const std::unique_ptr<RigidBodyPlant> plant = MakePlant(engine, scene);
      benchmark::DoNotOptimize(
          DriveAndRecord(*plant, 1.0, ReplayDrives()[2].heading, kDt, steps, &fault));
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++runs;
  }
  if (!fault.empty()) state.SkipWithError(fault.c_str());
  state.counters["us_per_robot_step"] = wall * 1e6 / static_cast<double>(runs * 2 * steps);
}
BENCHMARK(BM_EngineRobotStep)
    ->ArgNames({"engine"})
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace
}  // namespace formation

BENCHMARK_MAIN();
