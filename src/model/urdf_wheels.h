#pragma once
// A URDF robot's drive wheels and the chassis frame they define.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>

#include "model/urdf_tree.h"

namespace formation {

struct WheelPair {
  std::array<size_t, 2> links{};  ///< into UrdfTree::links: left, right
  /// The URDF root frame to the chassis frame of robot_model.h: the axle midpoint, y along the
  /// axle to the left wheel, x forward as close to the root link's x as the axle allows, z up.
  Eigen::Isometry3d to_chassis = Eigen::Isometry3d::Identity();

  bool IsWheel(size_t link) const { return link == links[0] || link == links[1]; }
};

/// The drive wheels: the two joints that spin freely (continuous, or revolute without limits)
/// with a horizontal axis, hanging straight from the chassis (a wheel on a swivel is a
/// caster's). Throws InputError naming the joints when there are fewer or more than two, or
/// their axes are not horizontal and parallel, or their centres are not on one axle.
WheelPair FindWheelPair(const UrdfTree& tree);

}  // namespace formation
