#include "physics/rigid_plant.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/error.h"
#include "common/number_format.h"
#include "common/worker_pool.h"
#include "core/disturbance.h"
#include "core/obstacles.h"
#include "physics/partition.h"
#include "scene/law_schema.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

// Faults: a chassis tilted beyond 60° has flipped; a chassis this far above its resting
// height has left the ground.
constexpr double kFlippedTilt = 60.0;     // [deg]
constexpr double kAirborneHeight = 0.15;  // [m]
// A tilt past this is worth a warning: the robot was on its way to rolling over.
constexpr double kTiltWarning = 20.0;  // [deg]
// Contacts of one pair closer together in time than this are one collision.
constexpr double kCollisionGap = 0.5;  // [s]
// summary.json lists at most this many collision events (all are counted).
constexpr size_t kMaxListedCollisions = 50;
// The bound of a body (RobotBody::bound_radius) holds its chassis mesh grown by this much: the
// collision margin of Bullet's hull, more than any engine's shape adds.
constexpr double kBodyMargin = 0.005;  // [m]

// Robots that may touch within a control period share a world (physics/partition.h): the
// discs bounding their bodies, grown by twice the distance each covers at its top or current
// speed, and by this much (Bullet's contact threshold is 0.02 m), overlap.
constexpr double kContactSlack = 0.05;  // [m]
// Worlds ("worlds") stepped on threads: one per this many robots, at most kMaxWorlds, whatever
// the thread count, so that results do not depend on it. More worlds than threads balance the
// threads' loads when groups are uneven. A small formation stays in one world: its results
// are those of earlier versions, which they would not be bit for bit in several (robots that
// meet join a world whose contact order is then another), and two threads gain little on a
// few robots.
// At most 128 worlds (16 before MuJoCo): MuJoCo 2.2.2's constraint matrices grow with the
// square of a world's robots, and the 1000-robot lattice ran 15 times faster on 2 threads in
// 125 worlds than in 16 (Bullet 0.9x, ODE 1.0x their speed in 16: docs/benchmarks-history.md).
constexpr int kRobotsPerWorld = 8;
constexpr int kMaxWorlds = 128;

double WrapToPi(double angle) { return std::remainder(angle, 2.0 * M_PI); }

// One robot's bookkeeping, whatever engine moves its body.
struct RobotBody {
  const RobotModel* model = nullptr;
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

// The bookkeeping of robot `spec` of `model` at its start.
RobotBody StartBody(const RobotSpec& spec, const RobotModel& model) {
  RobotBody robot;
  robot.model = &model;
  const std::array<double, 3>& com = model.chassis_com;
  const double r = model.wheel_radius;
  // The bound: the chassis mesh (with the margin), the wheel spheres, the caster balls.
  robot.bound_radius = 0.5 * model.track + r;
  const Mesh& mesh = model.chassis_mesh;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const double p[3] = {mesh.positions[3 * v], mesh.positions[3 * v + 1],
                         mesh.positions[3 * v + 2]};
    robot.bound_radius = std::max(robot.bound_radius,
                                  std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) + kBodyMargin);
  }
  for (const CasterSpec& caster : model.casters) {
    // The ball's centre about the centre of mass and back, as the engines place it.
    const double c[3] = {(caster.x - com[0]) + com[0], (caster.y - com[1]) + com[1],
                         ((-r + caster.radius + caster.clearance) - com[2]) + com[2]};
    robot.bound_radius = std::max(
        robot.bound_radius, std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) + caster.radius);
  }
  robot.resting_com_height = r + com[2];
  robot.yaw_previous = WrapToPi(spec.start.theta);
  robot.theta = spec.start.theta;
  robot.lag_model = {spec.start.v, spec.start.theta};
  robot.lag_free = robot.lag_model;
  const double half_track = 0.5 * model.track;
  const double wheel_radial = model.wheel_radial_inertia;
  robot.mass = model.chassis_mass + 2.0 * model.wheel_mass;
  robot.yaw_inertia =
      model.chassis_inertia[2] + 2.0 * (wheel_radial + model.wheel_mass * half_track * half_track);
  robot.targets = {spec.start.v / r, spec.start.v / r, false};
  return robot;
}

}  // namespace

