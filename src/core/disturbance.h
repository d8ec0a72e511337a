#pragma once
// The disturbances w_v(t), w_θ(t) of every robot, compiled once. Robots that share the same
// expressions (the usual case: the scene-wide default) share one entry, so a step evaluates
// each distinct expression once, not once per robot.

#include <vector>

#include "input/expression.h"
#include "scene/scene.h"

namespace formation {

/// w_v and w_θ of one group of robots at one instant.
struct DisturbanceValue {
  double v = 0.0;      ///< w_v, added to V̇ [m/s²]
  double theta = 0.0;  ///< w_θ, added to θ̇ [rad/s]
};

/// Compiled disturbance expressions and, per robot, which one applies.
class DisturbanceTable {
 public:
  explicit DisturbanceTable(const Scene& scene);

  /// Group of robot `robot`.
  int group_of(int robot) const { return group_of_[robot]; }
  /// Values of every group at t, indexed by group. The step loop asks for the same instant
  /// several times (a heading-rate measurement and RK4's first stage at t_k; the last stage of
  /// one step and the first of the next), so the last few instants are remembered; the
  /// reference stays valid until the next call.
  const std::vector<DisturbanceValue>& At(double t);

 private:
  struct Group {
    Expression v;
    Expression theta;
  };
  struct Remembered {
    double t = 0.0;  // [s]; compared bit for bit
    bool valid = false;
    std::vector<DisturbanceValue> values;
  };
  static constexpr int kRemembered = 4;

  std::vector<Group> groups_;
  std::vector<int> group_of_;
  Remembered remembered_[kRemembered];
  int next_slot_ = 0;
};

}  // namespace formation
