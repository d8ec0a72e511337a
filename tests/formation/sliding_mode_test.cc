#include "laws/sliding_mode.h"
#include "formation/targets.h"
#include "scene/scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace formation {
namespace {

// The law's command with the lags `lag` (SlidingModeGains holds them beside the gains).
RobotCommand CommandWithLag(double x, double y, double v, double theta, const TrackingTarget& target,
                            SlidingModeGains gains, const LagParams& lag, double direction = 1.0) {
  gains.lambda_v = lag.lambda_v, gains.lambda_theta = lag.lambda_theta;
  return SlidingModeCommand(x, y, v, theta, target, gains, direction);
}


// Every check here is algebra on doubles; this covers rounding of a few dozen operations.
constexpr double kAlgebraTolerance = 1e-9;

SlidingModeGains PaperGains() { return DefaultSlidingModeGains(); }
LagParams PaperLag() { return LagParams{}; }

// The plant's position acceleration under a command, no disturbance (NOTES.md):
// p̈ = R(θ) [λv (Vc − V); V λθ (θc − θ)].
void PlantAcceleration(double v, double theta, const RobotCommand& command, const LagParams& lag,
                       double* ax, double* ay) {
  const double a_t = lag.lambda_v * (command.v_cmd - v);
  const double a_n = v * lag.lambda_theta * (command.theta_cmd - theta);
  *ax = std::cos(theta) * a_t - std::sin(theta) * a_n;
  *ay = std::sin(theta) * a_t + std::cos(theta) * a_n;
}

TEST(SlidingModeController, ZeroErrorGivesFeedforwardOnly) {
  // On target, moving with it, target not accelerating: hold speed and heading.
  TrackingTarget target;
  target.vx = 1.0;
  const RobotCommand command =
      CommandWithLag(0.0, 0.0, 1.0, 0.0, target, PaperGains(), PaperLag());
  EXPECT_NEAR(command.v_cmd, 1.0, kAlgebraTolerance);
  EXPECT_NEAR(command.theta_cmd, 0.0, kAlgebraTolerance);
}

TEST(SlidingModeController, PlantAccelerationEqualsCommandedAcceleration) {
  const SlidingModeGains gains = PaperGains();
  const LagParams lag{7.0, 13.0};
  const double x = 0.3, y = -0.2, v = 0.8, theta = 2.5;
  TrackingTarget target{0.1, 0.4, -0.5, 0.7, 0.9, -1.1};
  const RobotCommand command = CommandWithLag(x, y, v, theta, target, gains, lag);
  // a* = p̈_d − λ ė − k tanh(β s), computed here from its definition.
  const double ex_dot = v * std::cos(theta) - target.vx;
  const double ey_dot = v * std::sin(theta) - target.vy;
  const double sx = ex_dot + gains.lambda * (x - target.x);
  const double sy = ey_dot + gains.lambda * (y - target.y);
  const double ax_star =
      target.ax - gains.lambda * ex_dot - gains.k * std::tanh(gains.switch_slope * sx);
  const double ay_star =
      target.ay - gains.lambda * ey_dot - gains.k * std::tanh(gains.switch_slope * sy);
  double ax = 0, ay = 0;
  PlantAcceleration(v, theta, command, lag, &ax, &ay);
  EXPECT_NEAR(ax, ax_star, kAlgebraTolerance);
  EXPECT_NEAR(ay, ay_star, kAlgebraTolerance);
}

TEST(SlidingModeController, SpeedFloorOfRemarkOneAppliesBelowEpsilon) {
  const SlidingModeGains gains = PaperGains();
  const LagParams lag = PaperLag();
  TrackingTarget target;
  target.ay = 1.0;  // a sideways demand: a_n = 1 at θ = 0 when on target and at rest
  for (const double v : {0.0, 0.01, -0.01}) {
    const RobotCommand command = CommandWithLag(0.0, 0.0, v, 0.0, target, gains, lag);
    const double floor = v < 0.0 ? -gains.v_min : gains.v_min;  // sgn(0) = +1
    // ė = (v, 0), s = (v, 0): a*_y = 1 exactly, so a_n = 1.
    EXPECT_NEAR(command.theta_cmd, 1.0 / (lag.lambda_theta * floor), kAlgebraTolerance) << v;
  }
  // Above the floor the true speed divides.
  const RobotCommand fast = CommandWithLag(0.0, 0.0, 0.5, 0.0, target, gains, lag);
  const double a_n = 1.0;  // ė_y = 0, s_y = 0
  EXPECT_NEAR(fast.theta_cmd, a_n / (lag.lambda_theta * 0.5), kAlgebraTolerance);
}

TEST(SlidingModeController, CommandLimitsClampSpeedAndYawRate) {
  SlidingModeGains gains = PaperGains();
  gains.v_max = 3.0;
  gains.omega_max = 20.0;
  const LagParams lag = PaperLag();
  TrackingTarget far_ahead{100.0, 100.0, 0.0, 0.0, 0.0, 0.0};
  const RobotCommand command = CommandWithLag(0.0, 0.0, 0.06, -2.0, far_ahead, gains, lag);
  EXPECT_LE(std::abs(command.v_cmd), 3.0);
  EXPECT_NEAR(std::abs(lag.lambda_theta * (command.theta_cmd + 2.0)), 20.0, kAlgebraTolerance);
  // Reversing fast on target: the law asks for a speed beyond the limit, which clamps.
  const RobotCommand back = CommandWithLag(0.0, 0.0, -10.0, 0.0, TrackingTarget{}, gains, lag);
  EXPECT_DOUBLE_EQ(back.v_cmd, -3.0);
}

TEST(SlidingModeController, SignSwitchingSaturatesAtK) {
  SlidingModeGains gains = PaperGains();
  gains.use_sign = true;
  const LagParams lag = PaperLag();
  // At rest at θ = 0, 1 mm behind the target in x: s = (λ e, 0), a*_x = −k exactly.
  TrackingTarget target{0.001, 0.0, 0.0, 0.0, 0.0, 0.0};
  const RobotCommand command = CommandWithLag(0.0, 0.0, 0.0, 0.0, target, gains, lag);
  EXPECT_NEAR(command.v_cmd, gains.k / lag.lambda_v, kAlgebraTolerance);
}

TEST(SlotTarget, MatchesDerivativesOfTheSlotOfATurningRobot) {
  // A followed robot turning at a constant rate with constant speed; its slot's position is
  // p + R(θ) q. Differentiate that numerically and compare with the closed form.
  const double v = 0.7, w = 0.9, qx = -1.0, qy = 0.5;
  const auto slot = [&](double t, double* x, double* y) {
    const double theta = 0.3 + w * t;
    // Exact arc of a unicycle with constant v and w, starting at the origin.
    const double px = v / w * (std::sin(theta) - std::sin(0.3));
    const double py = -v / w * (std::cos(theta) - std::cos(0.3));
    *x = px + std::cos(theta) * qx - std::sin(theta) * qy;
    *y = py + std::sin(theta) * qx + std::cos(theta) * qy;
  };
  const double t = 1.2, h = 1e-4;
  double x0, y0, xm, ym, xp, yp;
  slot(t, &x0, &y0);
  slot(t - h, &xm, &ym);
  slot(t + h, &xp, &yp);
  FollowedRobot followed;
  followed.theta = 0.3 + w * t;
  followed.x = v / w * (std::sin(followed.theta) - std::sin(0.3));
  followed.y = -v / w * (std::cos(followed.theta) - std::cos(0.3));
  followed.v = v;
  followed.heading_rate = w;
  const TrackingTarget target = SlotTarget(followed, {qx, qy});
  constexpr double kDifferenceTolerance = 1e-6;  // h² terms and rounding of the quotients
  EXPECT_NEAR(target.x, x0, kAlgebraTolerance);
  EXPECT_NEAR(target.y, y0, kAlgebraTolerance);
  EXPECT_NEAR(target.vx, (xp - xm) / (2 * h), kDifferenceTolerance);
  EXPECT_NEAR(target.vy, (yp - ym) / (2 * h), kDifferenceTolerance);
  EXPECT_NEAR(target.ax, (xp - 2 * x0 + xm) / (h * h), 1e3 * kDifferenceTolerance);
  EXPECT_NEAR(target.ay, (yp - 2 * y0 + ym) / (h * h), 1e3 * kDifferenceTolerance);
}

// A target straight to the robot's left: a* points along +y, so a_n = k·σ > 0 at heading 0.
TrackingTarget TargetToTheLeft() {
  TrackingTarget target;
  target.y = 1.0;
  return target;
}

TEST(SlidingModeController, PaperLowSpeedRuleTurnsWithTheSignOfV) {
  // V = −0.01, inside ±ε: V̄ = −ε, so the heading increment has the sign opposite to a_n.
  const RobotCommand command =
      CommandWithLag(0.0, 0.0, -0.01, 0.0, TargetToTheLeft(), PaperGains(), PaperLag());
  EXPECT_LT(command.theta_cmd, 0.0);
  EXPECT_EQ(command.vbar_sign, -1.0);
  // sgn(0) = +1.
  EXPECT_EQ(
      CommandWithLag(0.0, 0.0, 0.0, 0.0, TargetToTheLeft(), PaperGains(), PaperLag()).vbar_sign,
      1.0);
}

TEST(SlidingModeController, HysteresisKeepsItsDirectionInsideTheFloor) {
  SlidingModeGains gains = PaperGains();
  gains.hysteresis = true;
  // Kept +1 at V = −0.01 (inside ±ε): V̄ = +ε, the turn follows a_n.
  const RobotCommand kept =
      CommandWithLag(0.0, 0.0, -0.01, 0.0, TargetToTheLeft(), gains, PaperLag(), 1.0);
  EXPECT_GT(kept.theta_cmd, 0.0);
  EXPECT_EQ(kept.vbar_sign, 1.0);
  // Kept −1 at V = +0.01: V̄ = −ε.
  EXPECT_EQ(
      CommandWithLag(0.0, 0.0, 0.01, 0.0, TargetToTheLeft(), gains, PaperLag(), -1.0).vbar_sign,
      -1.0);
  // Beyond the floor the direction follows V whatever was kept, and V̄ = V.
  const RobotCommand reversing =
      CommandWithLag(0.0, 0.0, -0.2, 0.0, TargetToTheLeft(), gains, PaperLag(), 1.0);
  EXPECT_EQ(reversing.vbar_sign, -1.0);
  const RobotCommand paper =
      CommandWithLag(0.0, 0.0, -0.2, 0.0, TargetToTheLeft(), PaperGains(), PaperLag());
  EXPECT_NEAR(reversing.theta_cmd, paper.theta_cmd, kAlgebraTolerance);
  EXPECT_NEAR(reversing.v_cmd, paper.v_cmd, kAlgebraTolerance);
}

TEST(SlidingModeController, ForwardNeverCommandsReverseAndSteersForward) {
  SlidingModeGains gains = PaperGains();
  gains.forward = true;
  // Target straight behind: the law as published commands Vc < 0; forward holds Vc at 0.
  TrackingTarget behind;
  behind.x = -2.0;
  EXPECT_LT(CommandWithLag(0.0, 0.0, 0.0, 0.0, behind, PaperGains(), PaperLag()).v_cmd, 0.0);
  EXPECT_EQ(CommandWithLag(0.0, 0.0, 0.0, 0.0, behind, gains, PaperLag()).v_cmd, 0.0);
  // Driving backwards at −0.5 m/s (beyond ε), V̄ is still +ε: it steers as if going forwards.
  const RobotCommand command =
      CommandWithLag(0.0, 0.0, -0.5, 0.0, TargetToTheLeft(), gains, PaperLag(), -1.0);
  EXPECT_EQ(command.vbar_sign, 1.0);
  EXPECT_GT(command.theta_cmd, 0.0);
  EXPECT_GE(command.v_cmd, 0.0);
}

}  // namespace
}  // namespace formation
