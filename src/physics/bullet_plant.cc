#include "physics/bullet_plant.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "common/error.h"
#include "common/number_format.h"
#include "common/worker_pool.h"
#include "core/disturbance.h"
#include "core/obstacles.h"
#include "physics/caster_contact.h"
#include "physics/indexed_island_world.h"
#include "physics/partition.h"
#include "physics/tracker.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

constexpr double kGravity = 9.81;  // [m/s²]
// Collision margin of the chassis hull; Bullet's default 0.04 m would fatten it visibly.
constexpr double kHullMargin = 0.005;  // [m]
// Caster balls are point masses of this much, enough to keep the solver well conditioned.
constexpr double kCasterMass = 0.05;  // [kg]
// Friction of chassis hulls against each other and the floor (robot-robot contact).
constexpr double kChassisFriction = 0.5;
// Faults: a chassis tilted beyond 60° has flipped; a chassis this far above its resting
// height has left the ground.
constexpr double kFlippedTilt = 60.0;     // [deg]
constexpr double kAirborneHeight = 0.15;  // [m]
// A tilt past this is worth a warning: the robot was on its way to rolling over.
constexpr double kTiltWarning = 20.0;  // [deg]
// Share of a wheel's speed error each motor closes per physics step (Bullet's kd). Bullet's
// default, 1, closes it all, and with a converged solve (20 iterations or more) that drives the
// robot into a period-2 oscillation: the chassis pitches back and forth every physics step
// under the wheels' reaction torque, and the body drifts off what its wheels were told (the
// wheel-target replay's S-curve, tools/BENCHMARKS.md: 1.9 %/m at 1000 Hz, 17 %/m at 100 Hz;
// still 1.5 %/m at 0.9). At 0.8 and below every rate from 100 Hz and every iteration count
// keep within 0.4 %/m, converging as the iterations grow; 0.7 leaves a margin.
constexpr double kMotorVelocityGain = 0.7;
// A motor is torque-saturated when its impulse reaches this fraction of the limit.
constexpr double kTorqueSaturation = 0.999;
// Contacts of one pair closer together in time than this are one collision.
constexpr double kCollisionGap = 0.5;  // [s]
// summary.json lists at most this many collision events (all are counted).
constexpr size_t kMaxListedCollisions = 50;

// Collision groups. The wheels roll on spheres of the wheel radius, which bulge 10 cm sideways
// and up to twice the axle height: against another robot they would be ramps that a chassis
// rides up and rolls over on. So wheel spheres touch only the floor; robots meet through
// their chassis hulls (the casters, constraint rows against the floor, touch nothing else).
constexpr int kWheelGroup = 64;  // a bit Bullet's predefined filters leave free
constexpr int kBodyMask = btBroadphaseProxy::AllFilter ^ kWheelGroup;

// Robots that may touch within a control period share a world (physics/partition.h): the
// discs bounding their bodies, grown by twice the distance each covers at its top or current
// speed, and by this much (Bullet's contact threshold is 0.02 m), overlap.
constexpr double kContactSlack = 0.05;  // [m]
// Worlds ("cells") stepped on threads: one per this many robots, at most kMaxCells, whatever
// the thread count, so that results do not depend on it. More cells than threads balance the
// threads' loads when groups are uneven. A small formation stays in one world: its results
// are those of earlier versions, which they would not be bit for bit in several (robots that
// meet join a world whose contact order is then another), and two threads gain little on a
// few robots.
constexpr int kRobotsPerCell = 8;
constexpr int kMaxCells = 16;
// Manifolds and collision algorithms pooled per robot a world holds (MakeCell).
constexpr int kPoolPerRobot = 8;

// Link indices of a robot's multibody.
constexpr int kLeftWheel = 0;
constexpr int kRightWheel = 1;

double WrapToPi(double angle) { return std::remainder(angle, 2.0 * M_PI); }

btVector3 ToBt(const std::array<double, 3>& v) { return btVector3(v[0], v[1], v[2]); }

// A collision object of a robot and the filter it is added to a world with.
struct RobotCollider {
  btMultiBodyLinkCollider* object = nullptr;  // owned by Impl::colliders
  int group = 0;
  int mask = 0;
};

// One robot's Bullet objects and bookkeeping.
struct RobotBody {
  const RobotModel* model = nullptr;
  btMultiBody* body = nullptr;  // owned by Impl::bodies
  btMultiBodyJointMotor* motors[2] = {nullptr, nullptr};
  std::vector<CasterContact*> casters;   // owned by Impl::caster_contacts
  std::vector<RobotCollider> colliders;  // chassis first, then the links in order
  // Radius of a sphere about the axle midpoint that holds the whole body in any pose.
  double bound_radius = 0.0;        // [m]
  double speed = 0.0;               // of the axle midpoint at the last measurement [m/s]
  std::string fault;                // what went wrong at the last measurement, if anything
  double resting_com_height = 0.0;  // [m]
  double yaw_previous = 0.0;        // wrapped [rad]
  double theta = 0.0;               // unwrapped chassis heading [rad]
  LagModelState lag_model;          // the tracker's, kept within reach of the body
  LagModelState lag_free;  // the same lag model never clamped (tracker.csv v_lag, theta_lag)
  double max_tilt = 0.0;   // [deg]
  long collisions = 0;     // robot-robot collisions it took part in
  double first_collision_time = -1.0;  // [s]
  long obstacle_collisions = 0;
  double first_obstacle_time = -1.0;  // [s]
  WheelTargets targets;
  double max_abs_v_cmd = 0.0;  // [m/s]
  long speed_saturated_steps = 0;
  long torque_saturated_steps = 0;
  double first_saturation_time = -1.0;  // [s]
  // For a disturbance applied as a force (physics.disturbance): the body's whole mass and
  // its moment of inertia about the vertical (chassis and wheels; the casters are 1 % of it).
  double mass = 0.0;         // [kg]
  double yaw_inertia = 0.0;  // [kg m²]
};

