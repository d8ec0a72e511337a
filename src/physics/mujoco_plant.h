#pragma once
// MuJoCo (Debian's libmujoco 2.2.2) as the rigid-body backend's engine (physics/rigid_plant.h
// has what every engine shares). Each world is an mjModel and its mjData, made from MJCF text
// in memory (physics/mujoco_world.h) for the robots it holds: 2.2.2 cannot add a body to a
// compiled model, so a world whose robots change is compiled again for its new robots (the
// compiled models are kept by what they hold: a world of k robots of one model is compiled
// once) and takes its robots' states (positions, velocities, wheel rates, servo targets)
// across. Worlds step on the run's threads, each mjData alone.
//
// The wheels' speed servos are rows of MuJoCo's own solver, within the model's torque limit
// (physics/mujoco_world.h, StepMujocoWorld, says why not MuJoCo's velocity servos).
// physics.mujoco_solver, mujoco_iterations
// and mujoco_cone (backends/mujoco.h) set MuJoCo's solver, its iterations and its friction
// cone. A step MuJoCo finds non-finite (it would reset the world and go on) ends the run as a
// fault, as does a contact list that overflows.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "physics/rigid_plant.h"
#include "plant/backend.h"

namespace formation {

class MujocoPlant final : public RigidBodyPlant {
 public:
  /// As BulletPlant: loads the models, checks the starts, builds `worlds` worlds (0: one per
  /// 8 robots, 1 to 128). Throws InputError, also when MuJoCo refuses a robot's model.
  explicit MujocoPlant(const Scene& scene, int worlds = 0);
  ~MujocoPlant() override;
  /// What the constructor checks, without building a world (for `validate`): also that
  /// MuJoCo compiles each robot model of the scene.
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

/// MuJoCo's registry entry (physics/mujoco_backend.cc; listed in src/CMakeLists.txt).
Backend MujocoBackend();

}  // namespace formation
