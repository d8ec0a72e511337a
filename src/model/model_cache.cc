#include "model/model_cache.h"

#include <filesystem>
#include <map>
#include <mutex>

#include "common/error.h"
#include "common/number_format.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

struct CachedFile {
  std::uintmax_t size = 0;
  std::filesystem::file_time_type written;
  SharedRobotModel model;
};

// The settings as part of the cache's key.
std::string SettingsKey(const ModelSettings& settings) {
  std::string key;
  for (const std::optional<double>& value :
       {settings.heading_gain, settings.speed_gain, settings.friction, settings.max_torque,
        settings.max_speed, settings.caster_clearance}) {
    key += value ? "|" + FormatNumber(*value) : "|-";
  }
  return key;
}

// The search path as part of the cache's key: another path may find other meshes.
std::string SearchPathKey(const std::vector<std::string>& search_path) {
  std::string key;
  for (const std::string& folder : search_path) key += "|" + std::to_string(folder.size()) + ":" + folder;
  return key;
}

}  // namespace

SharedRobotModel CachedRobotModel(const std::string& path, const ModelSettings& settings,
                                  const std::vector<std::string>& search_path) {
  static std::mutex mutex;
  static std::map<std::string, CachedFile> cache;
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  const auto written = std::filesystem::last_write_time(path, error);
  if (error) return std::make_shared<const RobotModel>(LoadRobotModel(path, settings, search_path));  // why
  const std::string key = path + SettingsKey(settings) + SearchPathKey(search_path);
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it != cache.end() && it->second.size == size && it->second.written == written) {
    return it->second.model;
  }
  CachedFile file{size, written,
                  std::make_shared<const RobotModel>(LoadRobotModel(path, settings, search_path))};
  cache[key] = file;
  return file.model;
}

std::vector<SharedRobotModel> SceneRobotModels(const Scene& scene) {
  std::vector<SharedRobotModel> models;
  models.reserve(scene.robots.size());
  // Robots of one model look it up (and stat its file) once: a formation is mostly one model.
  std::map<std::string, SharedRobotModel> seen;
  for (const RobotSpec& robot : scene.robots) {
    const std::string key = robot.model + SettingsKey(robot.model_settings);
    auto it = seen.find(key);
    if (it == seen.end()) {
      try {
        it = seen.emplace(key, CachedRobotModel(robot.model, robot.model_settings, scene.model_path)).first;
      } catch (const InputError& error) {
        throw InputError(ModelOrigin(scene, robot) + ": " + error.what());
      }
    }
    models.push_back(it->second);
  }
  return models;
}

Scene WithModelValues(const Scene& scene) {
  Scene out = scene;
  const std::vector<SharedRobotModel> models = SceneRobotModels(scene);
  for (size_t i = 0; i < out.robots.size(); ++i) {
    if (!IsUrdfPath(out.robots[i].model)) continue;
    const RobotModel& model = *models[i];
    ModelSettings& settings = out.robots[i].model_settings;
    settings.heading_gain = model.heading_gain;
    settings.speed_gain = model.speed_gain;
    settings.friction = model.wheel_friction;
    settings.max_torque = model.max_torque;
    settings.max_speed = model.max_speed;
  }
  return out;
}

}  // namespace formation
