#pragma once
// A differential-drive robot described as data (a model file in models/, see
// models/README.md): chassis and wheel meshes, masses, geometry, motor limits, casters and the
// gains of the low-level tracker. Read once, then only read.

#include <array>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "scene/scene.h"

namespace formation {

/// A passive ball caster fixed under the chassis.
struct CasterSpec {
  double x = 0.0;          ///< position in the chassis frame [m]
  double y = 0.0;          ///< [m]
  double radius = 0.03;    ///< [m], > 0
  double clearance = 0.0;  ///< gap between the ball and a flat floor at rest [m], >= 0
};

/// A robot model. Chassis frame: origin at the axle midpoint at wheel-centre height, x
/// forward, y left, z up.
struct RobotModel {
  std::string name;
  std::string source_path;  ///< the model file
  std::string resembles;    ///< what real robot it is sized after
  Mesh chassis_mesh;        ///< chassis frame: its convex hull is the collision shape
  Mesh chassis_visual;      ///< chassis frame: what frames draw (a URDF's visuals)
  Mesh wheel_mesh;          ///< drawn; wheel frame: origin at the wheel centre, axle along y
  double chassis_mass = 0.0;                   ///< [kg], > 0
  std::array<double, 3> chassis_com{};         ///< centre of mass, chassis frame [m]
  std::array<double, 3> chassis_inertia{};     ///< principal moments about the COM [kg m²]
  double wheel_radius = 0.0;   ///< [m], > 0
  double wheel_mass = 0.0;     ///< [kg], > 0, each
  double wheel_axial_inertia = 0.0;   ///< about the axle [kg m²], > 0
  double wheel_radial_inertia = 0.0;  ///< about a diameter [kg m²], > 0
  double track = 0.0;          ///< distance between the wheel contact points [m], > 0
  double wheel_friction = 0.0; ///< Coulomb coefficient, > 0
  double max_torque = 0.0;     ///< per wheel motor [N m], > 0
  double max_speed = 0.0;      ///< per wheel [rad/s], > 0
  std::vector<CasterSpec> casters;  ///< at least one
  /// Each caster ball's mass, carried by the chassis [kg]: 0 when the chassis mass already
  /// holds the casters (a URDF's caster links are summed into the chassis).
  double caster_mass = 0.0;
  double heading_gain = 0.0;   ///< tracker's pull of body heading onto the model's [1/s], >= 0
  double speed_gain = 0.0;     ///< tracker's pull of body speed onto the model's [1/s], >= 0
  /// Where the values a file does not state came from, one line each ("wheels.friction 0.9:
  /// the default, no <gazebo> mu1 and no sidecar"); `formation validate` prints them.
  std::vector<std::string> derivation;

  /// Top forward speed, wheels at max_speed [m/s].
  double top_speed() const { return max_speed * wheel_radius; }
  /// Top yaw rate turning in place, wheels at ±max_speed [rad/s].
  double top_yaw_rate() const { return 2.0 * top_speed() / track; }
  /// Chassis, wheels and caster balls [kg].
  double total_mass() const {
    return chassis_mass + 2.0 * wheel_mass + caster_mass * static_cast<double>(casters.size());
  }
  /// Radius of a circle around the axle midpoint that holds the whole robot in plan [m].
  double footprint_radius() const;
};

/// True for a URDF (a .urdf file, in any case), which LoadRobotModel reads as urdf_model.h says.
bool IsUrdfPath(const std::string& path);

/// What `formation validate` prints of a model, one line each: masses, centre of mass, wheels,
/// casters, limits, the wheel envelope, then `derivation`.
std::vector<std::string> ModelFacts(const RobotModel& model);

/// Reads and checks a model file and its meshes (paths relative to the model file), or a URDF
/// (a .urdf file, urdf_model.h). Throws InputError naming the file, key, value and violated
/// constraint. `settings` (a scene's keys under `model:`) are for URDF robots only; a model
/// file states every value itself, and is refused with them. `search_path`: a URDF's
/// package:// folders (Scene::model_path).
RobotModel LoadRobotModel(const std::string& path, const ModelSettings& settings = {},
                          const std::vector<std::string>& search_path = {});

}  // namespace formation
