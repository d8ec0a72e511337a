#pragma once
// The scene: everything a run needs, parsed once from YAML and then only read (like MuJoCo's
// mjModel). Defaults live here, in the member initialisers, and nowhere else; a robot's own
// entry starts as a copy of the scene-wide defaults and overrides the keys it gives.

#include <array>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace formation {

/// Timing of a run. The control law runs every `dt` and holds its commands in between.
struct TimeConfig {
  double duration = 60.0;   ///< simulated time [s], > 0
  double dt = 0.001;        ///< control period [s]; a whole number of dt makes up `duration`
  double log_every = 0.01;  ///< logging period [s]; a whole multiple of dt
};

/// The plant of eq. (1): first-order lags on speed and heading ("robot:" in a scene).
struct LagParams {
  double lambda_v = 10.0;      ///< speed lag rate λv [1/s], > 0
  double lambda_theta = 10.0;  ///< heading lag rate λθ [1/s], > 0
};

/// Which way a robot may drive (controller.direction; docs/controller.md).
enum class Direction {
  kBoth,     ///< the law as published: Vc of either sign
  kForward,  ///< Vc ≥ 0 and V̄ = max(V, ε): a robot that must not reverse
};

/// The formation law of a robot and its keys ("controller:" in a scene). `law` picks the law
/// (scene/law_schema.h); v_min to direction are every law's, and `law_params` each law's own
/// keys (the paper's law's λ, k, switch, ... like any other's).
struct LawSettings {
  std::string law = "sliding_mode";  ///< controller.law: a name in the scene's LawCatalog
  double v_min = 0.05;  ///< ε, the |V| floor of Remark 1 [m/s], > 0
  double v_max = std::numeric_limits<double>::infinity();      ///< |Vc| limit [m/s]; inf = none
  double omega_max = std::numeric_limits<double>::infinity();  ///< |λθ(θc−θ)| limit [rad/s]
  Direction direction = Direction::kBoth;                      ///< may the robot reverse
  /// The values of each law's own keys, in the order of its LawSchema::keys (a choice key's
  /// value is its word's index): the chosen law's and any given for another law (a robot that
  /// switches to it inherits them).
  std::map<std::string, std::vector<double>> law_params;
  /// The chosen law's own key values.
  const std::vector<double>& params() const {
    static const std::vector<double> none;
    const auto found = law_params.find(law);
    return found == law_params.end() ? none : found->second;
  }
  /// The chosen law's key `name` (a choice key's word's index), or law `of`'s when given: a
  /// built-in law's (robot.controller.params() holds any law's, in the order of its keys).
  /// Throws std::out_of_range when the law has no such key or none was read for it.
  double param(const std::string& name, const std::string& of = "") const;
};

/// "both" or "forward".
const char* DirectionName(Direction direction);

/// The link from the robot a follower follows to the follower ("communication:"): how often
/// messages are broadcast, how late they arrive and how many are lost. The defaults are the
/// ideal link: every control instant, no delay, nothing lost.
struct LinkParams {
  double period = 0.0;  ///< between broadcasts [s], a whole number of dt; 0 = every dt
  double delay = 0.0;   ///< a message is usable from the first control instant ≥ sent + delay [s]
  double loss = 0.0;    ///< probability that a message is lost, in [0, 1]
  double seed = 1.0;    ///< seeds the link's losses (a whole number)
  bool ideal() const { return period == 0.0 && delay == 0.0 && loss == 0.0; }
};

/// What a robot measures of itself ("sensing:"): standard deviations of independent Gaussian
/// noise on each measurement at each control instant. Its own law uses the noisy values, and
/// it broadcasts them. The defaults are exact sensors.
struct SensingParams {
  double position = 0.0;      ///< on x and on y [m]
  double heading = 0.0;       ///< on θ [rad]
  double speed = 0.0;         ///< on V [m/s]
  double heading_rate = 0.0;  ///< on the measured θ̇ [rad/s]
  double seed = 1.0;          ///< seeds the robot's noise (a whole number)
  bool exact() const {
    return position == 0.0 && heading == 0.0 && speed == 0.0 && heading_rate == 0.0;
  }
};

