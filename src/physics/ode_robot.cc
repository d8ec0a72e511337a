#include "physics/ode_robot.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <limits>
#include <mutex>

namespace formation {
namespace {

// A sphere on a plane touches at one point, a box at up to four, two boxes at up to eight.
constexpr int kMaxContacts = 8;
// The contacts of a box with another box or an obstacle are up to eight points on one face,
// rows that are linearly dependent: dWorldStep's LCP then fails ("LCP internal error, s <= 0")
// and lets the boxes pass through each other. A little constraint force mixing on those rows
// (ODE's manual suggests 1e-9 to 1) makes the problem well posed; it lets a box sink by
// CFM x force, 1e-5 m/(N s) x 100 N ~ 1 mm/s, against the ERP's correction of 20 % per step.
constexpr double kBoxContactCfm = 1e-4;
// Share of a wheel's speed error each motor closes per physics step, as Bullet's motors do
// (physics/bullet_plant.cc: a motor that closes all of it rocks the chassis every step).
constexpr double kMotorVelocityGain = 0.7;

// The chassis frame rotated by yaw about z, applied to a vector of it.
std::array<double, 3> Rotate(double yaw, double x, double y, double z) {
  return {std::cos(yaw) * x - std::sin(yaw) * y, std::sin(yaw) * x + std::cos(yaw) * y, z};
}

OdeBodyState ReadState(dBodyID body) {
  OdeBodyState state;
  const dReal* p = dBodyGetPosition(body);
  const dReal* q = dBodyGetQuaternion(body);
  const dReal* l = dBodyGetLinearVel(body);
  const dReal* a = dBodyGetAngularVel(body);
  state.position = {p[0], p[1], p[2]};
  state.rotation = {q[0], q[1], q[2], q[3]};
  state.linear = {l[0], l[1], l[2]};
  state.angular = {a[0], a[1], a[2]};
  return state;
}

void WriteState(dBodyID body, const OdeBodyState& state) {
  dBodySetPosition(body, state.position[0], state.position[1], state.position[2]);
  const dQuaternion q = {state.rotation[0], state.rotation[1], state.rotation[2],
                         state.rotation[3]};
  dBodySetQuaternion(body, q);
  dBodySetLinearVel(body, state.linear[0], state.linear[1], state.linear[2]);
  dBodySetAngularVel(body, state.angular[0], state.angular[1], state.angular[2]);
}

// The bounding box of the chassis mesh in the chassis frame: centre and size.
void MeshBox(const Mesh& mesh, std::array<double, 3>* centre, std::array<double, 3>* size) {
  std::array<double, 3> low, high;
  low.fill(std::numeric_limits<double>::infinity());
  high.fill(-std::numeric_limits<double>::infinity());
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    for (int k = 0; k < 3; ++k) {
      low[k] = std::min(low[k], static_cast<double>(mesh.positions[3 * v + k]));
      high[k] = std::max(high[k], static_cast<double>(mesh.positions[3 * v + k]));
    }
  }
  for (int k = 0; k < 3; ++k) {
    (*centre)[k] = 0.5 * (low[k] + high[k]);
    (*size)[k] = std::max(high[k] - low[k], 1e-3);
  }
}

thread_local long ode_messages = 0;

// ODE's messages are warnings of a step that went on (the LCP solver's "s <= 0" when
// contact rows are degenerate): counted, for summary.json, not printed.
void CountOdeMessage(int /*number*/, const char* /*format*/, va_list /*arguments*/) {
  ++ode_messages;
}

// ODE's errors and failed internal checks (a quaternion it cannot normalise once a body went
// non-finite) would abort the process: they end the step instead, and the run with a fault.
[[noreturn]] void ThrowOdeError(int /*number*/, const char* format, va_list arguments) {
  char text[512];
  std::vsnprintf(text, sizeof(text), format, arguments);
  throw OdeStepError(text);
}

}  // namespace

void PrepareOdeThread() {
  static std::once_flag once;
  std::call_once(once, [] {
    dInitODE2(0);
    dSetMessageHandler(&CountOdeMessage);
    dSetDebugHandler(&ThrowOdeError);
    dSetErrorHandler(&ThrowOdeError);
  });
  // Once per thread: the ODE plant asks on every step of every world, from whichever worker.
  thread_local bool prepared = false;
  if (!prepared) prepared = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
}

long TakeOdeMessages() {
  const long count = ode_messages;
  ode_messages = 0;
  return count;
}