// Share of the physics steps so far at which a wheel motor was at its speed or torque limit.
double SaturatedShare(const RobotBody& robot, double steps) {
  return static_cast<double>(std::max(robot.speed_saturated_steps, robot.torque_saturated_steps)) /
         steps;
}

// One Bullet world with its floor and obstacles, holding the robots of some contact groups.
struct Cell {
  std::unique_ptr<btDefaultCollisionConfiguration> collision_configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<IndexedIslandWorld> world;
  std::unique_ptr<btRigidBody> ground;
  std::vector<std::unique_ptr<btRigidBody>> obstacles;  // static, user index −2 − k
  std::vector<int> robots;                              // ascending
  // Pairs of user indices (robots 0, 1, ...; obstacle k is −2 − k) in contact after the last
  // step, in the dispatcher's order.
  std::vector<std::pair<int, int>> touching;

  ~Cell() {
    // The world first, without removing its objects one by one: each removal searches
    // Bullet's arrays, which made tearing down n robots O(n²) (5.8 s at 10 000 robots). The
    // world's destructor releases each broadphase proxy, searching the overlapping pairs for
    // it: those are dropped first, in one pass. The objects are freed after the world.
    if (!world) return;
    struct DropEveryPair : btOverlapCallback {
      bool processOverlap(btBroadphasePair&) override { return true; }
    } drop;
    broadphase->getOverlappingPairCache()->processAllOverlappingPairs(&drop, dispatcher.get());
    world.reset();
  }
};

}  // namespace

struct BulletPlant::Impl {
  const Scene scene;  // a copy: the plant may outlive the scene it was built from
  std::map<std::string, RobotModel> models;  // by file path
  std::vector<const RobotModel*> model_of;   // per robot
  DisturbanceTable disturbances;
  double physics_step = 0.0;  // [s]
  long steps_per_control = 1;
  int cell_count = 1;  // worlds, fixed for the scene
  WorkerPool* workers = nullptr;

  // The worlds and what lives in them; rebuilt by Build(). Shapes are shared by the worlds
  // (collision only reads them); bodies move between worlds when the partition changes.
  std::vector<std::unique_ptr<Cell>> cells;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  btCollisionShape* floor_shape = nullptr;
  std::vector<btCollisionShape*> obstacle_shapes;
  std::vector<std::unique_ptr<btMultiBody>> bodies;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;
  std::vector<std::unique_ptr<CasterContact>> caster_contacts;
  std::vector<int> cell_of;  // per robot
  long cell_moves = 0;       // robots moved between worlds so far

  std::vector<RobotBody> robots;
  RobotStates states;
  std::vector<double> yaw_rates;
  std::vector<TrackerSample> tracker;
  std::string fault;
  double time = 0.0;          // [s] of the last physics step's end
  double wall_physics = 0.0;  // wall time spent stepping the worlds (with their trackers) [s]
  double wall_tracker = 0.0;  // the rest of the plant's step: partition, collision records [s]
  long collision_count = 0;
  std::vector<std::pair<double, std::pair<int, int>>> collision_events;
  // Robot pair (or robot and −2 − obstacle index) -> last time in contact [s].
  std::map<std::pair<int, int>, double> last_touch;
  long obstacle_collision_count = 0;
  std::vector<std::pair<double, std::pair<int, int>>> obstacle_events;  // (t, (robot, obstacle))

  explicit Impl(const Scene& s) : scene(s), disturbances(s) {}

  void Clear() {
    cells.clear();  // the worlds before the objects in them
    motors.clear();
    caster_contacts.clear();
    colliders.clear();
    bodies.clear();
    shapes.clear();
    floor_shape = nullptr;
    obstacle_shapes.clear();
  }

  btCollisionShape* Keep(btCollisionShape* shape) {
    shapes.emplace_back(shape);
    return shape;
  }

