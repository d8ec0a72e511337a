#include "model/model_cache.h"

#include <filesystem>
#include <map>
#include <mutex>

#include "common/error.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

struct CachedFile {
  std::uintmax_t size = 0;
  std::filesystem::file_time_type written;
  SharedRobotModel model;
};

}  // namespace

SharedRobotModel CachedRobotModel(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, CachedFile> cache;
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  const auto written = std::filesystem::last_write_time(path, error);
  if (error) return std::make_shared<const RobotModel>(LoadRobotModel(path));  // says why
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(path);
  if (it != cache.end() && it->second.size == size && it->second.written == written) {
    return it->second.model;
  }
  CachedFile file{size, written, std::make_shared<const RobotModel>(LoadRobotModel(path))};
  cache[path] = file;
  return file.model;
}

std::vector<SharedRobotModel> SceneRobotModels(const Scene& scene) {
  std::vector<SharedRobotModel> models;
  models.reserve(scene.robots.size());
  for (const RobotSpec& robot : scene.robots) {
    try {
      models.push_back(CachedRobotModel(robot.model));
    } catch (const InputError& error) {
      throw InputError(ModelOrigin(scene, robot) + ": " + error.what());
    }
  }
  return models;
}

}  // namespace formation