OdeRobotState OdeStartState(const RobotModel& model, double x, double y, double theta, double v) {
  const double r = model.wheel_radius;
  const std::array<double, 3>& com = model.chassis_com;
  // The chassis frame's origin is the axle midpoint at wheel-centre height.
  const auto at = [&](double bx, double by, double bz) {
    const std::array<double, 3> p = Rotate(theta, bx, by, bz);
    return std::array<double, 3>{x + p[0], y + p[1], r + p[2]};
  };
  const std::array<double, 4> rotation = {std::cos(0.5 * theta), 0, 0, std::sin(0.5 * theta)};
  const std::array<double, 3> forward = Rotate(theta, 1, 0, 0);
  const std::array<double, 3> axle = Rotate(theta, 0, 1, 0);
  OdeRobotState state;
  state.chassis.position = at(com[0], com[1], com[2]);
  state.chassis.rotation = rotation;
  state.chassis.linear = {v * forward[0], v * forward[1], 0};
  const double spin = v / r;
  for (int side = 0; side < 2; ++side) {
    OdeBodyState& wheel = state.wheels[static_cast<size_t>(side)];
    wheel.position = at(0, (side == 0 ? 0.5 : -0.5) * model.track, 0);
    wheel.rotation = rotation;
    wheel.linear = state.chassis.linear;
    wheel.angular = {spin * axle[0], spin * axle[1], 0};
  }
  state.targets = {spin, spin};
  return state;
}

int AddOdeContacts(dWorldID world, dJointGroupID group, dGeomID a, dGeomID b, double friction,
                   bool soft) {
  std::array<dContact, kMaxContacts> contact{};
  const int count = dCollide(a, b, kMaxContacts, &contact[0].geom, sizeof(dContact));
  for (int i = 0; i < count; ++i) {
    // Coulomb friction with the normal force of the solve (a pyramid), as Bullet combines it.
    contact[i].surface.mode = friction > 0.0 ? dContactApprox1 : 0;
    contact[i].surface.mu = friction;
    if (soft) {
      contact[i].surface.mode |= dContactSoftCFM;
      contact[i].surface.soft_cfm = kBoxContactCfm;
    }
    dJointID joint = dJointCreateContact(world, group, &contact[i]);
    dJointAttach(joint, dGeomGetBody(contact[i].geom.g1), dGeomGetBody(contact[i].geom.g2));
  }
  return count;
}

OdeRobot::OdeRobot(dWorldID world, dSpaceID space, dSpaceID wheel_space, const RobotModel& model,
                   const OdeRobotState& state, const OdeGeomTag* chassis_tag,
                   const OdeGeomTag* wheel_tag)
    : model_(model), world_(world) {
  const double r = model.wheel_radius;
  const std::array<double, 3>& com = model.chassis_com;
  chassis_ = dBodyCreate(world);
  dMass mass;
  dMassSetParameters(&mass, model.chassis_mass, 0, 0, 0, model.chassis_inertia[0],
                     model.chassis_inertia[1], model.chassis_inertia[2], 0, 0, 0);
  dBodySetMass(chassis_, &mass);
  WriteState(chassis_, state.chassis);
  for (const CasterSpec& caster : model.casters) {
    // Frictionless balls fixed to the chassis, `clearance` above the floor at rest.
    dGeomID ball = dCreateSphere(nullptr, caster.radius);
    dGeomSetBody(ball, chassis_);
    dGeomSetOffsetPosition(ball, caster.x - com[0], caster.y - com[1],
                           caster.radius + caster.clearance - r - com[2]);
    casters_.push_back(ball);
  }
  std::array<double, 3> centre, size;
  MeshBox(model.chassis_mesh, &centre, &size);
  box_ = dCreateBox(space, size[0], size[1], size[2]);
  dGeomSetBody(box_, chassis_);
  dGeomSetOffsetPosition(box_, centre[0] - com[0], centre[1] - com[1], centre[2] - com[2]);
  dGeomSetData(box_, const_cast<OdeGeomTag*>(chassis_tag));
  dGeomSetCategoryBits(box_, kOdeChassisCategory);
  dGeomSetCollideBits(box_, kOdeChassisCategory | kOdeObstacleCategory);

  // Wheels: discs of the model's inertia rolling on exact spheres, on hinges about the
  // chassis y axis (left at +y). Each hinge has the wheel first, so that its rate is the
  // wheel's spin relative to the chassis, forward rolling positive: Bullet's joint velocity.
  const double axial = model.wheel_axial_inertia, radial = model.wheel_radial_inertia;
  const dReal* c = dBodyGetRotation(chassis_);  // row-major 3x4
  for (size_t side = 0; side < 2; ++side) {
    dBodyID wheel = dBodyCreate(world);
    dMassSetParameters(&mass, model.wheel_mass, 0, 0, 0, radial, axial, radial, 0, 0, 0);
    dBodySetMass(wheel, &mass);
    WriteState(wheel, state.wheels[side]);
    dGeomID sphere = dCreateSphere(wheel_space, r);
    dGeomSetBody(sphere, wheel);
    dGeomSetData(sphere, const_cast<OdeGeomTag*>(wheel_tag));
    dGeomSetCategoryBits(sphere, kOdeWheelCategory);
    dGeomSetCollideBits(sphere, kOdeObstacleCategory);
    dJointID hinge = dJointCreateHinge(world, nullptr);
    dJointAttach(hinge, wheel, chassis_);
    const std::array<double, 3>& hub = state.wheels[side].position;
    dJointSetHingeAnchor(hinge, hub[0], hub[1], hub[2]);
    dJointSetHingeAxis(hinge, c[1], c[5], c[9]);  // the chassis y axis
    dJointSetHingeParam(hinge, dParamFMax, model.max_torque);
    dJointSetHingeParam(hinge, dParamVel, state.targets[side]);
    targets_[side] = state.targets[side];
    dJointSetFeedback(hinge, &feedback_[side]);
    wheel_bodies_[side] = wheel;
    wheels_[side] = sphere;
    motors_[side] = hinge;
  }
}

