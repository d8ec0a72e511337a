#include "model/urdf_model.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "common/number_format.h"
#include "model/urdf_meshes.h"
#include "model/urdf_sidecar.h"
#include "model/urdf_tree.h"
#include "model/urdf_wheels.h"

namespace formation {
namespace {

// Wheels this close are of one radius.
constexpr double kLengthTolerance = 1e-3;  // [m]
// A shape whose lowest point is this close to the floor in the rest pose touches it.
constexpr double kTouchTolerance = 5e-3;  // [m]
// The robot part sizes a model file allows (robot_model.cc), here for the combined values.
constexpr double kMaxSize = 10.0;
// What URDF does not carry, when neither a <gazebo> tag nor the sidecar gives it.
constexpr double kDefaultFriction = 0.9;      // dry rubber on a hard floor (models/README.md)
constexpr double kDefaultHeadingGain = 20.0;  // [1/s], as the shipped diffbot
constexpr double kDefaultSpeedGain = 3.0;     // [1/s]

// The model of one URDF tree: its wheels, chassis, casters and limits, checked.
class UrdfModelBuilder {
 public:
  UrdfModelBuilder(UrdfTree tree, UrdfSidecar sidecar, MeshLookup lookup)
      : tree_(std::move(tree)),
        sidecar_(std::move(sidecar)),
        lookup_(std::move(lookup)),
        wheels_(FindWheelPair(tree_)) {}

