#include "core/reference_path.h"

namespace formation {
namespace {

// Central-difference step for the path's derivatives: small enough that truncation
// (h²/12·|p''''|) and large enough that rounding (ε|p|/h²) both stay below 1e-8 m/s² for
// paths of metres over seconds.
constexpr double kPathDifferenceStep = 5e-4;  // [s]

}  // namespace

LeaderPath::LeaderPath(const Scene& scene)
    : x_(scene.path.x, "leader.path.x"), y_(scene.path.y, "leader.path.y") {}

TrackingTarget LeaderPath::At(double t) const {
  const double h = kPathDifferenceStep;
  const double x0 = x_.Evaluate(t), y0 = y_.Evaluate(t);
  TrackingTarget target;
  target.x = x0;
  target.y = y0;
  if (!x_.is_constant()) {
    const double before = x_.Evaluate(t - h), after = x_.Evaluate(t + h);
    target.vx = (after - before) / (2.0 * h);
    target.ax = (after - 2.0 * x0 + before) / (h * h);
  }
  if (!y_.is_constant()) {
    const double before = y_.Evaluate(t - h), after = y_.Evaluate(t + h);
    target.vy = (after - before) / (2.0 * h);
    target.ay = (after - 2.0 * y0 + before) / (h * h);
  }
  return target;
}

}  // namespace formation