std::vector<SharedRobotModel> LoadAndCheckModels(const Scene& scene, const std::string& engine) {
  const std::vector<SharedRobotModel> models = SceneRobotModels(scene);
  // Starts that overlap would be resolved by the engine as an explosion: refuse them. Swept
  // along x, so that a large formation is checked in n log n, not n².
  std::vector<size_t> by_x(scene.robots.size());
  std::map<const RobotModel*, double> radius_of;  // footprint_radius() walks the whole mesh
  for (const SharedRobotModel& model : models)
    radius_of.emplace(model.get(), model->footprint_radius());
  std::vector<double> radius(scene.robots.size());
  double widest = 0.0;
  for (size_t i = 0; i < by_x.size(); ++i) {
    by_x[i] = i;
    radius[i] = radius_of.at(models[i].get());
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
                         " m (footprint radii) and would overlap under --backend " + engine);
      }
    }
  }
  CheckStartsClearOfObstacles(scene, radius);
  return models;
}

struct RigidBodyPlant::Impl {
  const Scene scene;  // a copy: the plant may outlive the scene it was built from
  const std::string engine;
  std::vector<SharedRobotModel> models;
  DisturbanceTable disturbances;
  double physics_step = 0.0;  // [s]
  long steps_per_control = 1;
  int world_count = 1;  // worlds, fixed for the scene
  WorkerPool* workers = nullptr;

  std::vector<std::vector<int>> world_robots;  // per world, ascending
  // Per world, the pairs in contact after its last step (StepWorld).
  std::vector<std::vector<std::pair<int, int>>> touching;
  std::vector<int> world_of;  // per robot
  long world_moves = 0;       // robots moved between worlds so far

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

  Impl(const Scene& s, std::string e) : scene(s), engine(std::move(e)), disturbances(s) {}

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

  // Takes robot i's axle-midpoint state from its body, and keeps its tracker's lag model
  // within reach of the body (anti-windup). Touches only robot i's data: worlds measure their
  // robots on different threads.
  void Measure(size_t i, const BodyReading& body) {
    RobotBody& robot = robots[i];
    robot.theta += WrapToPi(body.yaw - robot.yaw_previous);
    robot.yaw_previous = body.yaw;
    states.x[i] = body.x;
    states.y[i] = body.y;
    states.v[i] = body.vx * std::cos(body.yaw) + body.vy * std::sin(body.yaw);
    states.theta[i] = robot.theta;
    yaw_rates[i] = body.yaw_rate;
    const double speed_squared = body.vx * body.vx + body.vy * body.vy + body.vz * body.vz;
    robot.speed = std::sqrt(speed_squared);
    const LagModelState held = ClampToBody(robot.lag_model, states.v[i], states.theta[i]);
    TrackerSample& sample = tracker[i];
    sample.clamped = held.v != robot.lag_model.v || held.theta != robot.lag_model.theta;
    robot.lag_model = held;
    sample.v_model = held.v;
    sample.theta_model = held.theta;
    sample.wheel_left_target = robot.targets.left;
    sample.wheel_right_target = robot.targets.right;
    sample.wheel_left = body.wheel_left;
    sample.wheel_right = body.wheel_right;
    sample.v_lag = robot.lag_free.v;
    sample.theta_lag = robot.lag_free.theta;
    // Faults: non-finite, flipped, airborne.
    const double tilt = std::acos(std::clamp(body.up_z, -1.0, 1.0)) * 180.0 / M_PI;
    robot.max_tilt = std::max(robot.max_tilt, tilt);
    if (robot.fault.empty()) {
      const auto who = [&] { return "robot " + scene.robots[i].name + " (" + engine + "): "; };
      const double height = body.com_height;
      if (!std::isfinite(body.x + body.y + height + robot.speed + body.up_z)) {
        robot.fault = who() + "the body state went non-finite";
      } else if (tilt > kFlippedTilt) {
        robot.fault = who() + "the chassis flipped (tilt " + FormatNumber(std::round(tilt)) + "°)";
      } else if (height > robot.resting_com_height + kAirborneHeight) {
        robot.fault = who() + "the chassis left the ground (" + FormatNumber(height) + " m up)";
      }
    }
  }

