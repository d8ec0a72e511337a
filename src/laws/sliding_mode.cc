#include "laws/sliding_mode.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "common/error.h"
#include "common/number_format.h"
#include "common/fast_math.h"
#include "common/independent_iterations.h"
#include "common/lanes.h"

namespace formation {
namespace {

// The places of its keys in LawRobot::params (SlidingModeDefinition's order).
constexpr size_t kLambda = 0, kK = 1, kSwitch = 2, kSwitchSlope = 3, kLowSpeed = 4;

// The law and the slot target, inlined into the loops of ComputeRobots so that they vectorise
// (branch-free, fast_math instead of libm calls). The exported functions below wrap them.
[[gnu::always_inline]] inline RobotCommand Command(double x, double y, double v, double theta,
                                                   const TrackingTarget& target,
                                                   const SlidingModeGains& gains,
                                                   double direction) {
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
  const bool use_sign = gains.use_sign;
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
  const bool forward = gains.forward;
  const bool hysteresis = gains.hysteresis;
  const double paper_sign = v < 0.0 ? -1.0 : 1.0;
  const double kept_sign = v >= eps ? 1.0 : (v <= -eps ? -1.0 : direction);
  const double vbar_sign = forward ? 1.0 : (hysteresis ? kept_sign : paper_sign);
  // Map onto the lags, with the |V| floor of Remark 1 and the optional limits.
  const double abs_v = v < 0.0 ? -v : v;
  const bool above_floor = forward ? v >= eps : abs_v >= eps;
  const double v_floor = above_floor ? v : eps * vbar_sign;
  const double max_increment = gains.omega_max / gains.lambda_theta;
  const double v_cmd = v + a_t / gains.lambda_v;
  const double increment = a_n / (gains.lambda_theta * v_floor);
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

// The law for its robots, one array per gain (indexed by robot index) so that the loop over a
// level vectorises.
class SlidingModeLaw final : public Law {
 public:
  explicit SlidingModeLaw(const std::vector<LawRobot>& robots) {
    int count = 0;
    for (const LawRobot& robot : robots) count = std::max(count, robot.index + 1);
    for (std::vector<double>* field :
         {&lambda_, &k_, &switch_slope_, &v_min_, &v_max_, &omega_max_, &use_sign_, &hysteresis_,
          &forward_, &start_v_, &lambda_v_, &lambda_theta_}) {
      field->assign(static_cast<size_t>(count), 1.0);
    }
    for (const LawRobot& robot : robots) {
      const size_t i = static_cast<size_t>(robot.index);
      lambda_[i] = robot.params.at(kLambda);
      k_[i] = robot.params.at(kK);
      use_sign_[i] = robot.params.at(kSwitch) == 1.0 ? 1.0 : 0.0;
      switch_slope_[i] = robot.params.at(kSwitchSlope);
      hysteresis_[i] = robot.params.at(kLowSpeed) == 1.0 ? 1.0 : 0.0;
      v_min_[i] = robot.v_min;
      v_max_[i] = robot.v_max;
      omega_max_[i] = robot.omega_max;
      forward_[i] = robot.forward_only ? 1.0 : 0.0;
      start_v_[i] = robot.start_v;
      lambda_v_[i] = robot.lambda_v;
      lambda_theta_[i] = robot.lambda_theta;
    }
  }

  int memory_width() const override { return 1; }

  void InitialMemory(int robot, double* memory) const override {
    memory[0] = start_v_[static_cast<size_t>(robot)] < 0.0 ? -1.0 : 1.0;
  }

  void Compute(const LawInputs& in, const int* robots, int count, double* memory,
               const LawOutputs& out) const override {
    double* direction = memory;
    double* v_cmd = out.v_cmd;
    double* theta_cmd = out.theta_cmd;
    double* vbar_sign = out.vbar_sign;
    const auto compute = [&](int i) {
      const RobotCommand command = Command(in.x[i], in.y[i], in.v[i], in.theta[i],
                                           TargetOf(in, i), Gains(i), direction[i]);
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

 private:
  // Inlined into the loop of Compute, which vectorises only without the call.
  [[gnu::always_inline]] SlidingModeGains Gains(int i) const {
    SlidingModeGains gains;
    gains.lambda = lambda_[i];
    gains.k = k_[i];
    gains.use_sign = use_sign_[i] != 0.0;
    gains.switch_slope = switch_slope_[i];
    gains.v_min = v_min_[i];
    gains.v_max = v_max_[i];
    gains.omega_max = omega_max_[i];
    gains.hysteresis = hysteresis_[i] != 0.0;
    gains.forward = forward_[i] != 0.0;
    gains.lambda_v = lambda_v_[i];
    gains.lambda_theta = lambda_theta_[i];
    return gains;
  }

  std::vector<double> lambda_, k_, switch_slope_, v_min_, v_max_, omega_max_;
  std::vector<double> use_sign_;    // 1 for switch: sign, 0 for tanh
  std::vector<double> hysteresis_;  // 1 for low_speed: hysteresis, 0 for paper
  std::vector<double> forward_;     // 1 for direction: forward, 0 for both
  std::vector<double> start_v_;     // start speed [m/s], for the initial direction
  std::vector<double> lambda_v_, lambda_theta_;
};

// Valid settings that are likely to go wrong: sign switching on a robot others follow, a
// surface slope too fast for dt, and on rigid bodies a start at rest under low_speed: paper.
std::vector<std::string> Warnings(const std::vector<LawRobot>& robots, const LawContext& context) {
  std::vector<std::string> chattering, at_rest;
  std::vector<std::pair<double, std::string>> coarse;
  for (const LawRobot& robot : robots) {
    const std::string name = robot.key_path + " (" + robot.name + ")";
    if (!context.rigid_bodies && robot.followed && robot.params.at(kSwitch) == 1.0) {
      chattering.push_back(name);
    }
    const double lambda = robot.params.at(kLambda);
    if (!context.rigid_bodies && lambda * context.dt > 0.2 &&
        lambda > std::max(robot.lambda_v, robot.lambda_theta)) {
      coarse.emplace_back(lambda, name);
    }
    if (context.rigid_bodies && robot.params.at(kLowSpeed) == 0.0 && !robot.forward_only &&
        std::abs(robot.start_v) < robot.v_min) {
      at_rest.push_back(name);
    }
  }
  std::vector<std::string> warnings;
  if (!chattering.empty()) {
    warnings.push_back(NameList(chattering) +
                       ": switch: sign on a robot that others follow; its heading rate "
                       "chatters and its followers will likely diverge (NOTES.md). "
                       "Use switch: tanh on followed robots.");
  }
  for (const auto& [lambda, name] : coarse) {
    warnings.push_back(name + ": dt = " + FormatNumber(context.dt) +
                       " is coarse for a max rate of " + FormatNumber(lambda) +
                       " 1/s (controller.lambda); the sampled loop may go unstable. Try dt <= " +
                       FormatNumber(0.05 / lambda) + ".");
  }
  if (!at_rest.empty()) {
    warnings.push_back(NameList(at_rest) +
                       ": starts with |V| below controller.v_min under low_speed: paper; a body "
                       "at rest measures V of about ±1e-4 m/s, so the sign of V̄ and the heading "
                       "command can flip every control step (set controller.low_speed: "
                       "hysteresis)");
  }
  return warnings;
}

}  // namespace

RobotCommand SlidingModeCommand(double x, double y, double v, double theta,
                                const TrackingTarget& target, const SlidingModeGains& gains,
                                double direction) {
  return Command(x, y, v, theta, target, gains, direction);
}

LawDefinition SlidingModeDefinition() {
  LawDefinition definition;
  definition.name = "sliding_mode";
  definition.description = "the paper's robust sliding-mode law (NOTES.md), the default";
  definition.keys = {
      {"lambda", 5.0, 0.0, 1e6, false, "1/s", "sliding-surface slope λ = λx = λy"},
      {"k", 4.0, 0.0, 1e6, true, "m/s²", "switching gain k = kx = ky (reject |w| < k)"},
      LawKey::Choice("switch", {"tanh", "sign"}, 0, "σ: tanh(β s) or sign(s) (paper Remark 2)"),
      {"switch_slope", 5.0, 0.0, 1e6, false, "s/m", "β in tanh(β s)"},
      LawKey::Choice("low_speed", {"paper", "hysteresis"}, 0,
                     "the direction of V̄ while |V| < ε (docs/controller.md)"),
  };
  definition.make = [](const std::vector<LawRobot>& robots) -> std::unique_ptr<Law> {
    return std::make_unique<SlidingModeLaw>(robots);
  };
  definition.warnings = Warnings;
  definition.chatter_hint = [](const LawRobot& robot) -> std::string {
    return robot.params.at(kLowSpeed) == 0.0
               ? " (controller.low_speed: hysteresis keeps a direction instead)"
               : "";
  };
  return definition;
}

SlidingModeGains DefaultSlidingModeGains() {
  const LawDefinition definition = SlidingModeDefinition();
  SlidingModeGains gains;
  gains.lambda = definition.keys.at(kLambda).default_value;
  gains.k = definition.keys.at(kK).default_value;
  gains.use_sign = definition.keys.at(kSwitch).default_value == 1.0;
  gains.switch_slope = definition.keys.at(kSwitchSlope).default_value;
  gains.hysteresis = definition.keys.at(kLowSpeed).default_value == 1.0;
  return gains;
}

}  // namespace formation
