#pragma once
// The Open Dynamics Engine as the rigid-body backend's engine (physics/rigid_plant.h has what
// every engine shares): each robot built as physics/ode_robot.h builds it, each world a dWorld
// (with its own threading object, so that worlds step on several threads at once) with a
// space for robot-robot and robot-obstacle contacts (simple up to 16 robots per world, hashed
// above) and the floor as a plane every robot touches directly. ODE's errors end the step
// and the run as a fault instead of aborting; its LCP warnings are counted (summary.json's
// ode_lcp_warnings). physics.ode_solver picks ODE's stepper: "step" (dWorldStep, a direct
// LCP solve) or "quick" (dWorldQuickStep, physics.ode_iterations SOR iterations).
//
// A robot moving between worlds is built again in its new world from its bodies' state
// (positions, rotations, velocities and motor targets; ODE keeps nothing else between steps).

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "physics/rigid_plant.h"
#include "plant/backend.h"

namespace formation {

class OdePlant final : public RigidBodyPlant {
 public:
  /// As BulletPlant: loads the models, checks the starts, builds `worlds` worlds (0: one per
  /// 8 robots, 1 to 128). Throws InputError.
  explicit OdePlant(const Scene& scene, int worlds = 0);
  ~OdePlant() override;
  /// What the constructor checks, without building a world (for `validate`).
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

/// ODE's registry entry (physics/ode_backend.cc; listed in src/CMakeLists.txt).
Backend OdeBackend();

}  // namespace formation
