#include "physics/bullet_plant.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>

#include "common/number_format.h"
#include "physics/caster_contact.h"
#include "physics/indexed_island_world.h"

namespace formation {
namespace {

constexpr double kGravity = 9.81;  // [m/s²]
// Collision margin of the chassis hull; Bullet's default 0.04 m would fatten it visibly.
constexpr double kHullMargin = 0.005;  // [m]
// Friction of chassis hulls against each other and the floor (robot-robot contact).
constexpr double kChassisFriction = 0.5;
// Share of a wheel's speed error each motor closes per physics step (Bullet's kd). Bullet's
// default, 1, closes it all, and with a converged solve (20 iterations or more) that drives the
// robot into a period-2 oscillation: the chassis pitches back and forth every physics step
// under the wheels' reaction torque, and the body drifts off what its wheels were told (the
// wheel-target replay's S-curve, docs/benchmarks-history.md: 1.9 %/m at 1000 Hz, 17 %/m at 100 Hz;
// still 1.5 %/m at 0.9). At 0.8 and below every rate from 100 Hz and every iteration count
// keep within 0.4 %/m, converging as the iterations grow; 0.7 leaves a margin.
constexpr double kMotorVelocityGain = 0.7;
// A motor is torque-saturated when its impulse reaches this fraction of the limit.
constexpr double kTorqueSaturation = 0.999;

// Collision groups. The wheels roll on spheres of the wheel radius, which bulge 10 cm sideways
// and up to twice the axle height: against another robot they would be ramps that a chassis
// rides up and rolls over on. So wheel spheres touch only the floor; robots meet through
// their chassis hulls (the casters, constraint rows against the floor, touch nothing else).
constexpr int kWheelGroup = 64;  // a bit Bullet's predefined filters leave free
constexpr int kBodyMask = btBroadphaseProxy::AllFilter ^ kWheelGroup;

// Manifolds and collision algorithms pooled per robot a world holds (MakeWorld).
constexpr int kPoolPerRobot = 8;

// Link indices of a robot's multibody.
constexpr int kLeftWheel = 0;
constexpr int kRightWheel = 1;
constexpr int kWheelLinks = 2;  // the multibody's links: the two wheels

btVector3 ToBt(const std::array<double, 3>& v) { return btVector3(v[0], v[1], v[2]); }

// A collision object of a robot and the filter it is added to a world with.
struct RobotCollider {
  btMultiBodyLinkCollider* object = nullptr;  // owned by Impl::colliders
  int group = 0;
  int mask = 0;
};

// One robot's Bullet objects.
struct BulletRobot {
  const RobotModel* model = nullptr;
  btMultiBody* body = nullptr;  // owned by Impl::bodies
  btMultiBodyJointMotor* motors[2] = {nullptr, nullptr};
  std::vector<CasterContact*> casters;   // owned by Impl::caster_contacts
  std::vector<RobotCollider> colliders;  // chassis first, then the links in order
};

// One Bullet world with its floor and obstacles, holding the robots of some contact groups.
struct BulletWorld {
  std::unique_ptr<btDefaultCollisionConfiguration> collision_configuration;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<IndexedIslandWorld> dynamics;
  std::unique_ptr<btRigidBody> ground;
  std::vector<std::unique_ptr<btRigidBody>> obstacles;  // static, user index −2 − k

  ~BulletWorld() {
    // The world first, without removing its objects one by one: each removal searches
    // Bullet's arrays, which made tearing down n robots O(n²) (5.8 s at 10 000 robots). The
    // world's destructor releases each broadphase proxy, searching the overlapping pairs for
    // it: those are dropped first, in one pass. The objects are freed after the world.
    if (!dynamics) return;
    struct DropEveryPair : btOverlapCallback {
      bool processOverlap(btBroadphasePair&) override { return true; }
    } drop;
    broadphase->getOverlappingPairCache()->processAllOverlappingPairs(&drop, dispatcher.get());
    dynamics.reset();
  }
};

}  // namespace

struct BulletPlant::Impl {
  const Scene& scene;  // the plant's copy

  // The worlds and what lives in them; rebuilt by BuildWorlds(). Shapes are shared by the
  // worlds (collision only reads them); bodies move between worlds when the partition changes.
  std::vector<std::unique_ptr<BulletWorld>> worlds;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  btCollisionShape* floor_shape = nullptr;
  std::vector<btCollisionShape*> obstacle_shapes;
  std::vector<std::unique_ptr<btMultiBody>> bodies;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;
  std::vector<std::unique_ptr<CasterContact>> caster_contacts;
  std::vector<BulletRobot> robots;

  explicit Impl(const Scene& s) : scene(s) {}