  void AddCollider(btMultiBody* body, int link, btCollisionShape* shape, double friction, int robot,
                   const btTransform& pose, int group, int mask) {
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body, link);
    collider->setCollisionShape(shape);
    collider->setWorldTransform(pose);
    collider->setFriction(friction);
    collider->setRestitution(0.0);
    collider->setUserIndex(robot);
    collider->setActivationState(DISABLE_DEACTIVATION);
    robots[robot].colliders.push_back({collider.get(), group, mask});
    if (link < 0) {
      body->setBaseCollider(collider.get());
    } else {
      body->getLink(link).m_collider = collider.get();
    }
    colliders.push_back(std::move(collider));
  }

  // One robot at its start pose and speed, wheels already turning, in no world yet.
  void BuildRobot(int index) {
    const RobotSpec& spec = scene.robots[index];
    const RobotModel& model = *model_of[index];
    const int links = 2;  // the wheels
    const btVector3 com = ToBt(model.chassis_com);
    const double r = model.wheel_radius;
    // The casters' balls are point masses carried by the chassis (parallel axes about its
    // centre of mass; they are 1 % of the robot).
    double mass = model.chassis_mass;
    btVector3 inertia = ToBt(model.chassis_inertia);
    std::vector<btVector3> caster_centres;  // in the base frame, about the centre of mass
    for (const CasterSpec& caster : model.casters) {
      const btVector3 centre =
          btVector3(caster.x, caster.y, -r + caster.radius + caster.clearance) - com;
      const btVector3 squared = centre * centre;
      mass += kCasterMass;
      inertia += kCasterMass * btVector3(squared.y() + squared.z(), squared.x() + squared.z(),
                                         squared.x() + squared.y());
      caster_centres.push_back(centre);
    }
    auto owned = std::make_unique<btMultiBody>(links, mass, inertia, false, false);
    btMultiBody* body = owned.get();
    // Wheels: discs on revolute joints about the chassis y axis (forward rolling = +y spin).
    const double wheel_axial = 0.5 * model.wheel_mass * r * r;
    const double wheel_radial = model.wheel_mass * r * r / 4.0;
    for (const int link : {kLeftWheel, kRightWheel}) {
      const double side = link == kLeftWheel ? 1.0 : -1.0;
      body->setupRevolute(
          link, model.wheel_mass, btVector3(wheel_radial, wheel_axial, wheel_radial), -1,
          btQuaternion::getIdentity(), btVector3(0, 1, 0),
          btVector3(0, side * 0.5 * model.track, 0) - com, btVector3(0, 0, 0), true);
    }
    body->finalizeMultiDof();
    body->setLinearDamping(0.0);
    body->setAngularDamping(0.0);
    body->setCanSleep(false);
    body->setHasSelfCollision(false);

    // Pose: the axle midpoint at the scene's (x, y) at wheel-centre height.
    const double theta = spec.start.theta;
    const btQuaternion orientation(btVector3(0, 0, 1), theta);
    const btVector3 axle(spec.start.x, spec.start.y, r);
    const btMatrix3x3 rotation(orientation);
    body->setBasePos(axle + rotation * com);
    body->setWorldToBaseRot(orientation.inverse());
    body->setBaseVel(btVector3(std::cos(theta), std::sin(theta), 0) * spec.start.v);
    body->setBaseOmega(btVector3(0, 0, 0));
    body->setJointVel(kLeftWheel, spec.start.v / r);
    body->setJointVel(kRightWheel, spec.start.v / r);
    RobotBody& robot = robots[index];
    robot = RobotBody{};
    robot.model = &model;
    robot.body = body;

    // Collision shapes: the chassis hull, exact spheres to roll on, caster balls.
    auto* hull = new btConvexHullShape();
    const Mesh& mesh = model.chassis_mesh;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      hull->addPoint(
          btVector3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]) -
              com,
          false);
    }
    hull->recalcLocalAabb();
    hull->setMargin(kHullMargin);
    Keep(hull);
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    body->forwardKinematics(world_to_local, local_origin);
    btTransform base_pose;
    base_pose.setOrigin(body->getBasePos());
    base_pose.setRotation(orientation);
    AddCollider(body, -1, hull, kChassisFriction, index, base_pose,
                btBroadphaseProxy::DefaultFilter, kBodyMask);
    btCollisionShape* wheel_shape = Keep(new btSphereShape(r));
    for (int link = 0; link < links; ++link) {
      btTransform pose;
      pose.setOrigin(local_origin[link + 1]);
      pose.setRotation(world_to_local[link + 1].inverse());
      AddCollider(body, link, wheel_shape, model.wheel_friction, index, pose, kWheelGroup,
                  btBroadphaseProxy::StaticFilter);
    }
    body->updateCollisionObjectWorldTransforms(world_to_local, local_origin);

    // Wheel motors: velocity servos whose per-step impulse is the torque limit times the step.
    for (const int link : {kLeftWheel, kRightWheel}) {
      auto motor = std::make_unique<btMultiBodyJointMotor>(body, link, 0, spec.start.v / r,
                                                           model.max_torque * physics_step);
      robot.motors[link] = motor.get();
      motors.push_back(std::move(motor));
    }
    for (size_t c = 0; c < model.casters.size(); ++c) {
      auto contact =
          std::make_unique<CasterContact>(body, caster_centres[c], model.casters[c].radius);
      robot.casters.push_back(contact.get());
      caster_contacts.push_back(std::move(contact));
    }
    // The bound: hull vertices (with the margin), the wheel spheres, the caster balls.
    robot.bound_radius = 0.5 * model.track + r;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const double length =
          btVector3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2])
              .length();
      robot.bound_radius = std::max(robot.bound_radius, length + kHullMargin);
    }
    for (size_t c = 0; c < model.casters.size(); ++c) {
      robot.bound_radius = std::max(robot.bound_radius,
                                    (caster_centres[c] + com).length() + model.casters[c].radius);
    }
    robot.resting_com_height = r + model.chassis_com[2];
    robot.yaw_previous = WrapToPi(theta);
    robot.theta = theta;
    robot.lag_model = {spec.start.v, theta};
    robot.lag_free = robot.lag_model;
    const double half_track = 0.5 * model.track;
    robot.mass = model.chassis_mass + 2.0 * model.wheel_mass;
    robot.yaw_inertia = model.chassis_inertia[2] +
                        2.0 * (wheel_radial + model.wheel_mass * half_track * half_track);
    robot.targets = {spec.start.v / r, spec.start.v / r, false};
    bodies.push_back(std::move(owned));
  }

  // A wheel is a sphere, which touches the floor (or an obstacle) at one point. Bullet keeps up
  // to four points per manifold: where the wheel touched at earlier steps stays in it while
  // rolling lifts that point less than the breaking threshold, and still gets its normal and
  // friction rows. At 300 Hz and above the new point replaces the old; at 100 Hz a wheel
  // carried 3.6 points on average, and a physics step cost 2.3 times one at 300 Hz. Only the
  // deepest point, this step's, is kept.
  static void KeepWheelContactPoint(btPersistentManifold& manifold) {
    const auto is_wheel = [](const btCollisionObject* object) {
      return (object->getBroadphaseHandle()->m_collisionFilterGroup & kWheelGroup) != 0;
    };
    if (!is_wheel(manifold.getBody0()) && !is_wheel(manifold.getBody1())) return;
    while (manifold.getNumContacts() > 1) {
      int shallowest = 0;
      for (int c = 1; c < manifold.getNumContacts(); ++c) {
        if (manifold.getContactPoint(c).getDistance() >
            manifold.getContactPoint(shallowest).getDistance()) {
          shallowest = c;
        }
      }
      manifold.removeContactPoint(shallowest);
    }
  }

  // An empty world with the floor and every obstacle.
  std::unique_ptr<Cell> MakeCell() {
    auto cell = std::make_unique<Cell>();
    // Bullet's default pools hold 4096 manifolds and 4096 collision algorithms, and building
    // their free lists touches every page: 6 MB per world, which cost 14-94 ms for the 12
    // worlds of 100 robots, more than a tenth of a 2 s run. A world needs a few per robot it
    // holds (wheels and chassis against the floor, obstacles, neighbours); when a pool runs
    // out Bullet allocates from the heap, so the size only moves cost, never results.
    btDefaultCollisionConstructionInfo pools;
    const int per_world = static_cast<int>(robots.size()) / cell_count + 1;
    pools.m_defaultMaxPersistentManifoldPoolSize =
        std::min(4096, kPoolPerRobot * per_world + static_cast<int>(scene.obstacles.size()) + 16);
    pools.m_defaultMaxCollisionAlgorithmPoolSize = pools.m_defaultMaxPersistentManifoldPoolSize;
    cell->collision_configuration = std::make_unique<btDefaultCollisionConfiguration>(pools);
    cell->dispatcher = std::make_unique<btCollisionDispatcher>(cell->collision_configuration.get());
    cell->broadphase = std::make_unique<btDbvtBroadphase>();
    cell->solver = std::make_unique<btMultiBodyConstraintSolver>();
    cell->world = std::make_unique<IndexedIslandWorld>(cell->dispatcher.get(),
                                                       cell->broadphase.get(), cell->solver.get(),
                                                       cell->collision_configuration.get());
    cell->world->SetManifoldHook(KeepWheelContactPoint);
    btMultiBodyDynamicsWorld& world = *cell->world;
    world.setGravity(btVector3(0, 0, -kGravity));
    world.getSolverInfo().m_numIterations = scene.physics.solver_iterations;
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, floor_shape);
    cell->ground = std::make_unique<btRigidBody>(info);
    cell->ground->setFriction(scene.physics.ground_friction);
    cell->ground->setUserIndex(-1);
    world.addRigidBody(cell->ground.get());
    for (size_t k = 0; k < scene.obstacles.size(); ++k) {
      cell->obstacles.push_back(MakeObstacle(static_cast<int>(k)));
      world.addRigidBody(cell->obstacles.back().get());
    }
    return cell;
  }

  void AddToCell(int index, int c) {
    RobotBody& robot = robots[index];
    Cell& cell = *cells[c];
    cell.world->addMultiBody(robot.body);
    for (const RobotCollider& collider : robot.colliders) {
      cell.world->addCollisionObject(collider.object, collider.group, collider.mask);
    }
    for (btMultiBodyJointMotor* motor : robot.motors) cell.world->addMultiBodyConstraint(motor);
    for (CasterContact* caster : robot.casters) cell.world->addMultiBodyConstraint(caster);
    cell.robots.insert(std::upper_bound(cell.robots.begin(), cell.robots.end(), index), index);
    cell_of[index] = c;
  }

  void RemoveFromCell(int index) {
    RobotBody& robot = robots[index];
    Cell& cell = *cells[cell_of[index]];
    for (btMultiBodyJointMotor* motor : robot.motors) cell.world->removeMultiBodyConstraint(motor);
    for (CasterContact* caster : robot.casters) cell.world->removeMultiBodyConstraint(caster);
    for (const RobotCollider& collider : robot.colliders) {
      cell.world->removeCollisionObject(collider.object);
    }
    cell.world->removeMultiBody(robot.body);
    cell.robots.erase(std::lower_bound(cell.robots.begin(), cell.robots.end(), index));
    cell_of[index] = -1;
  }

  // Contact groups for the next control period of dt, and the cells that hold them; robots
  // whose cell changes move (all removals first, then the additions, in robot order). With
  // one cell, every robot is in it and nothing needs grouping.
  void Partition(double dt) {
    const size_t n = robots.size();
    std::vector<int> next(n, 0);
    if (cell_count > 1) {
      std::vector<double> reach(n);
      for (size_t i = 0; i < n; ++i) {
        const RobotBody& robot = robots[i];
        const double speed = std::max(robot.speed, robot.model->top_speed());
        reach[i] = robot.bound_radius + 2.0 * speed * dt + kContactSlack;
      }
      next = AssignCells(ContactGroups(states.x, states.y, reach), cell_count, cell_of);
    }
    for (size_t i = 0; i < n; ++i) {
      if (cell_of[i] >= 0 && next[i] != cell_of[i]) {
        RemoveFromCell(static_cast<int>(i));
        ++cell_moves;
      }
    }
    for (size_t i = 0; i < n; ++i) {
      if (cell_of[i] != next[i]) AddToCell(static_cast<int>(i), next[i]);
    }
  }

  void Build() {
    Clear();
    floor_shape = Keep(new btStaticPlaneShape(btVector3(0, 0, 1), 0));
    for (const Obstacle& spec : scene.obstacles) {
      obstacle_shapes.push_back(
          spec.shape == Obstacle::Shape::kBox
              ? Keep(new btBoxShape(
                    btVector3(0.5 * spec.size_x, 0.5 * spec.size_y, 0.5 * spec.height)))
              : Keep(new btCylinderShapeZ(btVector3(spec.radius, spec.radius, 0.5 * spec.height))));
    }
    robots.clear();
    robots.resize(scene.robots.size());
    for (size_t i = 0; i < scene.robots.size(); ++i) BuildRobot(static_cast<int>(i));
    for (int c = 0; c < cell_count; ++c) cells.push_back(MakeCell());
    cell_of.assign(robots.size(), -1);
    cell_moves = 0;
    time = 0.0;
    wall_physics = wall_tracker = 0.0;
    collision_count = 0;
    collision_events.clear();
    last_touch.clear();
    obstacle_collision_count = 0;
    obstacle_events.clear();
    for (size_t i = 0; i < robots.size(); ++i) Measure(i);
    TakeFirstFault();
    Partition(scene.time.dt);
  }

  // The run's fault: the first robot's, in robot order, that has one.
  void TakeFirstFault() {
    fault.clear();
    for (const RobotBody& robot : robots) {
      if (!robot.fault.empty()) {
        fault = robot.fault;
        return;
      }
    }
  }

  // Reads a robot's axle-midpoint state from its body, and keeps its tracker's lag model
  // within reach of the body (anti-windup). Touches only robot i's data: cells measure their
  // robots on different threads.
  void Measure(size_t i) {
    RobotBody& robot = robots[i];
    const RobotModel& model = *robot.model;
    btMultiBody* body = robot.body;
    const btQuaternion orientation = body->getWorldToBaseRot().inverse();
    const btMatrix3x3 rotation(orientation);
    const btVector3 to_axle = rotation * (-ToBt(model.chassis_com));
    const btVector3 axle = body->getBasePos() + to_axle;
    const btVector3 omega = body->getBaseOmega();
    const btVector3 axle_velocity = body->getBaseVel() + omega.cross(to_axle);
    const btVector3 forward = rotation * btVector3(1, 0, 0);
    const double yaw = std::atan2(forward.y(), forward.x());
    robot.theta += WrapToPi(yaw - robot.yaw_previous);
    robot.yaw_previous = yaw;
    states.x[i] = axle.x();
    states.y[i] = axle.y();
    states.v[i] = axle_velocity.x() * std::cos(yaw) + axle_velocity.y() * std::sin(yaw);
    states.theta[i] = robot.theta;
    yaw_rates[i] = omega.z();
    robot.speed = axle_velocity.length();
    const LagModelState held = ClampToBody(robot.lag_model, states.v[i], states.theta[i]);
    TrackerSample& sample = tracker[i];
    sample.clamped = held.v != robot.lag_model.v || held.theta != robot.lag_model.theta;
    robot.lag_model = held;
    sample.v_model = held.v;
    sample.theta_model = held.theta;
    sample.wheel_left_target = robot.targets.left;
    sample.wheel_right_target = robot.targets.right;
    sample.wheel_left = body->getJointVel(kLeftWheel);
    sample.wheel_right = body->getJointVel(kRightWheel);
    sample.v_lag = robot.lag_free.v;
    sample.theta_lag = robot.lag_free.theta;
    // Faults: non-finite, flipped, airborne.
    const btVector3 up = rotation * btVector3(0, 0, 1);
    const double tilt = std::acos(std::clamp(up.z(), -1.0, 1.0)) * 180.0 / M_PI;
    robot.max_tilt = std::max(robot.max_tilt, tilt);
    if (robot.fault.empty()) {
      const auto who = [&] { return "robot " + scene.robots[i].name + " (bullet): "; };
      const double height = body->getBasePos().z();
      if (!std::isfinite(axle.x() + axle.y() + height + axle_velocity.length() + up.z())) {
        robot.fault = who() + "the body state went non-finite";
      } else if (tilt > kFlippedTilt) {
        robot.fault = who() + "the chassis flipped (tilt " + FormatNumber(std::round(tilt)) + "°)";
      } else if (height > robot.resting_com_height + kAirborneHeight) {
        robot.fault = who() + "the chassis left the ground (" + FormatNumber(height) + " m up)";
      }
    }
  }

  // A static collider resting on the floor, with the ground's friction.
  std::unique_ptr<btRigidBody> MakeObstacle(int k) const {
    const Obstacle& spec = scene.obstacles[static_cast<size_t>(k)];
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, obstacle_shapes[k]);
    info.m_startWorldTransform.setIdentity();
    info.m_startWorldTransform.setOrigin(btVector3(spec.x, spec.y, 0.5 * spec.height));
    info.m_startWorldTransform.setRotation(btQuaternion(btVector3(0, 0, 1), spec.yaw));
    auto body = std::make_unique<btRigidBody>(info);
    body->setFriction(scene.physics.ground_friction);
    body->setUserIndex(-2 - k);
    return body;
  }

  // The pairs in contact in a cell after its step: robot with robot, robot with obstacle.
  static void FindTouching(Cell& cell) {
    cell.touching.clear();
    const int manifolds = cell.dispatcher->getNumManifolds();
    for (int m = 0; m < manifolds; ++m) {
      const btPersistentManifold* manifold = cell.dispatcher->getManifoldByIndexInternal(m);
      const int a = manifold->getBody0()->getUserIndex();
      const int b = manifold->getBody1()->getUserIndex();
      // Robots are 0, 1, ...; the ground −1; obstacle k is −2 − k.
      const bool with_obstacle = std::min(a, b) <= -2 && std::max(a, b) >= 0;
      if (!with_obstacle && (a < 0 || b < 0 || a == b)) continue;
      bool touching = false;
      for (int c = 0; c < manifold->getNumContacts(); ++c) {
        touching |= manifold->getContactPoint(c).getDistance() <= 0.0;
      }
      if (touching) cell.touching.push_back({a, b});
    }
  }

  // Collisions from the cells' contacts, cell by cell. A pair that touches again within
  // kCollisionGap of its last contact is the same collision (bodies bounce and slide along
  // each other).
  void RecordCollisions() {
    for (const std::unique_ptr<Cell>& cell : cells) {
      for (const auto& [a, b] : cell->touching) {
        const bool with_obstacle = std::min(a, b) <= -2;
        const std::pair<int, int> pair{std::min(a, b), std::max(a, b)};
        const auto last = last_touch.find(pair);
        const bool new_contact = last == last_touch.end() || time - last->second > kCollisionGap;
        last_touch[pair] = time;
        if (!new_contact) continue;
        if (with_obstacle) {
          RobotBody& robot = robots[static_cast<size_t>(pair.second)];
          ++obstacle_collision_count;
          if (robot.obstacle_collisions++ == 0) robot.first_obstacle_time = time;
          if (obstacle_events.size() < kMaxListedCollisions) {
            obstacle_events.push_back({time, {pair.second, -2 - pair.first}});
          }
          continue;
        }
        ++collision_count;
        for (const int robot : {a, b}) {
          if (robots[robot].collisions++ == 0) robots[robot].first_collision_time = time;
        }
        if (collision_events.size() < kMaxListedCollisions)
          collision_events.push_back({time, pair});
      }
    }
  }

  // Robot i's tracker for one physics step of h: its lag model advanced under the held
  // commands and the disturbances w, the wheel targets that follow it, and the disturbance as
  // a force if the scene says so.
  void Track(size_t i, const Commands& commands, const std::vector<DisturbanceValue>& w, double h) {
    const PhysicsDisturbance where = scene.physics.disturbance;
    const bool in_model = where != PhysicsDisturbance::kForce;
    const bool as_force = where != PhysicsDisturbance::kModel;
    RobotBody& robot = robots[i];
    const LagParams& lag = scene.robots[i].lag;
    const DisturbanceValue& wi = w[disturbances.group_of(static_cast<int>(i))];
    const double w_v = in_model ? wi.v : 0.0, w_theta = in_model ? wi.theta : 0.0;
    const double v_cmd = commands.v_cmd[i], theta_cmd = commands.theta_cmd[i];
    robot.max_abs_v_cmd = std::max(robot.max_abs_v_cmd, std::abs(v_cmd));
    robot.lag_model = AdvanceLagModel(robot.lag_model, lag, v_cmd, theta_cmd, w_v, w_theta, h);
    robot.lag_free = AdvanceLagModel(robot.lag_free, lag, v_cmd, theta_cmd, wi.v, wi.theta, h);
    const double model_rate = lag.lambda_theta * (theta_cmd - robot.lag_model.theta) + w_theta;
    if (as_force) {
      // w_v is an acceleration of V: a force m·w_v along the heading. w_θ is a heading rate:
      // on a body whose yaw rate relaxes at λθ (the lag model), a torque I·λθ·w_θ holds the
      // same rate offset. The wheel servos then resist both, within their torque limit.
      const btMatrix3x3 rotation(robot.body->getWorldToBaseRot().inverse());
      robot.body->addBaseForce(rotation * btVector3(robot.mass * wi.v, 0, 0));
      robot.body->addBaseTorque(btVector3(0, 0, robot.yaw_inertia * lag.lambda_theta * wi.theta));
    }
    robot.targets =
        TrackModel(robot.lag_model, model_rate, states.v[i], states.theta[i], *robot.model);
    robot.motors[0]->setVelocityTarget(robot.targets.left, kMotorVelocityGain);
    robot.motors[1]->setVelocityTarget(robot.targets.right, kMotorVelocityGain);
  }

  // Saturation of robot i's wheels at the step just taken (of h, ending at `end`).
  void CountSaturation(size_t i, double h, double end) {
    RobotBody& robot = robots[i];
    const double limit = robot.model->max_torque * h;
    const bool torque =
        std::abs(robot.motors[0]->getAppliedImpulse(0)) >= kTorqueSaturation * limit ||
        std::abs(robot.motors[1]->getAppliedImpulse(0)) >= kTorqueSaturation * limit;
    robot.speed_saturated_steps += robot.targets.saturated;
    robot.torque_saturated_steps += torque;
    if ((torque || robot.targets.saturated) && robot.first_saturation_time < 0) {
      robot.first_saturation_time = end;
    }
  }

  // One physics step of one world: its robots' trackers, Bullet, their measurements. Reads
  // only shared data and writes only its robots' and its own, so cells run on any threads.
  void StepCell(Cell& cell, const Commands& commands, const std::vector<DisturbanceValue>& w,
                double t) {
    const double h = physics_step;
    for (const int i : cell.robots) Track(static_cast<size_t>(i), commands, w, h);
    cell.world->stepSimulation(h, 0);
    for (const int i : cell.robots) {
      Measure(static_cast<size_t>(i));
      CountSaturation(static_cast<size_t>(i), h, t + h);
    }
    FindTouching(cell);
  }

  void Step(const Commands& commands, double t) {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    const std::vector<DisturbanceValue>& w = disturbances.At(t + 0.5 * physics_step);
    const int count = static_cast<int>(cells.size());
    const Clock::time_point physics_start = Clock::now();
    if (workers && workers->threads() > 1 && count > 1) {
      workers->Run(count, [&](int c) { StepCell(*cells[c], commands, w, t); });
    } else {
      for (const std::unique_ptr<Cell>& cell : cells) StepCell(*cell, commands, w, t);
    }
    const Clock::time_point physics_end = Clock::now();
    wall_physics += std::chrono::duration<double>(physics_end - physics_start).count();
    time = t + physics_step;
    TakeFirstFault();
    RecordCollisions();
    wall_tracker += std::chrono::duration<double>(Clock::now() - start).count() -
                    std::chrono::duration<double>(physics_end - physics_start).count();
  }
};

