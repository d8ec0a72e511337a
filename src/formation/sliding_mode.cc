#include "formation/sliding_mode.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/fast_math.h"
#include "common/independent_iterations.h"
#include "common/lanes.h"

namespace formation {
namespace {

// The law and the slot target, inlined into the loops of ComputeRobots so that they vectorise
// (branch-free, fast_math instead of libm calls). The exported functions below wrap them.
[[gnu::always_inline]] inline RobotCommand Command(double x, double y, double v, double theta,
                                                   const TrackingTarget& target,
                                                   const ControllerParams& gains,
                                                   const LagParams& lag, double direction) {
  double s, c;
  SinCos(theta, &s, &c);
  // Errors and sliding surface.
  const double ex = x - target.x;
  const double ey = y - target.y;
  const double ex_dot = v * c - target.vx;
  const double ey_dot = v * s - target.vy;
  const double sx = ex_dot + gains.lambda * ex;
  const double sy = ey_dot + gains.lambda * ey;
  // σ(s): both forms computed and one selected, which keeps the loop free of branches.
  const bool use_sign = gains.switch_function == SwitchFunction::kSign;
  const double tanh_x = Tanh(gains.switch_slope * sx);
  const double tanh_y = Tanh(gains.switch_slope * sy);
  const double sign_x = sx > 0.0 ? 1.0 : (sx < 0.0 ? -1.0 : 0.0);
  const double sign_y = sy > 0.0 ? 1.0 : (sy < 0.0 ? -1.0 : 0.0);
  const double sigma_x = use_sign ? sign_x : tanh_x;
  const double sigma_y = use_sign ? sign_y : tanh_y;
  // Commanded acceleration a*, then in the body frame.
  const double ax = target.ax - gains.lambda * ex_dot - gains.k * sigma_x;
  const double ay = target.ay - gains.lambda * ey_dot - gains.k * sigma_y;
  const double a_t = c * ax + s * ay;
  const double a_n = -s * ax + c * ay;
  // The direction V̄ steers for while |V| < ε: sgn(V) (paper), the kept s (hysteresis), or
  // always forward.
  const double eps = gains.v_min;
  const bool forward = gains.direction == Direction::kForward;
  const bool hysteresis = gains.low_speed == LowSpeed::kHysteresis;
  const double paper_sign = v < 0.0 ? -1.0 : 1.0;
  const double kept_sign = v >= eps ? 1.0 : (v <= -eps ? -1.0 : direction);
  const double vbar_sign = forward ? 1.0 : (hysteresis ? kept_sign : paper_sign);
  // Map onto the lags, with the |V| floor of Remark 1 and the optional limits.
  const double abs_v = v < 0.0 ? -v : v;
  const bool above_floor = forward ? v >= eps : abs_v >= eps;
  const double v_floor = above_floor ? v : eps * vbar_sign;
  const double max_increment = gains.omega_max / lag.lambda_theta;
  const double v_cmd = v + a_t / lag.lambda_v;
  const double increment = a_n / (lag.lambda_theta * v_floor);
  RobotCommand command;
  const double v_clamped =
      v_cmd > gains.v_max ? gains.v_max : (v_cmd < -gains.v_max ? -gains.v_max : v_cmd);
  command.v_cmd = forward && v_clamped < 0.0 ? 0.0 : v_clamped;
  command.vbar_sign = vbar_sign;
  command.theta_cmd = theta + (increment > max_increment
                                   ? max_increment
                                   : (increment < -max_increment ? -max_increment : increment));
  return command;
}

[[gnu::always_inline]] inline TrackingTarget Slot(const FollowedRobot& followed, double slot_x,
                                                  double slot_y) {
  double s, c;
  SinCos(followed.theta, &s, &c);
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

// What follower i received from the robot it follows, as one struct.
[[gnu::always_inline]] inline FollowedRobot Received(const FollowedStates& f, int i) {
  FollowedRobot followed;
  followed.x = f.x[i];
  followed.y = f.y[i];
  followed.v = f.v[i];
  followed.theta = f.theta[i];
  followed.v_dot = f.v_dot[i];
  followed.heading_rate = f.heading_rate[i];
  return followed;
}

// The slot of a follower whose shape changes: Slot() of q plus the terms of q̇ and q̈,
// R(θ_ℓ) q̇ in ṗ_d and 2 θ̇_ℓ R(θ_ℓ) J q̇ + R(θ_ℓ) q̈ in p̈_d.
TrackingTarget MovingSlot(const FollowedRobot& followed, const SlotMotion& slot) {
  TrackingTarget target = Slot(followed, slot.x, slot.y);
  double s, c;
  SinCos(followed.theta, &s, &c);
  const double rqd_x = c * slot.vx - s * slot.vy;
  const double rqd_y = s * slot.vx + c * slot.vy;
  const double rqdd_x = c * slot.ax - s * slot.ay;
  const double rqdd_y = s * slot.ax + c * slot.ay;
  const double w = followed.heading_rate;
  target.vx += rqd_x;
  target.vy += rqd_y;
  target.ax += -2.0 * w * rqd_y + rqdd_x;
  target.ay += 2.0 * w * rqd_x + rqdd_y;
  return target;
}

// Central-difference step for q̇ and q̈, as for the leader's path (core/reference_path.cc).
constexpr double kSlotDifferenceStep = 5e-4;  // [s]

}  // namespace

SlotShape::SlotShape(double d0, double phi0, const std::string& distance, const std::string& angle)
    : d0_(d0), phi0_(phi0) {
  if (!distance.empty()) distance_.emplace(distance, "distance");
  if (!angle.empty()) angle_.emplace(angle, "angle");
}

void SlotShape::Position(double t, double* qx, double* qy) const {
  const double d = distance_ ? distance_->Evaluate(t) : d0_;
  const double phi = angle_ ? angle_->Evaluate(t) : phi0_;
  *qx = -d * std::cos(phi);
  *qy = -d * std::sin(phi);
}

SlotMotion SlotShape::At(double t) const {
  const double h = kSlotDifferenceStep;
  double x0, y0, xm, ym, xp, yp;
  Position(t, &x0, &y0);
  Position(t - h, &xm, &ym);
  Position(t + h, &xp, &yp);
  SlotMotion slot;
  slot.x = x0, slot.y = y0;
  slot.vx = (xp - xm) / (2.0 * h), slot.vy = (yp - ym) / (2.0 * h);
  slot.ax = (xp - 2.0 * x0 + xm) / (h * h), slot.ay = (yp - 2.0 * y0 + ym) / (h * h);
  return slot;
}

RobotCommand SlidingModeCommand(double x, double y, double v, double theta,
                                const TrackingTarget& target, const ControllerParams& gains,
                                const LagParams& lag, double direction) {
  return Command(x, y, v, theta, target, gains, lag, direction);
}

TrackingTarget SlotTarget(const FollowedRobot& followed, const SlotMotion& slot) {
  return MovingSlot(followed, slot);
}

FormationController::FormationController(const Scene& scene) : path_(scene) {
  const int count = static_cast<int>(scene.robots.size());
  follows_.assign(count, 0);
  slot_x_.assign(count, 0.0);
  slot_y_.assign(count, 0.0);
  for (int i = 0; i < count; ++i) {
    const RobotSpec& robot = scene.robots[i];
    const ControllerParams& gains = robot.controller;
    lambda_.push_back(gains.lambda);
    k_.push_back(gains.k);
    switch_slope_.push_back(gains.switch_slope);
    v_min_.push_back(gains.v_min);
    v_max_.push_back(gains.v_max);
    omega_max_.push_back(gains.omega_max);
    use_sign_.push_back(gains.switch_function == SwitchFunction::kSign ? 1.0 : 0.0);
    hysteresis_.push_back(gains.low_speed == LowSpeed::kHysteresis ? 1.0 : 0.0);
    forward_.push_back(gains.direction == Direction::kForward ? 1.0 : 0.0);
    start_v_.push_back(robot.start.v);
    lambda_v_.push_back(robot.lag.lambda_v);
    lambda_theta_.push_back(robot.lag.lambda_theta);
    // Scene keeps robots in dependency order, so a level starts where the level number grows.
    if (i == 0 || robot.level != scene.robots[i - 1].level) levels_.push_back({i, i});
    ++levels_.back().end;
    FORMATION_DEMAND(robot.level == static_cast<int>(levels_.size()) - 1);
    if (i == 0) continue;
    follows_[i] = robot.follows_index;
    FORMATION_DEMAND(follows_[i] < levels_.back().begin);
    slot_x_[i] = -robot.distance * std::cos(robot.angle);
    slot_y_[i] = -robot.distance * std::sin(robot.angle);
    if (!robot.distance_expression.empty() || !robot.angle_expression.empty()) {
      moving_.emplace_back(i, SlotShape(robot.distance, robot.angle, robot.distance_expression,
                                        robot.angle_expression));
    }
  }
  FORMATION_DEMAND(levels_[0].begin == 0 && levels_[0].end == 1);
  for (const LevelRange& range : levels_) {
    size_t begin = 0;
    while (begin < moving_.size() && moving_[begin].first < range.begin) ++begin;
    size_t end = begin;
    while (end < moving_.size() && moving_[end].first < range.end) ++end;
    moving_of_level_.emplace_back(begin, end);
  }
}

// Inlined into the loops of ComputeRobots, which vectorise only without the call.
[[gnu::always_inline]] inline ControllerParams FormationController::Gains(int i) const {
  ControllerParams gains;
  gains.lambda = lambda_[i];
  gains.k = k_[i];
  gains.switch_function = use_sign_[i] != 0.0 ? SwitchFunction::kSign : SwitchFunction::kTanh;
  gains.switch_slope = switch_slope_[i];
  gains.v_min = v_min_[i];
  gains.v_max = v_max_[i];
  gains.omega_max = omega_max_[i];
  gains.low_speed = hysteresis_[i] != 0.0 ? LowSpeed::kHysteresis : LowSpeed::kPaper;
  gains.direction = forward_[i] != 0.0 ? Direction::kForward : Direction::kBoth;
  return gains;
}

ControllerMemory FormationController::InitialMemory() const {
  ControllerMemory memory;
  for (const double v : start_v_) memory.direction.push_back(v < 0.0 ? -1.0 : 1.0);
  return memory;
}

void FormationController::TrueReferences(double t, const RobotStates& truth,
                                         ControlOutput* out) const {
  const int* follows = follows_.data();
  const double* x = truth.x.data();
  const double* y = truth.y.data();
  const double* theta = truth.theta.data();
  double* x_ref = out->x_ref.data();
  double* y_ref = out->y_ref.data();
  const int count = static_cast<int>(follows_.size());
  // Follower i's slot q placed from the true pose of the robot it follows.
  const auto place = [&](int i, double qx, double qy) {
    const int l = follows[i];
    FollowedRobot followed;
    followed.x = x[l];
    followed.y = y[l];
    followed.theta = theta[l];
    const TrackingTarget target = Slot(followed, qx, qy);
    x_ref[i] = target.x;
    y_ref[i] = target.y;
  };
  // Every follower from its fixed slot, in one loop that vectorises, then the followers
  // whose shape changes again from q(t).
  WithWidestLanes([&] {
    FORMATION_INDEPENDENT_ITERATIONS
    for (int i = 1; i < count; ++i) place(i, slot_x_[i], slot_y_[i]);
  });
  for (const auto& [i, shape] : moving_) {
    double qx, qy;
    shape.Position(t, &qx, &qy);
    place(i, qx, qy);
  }
}

void FormationController::ComputeRobots(int level, int begin, int end, double t,
                                        const RobotStates& states, ControllerMemory* memory,
                                        ControlOutput* out) const {
  const LevelRange range{begin, end};
  double* direction = memory->direction.data();
  double* vbar_sign = out->vbar_sign.data();
  double* v_cmd = out->commands.v_cmd.data();
  double* theta_cmd = out->commands.theta_cmd.data();
  double* x_ref = out->x_ref.data();
  double* y_ref = out->y_ref.data();
  if (level == 0) {
    const TrackingTarget target = path_.At(t);
    const RobotCommand command = Command(states.x[0], states.y[0], states.v[0], states.theta[0],
                                         target, Gains(0), Lag(0), direction[0]);
    v_cmd[0] = command.v_cmd, theta_cmd[0] = command.theta_cmd;
    vbar_sign[0] = direction[0] = command.vbar_sign;
    x_ref[0] = target.x, y_ref[0] = target.y;
    return;
  }
  const FollowedStates& f = out->followed;
  // Each follower writes only its own elements of these distinct arrays.
  WithWidestLanes([&] {
    FORMATION_INDEPENDENT_ITERATIONS
    for (int i = range.begin; i < range.end; ++i) {
      const FollowedRobot followed = Received(f, i);
      const TrackingTarget target = Slot(followed, slot_x_[i], slot_y_[i]);
      const RobotCommand command = Command(states.x[i], states.y[i], states.v[i], states.theta[i],
                                           target, Gains(i), Lag(i), direction[i]);
      v_cmd[i] = command.v_cmd;
      theta_cmd[i] = command.theta_cmd;
      vbar_sign[i] = command.vbar_sign;
      direction[i] = command.vbar_sign;
      x_ref[i] = target.x;
      y_ref[i] = target.y;
    }
  });
  // Followers whose shape changes: the same with q(t), q̇ and q̈. Their direction s was
  // already updated above, which changes nothing: the new s depends only on V and the old s.
  for (size_t m = moving_of_level_[level].first; m < moving_of_level_[level].second; ++m) {
    const int i = moving_[m].first;
    if (i < begin || i >= end) continue;
    const FollowedRobot followed = Received(f, i);
    const TrackingTarget target = MovingSlot(followed, moving_[m].second.At(t));
    const RobotCommand command = Command(states.x[i], states.y[i], states.v[i], states.theta[i],
                                         target, Gains(i), Lag(i), memory->direction[i]);
    v_cmd[i] = command.v_cmd;
    theta_cmd[i] = command.theta_cmd;
    vbar_sign[i] = command.vbar_sign;
    x_ref[i] = target.x;
    y_ref[i] = target.y;
  }
}

}  // namespace formation
