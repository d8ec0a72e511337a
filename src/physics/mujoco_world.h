#pragma once
// A MuJoCo world as MuJoCo 2.2.2 builds one: from MJCF text and mesh files in a virtual file
// system (2.2.2 has no API to make a model in code). A world holds the floor, every obstacle
// and its robots in slots, each slot three bodies: the chassis on a free joint (its frame at
// the chassis's centre of mass, chassis axes), and two wheels on hinges about its y axis,
// driven by speed servos within the model's torque limit (MujocoWheelGain). Private to the
// MuJoCo backend.
//
// Contacts: the wheels, casters and chassis meet the floor and the obstacles through explicit
// contact pairs, whose friction is the product of the two surfaces' (as Bullet and ODE combine
// them; MuJoCo's own rule would take the larger); the casters' contacts are frictionless
// (condim 1). Chassis meet chassis by MuJoCo's default collision rule (the same friction on
// both sides).

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "model/robot_model.h"
#include "scene/scene.h"

namespace formation {

/// Where a slot's state is in a world's mjData: its joints' qpos and qvel, its actuators.
struct MujocoSlot {
  int chassis_body = 0;
  int qpos = 0;  ///< the free joint's 7 (position, quaternion w x y z), then the 2 wheels
  int qvel = 0;  ///< the free joint's 6 (linear in the world frame, angular in the body's)
  int wheel_qpos[2] = {0, 0};
  int wheel_qvel[2] = {0, 0};
  int actuator[2] = {0, 0};  ///< left, right
  int wheel_geom[2] = {0, 0};
};

/// The solver settings of a scene's physics section (backends/mujoco.h) and its step.
struct MujocoOptions {
  double timestep = 0.001;  ///< [s]
  int solver = 0;           ///< MujocoSolver
  int iterations = 100;
  int cone = 0;  ///< MujocoCone
};

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
using MujocoModel = std::unique_ptr<mjModel, MjModelDeleter>;

/// The MJCF text of a world whose slots hold robots of `slot_models` (in slot order), with
/// `scene`'s floor and obstacles. Mesh files are named chassis<j>.stl, j indexing `meshes`
/// (the distinct models, in the order they first appear in the slots).
std::string MujocoWorldXml(const Scene& scene, const std::vector<const RobotModel*>& slot_models,
                           const std::vector<const RobotModel*>& meshes,
                           const MujocoOptions& options);

/// Compiles that world. Throws InputError with MuJoCo's message when it refuses the model.
MujocoModel CompileMujocoWorld(const Scene& scene,
                               const std::vector<const RobotModel*>& slot_models,
                               const MujocoOptions& options);

/// Where slot `slot` of a world compiled by CompileMujocoWorld is in its model.
MujocoSlot MujocoSlotOf(const mjModel& model, int slot);

/// What each geom of such a world belongs to: the slot of a robot's, −1 for the floor, −2 − k
/// for obstacle k.
std::vector<int> MujocoGeomOwners(const mjModel& model, int obstacles);

/// The gains of a wheel's speed servo [N m s/rad]: the torque it gives per rad/s of error,
/// before the torque limit. The servo is an explicit torque (a <motor>) computed at every
/// physics step: MuJoCo 2.2.2 integrates a velocity servo (<velocity>, or joint damping)
/// implicitly, but its contact solver does not see that damping, and with the wheels on the
/// floor that lets the chassis run up to 2.5 times faster than its wheels roll (measured on the
/// diffbot: 1.45 m/s over wheels rolling at 0.59 m/s); it also clamps such a servo's force
/// before taking the implicit damping off it (a saturated wheel then gets a tenth of its
/// torque). An explicit servo is stable only below twice the inertia it moves per step, and a
/// wheel on the floor moves its half of the robot, one in the air only itself: the servo
/// closes 70 % of a wheel's error per step on the floor (as Bullet's and ODE's motors do) and
/// all of it in the air, by whether the wheel touched anything in the last step.
struct MujocoWheelGains {
  double on_the_floor = 0.0;
  double in_the_air = 0.0;
};
MujocoWheelGains MujocoWheelGain(const RobotModel& model, double timestep);

}  // namespace formation
