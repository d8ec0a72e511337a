#include "model/urdf_wheels.h"

#include <cmath>
#include <string>
#include <vector>

#include "common/number_format.h"

namespace formation {
namespace {

// An axis this close to the floor plane (sine of its tilt) is horizontal; wheels this close are
// at one height.
constexpr double kAxisTolerance = 0.02;
constexpr double kLengthTolerance = 1e-3;  // [m]

void FindWheels(const UrdfTree& tree, WheelPair* wheels, std::array<Eigen::Vector3d, 2>* axes) {
  std::vector<size_t> candidates;
  for (size_t i = 0; i < tree.links.size(); ++i) {
    const PlacedLink& placed = tree.links[i];
    if (placed.joint.empty()) continue;
    const urdf::JointSharedPtr& joint = tree.joints.at(placed.joint);
    const bool spins =
        joint->type == urdf::Joint::CONTINUOUS ||
        (joint->type == urdf::Joint::REVOLUTE &&
         (!joint->limits || joint->limits->upper - joint->limits->lower >= 2.0 * M_PI ||
          (joint->limits->upper == 0.0 && joint->limits->lower == 0.0)));
    if (!spins) continue;
    const PlacedLink& parent = *tree.Find(placed.link->getParent()->name);
    if (parent.on_moving_joint) continue;  // on a swivel: a caster wheel
    const Eigen::Vector3d axis = placed.pose.linear() * ToEigen(joint->axis).normalized();
    if (std::abs(axis.z()) > 1.0 - kAxisTolerance) continue;  // a swivel, not a wheel
    candidates.push_back(i);
  }
  if (candidates.size() < 2) {
    FailInUrdf(
        tree.path,
        "no wheel pair: a differential-drive robot needs two joints of type continuous (or "
        "revolute without limits) with horizontal axes hanging from the chassis; found " +
            std::to_string(candidates.size()) +
            (candidates.empty() ? "" : " (joint " + Quote(tree.links[candidates[0]].joint) + ")"));
  }
  if (candidates.size() > 2) {
    std::string names;
    for (const size_t i : candidates)
      names += (names.empty() ? "" : ", ") + Quote(tree.links[i].joint);
    FailInUrdf(
        tree.path,
        std::to_string(candidates.size()) + " candidate wheels (joints " + names +
            "): a differential-drive robot has exactly two drive wheels; make the other joints "
            "fixed, or hang caster wheels from a swivel joint");
  }
  size_t axes_found = 0;
  for (const size_t i : candidates) {
    const urdf::JointSharedPtr& joint = tree.joints.at(tree.links[i].joint);
    const Eigen::Vector3d axis = tree.links[i].pose.linear() * ToEigen(joint->axis).normalized();
    if (std::abs(axis.z()) > kAxisTolerance) {
      FailInUrdf(
          tree.path,
          "joint " + Quote(joint->name) + ": the wheel axis is not horizontal (it is " +
              FormatNumber(std::asin(std::min(1.0, std::abs(axis.z()))) * 180.0 / M_PI) +
              "° from the floor plane in the rest pose); a drive wheel turns about a horizontal "
              "axis");
    }
    (*axes)[axes_found++] = axis;
  }
  if ((*axes)[0].cross((*axes)[1]).norm() > kAxisTolerance) {
    FailInUrdf(tree.path, "joints " + Quote(tree.links[candidates[0]].joint) + " and " +
                              Quote(tree.links[candidates[1]].joint) +
                              ": the wheel axes are not parallel");
  }
  wheels->links = {candidates[0], candidates[1]};
}

void SetChassisFrame(const UrdfTree& tree, const Eigen::Vector3d& axis, WheelPair* wheels) {
  Eigen::Vector3d y_axis = axis;
  y_axis.z() = 0.0;
  y_axis.normalize();
  Eigen::Vector3d x_axis = y_axis.cross(Eigen::Vector3d::UnitZ());
  if (x_axis.x() < 0.0 || (x_axis.x() == 0.0 && x_axis.y() < 0.0)) {
    x_axis = -x_axis, y_axis = -y_axis;
  }
  const Eigen::Vector3d a = tree.links[wheels->links[0]].pose.translation();
  const Eigen::Vector3d b = tree.links[wheels->links[1]].pose.translation();
  if ((a - b).dot(y_axis) < 0.0) std::swap(wheels->links[0], wheels->links[1]);  // left first
  if (std::abs(a.z() - b.z()) > kLengthTolerance) {
    FailInUrdf(tree.path, "joints " + Quote(tree.links[wheels->links[0]].joint) + " and " +
                              Quote(tree.links[wheels->links[1]].joint) +
                              ": the wheel centres are " + FormatNumber(std::abs(a.z() - b.z())) +
                              " m apart in height; the robot would lean");
  }
  if (std::abs((a - b).dot(x_axis)) > kLengthTolerance) {
    FailInUrdf(tree.path,
               "joints " + Quote(tree.links[wheels->links[0]].joint) + " and " +
                   Quote(tree.links[wheels->links[1]].joint) + ": the wheels are " +
                   FormatNumber(std::abs((a - b).dot(x_axis))) +
                   " m apart along the direction of travel; drive wheels share one axle");
  }
  Eigen::Matrix3d rotation;
  rotation << x_axis, y_axis, Eigen::Vector3d::UnitZ();
  Eigen::Isometry3d chassis = Eigen::Isometry3d::Identity();
  chassis.linear() = rotation;
  chassis.translation() = 0.5 * (a + b);
  wheels->to_chassis = chassis.inverse();
}

}  // namespace

WheelPair FindWheelPair(const UrdfTree& tree) {
  WheelPair wheels;
  std::array<Eigen::Vector3d, 2> axes;
  FindWheels(tree, &wheels, &axes);
  SetChassisFrame(tree, axes[0], &wheels);
  return wheels;
}

}  // namespace formation
