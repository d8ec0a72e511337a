#include "physics/ode_plant.h"

#include <ode/threading_impl.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "backends/ode.h"
#include "physics/ode_robot.h"

namespace formation {
namespace {

constexpr double kGravity = 9.81;  // [m/s²]
// Up to this many robots per world, a simple space (every pair of geoms) is cheaper than a
// hash space: on the paper scene's 4 robots the hash space was 7 % of the samples.
constexpr size_t kSimpleSpaceRobots = 16;

// One robot's ODE objects: its bodies while it is in a world, its state while it moves.
struct OdeRobotSlot {
  std::unique_ptr<OdeRobot> bodies;  // null between worlds
  OdeRobotState state;               // the start, or where it was when it left a world
  OdeGeomTag chassis_tag, wheel_tag;
};

// One ODE world with its floor, obstacles and contact joints.
struct OdeWorld {
  // ODE steps every world with one process-wide threading object by default, which two
  // threads stepping two worlds at once corrupt (an assertion in ODE's ReleaseAJob): each
  // world has its own.
  dThreadingImplementationID threading = nullptr;
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contacts = nullptr;
  dGeomID floor = nullptr;
  std::vector<dGeomID> obstacles;
  long messages = 0;   // ODE's warnings in its steps (TakeOdeMessages)
  std::string error;   // why the world cannot be stepped on (its bodies read non-finite)
  bool threw = false;  // ODE threw in a step: its objects cannot be destroyed safely
  // Filled by the space's contact callback during a step.
  std::vector<std::pair<int, int>>* touching = nullptr;

  OdeWorld() = default;
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;
  ~OdeWorld() {
    // A step ODE gave up on leaves its threading object and arena mid-job, and destroying
    // them fails ODE's own checks: such a world is left to the process's end.
    if (!world || threw) return;
    dGeomDestroy(floor);
    dJointGroupDestroy(contacts);
    dSpaceDestroy(space);  // and the obstacles in it; robots are gone first
    dWorldDestroy(world);
    dThreadingFreeImplementation(threading);
  }
};

}  // namespace

struct OdePlant::Impl {
  const Scene& scene;  // the plant's copy
  // physics.ode_solver and physics.ode_iterations (backends/ode.h)
  const OdeSolver solver;
  const int iterations;
  std::vector<OdeRobotSlot> robots;
  std::vector<std::unique_ptr<OdeWorld>> worlds;
  std::vector<OdeGeomTag> obstacle_tags;

  explicit Impl(const Scene& s)
      : scene(s),
        solver(static_cast<OdeSolver>(s.physics.param("ode", "ode_solver"))),
        iterations(static_cast<int>(s.physics.param("ode", "ode_iterations"))) {}

  // `world_of`: the world each robot is in (RigidBodyPlant::robot_worlds()).
  void Clear(const std::vector<int>& world_of) {
    for (size_t i = 0; i < robots.size(); ++i) {  // before their worlds
      const bool broken = world_of[i] >= 0 && worlds[static_cast<size_t>(world_of[i])]->threw;
      if (broken) {
        (void)robots[i].bodies.release();  // see ~OdeWorld
      } else {
        robots[i].bodies.reset();
      }
    }
    worlds.clear();
    robots.clear();
    obstacle_tags.clear();
  }