BulletPlant::BulletPlant(const Scene& scene, int cells) : impl_(std::make_unique<Impl>(scene)) {
  LoadAndCheck(*impl_);
  const int robots = static_cast<int>(scene.robots.size());
  impl_->cell_count = cells > 0 ? cells : std::clamp(robots / kRobotsPerCell, 1, kMaxCells);
  impl_->Build();
}

void BulletPlant::CheckScene(const Scene& scene) {
  Impl impl(scene);
  LoadAndCheck(impl);
}

void BulletPlant::LoadAndCheck(Impl& impl) {
  const Scene& scene = impl.scene;
  for (const RobotSpec& robot : scene.robots) {
    auto it = impl.models.find(robot.model);
    if (it == impl.models.end()) {
      try {
        it = impl.models.emplace(robot.model, LoadRobotModel(robot.model)).first;
      } catch (const InputError& error) {
        throw InputError(ModelOrigin(scene, robot) + ": " + error.what());
      }
    }
    impl.model_of.push_back(&it->second);
  }
  // Starts that overlap would be resolved by Bullet as an explosion: refuse them. Swept along
  // x, so that a large formation is checked in n log n, not n².
  std::vector<size_t> by_x(scene.robots.size());
  std::map<const RobotModel*, double> radius_of;  // footprint_radius() walks the whole mesh
  for (const RobotModel* model : impl.model_of) radius_of.emplace(model, model->footprint_radius());
  std::vector<double> radius(scene.robots.size());
  double widest = 0.0;
  for (size_t i = 0; i < by_x.size(); ++i) {
    by_x[i] = i;
    radius[i] = radius_of.at(impl.model_of[i]);
    widest = std::max(widest, radius[i]);
  }
  std::sort(by_x.begin(), by_x.end(), [&scene](size_t a, size_t b) {
    return std::make_pair(scene.robots[a].start.x, a) < std::make_pair(scene.robots[b].start.x, b);
  });
  for (size_t p = 0; p < by_x.size(); ++p) {
    for (size_t q = p + 1; q < by_x.size(); ++q) {
      const size_t i = std::min(by_x[p], by_x[q]), j = std::max(by_x[p], by_x[q]);
      const RobotSpec& a = scene.robots[i];
      const RobotSpec& b = scene.robots[j];
      if (std::abs(scene.robots[by_x[q]].start.x - scene.robots[by_x[p]].start.x) >= 2 * widest) {
        break;
      }
      const double gap = std::hypot(a.start.x - b.start.x, a.start.y - b.start.y);
      const double needed = radius[i] + radius[j];
      if (gap < needed) {
        const int line = std::max(a.line, b.line);
        throw InputError(scene.source_path + (line > 0 ? ":" + std::to_string(line) : "") + ": " +
                         a.key_path + " (" + a.name + ") and " + b.key_path + " (" + b.name +
                         ") start " + FormatNumber(std::round(gap * 1000) / 1000) +
                         " m apart; their bodies need " +
                         FormatNumber(std::round(needed * 1000) / 1000) +
                         " m (footprint radii) and would overlap under --backend bullet");
      }
    }
  }
  CheckStartsClearOfObstacles(scene, radius);
  impl.steps_per_control = PhysicsStepsPerControl(scene.time, scene.physics);
  impl.physics_step = scene.time.dt / static_cast<double>(impl.steps_per_control);
  const int count = static_cast<int>(scene.robots.size());
  impl.states.Resize(count);
  impl.yaw_rates.assign(count, 0.0);
  impl.tracker.assign(count, TrackerSample{});
}

