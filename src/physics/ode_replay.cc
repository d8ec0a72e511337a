#include "physics/ode_replay.h"

#include <ode/ode.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <utility>

namespace formation {
namespace {

constexpr double kGravity = 9.81;  // [m/s²]
// A chassis tilted beyond this has flipped (as BulletPlant declares it).
constexpr double kFlippedTilt = 60.0;  // [deg]
// A sphere on a plane touches at one point; room for more in case of a bounce.
constexpr int kMaxContacts = 4;

double Degrees(double radians) { return radians * 180.0 / M_PI; }

// The chassis frame rotated by yaw about z, applied to a vector of it.
std::array<double, 3> Rotate(double yaw, double x, double y, double z) {
  return {std::cos(yaw) * x - std::sin(yaw) * y, std::sin(yaw) * x + std::cos(yaw) * y, z};
}

// ODE's global state is set up once per process, its collision scratch once per thread.
void PrepareOde() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
}

// The ODE objects of one replay, destroyed with it.
class OdeRobot {
 public:
  OdeRobot(const RobotModel& model, const RecordedDrive& drive, double ground_friction)
      : model_(model), wheel_mu_(model.wheel_friction * ground_friction) {
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0, 0, -kGravity);
    space_ = dSimpleSpaceCreate(nullptr);
    contacts_ = dJointGroupCreate(0);
    floor_ = dCreatePlane(space_, 0, 0, 1, 0);

    const double r = model.wheel_radius, yaw = drive.theta0;
    const std::array<double, 3>& com = model.chassis_com;
    // The chassis frame's origin is the axle midpoint at wheel-centre height.
    const auto at = [&](double x, double y, double z) {
      const std::array<double, 3> p = Rotate(yaw, x, y, z);
      return std::array<double, 3>{drive.x0 + p[0], drive.y0 + p[1], r + p[2]};
    };
    dMatrix3 rotation;
    dRFromAxisAndAngle(rotation, 0, 0, 1, yaw);
    const std::array<double, 3> forward = Rotate(yaw, 1, 0, 0);
    const std::array<double, 3> axle = Rotate(yaw, 0, 1, 0);

    chassis_ = dBodyCreate(world_);
    dMass mass;
    dMassSetParameters(&mass, model.chassis_mass, 0, 0, 0, model.chassis_inertia[0],
                       model.chassis_inertia[1], model.chassis_inertia[2], 0, 0, 0);
    dBodySetMass(chassis_, &mass);
    const std::array<double, 3> centre = at(com[0], com[1], com[2]);
    dBodySetPosition(chassis_, centre[0], centre[1], centre[2]);
    dBodySetRotation(chassis_, rotation);
    dBodySetLinearVel(chassis_, drive.v0 * forward[0], drive.v0 * forward[1], 0);
    for (const CasterSpec& caster : model.casters) {
      // Frictionless balls fixed to the chassis, `clearance` above the floor at rest.
      dGeomID ball = dCreateSphere(space_, caster.radius);
      dGeomSetBody(ball, chassis_);
      dGeomSetOffsetPosition(ball, caster.x - com[0], caster.y - com[1],
                             caster.radius + caster.clearance - r - com[2]);
    }

    // Wheels: discs of the model's inertia rolling on exact spheres, on hinges about the
    // chassis y axis (left at +y). Each hinge has the wheel first, so that its rate is the
    // wheel's spin relative to the chassis, forward rolling positive: Bullet's joint velocity.
    const double axial = 0.5 * model.wheel_mass * r * r, radial = model.wheel_mass * r * r / 4.0;
    for (int side = 0; side < 2; ++side) {
      const double y = (side == 0 ? 0.5 : -0.5) * model.track;
      dBodyID wheel = dBodyCreate(world_);
      dMassSetParameters(&mass, model.wheel_mass, 0, 0, 0, radial, axial, radial, 0, 0, 0);
      dBodySetMass(wheel, &mass);
      const std::array<double, 3> hub = at(0, y, 0);
      dBodySetPosition(wheel, hub[0], hub[1], hub[2]);
      dBodySetRotation(wheel, rotation);
      dBodySetLinearVel(wheel, drive.v0 * forward[0], drive.v0 * forward[1], 0);
      const double spin = drive.v0 / r;
      dBodySetAngularVel(wheel, spin * axle[0], spin * axle[1], 0);
      dGeomID sphere = dCreateSphere(space_, r);
      dGeomSetBody(sphere, wheel);
      dJointID hinge = dJointCreateHinge(world_, nullptr);
      dJointAttach(hinge, wheel, chassis_);
      dJointSetHingeAnchor(hinge, hub[0], hub[1], hub[2]);
      dJointSetHingeAxis(hinge, axle[0], axle[1], axle[2]);
      dJointSetHingeParam(hinge, dParamFMax, model.max_torque);
      dJointSetHingeParam(hinge, dParamVel, spin);
      wheels_[side] = sphere;
      motors_[side] = hinge;
    }
  }

