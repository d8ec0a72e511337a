#include "run/ideal_backend.h"

#include "model/model_cache.h"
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

}  // namespace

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

}  // namespace formation
