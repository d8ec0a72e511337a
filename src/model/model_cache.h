#pragma once
// Robot models shared across a run: a comparison's plants, the frames and the start checks all
// read the same model files, and a URDF with its meshes is worth reading once.

#include <memory>
#include <string>
#include <vector>

#include "model/robot_model.h"
#include "scene/scene.h"

namespace formation {

using SharedRobotModel = std::shared_ptr<const RobotModel>;

/// The model in `path` (with a scene's `settings` and `search_path`), read on first use and
/// kept for the process. A file changed on disk since (size or modification time) is read
/// again. Thread-safe. Throws as LoadRobotModel.
SharedRobotModel CachedRobotModel(const std::string& path, const ModelSettings& settings = {},
                                  const std::vector<std::string>& search_path = {});

/// Each robot's model of `scene`, in robot order (robots with the same file share one). Throws
/// InputError prefixed with where the scene chose the model.
std::vector<SharedRobotModel> SceneRobotModels(const Scene& scene);

/// `scene` with the values each URDF robot's model took from its sidecar or a default written
/// under its `model:` (tracker gains, wheel friction and limits), so that the resolved scene
/// states every value the run used. Model files state theirs already.
Scene WithModelValues(const Scene& scene);

}  // namespace formation
