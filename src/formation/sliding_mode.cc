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

// Robot i's slot target from the law's inputs.
[[gnu::always_inline]] inline TrackingTarget TargetOf(const LawInputs& in, int i) {
  TrackingTarget target;
  target.x = in.target_x[i], target.y = in.target_y[i];
  target.vx = in.target_vx[i], target.vy = in.target_vy[i];
  target.ax = in.target_ax[i], target.ay = in.target_ay[i];
  return target;
}

}  // namespace

RobotCommand SlidingModeCommand(double x, double y, double v, double theta,
                                const TrackingTarget& target, const ControllerParams& gains,
                                const LagParams& lag, double direction) {
  return Command(x, y, v, theta, target, gains, lag, direction);
}

SlidingModeLaw::SlidingModeLaw(const Scene& scene, const std::vector<int>& robots) {
  const size_t count = scene.robots.size();
  for (std::vector<double>* field :
       {&lambda_, &k_, &switch_slope_, &v_min_, &v_max_, &omega_max_, &use_sign_, &hysteresis_,
        &forward_, &start_v_, &lambda_v_, &lambda_theta_}) {
    field->assign(count, 1.0);
  }
  for (const int i : robots) {
    const RobotSpec& robot = scene.robots[static_cast<size_t>(i)];
    const ControllerParams& gains = robot.controller;
    lambda_[i] = gains.lambda;
    k_[i] = gains.k;
    switch_slope_[i] = gains.switch_slope;
    v_min_[i] = gains.v_min;
    v_max_[i] = gains.v_max;
    omega_max_[i] = gains.omega_max;
    use_sign_[i] = gains.switch_function == SwitchFunction::kSign ? 1.0 : 0.0;
    hysteresis_[i] = gains.low_speed == LowSpeed::kHysteresis ? 1.0 : 0.0;
    forward_[i] = gains.direction == Direction::kForward ? 1.0 : 0.0;
    start_v_[i] = robot.start.v;
    lambda_v_[i] = robot.lag.lambda_v;
    lambda_theta_[i] = robot.lag.lambda_theta;
  }
}

// Inlined into the loop of Compute, which vectorises only without the call.
[[gnu::always_inline]] inline ControllerParams SlidingModeLaw::Gains(int i) const {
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

void SlidingModeLaw::InitialMemory(int robot, double* memory) const {
  memory[0] = start_v_[robot] < 0.0 ? -1.0 : 1.0;
}

void SlidingModeLaw::Compute(const LawInputs& in, const int* robots, int count, double* memory,
                             const LawOutputs& out) const {
  double* direction = memory;
  double* v_cmd = out.v_cmd;
  double* theta_cmd = out.theta_cmd;
  double* vbar_sign = out.vbar_sign;
  const auto compute = [&](int i) {
    const RobotCommand command = Command(in.x[i], in.y[i], in.v[i], in.theta[i], TargetOf(in, i),
                                         Gains(i), Lag(i), direction[i]);
    v_cmd[i] = command.v_cmd;
    theta_cmd[i] = command.theta_cmd;
    vbar_sign[i] = command.vbar_sign;
    direction[i] = command.vbar_sign;
  };
  if (count > 0 && robots[count - 1] - robots[0] == count - 1) {
    // Consecutive robots (a level of one law): one loop that vectorises. Each robot writes
    // only its own elements of these distinct arrays.
    const int begin = robots[0], end = robots[0] + count;
    WithWidestLanes([&] {
      FORMATION_INDEPENDENT_ITERATIONS
      for (int i = begin; i < end; ++i) compute(i);
    });
    return;
  }
  for (int r = 0; r < count; ++r) compute(robots[r]);
}

}  // namespace formation
