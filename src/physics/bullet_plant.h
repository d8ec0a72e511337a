#pragma once
// The Bullet engine of the rigid-body backend (physics/rigid_plant.h has what every engine
// shares): every robot a btMultiBody, a chassis with its convex-hull collision shape and two
// wheels on revolute joints driven by velocity motors with a torque limit, passive ball casters
// each one constraint row against the floor (physics/caster_contact.h), on a static floor.
// Worlds are btMultiBodyDynamicsWorlds (physics/indexed_island_world.h) solved with
// physics.solver_iterations sequential-impulse iterations.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "physics/rigid_plant.h"
#include "plant/backend.h"

namespace formation {

class BulletPlant final : public RigidBodyPlant {
 public:
  /// Loads the robots' models and builds the worlds: `worlds` of them, or by default one per 8
  /// robots, at least 1 and at most 128. Throws InputError for a bad model file or mesh, or robots
  /// whose start footprints overlap.
  explicit BulletPlant(const Scene& scene, int worlds = 0);
  ~BulletPlant() override;
  /// What the constructor checks (models, meshes, overlapping starts), without building the
  /// world: for `validate`, so that a 50 000-robot scene is checked in seconds. Throws
  /// InputError like the constructor.
  static void CheckScene(const Scene& scene);

 private:
  void ClearWorlds() override;
  void BuildWorlds() override;
  void AddToWorld(int robot, int world) override;
  void RemoveFromWorld(int robot, int world) override;
  void DriveWheels(int robot, const WheelTargets& targets, const ChassisPush* push) override;
  void StepWorld(int world, double h, std::vector<std::pair<int, int>>* touching) override;
  BodyReading ReadBody(int robot, double h) const override;
  std::string EngineJson() const override;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Bullet's registry entry (physics/bullet_backend.cc; listed in src/CMakeLists.txt).
Backend BulletBackend();

}  // namespace formation
