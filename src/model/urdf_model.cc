#include "model/urdf_model.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "common/error.h"
#include "common/input_file.h"
#include "common/number_format.h"
#include "input/yaml_reader.h"
#include "model/urdf_checks.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxUrdfBytes = 16u << 20;
constexpr std::uintmax_t kMaxSidecarBytes = 1u << 20;
// An axis this close to the floor plane (sine of its tilt) is horizontal; wheels this close are
// at one height and of one radius.
constexpr double kAxisTolerance = 0.02;
constexpr double kLengthTolerance = 1e-3;  // [m]
// A shape whose lowest point is this close to the floor in the rest pose touches it.
constexpr double kTouchTolerance = 5e-3;  // [m]
// The robot part sizes a model file allows (robot_model.cc), here for the combined values.
constexpr double kMaxSize = 10.0;
// A mesh vertex beyond this is a unit error, as mesh.cc holds the file's own vertices.
constexpr float kMaxMeshCoordinate = 100.0f;  // [m]
// What URDF does not carry, when neither a <gazebo> tag nor the sidecar gives it.
constexpr double kDefaultFriction = 0.9;      // dry rubber on a hard floor (models/README.md)
constexpr double kDefaultHeadingGain = 20.0;  // [1/s], as the shipped diffbot
constexpr double kDefaultSpeedGain = 3.0;     // [1/s]

std::vector<std::string>& SearchPath() {
  static std::vector<std::string> folders;
  return folders;
}

// Collects liburdfdom's messages (it logs why a file does not parse, then returns null).
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

Eigen::Vector3d ToEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Eigen::Isometry3d ToEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = ToEigen(pose.position);
  return t;
}

std::string Quote(const std::string& name) { return "'" + name + "'"; }

// A link in the rest pose (every joint at 0), in the root link's frame.
struct PlacedLink {
  urdf::LinkConstSharedPtr link;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  bool on_moving_joint = false;  // below a joint that is not fixed (a swivel, a wheel)
  std::string joint;             // the joint it hangs from, "" for the root
};

// A geometry's extent and mesh, in its own frame.
struct Shape {
  Mesh mesh;
  bool is_sphere = false;
  double radius = 0.0;  // sphere or cylinder
};

class UrdfReader {
 public:
  UrdfReader(std::string path, const ModelSettings& settings)
      : path_(std::move(path)), settings_(settings) {}

  RobotModel Read() {
    urdf::ModelInterfaceSharedPtr urdf = Parse();
    ReadWhatUrdfdomSkips();
    const Sidecar sidecar = WithSceneSettings(ReadSidecar());
    RobotModel model;
    model.source_path = path_;
    model.name = urdf->getName();
    model.resembles = sidecar.resembles;
    Place(urdf->getRoot(), Eigen::Isometry3d::Identity(), false, "");
    // liburdfdom keeps links by name; the model keeps them (and so its casters) in file order.
    std::stable_sort(links_.begin() + 1, links_.end(),
                     [this](const PlacedLink& a, const PlacedLink& b) {
                       return link_order_[a.link->name] < link_order_[b.link->name];
                     });
    FindWheels();
    SetChassisFrame();
    ReadWheels(&model, sidecar);
    ReadChassis(&model, sidecar);
    CheckStands(model);
    const std::string no_gains = "the default (URDF carries no tracker gains; neither " +
                                 UrdfSidecarPath(path_) + " nor the scene gives one)";
    model.heading_gain = sidecar.heading_gain ? sidecar.heading_gain->value : kDefaultHeadingGain;
    model.speed_gain = sidecar.speed_gain ? sidecar.speed_gain->value : kDefaultSpeedGain;
    model.derivation.push_back("tracker.heading_gain " + FormatNumber(model.heading_gain) +
                               ": " + (sidecar.heading_gain ? sidecar.heading_gain->from : no_gains));
    model.derivation.push_back("tracker.speed_gain " + FormatNumber(model.speed_gain) + ": " +
                               (sidecar.speed_gain ? sidecar.speed_gain->from : no_gains));
    return model;
  }