  // An empty world with the floor and every obstacle, one of `world_count`.
  std::unique_ptr<OdeWorld> MakeWorld(int world_count) {
    auto world = std::make_unique<OdeWorld>();
    world->world = dWorldCreate();
    world->threading = dThreadingAllocateSelfThreadedImplementation();
    dWorldSetStepThreadingImplementation(
        world->world, dThreadingImplementationGetFunctions(world->threading), world->threading);
    dWorldSetGravity(world->world, 0, 0, -kGravity);
    dWorldSetQuickStepNumIterations(world->world, iterations);
    // A world of a few robots tests every pair of its geoms (ODE's simple space); a larger one
    // hashes them into a grid first.
    const size_t per_world = scene.robots.size() / static_cast<size_t>(world_count);
    world->space =
        per_world <= kSimpleSpaceRobots ? dSimpleSpaceCreate(nullptr) : dHashSpaceCreate(nullptr);
    world->contacts = dJointGroupCreate(0);
    world->floor = dCreatePlane(nullptr, 0, 0, 1, 0);
    for (size_t k = 0; k < scene.obstacles.size(); ++k) {
      const Obstacle& spec = scene.obstacles[k];
      dGeomID geom = spec.shape == Obstacle::Shape::kBox
                         ? dCreateBox(world->space, spec.size_x, spec.size_y, spec.height)
                         : dCreateCylinder(world->space, spec.radius, spec.height);
      dGeomSetPosition(geom, spec.x, spec.y, 0.5 * spec.height);
      dMatrix3 rotation;
      dRFromAxisAndAngle(rotation, 0, 0, 1, spec.yaw);
      dGeomSetRotation(geom, rotation);
      dGeomSetData(geom, &obstacle_tags[k]);
      dGeomSetCategoryBits(geom, kOdeObstacleCategory);
      dGeomSetCollideBits(geom, kOdeChassisCategory | kOdeWheelCategory);
      world->obstacles.push_back(geom);
    }
    return world;
  }