OdeRobot::~OdeRobot() {
  for (dJointID motor : motors_) dJointDestroy(motor);
  for (dGeomID caster : casters_) dGeomDestroy(caster);
  for (dGeomID wheel : wheels_) dGeomDestroy(wheel);
  dGeomDestroy(box_);
  for (dBodyID wheel : wheel_bodies_) dBodyDestroy(wheel);
  dBodyDestroy(chassis_);
}

OdeRobotState OdeRobot::State() const {
  OdeRobotState state;
  state.chassis = ReadState(chassis_);
  for (size_t side = 0; side < 2; ++side) {
    state.wheels[side] = ReadState(wheel_bodies_[side]);
    state.targets[side] = targets_[side];
  }
  return state;
}

void OdeRobot::SetWheelTargets(double left, double right) {
  const double targets[2] = {left, right};
  for (size_t side = 0; side < 2; ++side) {
    const double rate = rates_read_ ? rates_[side] : dJointGetHingeAngleRate(motors_[side]);
    dJointSetHingeParam(motors_[side], dParamVel,
                        rate + kMotorVelocityGain * (targets[side] - rate));
    targets_[side] = targets[side];
  }
  rates_read_ = false;  // the step about to be taken moves the wheels
}

void OdeRobot::Push(double forward_force, double yaw_torque) {
  const dReal* m = dBodyGetRotation(chassis_);
  dBodyAddForce(chassis_, forward_force * m[0], forward_force * m[4], forward_force * m[8]);
  dBodyAddTorque(chassis_, 0, 0, yaw_torque);
}

void OdeRobot::TouchFloor(dGeomID floor, double ground_friction, dJointGroupID group) {
  for (dGeomID wheel : wheels_) {
    AddOdeContacts(world_, group, wheel, floor, model_.wheel_friction * ground_friction, false);
  }
  for (dGeomID caster : casters_) AddOdeContacts(world_, group, caster, floor, 0.0, false);
  AddOdeContacts(world_, group, box_, floor, kOdeChassisFriction * ground_friction, true);
}

BodyReading OdeRobot::reading() const {
  BodyReading reading = ReadingOf(model_, dBodyGetPosition(chassis_), dBodyGetRotation(chassis_),
                                  dBodyGetLinearVel(chassis_), dBodyGetAngularVel(chassis_));
  for (size_t side = 0; side < 2; ++side) rates_[side] = dJointGetHingeAngleRate(motors_[side]);
  rates_read_ = true;
  reading.wheel_left = rates_[0];
  reading.wheel_right = rates_[1];
  return reading;
}

BodyReading OdeRobot::ReadingOf(const RobotModel& model, const OdeRobotState& state) {
  const OdeBodyState& c = state.chassis;
  const dQuaternion q = {c.rotation[0], c.rotation[1], c.rotation[2], c.rotation[3]};
  dMatrix3 m;
  dQtoR(q, m);
  BodyReading reading = ReadingOf(model, c.position.data(), m, c.linear.data(), c.angular.data());
  reading.wheel_left = state.targets[0];
  reading.wheel_right = state.targets[1];
  return reading;
}

BodyReading OdeRobot::ReadingOf(const RobotModel& model, const double* position,
                                const double* rotation, const double* linear,
                                const double* angular) {
  const double* m = rotation;  // ODE's is row-major 3x4
  return ReadingAtCentreOfMass(model.chassis_com, position,
                               {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]}, linear,
                               angular);
}

double OdeRobot::motor_torque(int side) const {
  // The hinge constrains every rotation but its axis's: the torque about the axis on the
  // wheel is the motor's alone.
  const dJointFeedback& f = feedback_[static_cast<size_t>(side)];
  dVector3 axis;
  dJointGetHingeAxis(motors_[static_cast<size_t>(side)], axis);
  return f.t1[0] * axis[0] + f.t1[1] * axis[1] + f.t1[2] * axis[2];
}

}  // namespace formation
