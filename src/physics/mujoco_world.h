#pragma once
// A MuJoCo world as MuJoCo 2.2.2 builds one: from MJCF text and mesh files in a virtual file
// system (2.2.2 has no API to make a model in code). A world holds the floor, every obstacle
// and its robots in slots, each slot three bodies: the chassis on a free joint (its frame at
// the chassis's centre of mass, chassis axes), and two wheels on hinges about its y axis,
// driven by speed servos within the model's torque limit (StepMujocoWorld). Private to the
// MuJoCo backend.
//
// Contacts: the wheels, casters and chassis meet the floor and the obstacles through explicit
// contact pairs, whose friction is the product of the two surfaces' (as Bullet and ODE combine
// them; MuJoCo's own rule would take the larger); the casters' contacts are frictionless
// (condim 1). The pairs are stiffer than MuJoCo's default contacts (MujocoWorldXml says why).
// Chassis meet chassis by MuJoCo's default collision rule (the same friction on both sides),
// as stiff as MuJoCo allows.

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "model/robot_model.h"
#include "scene/scene.h"

namespace formation {

/// Where a slot's state is in a world's mjData: its joints' qpos and qvel.
struct MujocoSlot {
  int chassis_body = 0;
  int qpos = 0;  ///< the free joint's 7 (position, quaternion w x y z), then the 2 wheels
  int qvel = 0;  ///< the free joint's 6 (linear in the world frame, angular in the body's)
  int wheel_qpos[2] = {0, 0};
  int wheel_qvel[2] = {0, 0};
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

/// One physics step of a world (mj_step's stages, Euler's integrator), with each wheel's speed
/// servo driving its hinge's rate to `wheel_targets[dof]` [rad/s] (indexed by the hinge's dof;
/// other entries unread). Marks `saturated[dof]` for a servo that gave its whole torque.
///
/// A servo is the hinge's dry friction (frictionloss, at the torque limit) with its reference
/// moved from rest to the target rate: MuJoCo's constraint solver then solves it with the
/// contacts, as Bullet's and ODE's solvers solve their motors, and a saturated servo gives its
/// whole torque. MuJoCo 2.2.2's own velocity servos (<velocity>, or joint damping) are
/// integrated implicitly after the solver, which does not see them: with the wheels on the
/// floor the diffbot's chassis ran at 1.45 m/s over wheels rolling at 0.59 m/s, and a
/// forcelimited one is clamped before that damping is taken off (a tenth of its torque). An
/// explicit torque servo (a <motor> set every step) is stable only well below what the wheel
/// and the half robot it moves need per step: at 100 Hz it lagged 5.7 % on a speed step.
void StepMujocoWorld(const mjModel& model, mjData* data, const std::vector<double>& wheel_targets,
                     std::vector<char>* saturated);

}  // namespace formation
