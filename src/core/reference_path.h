#pragma once
// The leader's reference path p_d(t), shared by the formation layer (which tracks it) and the
// renderer (which draws it).

#include "input/expression.h"
#include "scene/scene.h"

namespace formation {

/// A desired position and its first two time derivatives (world frame).
struct TrackingTarget {
  double x = 0.0;   ///< [m]
  double y = 0.0;   ///< [m]
  double vx = 0.0;  ///< [m/s]
  double vy = 0.0;  ///< [m/s]
  double ax = 0.0;  ///< [m/s²]
  double ay = 0.0;  ///< [m/s²]
};

/// The leader's desired path p_d(t) with derivatives by central differences.
class LeaderPath {
 public:
  /// Compiles the path expressions of `scene`. Throws InputError on a bad expression.
  explicit LeaderPath(const Scene& scene);
  /// p_d, ṗ_d, p̈_d at t [s].
  TrackingTarget At(double t) const;

 private:
  Expression x_;
  Expression y_;
};

}  // namespace formation
