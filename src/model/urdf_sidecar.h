#pragma once
// What a URDF does not carry (tracker gains, wheel friction and limits, caster clearance),
// from its sidecar file robot.formation.yaml and the scene's `model:` keys, which win.

#include <optional>
#include <string>

#include "scene/scene.h"

namespace formation {

/// A value the URDF does not carry, and where it was given.
struct GivenValue {
  double value = 0.0;
  std::string from;  ///< the sidecar's path, or "the scene's model: keys"
};

struct UrdfSidecar {
  std::string path = "(no sidecar)";
  std::string resembles;
  std::optional<GivenValue> heading_gain, speed_gain, friction, max_torque, max_speed, clearance;
};

/// The sidecar of `urdf_path` if there is one (UrdfSidecarPath), with `settings` over it.
/// Throws InputError naming the sidecar, the key and the constraint.
UrdfSidecar ReadUrdfSidecar(const std::string& urdf_path, const ModelSettings& settings);

}  // namespace formation