  ~OdeRobot() {
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(space_);  // and its geoms
    dWorldDestroy(world_);  // and its bodies and joints
  }
  OdeRobot(const OdeRobot&) = delete;
  OdeRobot& operator=(const OdeRobot&) = delete;

  void Step(double left, double right, double h) {
    dJointSetHingeParam(motors_[0], dParamVel, left);
    dJointSetHingeParam(motors_[1], dParamVel, right);
    dSpaceCollide(space_, this, &OdeRobot::Touch);
    dWorldStep(world_, h);
    dJointGroupEmpty(contacts_);
  }

  // Axle midpoint and yaw; tilt of the chassis from upright [rad].
  void Pose(double* x, double* y, double* yaw, double* tilt) const {
    const dReal* p = dBodyGetPosition(chassis_);
    const dReal* m = dBodyGetRotation(chassis_);  // row-major 3x4
    const std::array<double, 3>& com = model_.chassis_com;
    *x = p[0] - (m[0] * com[0] + m[1] * com[1] + m[2] * com[2]);
    *y = p[1] - (m[4] * com[0] + m[5] * com[1] + m[6] * com[2]);
    *yaw = std::atan2(m[4], m[0]);
    *tilt = std::acos(std::clamp(m[10], -1.0, 1.0));
  }

 private:
  static void Touch(void* self, dGeomID a, dGeomID b) { static_cast<OdeRobot*>(self)->Touch(a, b); }
  // Only the floor touches anything: the wheels roll on it, the casters slide on it.
  void Touch(dGeomID a, dGeomID b) {
    if (b == floor_) std::swap(a, b);
    if (a != floor_) return;
    const bool wheel = b == wheels_[0] || b == wheels_[1];
    std::array<dContact, kMaxContacts> contact{};
    const int count = dCollide(a, b, kMaxContacts, &contact[0].geom, sizeof(dContact));
    for (int i = 0; i < count; ++i) {
      // Coulomb friction with the normal force of the solve (a pyramid), as Bullet combines it.
      contact[i].surface.mode = wheel ? dContactApprox1 : 0;
      contact[i].surface.mu = wheel ? wheel_mu_ : 0.0;
      dJointID joint = dJointCreateContact(world_, contacts_, &contact[i]);
      dJointAttach(joint, dGeomGetBody(contact[i].geom.g1), dGeomGetBody(contact[i].geom.g2));
    }
  }

  const RobotModel& model_;
  double wheel_mu_;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID floor_ = nullptr;
  dBodyID chassis_ = nullptr;
  std::array<dGeomID, 2> wheels_{};
  std::array<dJointID, 2> motors_{};
};

}  // namespace

OdeReplayEnd ReplayInOde(const RecordedDrive& drive, const RobotModel& model,
                         double ground_friction) {
  PrepareOde();
  OdeRobot robot(model, drive, ground_friction);
  OdeReplayEnd end;
  double x = drive.x0, y = drive.y0, yaw = 0, tilt = 0;
  double heading = drive.theta0, yaw_before = std::remainder(drive.theta0, 2.0 * M_PI);
  for (const auto& [left, right] : drive.targets) {
    robot.Step(left, right, drive.h);
    robot.Pose(&x, &y, &yaw, &tilt);
    end.max_tilt = std::max(end.max_tilt, Degrees(tilt));
    if (!std::isfinite(x) || !std::isfinite(y) || end.max_tilt > kFlippedTilt) {
      end.fault = "the ODE replay went unstable or flipped the robot";
      break;
    }
    heading += std::remainder(yaw - yaw_before, 2.0 * M_PI);
    yaw_before = yaw;
  }
  end.x = x;
  end.y = y;
  end.theta = heading;
  return end;
}

ReplayGap BodyAgainstOde(const RecordedDrive& drive, const RobotModel& model,
                         double ground_friction) {
  const OdeReplayEnd end = ReplayInOde(drive, model, ground_friction);
  WheelReplay reference = ReplayOnKinematics(drive, model);  // for the distance and the turn
  reference.x = end.x;
  reference.y = end.y;
  reference.theta = end.theta;
  ReplayGap gap = GapTo(reference, drive.x, drive.y, drive.theta);
  gap.fault = end.fault;
  return gap;
}

}  // namespace formation
