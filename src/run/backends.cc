#include "run/backends.h"

#include <map>

#include "backends/bullet.h"
#include "backends/ode.h"
#include "common/error.h"
#include "common/number_format.h"
#include "model/model_cache.h"
#include "physics/bullet_plant.h"
#include "physics/ode_plant.h"
#include "physics/tracker_csv.h"
#include "plant/ideal_plant.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

// The footprint radius of each robot's model, for a scene with obstacles (none otherwise: the
// ideal model reads no model file unless it has to).
std::vector<double> FootprintRadii(const Scene& scene) {
  std::vector<double> radii;
  if (scene.obstacles.empty()) return radii;
  for (const SharedRobotModel& model : SceneRobotModels(scene)) {
    radii.push_back(model->footprint_radius());
  }
  return radii;
}

Backend IdealBackend() {
  Backend backend;
  backend.name = "ideal";
  backend.description = "the paper's model (1): unicycle with first-order lags";
  backend.log_bytes_per_row = 220.0;  // trajectory.csv ~190
  backend.build = [](const Scene& scene) {
    BuiltPlant built;
    built.plant = std::make_unique<IdealPlant>(scene, FootprintRadii(scene));
    built.open_logs = [](const std::string&) {
      return std::vector<std::unique_ptr<TrajectorySink>>();
    };
    built.memory_logs = [] {
      return std::vector<std::pair<std::string, std::unique_ptr<LogTableSink>>>();
    };
    return built;
  };
  backend.check = [](const Scene& scene) { IdealPlant plant(scene, FootprintRadii(scene)); };
  backend.describe = [](const Scene&) { return std::string("exact lag model, no contact"); };
  backend.start_warnings = [](const Scene&) { return std::vector<std::string>(); };
  return backend;
}

// A rigid-body backend of engine `Engine` (a RigidBodyPlant): tracker.csv beside the trajectory.
template <typename Engine>
Backend RigidBodyBackend(const std::string& name, const std::string& description,
                         const BackendKeys& keys,
                         const std::function<std::string(const PhysicsConfig&)>& solver) {
  Backend backend;
  backend.name = name;
  backend.description = description;
  backend.keys = keys.keys;
  backend.physics_engine = true;
  backend.log_bytes_per_row = 450.0;  // trajectory.csv ~190 + tracker.csv ~210
  backend.log_files = {"tracker.csv"};
  backend.build = [](const Scene& scene) {
    auto plant = std::make_unique<Engine>(scene);
    const RigidBodyPlant* rigid = plant.get();
    BuiltPlant built;
    built.open_logs = [&scene, rigid](const std::string& directory) {
      std::vector<std::unique_ptr<TrajectorySink>> logs;
      logs.push_back(std::make_unique<TrackerCsvWriter>(scene, *rigid, directory + "/tracker.csv"));
      return logs;
    };
    built.memory_logs = [rigid] {
      std::vector<std::pair<std::string, std::unique_ptr<LogTableSink>>> logs;
      logs.emplace_back("tracker", std::make_unique<TrackerColumns>(*rigid));
      return logs;
    };
    built.plant = std::move(plant);
    return built;
  };
  backend.check = [](const Scene& scene) { Engine::CheckScene(scene); };
  backend.describe = [solver](const Scene& scene) {
    const long steps = PhysicsStepsPerControl(scene.time, scene.physics);
    const PhysicsDisturbance disturbance = scene.physics.disturbance;
    return "physics at " + FormatNumber(static_cast<double>(steps) / scene.time.dt) + " Hz (" +
           std::to_string(steps) + " steps per control period, " + solver(scene.physics) +
           "), disturbances " +
           (disturbance == PhysicsDisturbance::kModel   ? "in the lag model"
            : disturbance == PhysicsDisturbance::kForce ? "as a force and torque on the chassis"
                                                        : "in the lag model and as a force and "
                                                          "torque on the chassis");
  };
  backend.start_warnings = [](const Scene& scene) { return RigidBodyStartWarnings(scene); };
  return backend;
}

Backend BulletBackend() {
  return RigidBodyBackend<BulletPlant>(
      "bullet", "Bullet rigid-body robots driven by the lag-model tracker (the reference)",
      BulletKeys(), [](const PhysicsConfig& physics) {
        return FormatNumber(physics.param("bullet", "solver_iterations")) + " solver iterations";
      });
}

Backend OdeBackend() {
  return RigidBodyBackend<OdePlant>(
      "ode", "the same robots in the Open Dynamics Engine, driven by the same tracker",
      OdeKeys(), [](const PhysicsConfig& physics) {
        return static_cast<OdeSolver>(physics.param("ode", "ode_solver")) == OdeSolver::kQuick
                   ? "dWorldQuickStep, " + FormatNumber(physics.param("ode", "ode_iterations")) +
                         " iterations"
                   : std::string("dWorldStep");
      });
}

}  // namespace

const std::vector<Backend>& Backends() {
  static const std::vector<Backend> backends = {IdealBackend(), BulletBackend(), OdeBackend()};
  return backends;
}

std::string BackendNames() {
  std::string names;
  for (const Backend& backend : Backends()) names += (names.empty() ? "" : ", ") + backend.name;
  return names;
}

const Backend& FindBackend(const std::string& name, const std::string& origin) {
  for (const Backend& backend : Backends()) {
    if (backend.name == name) return backend;
  }
  throw InputError(origin + " = " + Quoted(name) +
                   ": unknown backend; available: " + BackendNames());
}

}  // namespace formation
