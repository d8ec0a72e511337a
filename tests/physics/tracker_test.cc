#include "physics/tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "model/robot_model.h"

namespace formation {
namespace {

constexpr double kExact = 1e-12;

RobotModel TestRobot() {
  RobotModel robot;
  robot.wheel_radius = 0.1;
  robot.track = 0.3;
  robot.max_speed = 35.0;
  robot.heading_gain = 40.0;
  return robot;
}

TEST(LowLevelTracker, LagModelIsIntegratedExactly) {
  const LagParams lag{10.0, 5.0};
  LagModelState model;
  for (int k = 0; k < 100; ++k) model = AdvanceLagModel(model, lag, 1.0, 2.0, 0.0, 0.0, 0.001);
  EXPECT_NEAR(model.v, 1.0 - std::exp(-1.0), kExact);
  EXPECT_NEAR(model.theta, 2.0 * (1.0 - std::exp(-0.5)), kExact);
  // A held disturbance moves the equilibrium to u + w/λ.
  const LagModelState disturbed = AdvanceLagModel({}, lag, 0.0, 0.0, 3.0, 0.0, 100.0);
  EXPECT_NEAR(disturbed.v, 0.3, kExact);
}

TEST(LowLevelTracker, OnTheModelTheWheelsRealiseItsSpeedAndTurnRate) {
  const RobotModel robot = TestRobot();
  const WheelTargets targets = TrackModel({1.0, 0.2}, 2.0, 1.0, 0.2, robot);
  EXPECT_NEAR(targets.left, (1.0 - 2.0 * 0.15) / 0.1, kExact);
  EXPECT_NEAR(targets.right, (1.0 + 2.0 * 0.15) / 0.1, kExact);
  EXPECT_FALSE(targets.saturated);
}

TEST(LowLevelTracker, HeadingErrorIsPulledIn) {
  const RobotModel robot = TestRobot();
  const WheelTargets targets = TrackModel({0.0, 0.1}, 0.0, 0.0, 0.0, robot);
  // ω = 40 · 0.1 = 4 rad/s, turning left in place.
  EXPECT_NEAR(targets.right, 4.0 * 0.15 / 0.1, kExact);
  EXPECT_NEAR(targets.left, -targets.right, kExact);
}

TEST(LowLevelTracker, SpeedLimitKeepsTheTurnRadius) {
  const RobotModel robot = TestRobot();
  const WheelTargets targets = TrackModel({5.0, 0.0}, 10.0, 5.0, 0.0, robot);
  EXPECT_TRUE(targets.saturated);
  EXPECT_NEAR(std::max(std::abs(targets.left), std::abs(targets.right)), 35.0, kExact);
  // Radius v/ω = 0.5 m before and after: (right + left)/(right − left) · b/2.
  EXPECT_NEAR((targets.right + targets.left) / (targets.right - targets.left) * 0.15, 0.5, 1e-9);
}

TEST(LowLevelTracker, AntiWindupKeepsTheModelNearTheBody) {
  const LagModelState clamped = ClampToBody({5.0, 3.0}, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(clamped.v, 2.0);
  EXPECT_DOUBLE_EQ(clamped.theta, 1.5);
  const LagModelState untouched = ClampToBody({1.01, 1.001}, 1.0, 1.0);
  EXPECT_DOUBLE_EQ(untouched.v, 1.01);
}

}  // namespace
}  // namespace formation
