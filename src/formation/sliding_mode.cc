#include "formation/sliding_mode.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace formation {
namespace {

// Central-difference step for the path's derivatives: small enough that truncation
// (h²/12·|p''''|) and large enough that rounding (ε|p|/h²) both stay below 1e-8 m/s² for
// paths of metres over seconds.
constexpr double kPathDifferenceStep = 5e-4;  // [s]

double Switch(double s, const ControllerParams& gains) {
  if (gains.switch_function == SwitchFunction::kSign) return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
  return std::tanh(gains.switch_slope * s);
}

}  // namespace

RobotCommand SlidingModeCommand(double x, double y, double v, double theta,
                                const TrackingTarget& target, const ControllerParams& gains,
                                const LagParams& lag) {
  const double c = std::cos(theta);
  const double s = std::sin(theta);
  // Errors and sliding surface.
  const double ex = x - target.x;
  const double ey = y - target.y;
  const double ex_dot = v * c - target.vx;
  const double ey_dot = v * s - target.vy;
  const double sx = ex_dot + gains.lambda * ex;
  const double sy = ey_dot + gains.lambda * ey;
  // Commanded acceleration a*, then in the body frame.
  const double ax = target.ax - gains.lambda * ex_dot - gains.k * Switch(sx, gains);
  const double ay = target.ay - gains.lambda * ey_dot - gains.k * Switch(sy, gains);
  const double a_t = c * ax + s * ay;
  const double a_n = -s * ax + c * ay;
  // Map onto the lags, with the |V| floor of Remark 1 and the optional limits.
  const double v_floor = std::abs(v) >= gains.v_min ? v : (v < 0.0 ? -gains.v_min : gains.v_min);
  const double max_increment = gains.omega_max / lag.lambda_theta;
  RobotCommand command;
  command.v_cmd = std::clamp(v + a_t / lag.lambda_v, -gains.v_max, gains.v_max);
  command.theta_cmd =
      theta + std::clamp(a_n / (lag.lambda_theta * v_floor), -max_increment, max_increment);
  return command;
}

TrackingTarget SlotTarget(const FollowedRobot& followed, double slot_x, double slot_y) {
  const double c = std::cos(followed.theta);
  const double s = std::sin(followed.theta);
  // R(θ_ℓ) q and J R(θ_ℓ) q.
  const double rq_x = c * slot_x - s * slot_y;
  const double rq_y = s * slot_x + c * slot_y;
  const double w = followed.heading_rate;
  const double v_w = followed.v * w;
  TrackingTarget target;
  target.x = followed.x + rq_x;
  target.y = followed.y + rq_y;
  target.vx = followed.v * c - w * rq_y;
  target.vy = followed.v * s + w * rq_x;
  target.ax = c * followed.v_dot - s * v_w - w * w * rq_x;
  target.ay = s * followed.v_dot + c * v_w - w * w * rq_y;
  return target;
}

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

FormationController::FormationController(const Scene& scene) : path_(scene) {
  const int count = static_cast<int>(scene.robots.size());
  follows_.assign(count, -1);
  slot_x_.assign(count, 0.0);
  slot_y_.assign(count, 0.0);
  std::vector<int> depth(count, 0);
  for (int i = 0; i < count; ++i) {
    const RobotSpec& robot = scene.robots[i];
    gains_.push_back(robot.controller);
    lag_.push_back(robot.lag);
    if (i == 0) continue;
    follows_[i] = *FindRobot(scene, robot.follows);
    slot_x_[i] = -robot.distance * std::cos(robot.angle);
    slot_y_[i] = -robot.distance * std::sin(robot.angle);
  }
  // Depth = number of hops to the leader; the loader has rejected cycles.
  for (int i = 1; i < count; ++i) {
    int hops = 0;
    for (int current = i; current != 0; current = follows_[current]) ++hops;
    depth[i] = hops;
  }
  const int deepest = *std::max_element(depth.begin(), depth.end());
  levels_.resize(deepest + 1);
  for (int i = 0; i < count; ++i) levels_[depth[i]].push_back(i);
  FORMATION_DEMAND(levels_[0].size() == 1 && levels_[0][0] == 0);
}

void FormationController::ComputeLevel(int level, double t, const RobotStates& states,
                                       const std::vector<double>& heading_rates,
                                       ControlOutput* out) const {
  for (int i : levels_[level]) {
    TrackingTarget target;
    if (level == 0) {
      target = path_.At(t);
    } else {
      const int l = follows_[i];
      FollowedRobot followed;
      followed.x = states.x[l];
      followed.y = states.y[l];
      followed.v = states.v[l];
      followed.theta = states.theta[l];
      followed.v_dot = lag_[l].lambda_v * (out->commands.v_cmd[l] - states.v[l]);
      followed.heading_rate = heading_rates[l];
      target = SlotTarget(followed, slot_x_[i], slot_y_[i]);
    }
    const RobotCommand command = SlidingModeCommand(states.x[i], states.y[i], states.v[i],
                                                    states.theta[i], target, gains_[i], lag_[i]);
    out->commands.v_cmd[i] = command.v_cmd;
    out->commands.theta_cmd[i] = command.theta_cmd;
    out->x_ref[i] = target.x;
    out->y_ref[i] = target.y;
  }
}

}  // namespace formation