/// Disturbances added to V̇ and θ̇ (paper Section III-B), as expressions in t [s].
struct DisturbanceSpec {
  std::string v = "0";      ///< w_v(t) [m/s²]
  std::string theta = "0";  ///< w_θ(t) [rad/s]
};

/// Where the scene's disturbances w_v, w_θ act on a physics body.
enum class PhysicsDisturbance {
  kModel,  ///< in the tracker's lag model, as the paper defines them (the default)
  kForce,  ///< as a force and yaw torque on the chassis, which the wheel servos then fight
  kBoth,   ///< both
};

/// Settings of the physics backends ("physics:" in a scene); the ideal backend ignores them.
struct PhysicsConfig {
  /// Physics steps per second [Hz]. 0 = automatic: the smallest rate of at least 100 Hz that
  /// puts a whole number of physics steps in the control period dt.
  double rate = 0.0;
  double ground_friction = 1.0;  ///< Coulomb coefficient of the floor (Bullet multiplies it by
                                 ///< the wheel's), > 0
  PhysicsDisturbance disturbance = PhysicsDisturbance::kModel;
  /// Each backend's own keys (backends/: Bullet's solver_iterations, ODE's ode_solver...), by
  /// backend, in the order it declares them; a choice key holds its word's index. A backend
  /// missing here (a scene made in code) has its defaults.
  std::map<std::string, std::vector<double>> backend_params;
  /// Backend `backend`'s key `name`, or its default when the scene did not read it. Throws
  /// std::out_of_range for a key the backend does not declare.
  double param(const std::string& backend, const std::string& name) const;
  /// Sets it (a scene made or changed in code: benchmarks, identify). Throws like param.
  void set_param(const std::string& backend, const std::string& name, double value);
};

/// "model", "force" or "both".
const char* PhysicsDisturbanceName(PhysicsDisturbance disturbance);

/// The fixed camera of rendered frames ("render: {camera: ...}" in a scene).
struct RenderCameraConfig {
  bool given = false;                      ///< false: the renderer picks a view of the path
  std::array<double, 3> eye{-8, -12, 10};  ///< [m], world frame
  std::array<double, 3> target{0, 0, 0};   ///< [m]
  double fov = 45.0;                       ///< vertical field of view [deg], in (1, 170)
};

/// Physics steps per control period for `time` and `physics`, >= 1.
long PhysicsStepsPerControl(const TimeConfig& time, const PhysicsConfig& physics);

/// A robot's state at t = 0 (world frame).
struct StartState {
  double x = 0.0;      ///< [m]
  double y = 0.0;      ///< [m]
  double v = 0.0;      ///< forward speed [m/s]
  double theta = 0.0;  ///< heading [rad], counter-clockwise from +x
};

/// The leader's desired path p_d(t) = (x(t), y(t)), as expressions in t [s] giving metres.
struct PathSpec {
  std::string x;
  std::string y;
};

/// What a scene says of a URDF robot beside its file, `model: {file: robot.urdf, tracker: ...}`:
/// the keys of its sidecar (models/README.md, "URDF robots"), which they override. Unset: the
/// sidecar's, else the default.
struct ModelSettings {
  std::optional<double> heading_gain, speed_gain;       ///< tracker [1/s], >= 0
  std::optional<double> friction, max_torque, max_speed;  ///< wheels, > 0
  std::optional<double> caster_clearance;               ///< casters [m], >= 0
  bool empty() const {
    return !heading_gain && !speed_gain && !friction && !max_torque && !max_speed &&
           !caster_clearance;
  }
};

