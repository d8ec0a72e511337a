#pragma once
// A URDF as liburdfdom reads it, placed in the rest pose (every joint at 0), with what
// liburdfdom skips: the links' order in the file, which <limit> attributes were written, and
// the wheels' <gazebo> friction. The first of the URDF readers behind urdf_model.h.

#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <Eigen/Geometry>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace formation {

/// A link in the rest pose, in the root link's frame.
struct PlacedLink {
  urdf::LinkConstSharedPtr link;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  bool on_moving_joint = false;  ///< below a joint that is not fixed (a swivel, a wheel)
  std::string joint;             ///< the joint it hangs from, "" for the root
};

struct UrdfTree {
  std::string path;  ///< the .urdf file, for messages
  urdf::ModelInterfaceSharedPtr urdf;
  std::vector<PlacedLink> links;  ///< the root first, the others in the file's order
  std::map<std::string, urdf::JointSharedPtr> joints;
  std::map<std::string, double> gazebo_mu;  ///< <gazebo reference="LINK"><mu1> by link
  std::set<std::pair<std::string, std::string>> limit_attributes;  ///< (joint, attribute) given

  /// Whether joint's <limit> wrote `attribute` (liburdfdom reads a missing effort as 0).
  bool HasLimitAttribute(const std::string& joint, const std::string& attribute) const {
    return limit_attributes.count({joint, attribute}) > 0;
  }
  /// The placed link called `name`, or null.
  const PlacedLink* Find(const std::string& name) const;
};

/// Reads and checks `path` (urdf_checks.h) into its tree. Throws InputError naming the file.
UrdfTree ReadUrdfTree(const std::string& path);

/// Throws InputError("PATH: WHAT"): how every URDF reader refuses a robot.
[[noreturn]] void FailInUrdf(const std::string& path, const std::string& what);

Eigen::Vector3d ToEigen(const urdf::Vector3& v);
Eigen::Isometry3d ToEigen(const urdf::Pose& pose);

/// 'name', as the messages quote links and joints.
std::string Quote(const std::string& name);

}  // namespace formation