  void Clear() {
    worlds.clear();  // the worlds before the objects in them
    motors.clear();
    caster_contacts.clear();
    colliders.clear();
    bodies.clear();
    shapes.clear();
    floor_shape = nullptr;
    obstacle_shapes.clear();
    robots.clear();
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
    robots[static_cast<size_t>(robot)].colliders.push_back({collider.get(), group, mask});
    if (link < 0) {
      body->setBaseCollider(collider.get());
    } else {
      body->getLink(link).m_collider = collider.get();
    }
    colliders.push_back(std::move(collider));
  }

  // One robot at its start pose and speed, wheels already turning, in no world yet.
  // The chassis (with the casters' balls as point masses carried by it: parallel axes about
  // its centre of mass; they are 1 % of the robot) and two wheels, discs on revolute joints
  // about the chassis y axis (forward rolling = +y spin). `caster_centres`: in the base frame,
  // about the centre of mass.
  static std::unique_ptr<btMultiBody> MakeBody(const RobotModel& model,
                                               std::vector<btVector3>* caster_centres) {
    const btVector3 com = ToBt(model.chassis_com);
    const double r = model.wheel_radius;
    double mass = model.chassis_mass;
    btVector3 inertia = ToBt(model.chassis_inertia);
    for (const CasterSpec& caster : model.casters) {
      const btVector3 centre =
          btVector3(caster.x, caster.y, -r + caster.radius + caster.clearance) - com;
      const btVector3 squared = centre * centre;
      mass += model.caster_mass;
      inertia += model.caster_mass * btVector3(squared.y() + squared.z(), squared.x() + squared.z(),
                                               squared.x() + squared.y());
      caster_centres->push_back(centre);
    }
    auto body = std::make_unique<btMultiBody>(kWheelLinks, mass, inertia, false, false);
    const double wheel_axial = model.wheel_axial_inertia;
    const double wheel_radial = model.wheel_radial_inertia;
    for (const int link : {kLeftWheel, kRightWheel}) {
      const double side = link == kLeftWheel ? 1.0 : -1.0;
      body->setupRevolute(link, model.wheel_mass, btVector3(wheel_radial, wheel_axial, wheel_radial),
                          -1, btQuaternion::getIdentity(), btVector3(0, 1, 0),
                          btVector3(0, side * 0.5 * model.track, 0) - com, btVector3(0, 0, 0),
                          true);
    }
    body->finalizeMultiDof();
    body->setLinearDamping(0.0);
    body->setAngularDamping(0.0);
    body->setCanSleep(false);
    body->setHasSelfCollision(false);
    return body;
  }

  // The start pose: the axle midpoint at the scene's (x, y) at wheel-centre height, rolling at
  // the start speed.
  static void PlaceBody(const RobotSpec& spec, const RobotModel& model, btMultiBody* body) {
    const double r = model.wheel_radius;
    const double theta = spec.start.theta;
    const btQuaternion orientation(btVector3(0, 0, 1), theta);
    const btVector3 axle(spec.start.x, spec.start.y, r);
    const btMatrix3x3 rotation(orientation);
    body->setBasePos(axle + rotation * ToBt(model.chassis_com));
    body->setWorldToBaseRot(orientation.inverse());
    body->setBaseVel(btVector3(std::cos(theta), std::sin(theta), 0) * spec.start.v);
    body->setBaseOmega(btVector3(0, 0, 0));
    body->setJointVel(kLeftWheel, spec.start.v / r);
    body->setJointVel(kRightWheel, spec.start.v / r);
  }

  // Collision shapes: the chassis hull, exact spheres to roll on.
  void AddColliders(int index, const RobotSpec& spec, const RobotModel& model, btMultiBody* body) {
    const btVector3 com = ToBt(model.chassis_com);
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
    base_pose.setRotation(btQuaternion(btVector3(0, 0, 1), spec.start.theta));
    AddCollider(body, -1, hull, kChassisFriction, index, base_pose,
                btBroadphaseProxy::DefaultFilter, kBodyMask);
    btCollisionShape* wheel_shape = Keep(new btSphereShape(model.wheel_radius));
    for (int link = 0; link < kWheelLinks; ++link) {
      btTransform pose;
      pose.setOrigin(local_origin[link + 1]);
      pose.setRotation(world_to_local[link + 1].inverse());
      AddCollider(body, link, wheel_shape, model.wheel_friction, index, pose, kWheelGroup,
                  btBroadphaseProxy::StaticFilter);
    }
    body->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  }