  // Robot i's tracker for one physics step: its lag model advanced under the held commands and
  // the disturbances w, the wheel targets that follow it (robots[i].targets), and the
  // disturbance as a push (*push) if the scene says so (the return value).
  bool Track(size_t i, const Commands& commands, const std::vector<DisturbanceValue>& w,
             ChassisPush* push) {
    const double h = physics_step;
    const PhysicsDisturbance where = scene.physics.disturbance;
    const bool in_model = where != PhysicsDisturbance::kForce;
    RobotBody& robot = robots[i];
    const LagParams& lag = scene.robots[i].lag;
    const DisturbanceValue& wi = w[disturbances.group_of(static_cast<int>(i))];
    const double w_v = in_model ? wi.v : 0.0, w_theta = in_model ? wi.theta : 0.0;
    const double v_cmd = commands.v_cmd[i], theta_cmd = commands.theta_cmd[i];
    robot.max_abs_v_cmd = std::max(robot.max_abs_v_cmd, std::abs(v_cmd));
    robot.lag_model = AdvanceLagModel(robot.lag_model, lag, v_cmd, theta_cmd, w_v, w_theta, h);
    robot.lag_free = AdvanceLagModel(robot.lag_free, lag, v_cmd, theta_cmd, wi.v, wi.theta, h);
    const double model_rate = lag.lambda_theta * (theta_cmd - robot.lag_model.theta) + w_theta;
    robot.targets =
        TrackModel(robot.lag_model, model_rate, states.v[i], states.theta[i], *robot.model);
    // w_v is an acceleration of V: a force m·w_v along the heading. w_θ is a heading rate: on
    // a body whose yaw rate relaxes at λθ (the lag model), a torque I·λθ·w_θ holds the same
    // rate offset. The wheel servos then resist both, within their torque limit.
    *push = {robot.mass * wi.v, robot.yaw_inertia * lag.lambda_theta * wi.theta};
    return where != PhysicsDisturbance::kModel;
  }

  // Saturation of robot i's wheels at the step just taken (of h, ending at `end`).
  void CountSaturation(size_t i, bool torque, double end) {
    RobotBody& robot = robots[i];
    robot.speed_saturated_steps += robot.targets.saturated;
    robot.torque_saturated_steps += torque;
    if ((torque || robot.targets.saturated) && robot.first_saturation_time < 0) {
      robot.first_saturation_time = end;
    }
  }