 private:
  // A value the URDF does not carry, and where it was given.
  struct Given {
    double value = 0.0;
    std::string from;  // the sidecar's path, or "the scene's model:"
  };
  struct Sidecar {
    std::string path = "(no sidecar)";
    std::string resembles;
    std::optional<Given> heading_gain, speed_gain, friction, max_torque, max_speed, clearance;
  };

  Sidecar WithSceneSettings(Sidecar sidecar) const {
    const auto take = [](const std::optional<double>& scene, std::optional<Given>* value) {
      if (scene) *value = Given{*scene, "the scene's model: keys"};
    };
    take(settings_.heading_gain, &sidecar.heading_gain);
    take(settings_.speed_gain, &sidecar.speed_gain);
    take(settings_.friction, &sidecar.friction);
    take(settings_.max_torque, &sidecar.max_torque);
    take(settings_.max_speed, &sidecar.max_speed);
    take(settings_.caster_clearance, &sidecar.clearance);
    return sidecar;
  }

  [[noreturn]] void Fail(const std::string& what) const { throw InputError(path_ + ": " + what); }

  urdf::ModelInterfaceSharedPtr Parse() {
    const std::string text = ReadInputFile(path_, "URDF file", kMaxUrdfBytes);
    // Before TinyXML sees the text (it reads past the end of one that ends inside a UTF-8
    // sequence) and before liburdfdom drops what it cannot read.
    CheckUrdfText(path_, text);
    {
      TiXmlDocument document;
      document.Parse(text.c_str());
      CheckUrdfNumbers(path_, document);
    }
    xml_ = text;
    static std::mutex mutex;  // console_bridge's handler is one per process
    const std::lock_guard<std::mutex> lock(mutex);
    CollectingHandler handler;
    console_bridge::useOutputHandler(&handler);
    urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
    console_bridge::restorePreviousOutputHandler();
    if (!model || !model->getRoot()) {
      Fail("not a URDF liburdfdom can read" +
           (handler.messages.empty() ? std::string() : ": " + handler.messages));
    }
    return model;
  }

