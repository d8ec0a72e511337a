#pragma once
// The leader's reference path p_d(t), shared by the formation layer (which tracks it) and the
// renderer (which draws it).

#include "formation/law_api.h"  // TrackingTarget
#include "input/expression.h"
#include "scene/scene.h"

namespace formation {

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