BulletPlant::~BulletPlant() { impl_->Clear(); }

void BulletPlant::Reset() { impl_->Build(); }

const RobotStates& BulletPlant::states() const { return impl_->states; }

void BulletPlant::MeasureHeadingRates(int begin, int end, const Commands& /*commands*/,
                                      double /*t*/, std::vector<double>* rates) {
  for (int i = begin; i < end; ++i) (*rates)[i] = impl_->yaw_rates[i];
}

void BulletPlant::Advance(const Commands& commands, double t, double dt) {
  Impl& impl = *impl_;
  FORMATION_DEMAND(std::abs(dt - impl.physics_step * static_cast<double>(impl.steps_per_control)) <=
                   1e-12 * dt);
  if (impl.fault.empty() && impl.cell_count > 1) {
    const auto start = std::chrono::steady_clock::now();
    impl.Partition(dt);
    impl.wall_tracker +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  for (long s = 0; s < impl.steps_per_control && impl.fault.empty(); ++s) {
    impl.Step(commands, t + static_cast<double>(s) * impl.physics_step);
  }
}

void BulletPlant::UseWorkers(WorkerPool* workers) { impl_->workers = workers; }

const std::vector<int>& BulletPlant::cells() const { return impl_->cell_of; }

std::string BulletPlant::fault() const { return impl_->fault; }

const std::vector<TrackerSample>& BulletPlant::tracker() const { return impl_->tracker; }

double BulletPlant::physics_rate() const { return 1.0 / impl_->physics_step; }

std::vector<std::string> BulletPlant::StartWarnings() const {
  return BulletStartWarnings(impl_->scene);
}

std::vector<std::string> BulletStartWarnings(const Scene& scene) {
  std::vector<std::string> at_rest;
  for (const RobotSpec& robot : scene.robots) {
    if (robot.controller.low_speed == LowSpeed::kPaper &&
        robot.controller.direction == Direction::kBoth &&
        std::abs(robot.start.v) < robot.controller.v_min) {
      at_rest.push_back(robot.key_path + " (" + robot.name + ")");
    }
  }
  if (at_rest.empty()) return {};
  return {NameList(at_rest) +
          ": starts with |V| below controller.v_min under low_speed: paper; a body at "
          "rest measures V of about ±1e-4 m/s, so the sign of V̄ and the heading command "
          "can flip every control step (set controller.low_speed: hysteresis)"};
}

std::vector<std::string> BulletPlant::RunWarnings() const {
  // Saturation beyond this share of the run means the robot, not the law, shaped the result.
  constexpr double kSaturationWarning = 0.05;
  // Beyond this many robots a warning is one line naming the worst; the plant section of
  // summary.json has every robot's numbers.
  constexpr size_t kListedRobots = 4;
  const Impl& impl = *impl_;
  const double steps = std::max(1.0, impl.time / impl.physics_step);
  std::vector<std::pair<double, size_t>> too_fast, saturated;  // (how much, robot)
  for (size_t i = 0; i < impl.robots.size(); ++i) {
    const RobotBody& robot = impl.robots[i];
    if (robot.max_abs_v_cmd > robot.model->top_speed())
      too_fast.push_back({robot.max_abs_v_cmd, i});
    const double share = SaturatedShare(robot, steps);
    if (share > kSaturationWarning) saturated.push_back({share, i});
  }
  const auto who = [&impl](size_t i) {
    return "robot " + impl.scene.robots[i].name + " (model " + impl.robots[i].model->name + ")";
  };
  const auto speed = [](double v) { return FormatNumber(std::round(v * 100) / 100) + " m/s"; };
  const auto percent = [](double share) {
    return FormatNumber(std::round(share * 1000) / 10) + " %";
  };
  std::vector<std::string> warnings;
  const auto report = [&](std::vector<std::pair<double, size_t>> found, const auto& amount,
                          const auto& one, const std::string& many) {
    if (found.size() <= kListedRobots) {
      for (const auto& [value, i] : found) warnings.push_back(who(i) + ": " + one(value, i));
      return;
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a > b; });
    std::string worst;
    for (size_t k = 0; k < 3; ++k) {
      worst +=
          (k ? ", " : "") + impl.scene.robots[found[k].second].name + " " + amount(found[k].first);
    }
    warnings.push_back(std::to_string(found.size()) + " robots " + many + " (worst: " + worst +
                       "; every robot's numbers are in summary.json)");
  };
  std::vector<std::pair<double, size_t>> tilted;
  for (size_t i = 0; i < impl.robots.size(); ++i) {
    if (impl.robots[i].max_tilt > kTiltWarning) tilted.push_back({impl.robots[i].max_tilt, i});
  }
  const auto degrees = [](double tilt) { return FormatNumber(std::round(tilt * 10) / 10) + "°"; };
  report(
      tilted, degrees,
      [&](double tilt, size_t) {
        return "its chassis tilted up to " + degrees(tilt) +
               (tilt > kFlippedTilt ? ": it rolled over"
                                    : " (a flip is declared at " + degrees(kFlippedTilt) +
                                          "): it was close to rolling over");
      },
      "tilted past " + degrees(kTiltWarning));
  report(
      too_fast, speed,
      [&](double v, size_t i) {
        return "commanded speeds up to " + speed(v) + " exceed its top speed of " +
               speed(impl.robots[i].model->top_speed()) +
               "; the motors cannot follow (set controller.v_max, or use a faster model)";
      },
      "were commanded faster than their top speed");
  report(
      saturated, percent,
      [&](double share, size_t) {
        return "its wheel motors were at their speed or torque limit " + percent(share) +
               " of the time; it could not follow the lag model then";
      },
      "had their wheel motors at their speed or torque limit more than 5 % of the time");
  return warnings;
}

