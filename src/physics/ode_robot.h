#pragma once
// One robot of a model file as bodies of the Open Dynamics Engine (Debian's libode, double
// precision): the chassis of the model's mass and inertia at its centre of mass, two wheel
// bodies of the model's disc inertia rolling on exact spheres, on hinges about the chassis y
// axis with velocity motors at the model's torque limit, and the casters as frictionless
// spheres fixed to the chassis. The chassis collides with other robots and obstacles through
// the box that bounds its mesh. Contacts are Coulomb (ODE's friction pyramid scaled by the
// normal force, dContactApprox1) with the product of the two surfaces' frictions, as Bullet
// combines them.
//
// Used by the ODE backend (physics/ode_plant.h), whose worlds also replay another engine's
// wheel targets (RigidBodyPlant::ReplayWheelTargets) on the same robot.

#include <ode/ode.h>

#include <array>
#include <stdexcept>
#include <vector>

#include "model/robot_model.h"
#include "physics/body_reading.h"

namespace formation {

/// ODE's global state once per process (with the handlers below), its collision scratch once
/// per calling thread.
void PrepareOdeThread();

/// What ODE's error and internal-check handlers throw from inside a step (ODE would abort).
class OdeStepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// ODE's warning messages on this thread since the last call (LCP solves that failed on
/// degenerate contact rows: the step goes on with a partial solution).
long TakeOdeMessages();

/// One rigid body's state, enough to build it again in another world.
struct OdeBodyState {
  std::array<double, 3> position{};            ///< of the centre of mass [m]
  std::array<double, 4> rotation{1, 0, 0, 0};  ///< quaternion (w, x, y, z)
  std::array<double, 3> linear{};              ///< [m/s]
  std::array<double, 3> angular{};             ///< [rad/s]
};

/// A robot's state: chassis, left and right wheel, and the motors' targets [rad/s].
struct OdeRobotState {
  OdeBodyState chassis;
  std::array<OdeBodyState, 2> wheels;
  std::array<double, 2> targets{};
};

/// `model` at rest on the floor with its axle midpoint at (x, y), heading theta, driving
/// forward at v with its wheels rolling.
OdeRobotState OdeStartState(const RobotModel& model, double x, double y, double theta, double v);

/// What a geom belongs to, for the contact callbacks: a robot (>= 0) or obstacle k (−2 − k),
/// and its surface friction.
struct OdeGeomTag {
  int owner = 0;
  double friction = 0.0;
  bool wheel = false;  ///< a wheel sphere: rolls with friction on the floor
};

/// Collision categories: chassis boxes meet chassis boxes and obstacles, wheels only obstacles
/// (as under Bullet: a wheel sphere bulges sideways and would be a ramp for another chassis).
constexpr unsigned long kOdeChassisCategory = 1;
constexpr unsigned long kOdeWheelCategory = 2;
constexpr unsigned long kOdeObstacleCategory = 4;

/// Friction of chassis boxes (robot-robot contact), the same as Bullet's hulls.
constexpr double kOdeChassisFriction = 0.5;

/// Adds the Coulomb contacts (friction `friction`, none when 0) between geoms a and b to
/// `group` of `world`; returns how many touch. `soft`: a box's contacts (a little constraint
/// force mixing, see ode_robot.cc).
int AddOdeContacts(dWorldID world, dJointGroupID group, dGeomID a, dGeomID b, double friction,
                   bool soft);

/// The bodies, joints and geoms of one robot in one world, destroyed with it.
class OdeRobot {
 public:
  /// Builds `model` at `state` in `world`. The chassis box goes into `space` and the wheel
  /// spheres into `wheel_space` (null: none; they then touch only the floor), tagged with
  /// `chassis_tag` and `wheel_tag` (which must outlive the robot).
  OdeRobot(dWorldID world, dSpaceID space, dSpaceID wheel_space, const RobotModel& model,
           const OdeRobotState& state, const OdeGeomTag* chassis_tag, const OdeGeomTag* wheel_tag);
  ~OdeRobot();
  OdeRobot(const OdeRobot&) = delete;
  OdeRobot& operator=(const OdeRobot&) = delete;

  OdeRobotState State() const;
  void SetWheelTargets(double left, double right);
  /// A force along the chassis x axis at its centre of mass and a torque about the vertical.
  void Push(double forward_force, double yaw_torque);
  /// Contacts of the wheels, casters and chassis with the floor plane `floor`, floor
  /// friction `ground_friction`.
  void TouchFloor(dGeomID floor, double ground_friction, dJointGroupID group);

  /// The body now: axle midpoint and its velocity, chassis yaw, yaw rate, up axis, height of
  /// the centre of mass, and the wheels' spin relative to the chassis (forward rolling
  /// positive). torque_saturated is left false: the plant judges it from motor_torque.
  BodyReading reading() const;
  /// The same of a robot of `model` in `state` (between worlds), its wheels at their targets.
  static BodyReading ReadingOf(const RobotModel& model, const OdeRobotState& state);
  /// The torque the motor of wheel `side` applied in the last step, about its axis [N m].
  double motor_torque(int side) const;

 private:
  static BodyReading ReadingOf(const RobotModel& model, const double* position,
                               const double* rotation, const double* linear, const double* angular);
  const RobotModel& model_;
  dWorldID world_;
  dBodyID chassis_ = nullptr;
  std::array<dBodyID, 2> wheel_bodies_{};
  std::array<dJointID, 2> motors_{};
  std::array<dJointFeedback, 2> feedback_{};
  std::array<double, 2> targets_{};  // the wheel targets asked for [rad/s]
  // The wheels' rates read by reading() after a step, which SetWheelTargets then uses for the
  // next step instead of asking ODE again (the bodies have not moved in between); used once.
  mutable std::array<double, 2> rates_{};
  mutable bool rates_read_ = false;
  dGeomID box_ = nullptr;
  std::array<dGeomID, 2> wheels_{};
  std::vector<dGeomID> casters_;
};

}  // namespace formation