  // What liburdfdom does not keep: the order of the <link> elements, and the only friction URDF
  // files carry, <gazebo reference="LINK"><mu1>μ</mu1></gazebo>.
  void ReadWhatUrdfdomSkips() {
    TiXmlDocument document;
    document.Parse(xml_.c_str());
    const TiXmlElement* robot = document.RootElement();
    if (!robot) return;
    for (const TiXmlElement* link = robot->FirstChildElement("link"); link;
         link = link->NextSiblingElement("link")) {
      if (const char* name = link->Attribute("name")) {
        link_order_.emplace(name, static_cast<int>(link_order_.size()));
      }
    }
    // liburdfdom reads a missing <limit effort> as 0, as it reads effort="0".
    for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint;
         joint = joint->NextSiblingElement("joint")) {
      const char* name = joint->Attribute("name");
      const TiXmlElement* limit = joint->FirstChildElement("limit");
      if (!name || !limit) continue;
      for (const char* attribute : {"effort", "velocity"}) {
        if (limit->Attribute(attribute)) limit_attributes_.insert({name, attribute});
      }
    }
    for (const TiXmlElement* gazebo = robot->FirstChildElement("gazebo"); gazebo;
         gazebo = gazebo->NextSiblingElement("gazebo")) {
      const char* reference = gazebo->Attribute("reference");
      const TiXmlElement* mu = gazebo->FirstChildElement("mu1");
      if (!reference || !mu || !mu->GetText()) continue;
      char* end = nullptr;
      const double value = std::strtod(mu->GetText(), &end);
      if (end == mu->GetText() || !std::isfinite(value) || value <= 0.0) {
        Fail("<gazebo reference=\"" + std::string(reference) + "\"><mu1> = " + mu->GetText() +
             ": must be a number > 0");
      }
      gazebo_mu_[reference] = value;
    }
  }

  Sidecar ReadSidecar() const {
    Sidecar sidecar;
    const std::string path = UrdfSidecarPath(path_);
    if (!fs::exists(path)) return sidecar;
    sidecar.path = path;
    const std::string text = ReadInputFile(path, "URDF sidecar file", kMaxSidecarBytes);
    const YamlReader reader(path);
    const yaml::Node root = LoadYaml(text, path);
    if (!root || root.IsNull()) return sidecar;
    reader.CheckKeys(root, "", {"resembles", "tracker", "wheels", "casters"});
    if (root["resembles"]) sidecar.resembles = reader.String(root["resembles"], "resembles");
    const auto positive = [](double v) { return v > 0.0; };
    const auto non_negative = [](double v) { return v >= 0.0; };
    const auto read = [&](const char* section, const char* key, std::optional<Given>* value,
                          const std::function<bool(double)>& check, const char* constraint) {
      const yaml::Node map = root[section];
      if (!map) return;
      if (!map[key]) return;
      double number = 0.0;
      reader.OptionalNumber(map, section, key, &number, check, constraint);
      *value = Given{number, path};
    };
    if (root["tracker"]) reader.CheckKeys(root["tracker"], "tracker", {"heading_gain", "speed_gain"});
    if (root["wheels"]) {
      reader.CheckKeys(root["wheels"], "wheels", {"friction", "max_torque", "max_speed"});
    }
    if (root["casters"]) reader.CheckKeys(root["casters"], "casters", {"clearance"});
    read("tracker", "heading_gain", &sidecar.heading_gain, non_negative, ">= 0");
    read("tracker", "speed_gain", &sidecar.speed_gain, non_negative, ">= 0");
    read("wheels", "friction", &sidecar.friction, positive, "> 0");
    // The bounds of a URDF's <limit effort> and <limit velocity> (urdf_checks.cc).
    read("wheels", "max_torque", &sidecar.max_torque,
         [](double v) { return v > 0.0 && v <= 1e4; }, "in (0, 1e4] N m");
    read("wheels", "max_speed", &sidecar.max_speed,
         [](double v) { return v > 0.0 && v <= 1e4; }, "in (0, 1e4] rad/s");
    read("casters", "clearance", &sidecar.clearance, non_negative, ">= 0");
    return sidecar;
  }

  void Place(const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& pose, bool moving,
             const std::string& joint) {
    links_.push_back({link, pose, moving, joint});
    for (const urdf::JointSharedPtr& child : link->child_joints) {
      const urdf::LinkConstSharedPtr child_link = FindChild(link, child->child_link_name);
      const bool fixed = child->type == urdf::Joint::FIXED;
      Place(child_link, pose * ToEigen(child->parent_to_joint_origin_transform),
            moving || !fixed, child->name);
      joints_[child->name] = child;
    }
  }

  static urdf::LinkConstSharedPtr FindChild(const urdf::LinkConstSharedPtr& link,
                                            const std::string& name) {
    for (const urdf::LinkSharedPtr& child : link->child_links) {
      if (child->name == name) return child;
    }
    return nullptr;
  }

  // The drive wheels: joints that spin freely (continuous, or revolute without limits) with a
  // horizontal axis, hanging straight from the chassis (a wheel on a swivel is a caster's).
  void FindWheels() {
    std::vector<size_t> candidates;
    for (size_t i = 0; i < links_.size(); ++i) {
      const PlacedLink& placed = links_[i];
      if (placed.joint.empty()) continue;
      const urdf::JointSharedPtr& joint = joints_.at(placed.joint);
      const bool spins = joint->type == urdf::Joint::CONTINUOUS ||
                         (joint->type == urdf::Joint::REVOLUTE &&
                          (!joint->limits || joint->limits->upper - joint->limits->lower >=
                                                 2.0 * M_PI ||
                           (joint->limits->upper == 0.0 && joint->limits->lower == 0.0)));
      if (!spins) continue;
      const PlacedLink& parent = *PlacedOf(placed.link->getParent()->name);
      if (parent.on_moving_joint) continue;  // on a swivel: a caster wheel
      const Eigen::Vector3d axis = placed.pose.linear() * ToEigen(joint->axis).normalized();
      if (std::abs(axis.z()) > 1.0 - kAxisTolerance) continue;  // a swivel, not a wheel
      candidates.push_back(i);
    }
    if (candidates.size() < 2) {
      Fail("no wheel pair: a differential-drive robot needs two joints of type continuous (or "
           "revolute without limits) with horizontal axes hanging from the chassis; found " +
           std::to_string(candidates.size()) +
           (candidates.empty() ? "" : " (joint " + Quote(links_[candidates[0]].joint) + ")"));
    }
    if (candidates.size() > 2) {
      std::string names;
      for (const size_t i : candidates) names += (names.empty() ? "" : ", ") + Quote(links_[i].joint);
      Fail(std::to_string(candidates.size()) + " candidate wheels (joints " + names +
           "): a differential-drive robot has exactly two drive wheels; make the other joints "
           "fixed, or hang caster wheels from a swivel joint");
    }
    for (const size_t i : candidates) {
      const urdf::JointSharedPtr& joint = joints_.at(links_[i].joint);
      const Eigen::Vector3d axis = links_[i].pose.linear() * ToEigen(joint->axis).normalized();
      if (std::abs(axis.z()) > kAxisTolerance) {
        Fail("joint " + Quote(joint->name) + ": the wheel axis is not horizontal (it is " +
             FormatNumber(std::asin(std::min(1.0, std::abs(axis.z()))) * 180.0 / M_PI) +
             "° from the floor plane in the rest pose); a drive wheel turns about a horizontal "
             "axis");
      }
      wheel_axes_.push_back(axis);
    }
    if (wheel_axes_[0].cross(wheel_axes_[1]).norm() > kAxisTolerance) {
      Fail("joints " + Quote(links_[candidates[0]].joint) + " and " +
           Quote(links_[candidates[1]].joint) + ": the wheel axes are not parallel");
    }
    wheel_links_ = {candidates[0], candidates[1]};
  }

  const PlacedLink* PlacedOf(const std::string& name) const {
    for (const PlacedLink& placed : links_) {
      if (placed.link->name == name) return &placed;
    }
    return nullptr;
  }

  // The chassis frame: the axle midpoint, y along the axle to the left wheel, x forward as
  // close to the root link's x as the axle allows, z up.
  void SetChassisFrame() {
    Eigen::Vector3d y_axis = wheel_axes_[0];
    y_axis.z() = 0.0;
    y_axis.normalize();
    Eigen::Vector3d x_axis = y_axis.cross(Eigen::Vector3d::UnitZ());
    if (x_axis.x() < 0.0 || (x_axis.x() == 0.0 && x_axis.y() < 0.0)) {
      x_axis = -x_axis, y_axis = -y_axis;
    }
    const Eigen::Vector3d a = links_[wheel_links_[0]].pose.translation();
    const Eigen::Vector3d b = links_[wheel_links_[1]].pose.translation();
    if ((a - b).dot(y_axis) < 0.0) std::swap(wheel_links_[0], wheel_links_[1]);  // left first
    if (std::abs(a.z() - b.z()) > kLengthTolerance) {
      Fail("joints " + Quote(links_[wheel_links_[0]].joint) + " and " +
           Quote(links_[wheel_links_[1]].joint) + ": the wheel centres are " +
           FormatNumber(std::abs(a.z() - b.z())) + " m apart in height; the robot would lean");
    }
    if (std::abs((a - b).dot(x_axis)) > kLengthTolerance) {
      Fail("joints " + Quote(links_[wheel_links_[0]].joint) + " and " +
           Quote(links_[wheel_links_[1]].joint) + ": the wheels are " +
           FormatNumber(std::abs((a - b).dot(x_axis))) +
           " m apart along the direction of travel; drive wheels share one axle");
    }
    Eigen::Matrix3d rotation;
    rotation << x_axis, y_axis, Eigen::Vector3d::UnitZ();
    Eigen::Isometry3d chassis = Eigen::Isometry3d::Identity();
    chassis.linear() = rotation;
    chassis.translation() = 0.5 * (a + b);
    to_chassis_ = chassis.inverse();
  }

  Shape ShapeOf(const urdf::GeometrySharedPtr& geometry, const std::string& owner) const {
    Shape shape;
    switch (geometry->type) {
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
        shape.mesh = SphereMesh(static_cast<float>(sphere.radius));
        shape.is_sphere = true;
        shape.radius = sphere.radius;
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*geometry);
        shape.mesh = BoxMesh(static_cast<float>(box.dim.x), static_cast<float>(box.dim.y),
                             static_cast<float>(box.dim.z));
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
        shape.mesh = CylinderMesh(static_cast<float>(cylinder.radius),
                                  static_cast<float>(cylinder.length));
        shape.radius = cylinder.radius;
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
        const std::string file = ResolveMesh(mesh.filename, owner);
        try {
          shape.mesh = LoadMesh(file);
        } catch (const InputError& error) {
          Fail(owner + ": mesh " + Quote(mesh.filename) + ": " + error.what());
        }
        const Eigen::Vector3d scale = ToEigen(mesh.scale);
        for (size_t i = 0; i < shape.mesh.positions.size(); ++i) {
          shape.mesh.positions[i] *= static_cast<float>(scale[static_cast<Eigen::Index>(i % 3)]);
          // The mesh's own bound, on what the robot is made of: after the scale.
          if (!(std::abs(shape.mesh.positions[i]) <= kMaxMeshCoordinate)) {
            Fail(owner + ": mesh " + Quote(mesh.filename) + " scaled by (" +
                 FormatNumber(scale.x()) + ", " + FormatNumber(scale.y()) + ", " +
                 FormatNumber(scale.z()) + "): vertex " + std::to_string(i / 3 + 1) +
                 " reaches " + FormatNumber(shape.mesh.positions[i]) + " m (limit ±100 m)");
          }
        }
        break;
      }
    }
    return shape;
  }

  // package://NAME/REST: in an ancestor folder of the URDF called NAME, else NAME/REST in a
  // folder of the search path. file://ABSOLUTE, and paths relative to the URDF's folder.
  std::string ResolveMesh(const std::string& uri, const std::string& owner) const {
    const fs::path folder = fs::absolute(fs::path(path_)).parent_path();
    const std::string package_prefix = "package://", file_prefix = "file://";
    std::vector<fs::path> tried;
    if (uri.rfind(package_prefix, 0) == 0) {
      const std::string rest = uri.substr(package_prefix.size());
      const size_t slash = rest.find('/');
      const std::string package = rest.substr(0, slash);
      if (package.empty()) {
        Fail(owner + ": mesh " + Quote(uri) + ": package:// names no package (package://NAME/" +
             "PATH); for an absolute path write file:///PATH");
      }
      const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
      for (fs::path up = folder; !up.empty(); up = up.parent_path()) {
        if (up.filename() == package) tried.push_back(up / inside);
        if (up == up.parent_path()) break;
      }
      for (const std::string& dir : SearchPath()) tried.push_back(fs::path(dir) / package / inside);
      for (const fs::path& candidate : tried) {
        if (fs::is_regular_file(candidate)) return candidate.string();
      }
      std::string where;
      for (const fs::path& candidate : tried) where += "\n  " + candidate.string();
      Fail(owner + ": mesh " + Quote(uri) + " not found; package " + Quote(package) +
           " is neither a folder above the URDF nor in --model-path / FORMATION_MODEL_PATH" +
           (where.empty() ? std::string(" (both empty)") : "; looked in:" + where));
    }
    const fs::path file = uri.rfind(file_prefix, 0) == 0 ? fs::path(uri.substr(file_prefix.size()))
                                                         : fs::path(uri);
    return (file.is_absolute() ? file : folder / file).lexically_normal().string();
  }

  // Appends `mesh` placed by `pose` (mesh frame to target frame).
  static void Append(const Mesh& mesh, const Eigen::Isometry3d& pose, Mesh* into) {
    const auto base = static_cast<std::uint32_t>(into->vertex_count());
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      const Eigen::Vector3d p =
          pose * Eigen::Vector3d(mesh.positions[3 * v], mesh.positions[3 * v + 1],
                                 mesh.positions[3 * v + 2]);
      into->positions.insert(into->positions.end(), {static_cast<float>(p.x()),
                                                     static_cast<float>(p.y()),
                                                     static_cast<float>(p.z())});
    }
    for (const std::uint32_t index : mesh.indices) into->indices.push_back(base + index);
  }

  bool IsWheel(size_t i) const { return i == wheel_links_[0] || i == wheel_links_[1]; }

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
    const Eigen::Isometry3d frame = to_chassis_ * placed.pose * ToEigen(in->origin);
    Eigen::Matrix3d local;
    local << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
    inertia.mass = in->mass;
    inertia.centre = frame.translation();
    inertia.tensor = frame.linear() * local * frame.linear().transpose();
    return inertia;
  }

  void ReadWheels(RobotModel* model, const Sidecar& sidecar) {
    const PlacedLink& left = links_[wheel_links_[0]];
    const PlacedLink& right = links_[wheel_links_[1]];
    double radius[2] = {0.0, 0.0};
    for (int side = 0; side < 2; ++side) {
      const PlacedLink& wheel = side == 0 ? left : right;
      const std::string owner = "link " + Quote(wheel.link->name) + " (wheel)";
      if (!wheel.link->child_joints.empty()) {
        Fail(owner + ": links hanging from a wheel (" +
             Quote(wheel.link->child_joints[0]->name) + ") are not supported");
      }
      const Inertia inertia = InertiaOf(wheel);
      if (!(inertia.mass > 0.0) || !(inertia.tensor.trace() > 0.0)) {
        Fail(owner + ": zero or missing inertia (<inertial> with mass and ixx, iyy, izz > 0 "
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
    model->track = (to_chassis_ * left.pose).translation().y() -
                   (to_chassis_ * right.pose).translation().y();
    if (!(model->track > 0.0 && model->track <= kMaxSize)) Fail("the wheels' track is zero");

    // Limits: the smaller of the two joints', else the sidecar's.
    const auto limit = [&](const char* what, double urdf::JointLimits::*field,
                           const std::optional<Given>& fallback, const char* key) {
      double value = 0.0;
      std::string from;
      for (const PlacedLink* wheel : {&left, &right}) {
        const urdf::JointSharedPtr& joint = joints_.at(wheel->joint);
        const double given = joint->limits ? (*joint->limits).*field : 0.0;
        if (joint->limits && given == 0.0 && !fallback && HasLimitAttribute(joint->name, what)) {
          Fail("joint " + Quote(joint->name) + ": <limit " + what + "=\"0\">: a wheel's " +
               what + " limit must be > 0 (or give wheels." + key + " in " +
               UrdfSidecarPath(path_) + " or under the scene's model:)");
        }
        if (given > 0.0 && (value == 0.0 || given < value)) {
          value = given;
          from = "joint " + Quote(joint->name) + " <limit " + what + ">";
        }
      }
      if (fallback) value = fallback->value, from = fallback->from;
      if (!(value > 0.0)) {
        Fail("joint " + Quote(left.joint) + ": no <limit " + what + "> on the wheel joints; give "
             "wheels." + key + " in " + UrdfSidecarPath(path_) + " or under the scene's model:");
      }
      model->derivation.push_back(std::string("wheels.") + key + " " + FormatNumber(value) +
                                  ": " + from);
      return value;
    };
    model->max_torque = limit("effort", &urdf::JointLimits::effort, sidecar.max_torque,
                              "max_torque");
    model->max_speed = limit("velocity", &urdf::JointLimits::velocity, sidecar.max_speed,
                             "max_speed");

    // Friction: the sidecar's, else the smaller of the wheels' <gazebo> mu1, else the default.
    std::string from = "the default (no <gazebo> mu1 on the wheel links, no sidecar value)";
    model->wheel_friction = kDefaultFriction;
    bool tagged = false;
    for (const PlacedLink* wheel : {&left, &right}) {
      auto it = gazebo_mu_.find(wheel->link->name);
      if (it != gazebo_mu_.end() && (!tagged || it->second < model->wheel_friction)) {
        model->wheel_friction = it->second;
        from = "<gazebo reference=\"" + wheel->link->name + "\"> mu1";
        tagged = true;
      }
    }
    if (sidecar.friction) model->wheel_friction = sidecar.friction->value, from = sidecar.friction->from;
    model->derivation.push_back("wheels.friction " + FormatNumber(model->wheel_friction) + ": " +
                                from);

    // Drawn: the left wheel's visuals about its centre, chassis axes; else a disc.
    const Eigen::Isometry3d wheel_frame =
        Eigen::Translation3d(-(to_chassis_ * left.pose).translation()) * to_chassis_ * left.pose;
    for (const urdf::VisualSharedPtr& visual : left.link->visual_array) {
      if (!visual || !visual->geometry) continue;
      const Shape shape = ShapeOf(visual->geometry, "link " + Quote(left.link->name));
      Append(shape.mesh, wheel_frame * ToEigen(visual->origin), &model->wheel_mesh);
    }
    if (model->wheel_mesh.triangle_count() == 0) {
      const Eigen::Isometry3d across(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
      Append(CylinderMesh(static_cast<float>(model->wheel_radius),
                          static_cast<float>(0.3 * model->wheel_radius)),
             across, &model->wheel_mesh);
    }
  }

  // A cylinder's or sphere's radius, else half the collision mesh's extent across the axle.
  double WheelRadius(const PlacedLink& wheel, const std::string& owner) const {
    const Eigen::Isometry3d frame = to_chassis_ * wheel.pose;
    for (const urdf::CollisionSharedPtr& collision : wheel.link->collision_array) {
      if (!collision || !collision->geometry) continue;
      const Shape shape = ShapeOf(collision->geometry, owner);
      if (shape.radius > 0.0) return shape.radius;
      double reach = 0.0;
      const Eigen::Isometry3d pose = frame * ToEigen(collision->origin);
      const Eigen::Vector3d centre = frame.translation();
      for (int v = 0; v < shape.mesh.vertex_count(); ++v) {
        Eigen::Vector3d p = pose * Eigen::Vector3d(shape.mesh.positions[3 * v],
                                                   shape.mesh.positions[3 * v + 1],
                                                   shape.mesh.positions[3 * v + 2]);
        p -= centre;
        reach = std::max(reach, std::hypot(p.x(), p.z()));
      }
      if (reach > 0.0) return reach;
    }
    Fail(owner + ": no <collision> to take the wheel radius from (a cylinder, a sphere or a "
                 "mesh)");
  }

  void ReadChassis(RobotModel* model, const Sidecar& sidecar) {
    const double r = model->wheel_radius;
    const double floor = -r;  // in the chassis frame
    std::vector<bool> caster_link(links_.size(), false);  // every collision of it a caster
    // Casters: shapes of the other links touching the floor at rest; the rest is the chassis.
    for (size_t i = 0; i < links_.size(); ++i) {
      if (IsWheel(i)) continue;
      const PlacedLink& placed = links_[i];
      const std::string owner = "link " + Quote(placed.link->name);
      int shapes = 0, casters = 0;
      for (const urdf::CollisionSharedPtr& collision : placed.link->collision_array) {
        if (!collision || !collision->geometry) continue;
        ++shapes;
        const Shape shape = ShapeOf(collision->geometry, owner);
        const Eigen::Isometry3d pose = to_chassis_ * placed.pose * ToEigen(collision->origin);
        Mesh placed_mesh;
        Append(shape.mesh, pose, &placed_mesh);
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
          caster.clearance = sidecar.clearance ? sidecar.clearance->value : std::max(0.0, gap);
          if (caster.radius + caster.clearance >= r) {
            Fail(owner + ": the caster (radius " + FormatNumber(caster.radius) +
                 " m) reaches above the wheel centres; a caster hangs under the chassis");
          }
          model->casters.push_back(caster);
          ++casters;
          model->derivation.push_back(
              "caster " + Quote(placed.link->name) + " at (" + FormatNumber(caster.x) + ", " +
              FormatNumber(caster.y) + ") m, ball radius " + FormatNumber(caster.radius) +
              " m, clearance " + FormatNumber(caster.clearance) + " m" +
              (sidecar.clearance ? " (" + sidecar.clearance->from + ")" : " (as the URDF places it)"));
          continue;  // drawn with the chassis' visuals, not part of its collision hull
        }
        Append(placed_mesh, Eigen::Isometry3d::Identity(), &model->chassis_mesh);
      }
      caster_link[i] = shapes > 0 && casters == shapes;
      for (const urdf::VisualSharedPtr& visual : placed.link->visual_array) {
        if (!visual || !visual->geometry) continue;
        const Shape shape = ShapeOf(visual->geometry, owner);
        Append(shape.mesh, to_chassis_ * placed.pose * ToEigen(visual->origin),
               &model->chassis_visual);
      }
    }
    Inertia total;
    double caster_mass = 0.0;
    int caster_links = 0;
    std::vector<Inertia> parts;
    for (size_t i = 0; i < links_.size(); ++i) {
      if (IsWheel(i)) continue;
      const Inertia part = InertiaOf(links_[i]);
      if (part.mass < 0.0) Fail("link " + Quote(links_[i].link->name) + ": a negative mass");
      if (caster_link[i]) {  // a ball carried by the chassis, as a model file's casters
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
      Fail("link " + Quote(links_[0].link->name) +
           " (the chassis, with every link fixed to it): zero or missing inertia; an <inertial> "
           "with a mass > 0 is needed");
    }
    total.centre /= total.mass;
    for (const Inertia& part : parts) {  // parallel axes onto the combined centre
      const Eigen::Vector3d d = part.centre - total.centre;
      total.tensor += part.tensor +
                      part.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    model->chassis_mass = total.mass;
    model->caster_mass = caster_links > 0 ? caster_mass / caster_links : 0.0;
    for (int k = 0; k < 3; ++k) {
      model->chassis_com[static_cast<size_t>(k)] = total.centre[k];
      model->chassis_inertia[static_cast<size_t>(k)] = total.tensor(k, k);
      if (!(total.tensor(k, k) > 0.0 && total.tensor(k, k) <= kMaxSize)) {
        Fail("link " + Quote(links_[0].link->name) + " (the chassis, with every link fixed to " +
             "it): " + (total.tensor(k, k) > 0.0 ? "its " : "zero or missing inertia: ") +
             "xyz"[k] + std::string(" moment ") + FormatNumber(total.tensor(k, k)) +
             " kg m² is " + (total.tensor(k, k) > 0.0 ? "above 10 kg m²" : "not > 0") +
             " (0 < moment <= 10 kg m²)");
      }
    }
    const double products = std::max({std::abs(total.tensor(0, 1)), std::abs(total.tensor(0, 2)),
                                      std::abs(total.tensor(1, 2))});
    if (products > 0.01 * total.tensor.diagonal().minCoeff()) {
      model->derivation.push_back(
          "chassis products of inertia up to " + FormatNumber(products) +
          " kg m² are left out (the model takes the chassis axes as principal)");
    }

    if (model->chassis_mesh.triangle_count() == 0) {
      Fail("link " + Quote(links_[0].link->name) +
           ": no <collision> on the chassis (besides the casters) to collide with");
    }
    if (model->chassis_visual.triangle_count() == 0) model->chassis_visual = model->chassis_mesh;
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
           FormatNumber(com.y()) + ") m in the chassis frame is outside the support polygon of "
           "its wheels and " + std::to_string(support.size() - 2) +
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

  const std::string path_;
  const ModelSettings settings_;
  std::string xml_;
  std::map<std::string, double> gazebo_mu_;
  std::set<std::pair<std::string, std::string>> limit_attributes_;  // (joint, attribute) given

  bool HasLimitAttribute(const std::string& joint, const std::string& attribute) const {
    return limit_attributes_.count({joint, attribute}) > 0;
  }
  std::map<std::string, int> link_order_;  // <link> elements in the file's order
  std::vector<PlacedLink> links_;  // the root first
  std::map<std::string, urdf::JointSharedPtr> joints_;
  std::vector<Eigen::Vector3d> wheel_axes_;
  std::array<size_t, 2> wheel_links_{};  // into links_: left, right
  Eigen::Isometry3d to_chassis_ = Eigen::Isometry3d::Identity();  // root frame to chassis
};

}  // namespace

void SetModelSearchPath(std::vector<std::string> folders) { SearchPath() = std::move(folders); }


std::string UrdfSidecarPath(const std::string& urdf_path) {
  fs::path path(urdf_path);
  return (path.parent_path() / (path.stem().string() + ".formation.yaml")).string();
}

RobotModel LoadUrdfModel(const std::string& path, const ModelSettings& settings) {
  return UrdfReader(path, settings).Read();
}

}  // namespace formation