std::vector<std::pair<std::string, double>> BulletPlant::WallTimes() const {
  return {{"physics", impl_->wall_physics}, {"tracker", impl_->wall_tracker}};
}

std::vector<PlantRobotFacts> BulletPlant::RobotFacts() const {
  const Impl& impl = *impl_;
  const double steps = std::max(1.0, impl.time / impl.physics_step);
  std::vector<PlantRobotFacts> facts(impl.robots.size());
  for (size_t i = 0; i < impl.robots.size(); ++i) {
    const RobotBody& robot = impl.robots[i];
    facts[i].saturated_fraction = SaturatedShare(robot, steps);
    facts[i].max_tilt_deg = robot.max_tilt;
    facts[i].collisions = robot.collisions;
    facts[i].first_collision_time = robot.first_collision_time;
    facts[i].obstacle_collisions = robot.obstacle_collisions;
    facts[i].first_obstacle_time = robot.first_obstacle_time;
  }
  return facts;
}

std::string BulletPlant::ReportJson() const {
  const Impl& impl = *impl_;
  const auto quote = [](const std::string& text) { return "\"" + text + "\""; };
  std::string json =
      "{\"physics_rate\": " + FormatNumber(1.0 / impl.physics_step) +
      ", \"physics_steps_per_control\": " + std::to_string(impl.steps_per_control) +
      ", \"solver_iterations\": " + std::to_string(impl.scene.physics.solver_iterations) +
      ", \"worlds\": " + std::to_string(impl.cells.size()) +
      ", \"world_moves\": " + std::to_string(impl.cell_moves) + ",\n    \"robots\": [";
  const double steps = std::max(1.0, impl.time / impl.physics_step);
  for (size_t i = 0; i < impl.robots.size(); ++i) {
    const RobotBody& robot = impl.robots[i];
    json += std::string(i ? ",\n      " : "\n      ") +
            "{\"name\": " + quote(impl.scene.robots[i].name) +
            ", \"model\": " + quote(robot.model->name) +
            ", \"top_speed\": " + FormatNumber(robot.model->top_speed()) +
            ", \"speed_saturated_fraction\": " +
            FormatNumber(static_cast<double>(robot.speed_saturated_steps) / steps) +
            ", \"torque_saturated_fraction\": " +
            FormatNumber(static_cast<double>(robot.torque_saturated_steps) / steps) +
            ", \"first_saturation_time\": " +
            (robot.first_saturation_time < 0 ? "null" : FormatNumber(robot.first_saturation_time)) +
            ", \"max_tilt_deg\": " + FormatNumber(robot.max_tilt) + "}";
  }
  json += "],\n    \"collisions\": {\"count\": " + std::to_string(impl.collision_count) +
          ", \"events\": [";
  for (size_t e = 0; e < impl.collision_events.size(); ++e) {
    const auto& [t, pair] = impl.collision_events[e];
    json += std::string(e ? ", " : "") + "{\"t\": " + FormatNumber(t) + ", \"robots\": [" +
            quote(impl.scene.robots[pair.first].name) + ", " +
            quote(impl.scene.robots[pair.second].name) + "]}";
  }
  json += "]}";
  if (!impl.scene.obstacles.empty()) {
    json += ",\n    \"obstacle_collisions\": {\"count\": " +
            std::to_string(impl.obstacle_collision_count) + ", \"events\": [";
    for (size_t e = 0; e < impl.obstacle_events.size(); ++e) {
      const auto& [t, pair] = impl.obstacle_events[e];
      json += std::string(e ? ", " : "") + "{\"t\": " + FormatNumber(t) +
              ", \"robot\": " + quote(impl.scene.robots[pair.first].name) +
              ", \"obstacle\": " + quote(impl.scene.obstacles[pair.second].key_path) + "}";
    }
    json += "]}";
  }
  return json + "}";
}

}  // namespace formation
