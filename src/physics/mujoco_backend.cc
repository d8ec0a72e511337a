#include <mujoco/mujoco.h>

#include "backends/mujoco.h"
#include "physics/mujoco_plant.h"
#include "physics/rigid_backend.h"

namespace formation {

Backend MujocoBackend() {
  return RigidBodyBackend<MujocoPlant>(
      "mujoco",
      "the same robots in MuJoCo (soft contacts, implicit integration), driven by the same "
      "tracker",
      MujocoKeys(), [](const PhysicsConfig& physics) {
        return std::string("MuJoCo ") + mj_versionString() + ", solver " +
               MujocoWord("mujoco_solver", physics.param("mujoco", "mujoco_solver")) + ", " +
               FormatNumber(physics.param("mujoco", "mujoco_iterations")) +
               " iterations at most, " +
               MujocoWord("mujoco_cone", physics.param("mujoco", "mujoco_cone")) + " cone";
      });
}

}  // namespace formation
