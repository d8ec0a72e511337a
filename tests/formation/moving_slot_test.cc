// Formations that change shape: the slot's own motion q̇, q̈ in the follower's target
// (sliding_mode.h), checked against derivatives of the slot's world position and in closed
// loop, where dropping either of the terms 2 θ̇ R J q̇ and R q̈ loses the slot.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "laws/sliding_mode.h"
#include "formation/targets.h"
#include "scene/scene.h"

namespace formation {
namespace {

// The law's command with the lags `lag` (SlidingModeGains holds them beside the gains).
RobotCommand CommandWithLag(double x, double y, double v, double theta, const TrackingTarget& target,
                            SlidingModeGains gains, const LagParams& lag, double direction = 1.0) {
  gains.lambda_v = lag.lambda_v, gains.lambda_theta = lag.lambda_theta;
  return SlidingModeCommand(x, y, v, theta, target, gains, direction);
}


// The followed robot drives a circle: speed V, heading rate w, from the origin heading +x.
constexpr double kV = 1.0, kW = 0.5;
// Its follower's slot turns around it: d fixed, φ(t) = φ0 + Ω t.
constexpr double kD = 1.5, kPhi0 = 2.0, kOmega = 0.6;

FollowedRobot CircleAt(double t) {
  FollowedRobot robot;
  robot.theta = kW * t;
  robot.x = kV / kW * std::sin(robot.theta);
  robot.y = kV / kW * (1.0 - std::cos(robot.theta));
  robot.v = kV;
  robot.heading_rate = kW;
  return robot;
}

SlotMotion TurningSlot(double t) {
  const double phi = kPhi0 + kOmega * t, c = std::cos(phi), s = std::sin(phi);
  SlotMotion slot;
  slot.x = -kD * c, slot.y = -kD * s;
  slot.vx = kD * kOmega * s, slot.vy = -kD * kOmega * c;
  slot.ax = kD * kOmega * kOmega * c, slot.ay = kD * kOmega * kOmega * s;
  return slot;
}

TEST(MovingSlot, TargetIsTheDerivativeOfTheSlotsWorldPosition) {
  const auto world = [](double t, double* x, double* y) {
    const FollowedRobot robot = CircleAt(t);
    const SlotMotion q = TurningSlot(t);
    const double c = std::cos(robot.theta), s = std::sin(robot.theta);
    *x = robot.x + c * q.x - s * q.y;
    *y = robot.y + s * q.x + c * q.y;
  };
  const double t = 1.7, h = 1e-4;
  double x0, y0, xm, ym, xp, yp;
  world(t, &x0, &y0), world(t - h, &xm, &ym), world(t + h, &xp, &yp);
  const TrackingTarget target = SlotTarget(CircleAt(t), TurningSlot(t));
  EXPECT_NEAR(target.x, x0, 1e-12);
  EXPECT_NEAR(target.y, y0, 1e-12);
  EXPECT_NEAR(target.vx, (xp - xm) / (2 * h), 1e-7);
  EXPECT_NEAR(target.vy, (yp - ym) / (2 * h), 1e-7);
  EXPECT_NEAR(target.ax, (xp - 2 * x0 + xm) / (h * h), 1e-4);
  EXPECT_NEAR(target.ay, (yp - 2 * y0 + ym) / (h * h), 1e-4);
}

TEST(MovingSlot, ShapeExpressionsGiveTheSlotAndItsDerivatives) {
  const SlotShape shape(0.0, 0.0, "1.5", "2 + 0.6*t");
  EXPECT_FALSE(shape.fixed());
  const double t = 3.1;
  const SlotMotion numeric = shape.At(t), exact = TurningSlot(t);
  EXPECT_NEAR(numeric.x, exact.x, 1e-12);
  EXPECT_NEAR(numeric.y, exact.y, 1e-12);
  // Central differences with h = 5e-4 s: h²/6 |q'''| and rounding ε|q|/h².
  EXPECT_NEAR(numeric.vx, exact.vx, 1e-7);
  EXPECT_NEAR(numeric.vy, exact.vy, 1e-7);
  EXPECT_NEAR(numeric.ax, exact.ax, 1e-6);
  EXPECT_NEAR(numeric.ay, exact.ay, 1e-6);
  EXPECT_TRUE(SlotShape(1.0, 0.5, "", "").fixed());
}

// A follower on model (1) without disturbance, started on its slot at the slot's velocity,
// tracks it for 20 s under `target_of` (the target at t), integrated by RK4 over 1 ms steps
// with the commands held; returns the largest distance from the slot.
double LargestTrackingError(const std::function<TrackingTarget(double)>& target_of) {
  SlidingModeGains gains;
  gains.lambda = 5.0, gains.k = 0.3, gains.switch_slope = 5.0;
  const LagParams lag{10.0, 10.0};
  const double dt = 1e-3;
  const TrackingTarget start = target_of(0.0);
  double x = start.x, y = start.y, v = std::hypot(start.vx, start.vy);
  double theta = std::atan2(start.vy, start.vx);
  double worst = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * dt;
    const TrackingTarget target = target_of(t);
    worst = std::max(worst, std::hypot(x - target.x, y - target.y));
    const RobotCommand command = CommandWithLag(x, y, v, theta, target, gains, lag);
    const auto f = [&](const double* s, double* d) {
      d[0] = s[2] * std::cos(s[3]), d[1] = s[2] * std::sin(s[3]);
      d[2] = lag.lambda_v * (command.v_cmd - s[2]);
      d[3] = lag.lambda_theta * (command.theta_cmd - s[3]);
    };
    double s0[4] = {x, y, v, theta}, k1[4], k2[4], k3[4], k4[4], s[4];
    f(s0, k1);
    for (int i = 0; i < 4; ++i) s[i] = s0[i] + 0.5 * dt * k1[i];
    f(s, k2);
    for (int i = 0; i < 4; ++i) s[i] = s0[i] + 0.5 * dt * k2[i];
    f(s, k3);
    for (int i = 0; i < 4; ++i) s[i] = s0[i] + dt * k3[i];
    f(s, k4);
    for (int i = 0; i < 4; ++i) s0[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    x = s0[0], y = s0[1], v = s0[2], theta = s0[3];
  }
  return worst;
}

// R(θ) applied to (x, y).
void Rotate(double theta, double x, double y, double* rx, double* ry) {
  *rx = std::cos(theta) * x - std::sin(theta) * y;
  *ry = std::sin(theta) * x + std::cos(theta) * y;
}

TEST(MovingSlot, EveryTermOfTheSlotsMotionIsNeededToKeepIt) {
  // The boundary layer of tanh with slope β = 5 and λ = 5: |s| ≲ 1/β, so |e| ≲ 1/(βλ) = 4 cm.
  // The dropped terms are 2 w d Ω = 0.9 m/s² and d Ω² = 0.54 m/s², above the gain k = 0.3 that
  // could absorb them.
  constexpr double kBoundaryLayer = 1.0 / (5.0 * 5.0);
  const double full = LargestTrackingError(
      [](double t) { return SlotTarget(CircleAt(t), TurningSlot(t)); });
  // Held commands over 1 ms steps keep the full target a millimetre off, a tenth of the layer.
  EXPECT_LT(full, 0.1 * kBoundaryLayer);
  const double without_coriolis = LargestTrackingError([](double t) {
    const FollowedRobot robot = CircleAt(t);
    const SlotMotion q = TurningSlot(t);
    TrackingTarget target = SlotTarget(robot, q);
    double rx, ry;  // R q̇; R J q̇ = (−ry, rx)
    Rotate(robot.theta, q.vx, q.vy, &rx, &ry);
    target.ax -= 2.0 * robot.heading_rate * -ry;
    target.ay -= 2.0 * robot.heading_rate * rx;
    return target;
  });
  EXPECT_GT(without_coriolis, kBoundaryLayer);
  const double without_slot_acceleration = LargestTrackingError([](double t) {
    const FollowedRobot robot = CircleAt(t);
    const SlotMotion q = TurningSlot(t);
    TrackingTarget target = SlotTarget(robot, q);
    double rx, ry;  // R q̈
    Rotate(robot.theta, q.ax, q.ay, &rx, &ry);
    target.ax -= rx;
    target.ay -= ry;
    return target;
  });
  EXPECT_GT(without_slot_acceleration, kBoundaryLayer);
  std::printf("largest error: full %.3g m, without 2θ̇RJq̇ %.3g m, without Rq̈ %.3g m\n", full,
              without_coriolis, without_slot_acceleration);
}

}  // namespace
}  // namespace formation
