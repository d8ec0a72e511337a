#pragma once
// What the registry entry of every rigid-body engine shares: tracker.csv beside the
// trajectory, the start checks and warnings, and the line `validate` prints.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/number_format.h"
#include "physics/rigid_plant.h"
#include "physics/tracker_csv.h"
#include "plant/backend.h"

namespace formation {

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

}  // namespace formation
