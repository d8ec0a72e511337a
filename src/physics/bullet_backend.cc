#include "backends/bullet.h"
#include "physics/bullet_plant.h"
#include "physics/rigid_backend.h"

namespace formation {

Backend BulletBackend() {
  return RigidBodyBackend<BulletPlant>(
      "bullet", "Bullet rigid-body robots driven by the lag-model tracker (the reference)",
      BulletKeys(), [](const PhysicsConfig& physics) {
        return FormatNumber(physics.param("bullet", "solver_iterations")) + " solver iterations";
      });
}

}  // namespace formation