  // Collisions from the worlds' contacts, world by world. A pair that touches again within
  // kCollisionGap of its last contact is the same collision (bodies bounce and slide along
  // each other).
  void RecordCollisions() {
    for (const std::vector<std::pair<int, int>>& pairs : touching) {
      for (const auto& [a, b] : pairs) {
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
};

RigidBodyPlant::RigidBodyPlant(const Scene& scene, std::string engine, int worlds)
    : impl_(std::make_unique<Impl>(scene, std::move(engine))) {
  Impl& impl = *impl_;
  impl.models = LoadAndCheckModels(impl.scene, impl.engine);
  impl.steps_per_control = PhysicsStepsPerControl(scene.time, scene.physics);
  impl.physics_step = scene.time.dt / static_cast<double>(impl.steps_per_control);
  const int count = static_cast<int>(scene.robots.size());
  impl.states.Resize(count);
  impl.yaw_rates.assign(count, 0.0);
  impl.tracker.assign(count, TrackerSample{});
  impl.world_count = worlds > 0 ? worlds : std::clamp(count / kRobotsPerWorld, 1, kMaxWorlds);
}

RigidBodyPlant::~RigidBodyPlant() = default;

const Scene& RigidBodyPlant::scene() const { return impl_->scene; }
const RobotModel& RigidBodyPlant::model_of(int robot) const {
  return *impl_->models[static_cast<size_t>(robot)];
}
double RigidBodyPlant::physics_step() const { return impl_->physics_step; }
int RigidBodyPlant::world_count() const { return impl_->world_count; }
const std::vector<int>& RigidBodyPlant::robots_in(int world) const {
  return impl_->world_robots[static_cast<size_t>(world)];
}

void RigidBodyPlant::Build() {
  Impl& impl = *impl_;
  ClearWorlds();
  const size_t n = impl.scene.robots.size();
  impl.robots.clear();
  for (size_t i = 0; i < n; ++i) {
    impl.robots.push_back(StartBody(impl.scene.robots[i], *impl.models[i]));
  }
  BuildWorlds();
  impl.world_robots.assign(static_cast<size_t>(impl.world_count), {});
  impl.touching.assign(static_cast<size_t>(impl.world_count), {});
  impl.world_of.assign(n, -1);
  impl.world_moves = 0;
  impl.time = 0.0;
  impl.wall_physics = impl.wall_tracker = 0.0;
  impl.collision_count = 0;
  impl.collision_events.clear();
  impl.last_touch.clear();
  impl.obstacle_collision_count = 0;
  impl.obstacle_events.clear();
  for (size_t i = 0; i < n; ++i) impl.Measure(i, ReadBody(static_cast<int>(i), 0.0));
  impl.TakeFirstFault();
  Partition(impl.scene.time.dt);
}

void RigidBodyPlant::Partition(double dt) {
  Impl& impl = *impl_;
  const size_t n = impl.robots.size();
  std::vector<int> next(n, 0);
  if (impl.world_count > 1) {
    std::vector<double> reach(n);
    for (size_t i = 0; i < n; ++i) {
      const RobotBody& robot = impl.robots[i];
      const double speed = std::max(robot.speed, robot.model->top_speed());
      reach[i] = robot.bound_radius + 2.0 * speed * dt + kContactSlack;
    }
    next = AssignWorlds(ContactGroups(impl.states.x, impl.states.y, reach), impl.world_count,
                       impl.world_of);
  }
  // All removals first, then the additions, in robot order.
  for (size_t i = 0; i < n; ++i) {
    const int from = impl.world_of[i];
    if (from >= 0 && next[i] != from) {
      RemoveFromWorld(static_cast<int>(i), from);
      std::vector<int>& members = impl.world_robots[static_cast<size_t>(from)];
      members.erase(std::lower_bound(members.begin(), members.end(), static_cast<int>(i)));
      impl.world_of[i] = -1;
      ++impl.world_moves;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (impl.world_of[i] == next[i]) continue;
    AddToWorld(static_cast<int>(i), next[i]);
    std::vector<int>& members = impl.world_robots[static_cast<size_t>(next[i])];
    members.insert(std::upper_bound(members.begin(), members.end(), static_cast<int>(i)),
                   static_cast<int>(i));
    impl.world_of[i] = next[i];
  }
}

template <typename Drive>
void RigidBodyPlant::StepWorldAndRobots(int c, double t, const Drive& drive) {
  Impl& impl = *impl_;
  const double h = impl.physics_step;
  const std::vector<int>& members = impl.world_robots[static_cast<size_t>(c)];
  for (const int index : members) drive(index);
  StepWorld(c, h, &impl.touching[static_cast<size_t>(c)]);
  for (const int index : members) {
    const BodyReading body = ReadBody(index, h);
    impl.Measure(static_cast<size_t>(index), body);
    impl.CountSaturation(static_cast<size_t>(index), body.torque_saturated, t + h);
  }
}

void RigidBodyPlant::ReplayWheelTargets(const RecordedDrive& drive, double* x, double* y,
                                        double* theta, std::string* fault) {
  Impl& impl = *impl_;
  FORMATION_DEMAND(std::abs(drive.h - impl.physics_step) <= 1e-12 * drive.h);
  for (const auto& [left, right] : drive.targets) {
    if (!impl.fault.empty()) break;
    for (int c = 0; c < impl.world_count; ++c) {
      StepWorldAndRobots(c, impl.time, [&](int i) {
        RobotBody& robot = impl.robots[static_cast<size_t>(i)];
        robot.targets = i == 0 ? WheelTargets{left, right, false} : WheelTargets{};
        DriveWheels(i, robot.targets, nullptr);
      });
    }
    impl.time += impl.physics_step;
    impl.TakeFirstFault();
  }
  *x = impl.states.x[0];
  *y = impl.states.y[0];
  *theta = impl.states.theta[0];
  *fault = impl.fault;
}

void RigidBodyPlant::Reset() { Build(); }

const RobotStates& RigidBodyPlant::states() const { return impl_->states; }

std::string RigidBodyPlant::backend() const { return impl_->engine; }

void RigidBodyPlant::MeasureHeadingRates(int begin, int end, const Commands& /*commands*/,
                                         double /*t*/, std::vector<double>* rates) {
  for (int i = begin; i < end; ++i) (*rates)[i] = impl_->yaw_rates[i];
}

void RigidBodyPlant::Advance(const Commands& commands, double t, double dt) {
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::duration d) { return std::chrono::duration<double>(d).count(); };
  Impl& impl = *impl_;
  FORMATION_DEMAND(std::abs(dt - impl.physics_step * static_cast<double>(impl.steps_per_control)) <=
                   1e-12 * dt);
  if (impl.fault.empty() && impl.world_count > 1) {
    const Clock::time_point start = Clock::now();
    Partition(dt);
    impl.wall_tracker += seconds(Clock::now() - start);
  }
  for (long s = 0; s < impl.steps_per_control && impl.fault.empty(); ++s) {
    const double step_t = t + static_cast<double>(s) * impl.physics_step;
    const Clock::time_point start = Clock::now();
    const std::vector<DisturbanceValue>& w = impl.disturbances.At(step_t + 0.5 * impl.physics_step);
    const Clock::time_point physics_start = Clock::now();
    // Each robot's tracker gives its wheels their targets for the step.
    const auto track = [&](int i) {
      ChassisPush push;
      const bool as_force = impl.Track(static_cast<size_t>(i), commands, w, &push);
      DriveWheels(i, impl.robots[static_cast<size_t>(i)].targets, as_force ? &push : nullptr);
    };
    if (impl.workers && impl.workers->threads() > 1 && impl.world_count > 1) {
      impl.workers->Run(impl.world_count, [&](int c) { StepWorldAndRobots(c, step_t, track); });
    } else {
      for (int c = 0; c < impl.world_count; ++c) StepWorldAndRobots(c, step_t, track);
    }
    const Clock::time_point physics_end = Clock::now();
    impl.wall_physics += seconds(physics_end - physics_start);
    impl.time = step_t + impl.physics_step;
    impl.TakeFirstFault();
    impl.RecordCollisions();
    impl.wall_tracker += seconds(Clock::now() - start) - seconds(physics_end - physics_start);
  }
}

void RigidBodyPlant::UseWorkers(WorkerPool* workers) { impl_->workers = workers; }

const std::vector<int>& RigidBodyPlant::robot_worlds() const { return impl_->world_of; }

std::string RigidBodyPlant::fault() const { return impl_->fault; }

const std::vector<TrackerSample>& RigidBodyPlant::tracker() const { return impl_->tracker; }

double RigidBodyPlant::physics_rate() const { return 1.0 / impl_->physics_step; }

std::vector<std::string> RigidBodyPlant::StartWarnings() const {
  return RigidBodyStartWarnings(impl_->scene);
}

std::vector<std::string> RigidBodyStartWarnings(const Scene& scene) {
  // What each law says of its robots on bodies whose speed at rest is not 0.
  LawContext context;
  context.dt = scene.time.dt;
  context.rigid_bodies = true;
  return LawWarnings(scene, context);
}

std::vector<std::string> RigidBodyPlant::RunWarnings() const {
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

std::vector<std::pair<std::string, double>> RigidBodyPlant::WallTimes() const {
  return {{"physics", impl_->wall_physics}, {"tracker", impl_->wall_tracker}};
}

std::vector<PlantRobotFacts> RigidBodyPlant::RobotFacts() const {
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

std::string RigidBodyPlant::ReportJson() const {
  const Impl& impl = *impl_;
  const auto quote = [](const std::string& text) { return "\"" + text + "\""; };
  std::string json = "{\"physics_rate\": " + FormatNumber(1.0 / impl.physics_step) +
                     ", \"physics_steps_per_control\": " + std::to_string(impl.steps_per_control) +
                     ", " + EngineJson() + ", \"worlds\": " + std::to_string(impl.world_count) +
                     ", \"world_moves\": " + std::to_string(impl.world_moves) +
                     ",\n    \"robots\": [";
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