/// One robot, defaults resolved. The leader is robots[0] and has no `follows`.
struct RobotSpec {
  std::string name;
  int line = 0;          ///< line of its entry in the scene file (1-based), for messages
  std::string key_path;  ///< "leader" or "followers[2]", for messages
  StartState start;
  LagParams lag;
  LawSettings controller;
  DisturbanceSpec disturbance;
  SensingParams sensing;
  std::string model;         ///< robot model file for the physics backend (absolute path)
  std::string model_origin;  ///< "FILE:LINE:COL: KEY" that chose it; "" for the default
  ModelSettings model_settings;  ///< keys under `model:` beside its file (URDF robots)
  // Followers only (eq. 2): the slot q = −distance·(cos angle, sin angle) in the frame of
  // the robot followed.
  std::string follows;     ///< name of the robot whose frame it keeps; empty for the leader
  int follows_index = -1;  ///< its index in Scene::robots (dependency order); −1 for the leader
  int level = 0;           ///< hops to the leader along `follows`: 0 leader, 1, 2, ...
  double distance = 0.0;   ///< d [m], > 0 (at t = 0 when it changes over time)
  double angle = 0.0;      ///< φ [rad] (at t = 0 when it changes over time)
  /// d(t) [m] and φ(t) [rad] as expressions in t when the formation changes shape; "" when
  /// they are the constants above.
  std::string distance_expression, angle_expression;
  LinkParams link;          ///< the link from the robot followed to it
  std::string link_origin;  ///< "FILE:LINE:COL: KEY" of its communication entry, for messages
};

/// A static obstacle resting on the floor (scenes/README.md "world").
struct Obstacle {
  enum class Shape { kBox, kCylinder };
  Shape shape = Shape::kBox;
  double x = 0.0, y = 0.0;            ///< centre on the floor [m]
  double size_x = 0.0, size_y = 0.0;  ///< box: edge lengths along its own axes [m], > 0
  double yaw = 0.0;                   ///< box: rotation about z [rad]
  double radius = 0.0;                ///< cylinder [m], > 0
  double height = 0.0;                ///< [m], > 0
  std::string key_path;               ///< "world.obstacles[2]", for messages
  std::string origin;                 ///< "FILE:LINE:COL: world.obstacles[2]", for messages
};

class LawCatalog;
/// The built-in laws (scene/law_schema.h), the catalog of a scene read without added laws.
std::shared_ptr<const LawCatalog> BuiltInLaws();

/// A parsed, validated scene. Robots are in dependency order: the leader, then the robots of
/// level 1, level 2, ..., each level in file order (the same as file order unless a follower
/// is listed before the robot it follows). Robot indices everywhere refer to this order.
struct Scene {
  std::string name;
  std::string source_path;  ///< file it was read from ("" when parsed from a string)
  std::string source_hash;  ///< "fnv1a64:<16 hex digits>" of the file's bytes
  TimeConfig time;
  PhysicsConfig physics;
  RenderCameraConfig render_camera;
  PathSpec path;
  std::vector<RobotSpec> robots;
  std::vector<Obstacle> obstacles;  ///< world.obstacles; none by default
  /// The changes made to the file's keys (`--set`, a sweep's keys), by origin, in order.
  std::vector<std::string> overrides;
  std::vector<std::string> warnings;  ///< valid but suspicious settings, shown by validate/run
  std::string time_origin;            ///< "FILE:LINE:COL: time" of the time section, for messages
  /// "FILE:LINE:COL: KEY" where each expression text first appears in the file, for messages.
  std::map<std::string, std::string> expression_origins;
  /// The laws it was read with (its request's catalog): what its robots' controller.law names.
  std::shared_ptr<const LawCatalog> laws = BuiltInLaws();
  /// Folders its URDF robots' package://NAME/ meshes are looked for in (each holds NAME/),
  /// after the URDF's own package: from its request (--model-path, FORMATION_MODEL_PATH, a
  /// Python call's model_path), never from the file.
  std::vector<std::string> model_path;
};

}  // namespace formation
