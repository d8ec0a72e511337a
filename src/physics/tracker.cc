#include "physics/tracker.h"

#include <algorithm>
#include <cmath>

namespace formation {
namespace {

// Anti-windup band: far outside what tracking errors are when the body can follow (a few
// mm/s and mrad), small enough that a saturated robot's model stays meaningful.
constexpr double kSpeedBand = 1.0;    // [m/s]
constexpr double kHeadingBand = 0.5;  // [rad]

// x(h) of ẋ = λ (u − x) + w with u, w held: the exact solution, x → u + w/λ.
double ExactLag(double x, double rate, double u, double w, double h) {
  const double equilibrium = u + w / rate;
  return equilibrium + (x - equilibrium) * std::exp(-rate * h);
}

}  // namespace

LagModelState AdvanceLagModel(const LagModelState& model, const LagParams& lag, double v_cmd,
                              double theta_cmd, double w_v, double w_theta, double h) {
  return {ExactLag(model.v, lag.lambda_v, v_cmd, w_v, h),
          ExactLag(model.theta, lag.lambda_theta, theta_cmd, w_theta, h)};
}

WheelTargets TrackModel(const LagModelState& model, double model_heading_rate, double body_v,
                        double body_theta, const RobotModel& robot) {
  const double v = model.v + robot.speed_gain * (model.v - body_v);
  const double omega = model_heading_rate + robot.heading_gain * (model.theta - body_theta);
  const double half_track = 0.5 * robot.track;
  WheelTargets targets;
  targets.left = (v - omega * half_track) / robot.wheel_radius;
  targets.right = (v + omega * half_track) / robot.wheel_radius;
  const double fastest = std::max(std::abs(targets.left), std::abs(targets.right));
  if (fastest > robot.max_speed) {
    const double scale = robot.max_speed / fastest;
    targets.left *= scale;
    targets.right *= scale;
    targets.saturated = true;
  }
  return targets;
}

LagModelState ClampToBody(const LagModelState& model, double body_v, double body_theta) {
  return {std::clamp(model.v, body_v - kSpeedBand, body_v + kSpeedBand),
          std::clamp(model.theta, body_theta - kHeadingBand, body_theta + kHeadingBand)};
}

}  // namespace formation
