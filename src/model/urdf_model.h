#pragma once
// Robots described in URDF, the format robot vendors ship, read with liburdfdom into the same
// RobotModel a model file gives. models/README.md ("URDF robots") says what is read from where.

#include <string>
#include <vector>

#include "model/robot_model.h"

namespace formation {

/// Reads `path` (a .urdf) and its sidecar `<stem>.formation.yaml` if there is one, into a
/// model in the chassis frame of robot_model.h. Throws InputError naming the file, the link or
/// joint and why, for every way the robot cannot be simulated (no wheel pair, more than two
/// candidate wheels, a wheel axis that is not horizontal, a zero or missing inertia, a mesh
/// that cannot be read, a robot that cannot stand).
/// `settings` (a scene's keys under `model:`) override the sidecar's. `package://NAME/...`
/// meshes are looked for in an ancestor folder of the URDF called NAME, then in the folders of
/// `search_path` (each holds NAME/ folders; a scene's `model_path`).
RobotModel LoadUrdfModel(const std::string& path, const ModelSettings& settings = {},
                         const std::vector<std::string>& search_path = {});

/// The sidecar file of a URDF: robot.urdf -> robot.formation.yaml.
std::string UrdfSidecarPath(const std::string& urdf_path);

}  // namespace formation