  RobotModel Build() {
    RobotModel model;
    model.source_path = tree_.path;
    model.name = tree_.urdf->getName();
    model.resembles = sidecar_.resembles;
    ReadWheels(&model);
    ReadChassisShapes(&model);
    ReadChassisInertia(&model);
    CheckStands(model);
    const std::string no_gains = "the default (URDF carries no tracker gains; neither " +
                                 UrdfSidecarPath(tree_.path) + " nor the scene gives one)";
    model.heading_gain = sidecar_.heading_gain ? sidecar_.heading_gain->value : kDefaultHeadingGain;
    model.speed_gain = sidecar_.speed_gain ? sidecar_.speed_gain->value : kDefaultSpeedGain;
    model.derivation.push_back("tracker.heading_gain " + FormatNumber(model.heading_gain) + ": " +
                               (sidecar_.heading_gain ? sidecar_.heading_gain->from : no_gains));
    model.derivation.push_back("tracker.speed_gain " + FormatNumber(model.speed_gain) + ": " +
                               (sidecar_.speed_gain ? sidecar_.speed_gain->from : no_gains));
    return model;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const { FailInUrdf(tree_.path, what); }
  Shape ShapeOf(const urdf::GeometrySharedPtr& geometry, const std::string& owner) const {
    return formation::ShapeOf(geometry, owner, lookup_);
  }

  // Mass, centre and inertia tensor about that centre, of `link`, in the chassis frame.
  struct Inertia {
    double mass = 0.0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    Eigen::Matrix3d tensor = Eigen::Matrix3d::Zero();
  };
  Inertia InertiaOf(const PlacedLink& placed) const {
    Inertia inertia;
    const urdf::InertialSharedPtr& in = placed.link->inertial;
    if (!in) return inertia;
    const Eigen::Isometry3d frame = wheels_.to_chassis * placed.pose * ToEigen(in->origin);
    Eigen::Matrix3d local;
    local << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
    inertia.mass = in->mass;
    inertia.centre = frame.translation();
    inertia.tensor = frame.linear() * local * frame.linear().transpose();
    return inertia;
  }

  // The wheels' mass, inertia, radius and track, then their limits, friction and mesh.
  void ReadWheels(RobotModel* model) {
    const PlacedLink& left = tree_.links[wheels_.links[0]];
    const PlacedLink& right = tree_.links[wheels_.links[1]];
    double radius[2] = {0.0, 0.0};
    for (int side = 0; side < 2; ++side) {
      const PlacedLink& wheel = side == 0 ? left : right;
      const std::string owner = "link " + Quote(wheel.link->name) + " (wheel)";
      if (!wheel.link->child_joints.empty()) {
        Fail(owner + ": links hanging from a wheel (" + Quote(wheel.link->child_joints[0]->name) +
             ") are not supported");
      }
      const Inertia inertia = InertiaOf(wheel);
      if (!(inertia.mass > 0.0) || !(inertia.tensor.trace() > 0.0)) {
        Fail(owner +
             ": zero or missing inertia (<inertial> with mass and ixx, iyy, izz > 0 "
             "is needed to spin the wheel)");
      }
      const Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
      const double axial = axis.dot(inertia.tensor * axis);
      const double radial = 0.5 * (inertia.tensor.trace() - axial);
      if (!(axial > 0.0) || !(radial > 0.0)) {
        Fail(owner + ": zero inertia about or across the axle");
      }
      if (side == 0) {
        model->wheel_mass = inertia.mass;
        model->wheel_axial_inertia = axial;
        model->wheel_radial_inertia = radial;
      }
      radius[side] = WheelRadius(wheel, owner);
    }
    if (std::abs(radius[0] - radius[1]) > kLengthTolerance ||
        std::abs(InertiaOf(left).mass - InertiaOf(right).mass) > 1e-6 * InertiaOf(left).mass) {
      Fail("links " + Quote(left.link->name) + " and " + Quote(right.link->name) +
           ": the wheels differ (radius " + FormatNumber(radius[0]) + " and " +
           FormatNumber(radius[1]) + " m, mass " + FormatNumber(InertiaOf(left).mass) + " and " +
           FormatNumber(InertiaOf(right).mass) + " kg); the model simulates two equal wheels");
    }
    if (!(radius[0] > 0.0 && radius[0] <= kMaxSize)) {
      Fail("link " + Quote(left.link->name) + ": wheel radius " + FormatNumber(radius[0]) +
           " m (0 < radius <= 10 m)");
    }
    model->wheel_radius = radius[0];
    model->track = (wheels_.to_chassis * left.pose).translation().y() -
                   (wheels_.to_chassis * right.pose).translation().y();
    if (!(model->track > 0.0 && model->track <= kMaxSize)) Fail("the wheels' track is zero");

    model->max_torque =
        WheelLimit("effort", &urdf::JointLimits::effort, sidecar_.max_torque, "max_torque", model);
    model->max_speed = WheelLimit("velocity", &urdf::JointLimits::velocity, sidecar_.max_speed,
                                  "max_speed", model);
    ReadWheelFriction(model);
    DrawWheel(model);
  }

  // A wheel limit: the smaller of the two joints', else the sidecar's.
  double WheelLimit(const char* what, double urdf::JointLimits::*field,
                    const std::optional<GivenValue>& fallback, const char* key,
                    RobotModel* model) const {
    double value = 0.0;
    std::string from;
    for (const size_t link : wheels_.links) {
      const urdf::JointSharedPtr& joint = tree_.joints.at(tree_.links[link].joint);
      const double given = joint->limits ? (*joint->limits).*field : 0.0;
      if (joint->limits && given == 0.0 && !fallback &&
          tree_.HasLimitAttribute(joint->name, what)) {
        Fail("joint " + Quote(joint->name) + ": <limit " + what + "=\"0\">: a wheel's " + what +
             " limit must be > 0 (or give wheels." + key + " in " + UrdfSidecarPath(tree_.path) +
             " or under the scene's model:)");
      }
      if (given > 0.0 && (value == 0.0 || given < value)) {
        value = given;
        from = "joint " + Quote(joint->name) + " <limit " + what + ">";
      }
    }
    if (fallback) value = fallback->value, from = fallback->from;
    if (!(value > 0.0)) {
      Fail("joint " + Quote(tree_.links[wheels_.links[0]].joint) + ": no <limit " + what +
           "> on the wheel joints; give wheels." + key + " in " + UrdfSidecarPath(tree_.path) +
           " or under the scene's model:");
    }
    model->derivation.push_back(std::string("wheels.") + key + " " + FormatNumber(value) + ": " +
                                from);
    return value;
  }

  // Friction: the sidecar's, else the smaller of the wheels' <gazebo> mu1, else the default.
  void ReadWheelFriction(RobotModel* model) const {
    std::string from = "the default (no <gazebo> mu1 on the wheel links, no sidecar value)";
    model->wheel_friction = kDefaultFriction;
    bool tagged = false;
    for (const size_t link : wheels_.links) {
      const std::string& name = tree_.links[link].link->name;
      auto it = tree_.gazebo_mu.find(name);
      if (it != tree_.gazebo_mu.end() && (!tagged || it->second < model->wheel_friction)) {
        model->wheel_friction = it->second;
        from = "<gazebo reference=\"" + name + "\"> mu1";
        tagged = true;
      }
    }
    if (sidecar_.friction) {
      model->wheel_friction = sidecar_.friction->value, from = sidecar_.friction->from;
    }
    model->derivation.push_back("wheels.friction " + FormatNumber(model->wheel_friction) + ": " +
                                from);
  }

  // Drawn: the left wheel's visuals about its centre, chassis axes; else a disc.
  void DrawWheel(RobotModel* model) const {
    const PlacedLink& left = tree_.links[wheels_.links[0]];
    const Eigen::Isometry3d wheel_frame =
        Eigen::Translation3d(-(wheels_.to_chassis * left.pose).translation()) * wheels_.to_chassis *
        left.pose;
    for (const urdf::VisualSharedPtr& visual : left.link->visual_array) {
      if (!visual || !visual->geometry) continue;
      const Shape shape = ShapeOf(visual->geometry, "link " + Quote(left.link->name));
      AppendMesh(shape.mesh, wheel_frame * ToEigen(visual->origin), &model->wheel_mesh);
    }
    if (model->wheel_mesh.triangle_count() == 0) {
      const Eigen::Isometry3d across(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
      AppendMesh(CylinderMesh(static_cast<float>(model->wheel_radius),
                              static_cast<float>(0.3 * model->wheel_radius)),
                 across, &model->wheel_mesh);
    }
  }

  // A cylinder's or sphere's radius, else half the collision mesh's extent across the axle.
  double WheelRadius(const PlacedLink& wheel, const std::string& owner) const {
    const Eigen::Isometry3d frame = wheels_.to_chassis * wheel.pose;
    for (const urdf::CollisionSharedPtr& collision : wheel.link->collision_array) {
      if (!collision || !collision->geometry) continue;
      const Shape shape = ShapeOf(collision->geometry, owner);
      if (shape.radius > 0.0) return shape.radius;
      double reach = 0.0;
      const Eigen::Isometry3d pose = frame * ToEigen(collision->origin);
      const Eigen::Vector3d centre = frame.translation();
      for (int v = 0; v < shape.mesh.vertex_count(); ++v) {
        Eigen::Vector3d p =
            pose * Eigen::Vector3d(shape.mesh.positions[3 * v], shape.mesh.positions[3 * v + 1],
                                   shape.mesh.positions[3 * v + 2]);
        p -= centre;
        reach = std::max(reach, std::hypot(p.x(), p.z()));
      }
      if (reach > 0.0) return reach;
    }
    Fail(owner +
         ": no <collision> to take the wheel radius from (a cylinder, a sphere or a "
         "mesh)");
  }

  // Casters: shapes of the links other than the wheels touching the floor at rest; the rest of
  // the collisions are the chassis's hull. Every visual but the wheels' is the chassis's.
  void ReadChassisShapes(RobotModel* model) {
    const double r = model->wheel_radius;
    const double floor = -r;  // in the chassis frame
    caster_link_.assign(tree_.links.size(), false);
    for (size_t i = 0; i < tree_.links.size(); ++i) {
      if (wheels_.IsWheel(i)) continue;
      const PlacedLink& placed = tree_.links[i];
      const std::string owner = "link " + Quote(placed.link->name);
      int shapes = 0, casters = 0;
      for (const urdf::CollisionSharedPtr& collision : placed.link->collision_array) {
        if (!collision || !collision->geometry) continue;
        ++shapes;
        const Shape shape = ShapeOf(collision->geometry, owner);
        const Eigen::Isometry3d pose =
            wheels_.to_chassis * placed.pose * ToEigen(collision->origin);
        Mesh placed_mesh;
        AppendMesh(shape.mesh, pose, &placed_mesh);
        float low = 1e9f, high = -1e9f;
        for (size_t k = 2; k < placed_mesh.positions.size(); k += 3) {
          low = std::min(low, placed_mesh.positions[k]);
          high = std::max(high, placed_mesh.positions[k]);
        }
        const double gap = (shape.is_sphere ? pose.translation().z() - shape.radius : low) - floor;
        if (gap < -kTouchTolerance) {
          Fail(owner + ": its collision reaches " + FormatNumber(-gap) +
               " m below the wheels' contact with the floor in the rest pose; the robot would "
               "stand on it, not on its wheels");
        }
        if ((shape.is_sphere || i != 0) && gap <= kTouchTolerance) {
          CasterSpec caster;
          caster.x = pose.translation().x();
          caster.y = pose.translation().y();
          caster.radius = shape.is_sphere ? shape.radius : 0.5 * (high - low);
          caster.clearance = sidecar_.clearance ? sidecar_.clearance->value : std::max(0.0, gap);
          if (caster.radius + caster.clearance >= r) {
            Fail(owner + ": the caster (radius " + FormatNumber(caster.radius) +
                 " m) reaches above the wheel centres; a caster hangs under the chassis");
          }
          model->casters.push_back(caster);
          ++casters;
          model->derivation.push_back("caster " + Quote(placed.link->name) + " at (" +
                                      FormatNumber(caster.x) + ", " + FormatNumber(caster.y) +
                                      ") m, ball radius " + FormatNumber(caster.radius) +
                                      " m, clearance " + FormatNumber(caster.clearance) + " m" +
                                      (sidecar_.clearance ? " (" + sidecar_.clearance->from + ")"
                                                          : " (as the URDF places it)"));
          continue;  // drawn with the chassis' visuals, not part of its collision hull
        }
        AppendMesh(placed_mesh, Eigen::Isometry3d::Identity(), &model->chassis_mesh);
      }
      caster_link_[i] = shapes > 0 && casters == shapes;
      for (const urdf::VisualSharedPtr& visual : placed.link->visual_array) {
        if (!visual || !visual->geometry) continue;
        const Shape shape = ShapeOf(visual->geometry, owner);
        AppendMesh(shape.mesh, wheels_.to_chassis * placed.pose * ToEigen(visual->origin),
                   &model->chassis_visual);
      }
    }
    if (model->chassis_mesh.triangle_count() == 0) {
      Fail("link " + Quote(tree_.links[0].link->name) +
           ": no <collision> on the chassis (besides the casters) to collide with");
    }
    if (model->chassis_visual.triangle_count() == 0) model->chassis_visual = model->chassis_mesh;
  }

  // The chassis's mass, centre and principal moments: every link fixed to it but the casters'
  // balls, combined about their common centre.
  void ReadChassisInertia(RobotModel* model) {
    Inertia total;
    double caster_mass = 0.0;
    int caster_links = 0;
    std::vector<Inertia> parts;
    for (size_t i = 0; i < tree_.links.size(); ++i) {
      if (wheels_.IsWheel(i)) continue;
      const Inertia part = InertiaOf(tree_.links[i]);
      if (part.mass < 0.0) Fail("link " + Quote(tree_.links[i].link->name) + ": a negative mass");
      if (caster_link_[i]) {  // a ball carried by the chassis, as a model file's casters
        caster_mass += part.mass;
        ++caster_links;
        continue;
      }
      if (part.mass == 0.0) continue;
      parts.push_back(part);
      total.mass += part.mass;
      total.centre += part.mass * part.centre;
    }
    if (!(total.mass > 0.0)) {
      Fail("link " + Quote(tree_.links[0].link->name) +
           " (the chassis, with every link fixed to it): zero or missing inertia; an <inertial> "
           "with a mass > 0 is needed");
    }
    total.centre /= total.mass;
    for (const Inertia& part : parts) {  // parallel axes onto the combined centre
      const Eigen::Vector3d d = part.centre - total.centre;
      total.tensor += part.tensor + part.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                 d * d.transpose());
    }
    model->chassis_mass = total.mass;
    model->caster_mass = caster_links > 0 ? caster_mass / caster_links : 0.0;
    for (int k = 0; k < 3; ++k) {
      model->chassis_com[static_cast<size_t>(k)] = total.centre[k];
      model->chassis_inertia[static_cast<size_t>(k)] = total.tensor(k, k);
      if (!(total.tensor(k, k) > 0.0 && total.tensor(k, k) <= kMaxSize)) {
        Fail("link " + Quote(tree_.links[0].link->name) +
             " (the chassis, with every link fixed to " +
             "it): " + (total.tensor(k, k) > 0.0 ? "its " : "zero or missing inertia: ") +
             "xyz"[k] + std::string(" moment ") + FormatNumber(total.tensor(k, k)) + " kg m² is " +
             (total.tensor(k, k) > 0.0 ? "above 10 kg m²" : "not > 0") +
             " (0 < moment <= 10 kg m²)");
      }
    }
    const double products = std::max(
        {std::abs(total.tensor(0, 1)), std::abs(total.tensor(0, 2)), std::abs(total.tensor(1, 2))});
    if (products > 0.01 * total.tensor.diagonal().minCoeff()) {
      model->derivation.push_back(
          "chassis products of inertia up to " + FormatNumber(products) +
          " kg m² are left out (the model takes the chassis axes as principal)");
    }
  }

  // Stands when the centre of mass of the whole robot is over its support polygon: the two
  // wheels' contact points and the casters that touch.
  void CheckStands(const RobotModel& model) const {
    const double total = model.chassis_mass + 2.0 * model.wheel_mass;
    const Eigen::Vector2d com =
        model.chassis_mass / total * Eigen::Vector2d(model.chassis_com[0], model.chassis_com[1]);
    std::vector<Eigen::Vector2d> support = {{0.0, 0.5 * model.track}, {0.0, -0.5 * model.track}};
    for (const CasterSpec& caster : model.casters) {
      if (caster.clearance <= kTouchTolerance) support.push_back({caster.x, caster.y});
    }
    // Inside the convex hull of the support points iff no line through two of them has the
    // centre strictly on the far side from all the others.
    bool inside = support.size() >= 3;
    if (inside) {
      std::vector<Eigen::Vector2d> hull = ConvexHull(support);
      for (size_t k = 0; k < hull.size() && inside; ++k) {
        const Eigen::Vector2d a = hull[k], b = hull[(k + 1) % hull.size()];
        const Eigen::Vector2d edge = b - a, to = com - a;
        if (edge.x() * to.y() - edge.y() * to.x() < -1e-9) inside = false;
      }
    }
    if (!inside) {
      Fail("the robot cannot stand: its centre of mass (" + FormatNumber(com.x()) + ", " +
           FormatNumber(com.y()) +
           ") m in the chassis frame is outside the support polygon of "
           "its wheels and " +
           std::to_string(support.size() - 2) +
           " caster(s) touching the floor (casters are links with a collision touching the "
           "floor in the rest pose)");
    }
  }

  static std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points) {
    std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                          const Eigen::Vector2d& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<Eigen::Vector2d> hull(2 * points.size());
    size_t k = 0;
    for (size_t i = 0; i < points.size(); ++i) {  // lower, then upper: counter-clockwise
      while (k >= 2 && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
      hull[k++] = points[i];
    }
    for (size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
      while (k >= t && cross(hull[k - 2], hull[k - 1], points[i - 1]) <= 0) --k;
      hull[k++] = points[i - 1];
    }
    hull.resize(k - 1);
    return hull;
  }

  const UrdfTree tree_;
  const UrdfSidecar sidecar_;
  const MeshLookup lookup_;
  WheelPair wheels_;
  std::vector<bool> caster_link_;  // by link: every collision of it is a caster
};

}  // namespace

RobotModel LoadUrdfModel(const std::string& path, const ModelSettings& settings,
                         const std::vector<std::string>& search_path) {
  return UrdfModelBuilder(ReadUrdfTree(path), ReadUrdfSidecar(path, settings),
                          MeshLookup{path, search_path})
      .Build();
}

}  // namespace formation