  // Contacts between two geoms of a world's space: chassis with chassis, chassis or wheel with
  // an obstacle. Pairs that touch are recorded for the collision counts.
  static void Near(void* data, dGeomID a, dGeomID b) {
    OdeWorld& world = *static_cast<OdeWorld*>(data);
    const auto* tag_a = static_cast<const OdeGeomTag*>(dGeomGetData(a));
    const auto* tag_b = static_cast<const OdeGeomTag*>(dGeomGetData(b));
    if (tag_a->owner == tag_b->owner) return;  // a robot's own wheel and chassis
    const int touching =
        AddOdeContacts(world.world, world.contacts, a, b, tag_a->friction * tag_b->friction,
                       !tag_a->wheel && !tag_b->wheel);
    if (touching > 0) world.touching->push_back({tag_a->owner, tag_b->owner});
  }
};

OdePlant::OdePlant(const Scene& scene, int worlds)
    : RigidBodyPlant(scene, "ode", worlds), impl_(std::make_unique<Impl>(this->scene())) {
  PrepareOdeThread();
  Build();
}

OdePlant::~OdePlant() { impl_->Clear(robot_worlds()); }

void OdePlant::CheckScene(const Scene& scene) { LoadAndCheckModels(scene, "ode"); }

void OdePlant::ClearWorlds() { impl_->Clear(robot_worlds()); }

void OdePlant::BuildWorlds() {
  Impl& impl = *impl_;
  const Scene& scene = impl.scene;
  impl.obstacle_tags.resize(scene.obstacles.size());
  for (size_t k = 0; k < scene.obstacles.size(); ++k) {
    impl.obstacle_tags[k] = {-2 - static_cast<int>(k), scene.physics.ground_friction, false};
  }
  impl.robots.resize(scene.robots.size());
  for (size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotModel& model = model_of(static_cast<int>(i));
    const StartState& start = scene.robots[i].start;
    OdeRobotSlot& robot = impl.robots[i];
    robot.state = OdeStartState(model, start.x, start.y, start.theta, start.v);
    robot.chassis_tag = {static_cast<int>(i), kOdeChassisFriction, false};
    robot.wheel_tag = {static_cast<int>(i), model.wheel_friction, true};
  }
  for (int c = 0; c < world_count(); ++c) impl.worlds.push_back(impl.MakeWorld(world_count()));
}

void OdePlant::AddToWorld(int index, int c) {
  OdeRobotSlot& robot = impl_->robots[static_cast<size_t>(index)];
  OdeWorld& world = *impl_->worlds[static_cast<size_t>(c)];
  // Wheels meet only obstacles: without any, they need not be in the space.
  dSpaceID wheel_space = impl_->scene.obstacles.empty() ? nullptr : world.space;
  robot.bodies = std::make_unique<OdeRobot>(world.world, world.space, wheel_space, model_of(index),
                                            robot.state, &robot.chassis_tag, &robot.wheel_tag);
}

void OdePlant::RemoveFromWorld(int index, int /*world*/) {
  // Its bodies are destroyed with their geoms and joints, which leaves the world.
  OdeRobotSlot& robot = impl_->robots[static_cast<size_t>(index)];
  robot.state = robot.bodies->State();
  robot.bodies.reset();
}

void OdePlant::DriveWheels(int index, const WheelTargets& targets, const ChassisPush* push) {
  OdeRobot& robot = *impl_->robots[static_cast<size_t>(index)].bodies;
  // ODE would step a non-finite force into a non-finite body and abort on it: the body's state
  // is then non-finite without asking ODE.
  if (!std::isfinite(targets.left + targets.right +
                     (push ? push->forward_force + push->yaw_torque : 0.0))) {
    impl_->worlds[static_cast<size_t>(robot_worlds()[static_cast<size_t>(index)])]->error =
        "a non-finite force or wheel target";
    return;
  }
  if (push) robot.Push(push->forward_force, push->yaw_torque);
  robot.SetWheelTargets(targets.left, targets.right);
}

void OdePlant::StepWorld(int c, double h, std::vector<std::pair<int, int>>* touching) {
  PrepareOdeThread();  // the workers' threads need ODE's collision scratch too
  Impl& impl = *impl_;
  OdeWorld& world = *impl.worlds[static_cast<size_t>(c)];
  touching->clear();
  world.touching = touching;
  for (const int i : robots_in(c)) {
    impl.robots[static_cast<size_t>(i)].bodies->TouchFloor(
        world.floor, impl.scene.physics.ground_friction, world.contacts);
  }
  if (world.error.empty()) {
    try {
      dSpaceCollide(world.space, &world, &Impl::Near);
      if (impl.solver == OdeSolver::kQuick) {
        dWorldQuickStep(world.world, h);
      } else {
        dWorldStep(world.world, h);
      }
    } catch (const OdeStepError& error) {
      world.error = error.what();
      world.threw = true;
    }
  }
  dJointGroupEmpty(world.contacts);
  world.messages += TakeOdeMessages();
  world.touching = nullptr;
}

BodyReading OdePlant::ReadBody(int index, double h) const {
  const OdeRobotSlot& slot = impl_->robots[static_cast<size_t>(index)];
  // Before the robot is in a world: its start.
  if (!slot.bodies) return OdeRobot::ReadingOf(model_of(index), slot.state);
  const OdeRobot& robot = *slot.bodies;
  if (!impl_->worlds[static_cast<size_t>(robot_worlds()[static_cast<size_t>(index)])]->error.empty()) {
    // ODE gave up on the step: the bodies' state is not to be trusted.
    BodyReading reading;
    reading.com_height = std::numeric_limits<double>::quiet_NaN();
    return reading;
  }
  BodyReading reading = robot.reading();
  if (h <= 0.0) return reading;  // no step yet: the motors applied nothing
  // A motor is torque-saturated when its torque reaches this fraction of the limit.
  constexpr double kTorqueSaturation = 0.999;
  const double limit = kTorqueSaturation * model_of(index).max_torque;
  reading.torque_saturated =
      std::abs(robot.motor_torque(0)) >= limit || std::abs(robot.motor_torque(1)) >= limit;
  return reading;
}

std::string OdePlant::EngineJson() const {
  long messages = 0;
  for (const std::unique_ptr<OdeWorld>& world : impl_->worlds) messages += world->messages;
  const bool quick = impl_->solver == OdeSolver::kQuick;
  return std::string("\"ode_solver\": \"") + (quick ? "quick" : "step") + "\"" +
         (quick ? ", \"ode_iterations\": " + std::to_string(impl_->iterations) : std::string()) +
         ", \"ode_lcp_warnings\": " + std::to_string(messages);
}

}  // namespace formation