  void BuildRobot(int index, const RobotSpec& spec, const RobotModel& model, double physics_step) {
    std::vector<btVector3> caster_centres;
    std::unique_ptr<btMultiBody> owned = MakeBody(model, &caster_centres);
    btMultiBody* body = owned.get();
    PlaceBody(spec, model, body);
    BulletRobot& robot = robots[static_cast<size_t>(index)];
    robot = BulletRobot{};
    robot.model = &model;
    robot.body = body;
    AddColliders(index, spec, model, body);
    // Wheel motors: velocity servos whose per-step impulse is the torque limit times the step.
    const double r = model.wheel_radius;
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

  // An empty world with the floor and every obstacle, one of `world_count`.
  std::unique_ptr<BulletWorld> MakeWorld(int world_count) {
    auto world = std::make_unique<BulletWorld>();
    // Bullet's default pools hold 4096 manifolds and 4096 collision algorithms, and building
    // their free lists touches every page: 6 MB per world, which cost 14-94 ms for the 12
    // worlds of 100 robots, more than a tenth of a 2 s run. A world needs a few per robot it
    // holds (wheels and chassis against the floor, obstacles, neighbours); when a pool runs
    // out Bullet allocates from the heap, so the size only moves cost, never results.
    btDefaultCollisionConstructionInfo pools;
    const int per_world = static_cast<int>(scene.robots.size()) / world_count + 1;
    pools.m_defaultMaxPersistentManifoldPoolSize =
        std::min(4096, kPoolPerRobot * per_world + static_cast<int>(scene.obstacles.size()) + 16);
    pools.m_defaultMaxCollisionAlgorithmPoolSize = pools.m_defaultMaxPersistentManifoldPoolSize;
    world->collision_configuration = std::make_unique<btDefaultCollisionConfiguration>(pools);
    world->dispatcher = std::make_unique<btCollisionDispatcher>(world->collision_configuration.get());
    world->broadphase = std::make_unique<btDbvtBroadphase>();
    world->solver = std::make_unique<btMultiBodyConstraintSolver>();
    world->dynamics = std::make_unique<IndexedIslandWorld>(
        world->dispatcher.get(), world->broadphase.get(), world->solver.get(),
        world->collision_configuration.get());
    world->dynamics->SetManifoldHook(KeepWheelContactPoint);
    btMultiBodyDynamicsWorld& dynamics = *world->dynamics;
    dynamics.setGravity(btVector3(0, 0, -kGravity));
    dynamics.getSolverInfo().m_numIterations =
        static_cast<int>(scene.physics.param("bullet", "solver_iterations"));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, floor_shape);
    world->ground = std::make_unique<btRigidBody>(info);
    world->ground->setFriction(scene.physics.ground_friction);
    world->ground->setUserIndex(-1);
    dynamics.addRigidBody(world->ground.get());
    for (size_t k = 0; k < scene.obstacles.size(); ++k) {
      world->obstacles.push_back(MakeObstacle(static_cast<int>(k)));
      dynamics.addRigidBody(world->obstacles.back().get());
    }
    return world;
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

  // The pairs in contact in a world after its step: robot with robot, robot with obstacle.
  static void FindTouching(const BulletWorld& world, std::vector<std::pair<int, int>>* touching) {
    touching->clear();
    const int manifolds = world.dispatcher->getNumManifolds();
    for (int m = 0; m < manifolds; ++m) {
      const btPersistentManifold* manifold = world.dispatcher->getManifoldByIndexInternal(m);
      const int a = manifold->getBody0()->getUserIndex();
      const int b = manifold->getBody1()->getUserIndex();
      // Robots are 0, 1, ...; the ground −1; obstacle k is −2 − k.
      const bool with_obstacle = std::min(a, b) <= -2 && std::max(a, b) >= 0;
      if (!with_obstacle && (a < 0 || b < 0 || a == b)) continue;
      bool in_contact = false;
      for (int c = 0; c < manifold->getNumContacts(); ++c) {
        in_contact |= manifold->getContactPoint(c).getDistance() <= 0.0;
      }
      if (in_contact) touching->push_back({a, b});
    }
  }
};

BulletPlant::BulletPlant(const Scene& scene, int worlds)
    : RigidBodyPlant(scene, "bullet", worlds), impl_(std::make_unique<Impl>(this->scene())) {
  Build();
}

BulletPlant::~BulletPlant() { impl_->Clear(); }

void BulletPlant::CheckScene(const Scene& scene) { LoadAndCheckModels(scene, "bullet"); }

void BulletPlant::ClearWorlds() { impl_->Clear(); }

void BulletPlant::BuildWorlds() {
  Impl& impl = *impl_;
  const Scene& scene = impl.scene;
  impl.floor_shape = impl.Keep(new btStaticPlaneShape(btVector3(0, 0, 1), 0));
  for (const Obstacle& spec : scene.obstacles) {
    impl.obstacle_shapes.push_back(
        spec.shape == Obstacle::Shape::kBox
            ? impl.Keep(new btBoxShape(
                  btVector3(0.5 * spec.size_x, 0.5 * spec.size_y, 0.5 * spec.height)))
            : impl.Keep(
                  new btCylinderShapeZ(btVector3(spec.radius, spec.radius, 0.5 * spec.height))));
  }
  impl.robots.resize(scene.robots.size());
  for (size_t i = 0; i < scene.robots.size(); ++i) {
    impl.BuildRobot(static_cast<int>(i), scene.robots[i], model_of(static_cast<int>(i)),
                    physics_step());
  }
  for (int c = 0; c < world_count(); ++c) impl.worlds.push_back(impl.MakeWorld(world_count()));
}

void BulletPlant::AddToWorld(int index, int c) {
  const BulletRobot& robot = impl_->robots[static_cast<size_t>(index)];
  BulletWorld& world = *impl_->worlds[static_cast<size_t>(c)];
  world.dynamics->addMultiBody(robot.body);
  for (const RobotCollider& collider : robot.colliders) {
    world.dynamics->addCollisionObject(collider.object, collider.group, collider.mask);
  }
  for (btMultiBodyJointMotor* motor : robot.motors) world.dynamics->addMultiBodyConstraint(motor);
  for (CasterContact* caster : robot.casters) world.dynamics->addMultiBodyConstraint(caster);
}

void BulletPlant::RemoveFromWorld(int index, int c) {
  const BulletRobot& robot = impl_->robots[static_cast<size_t>(index)];
  BulletWorld& world = *impl_->worlds[static_cast<size_t>(c)];
  for (btMultiBodyJointMotor* motor : robot.motors) world.dynamics->removeMultiBodyConstraint(motor);
  for (CasterContact* caster : robot.casters) world.dynamics->removeMultiBodyConstraint(caster);
  for (const RobotCollider& collider : robot.colliders) {
    world.dynamics->removeCollisionObject(collider.object);
  }
  world.dynamics->removeMultiBody(robot.body);
}

void BulletPlant::DriveWheels(int index, const WheelTargets& targets, const ChassisPush* push) {
  const BulletRobot& robot = impl_->robots[static_cast<size_t>(index)];
  if (push) {
    const btMatrix3x3 rotation(robot.body->getWorldToBaseRot().inverse());
    robot.body->addBaseForce(rotation * btVector3(push->forward_force, 0, 0));
    robot.body->addBaseTorque(btVector3(0, 0, push->yaw_torque));
  }
  robot.motors[0]->setVelocityTarget(targets.left, kMotorVelocityGain);
  robot.motors[1]->setVelocityTarget(targets.right, kMotorVelocityGain);
}

void BulletPlant::StepWorld(int c, double h, std::vector<std::pair<int, int>>* touching) {
  BulletWorld& world = *impl_->worlds[static_cast<size_t>(c)];
  world.dynamics->stepSimulation(h, 0);
  Impl::FindTouching(world, touching);
}

BodyReading BulletPlant::ReadBody(int index, double h) const {
  const BulletRobot& robot = impl_->robots[static_cast<size_t>(index)];
  const btMultiBody* body = robot.body;
  const btQuaternion orientation = body->getWorldToBaseRot().inverse();
  const btMatrix3x3 rotation(orientation);
  const btVector3 to_axle = rotation * (-ToBt(robot.model->chassis_com));
  const btVector3 axle = body->getBasePos() + to_axle;
  const btVector3 omega = body->getBaseOmega();
  const btVector3 axle_velocity = body->getBaseVel() + omega.cross(to_axle);
  const btVector3 forward = rotation * btVector3(1, 0, 0);
  const btVector3 up = rotation * btVector3(0, 0, 1);
  BodyReading reading;
  reading.x = axle.x();
  reading.y = axle.y();
  reading.vx = axle_velocity.x();
  reading.vy = axle_velocity.y();
  reading.vz = axle_velocity.z();
  reading.yaw = std::atan2(forward.y(), forward.x());
  reading.yaw_rate = omega.z();
  reading.up_z = up.z();
  reading.com_height = body->getBasePos().z();
  reading.wheel_left = body->getJointVel(kLeftWheel);
  reading.wheel_right = body->getJointVel(kRightWheel);
  if (h <= 0.0) return reading;  // no step yet: the motors hold no impulse
  const double limit = robot.model->max_torque * h;
  reading.torque_saturated =
      std::abs(robot.motors[0]->getAppliedImpulse(0)) >= kTorqueSaturation * limit ||
      std::abs(robot.motors[1]->getAppliedImpulse(0)) >= kTorqueSaturation * limit;
  return reading;
}

std::string BulletPlant::EngineJson() const {
  return "\"solver_iterations\": " +
         FormatNumber(impl_->scene.physics.param("bullet", "solver_iterations"));
}

}  // namespace formation
