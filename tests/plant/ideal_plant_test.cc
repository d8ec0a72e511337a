#include "plant/ideal_plant.h"


#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "run/backends.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

// RK4 with dt = 1 ms on a lag of rate 10/s: local error ~ (λ dt)^5 / 120 per step.
constexpr double kRk4StepResponseTolerance = 1e-9;

Scene OneRobotScene(const std::string& disturbance_v = "0",
                    const std::string& disturbance_theta = "0") {
  return ParseScene(R"(
name: one
time: {duration: 1.0, dt: 0.001, log_every: 0.001}
disturbance: {v: ")" + disturbance_v + R"(", theta: ")" + disturbance_theta + R"("}
leader: {name: a, start: {x: 0, y: 0, v: 0, theta: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: b, distance: 1, angle: 0, start: {x: -1, y: 3, v: 0, theta: 0}}
)",
                    "one.yaml");
}

Commands Hold(double v_cmd, double theta_cmd) {
  Commands commands;
  commands.v_cmd = {v_cmd, v_cmd};
  commands.theta_cmd = {theta_cmd, theta_cmd};
  return commands;
}

// Advances `plant` under constant commands for `duration` in steps of dt.
void Drive(Plant& plant, const Commands& commands, double duration, double dt) {
  const long steps = std::lround(duration / dt);
  for (long k = 0; k < steps; ++k) plant.Advance(commands, static_cast<double>(k) * dt, dt);
}

TEST(IdealPlant, SpeedStepFollowsTheLag) {
  IdealPlant plant(OneRobotScene());
  Drive(plant, Hold(1.0, 0.0), 0.3, 0.001);
  EXPECT_NEAR(plant.states().v[0], 1.0 - std::exp(-10.0 * 0.3), kRk4StepResponseTolerance);
}

TEST(IdealPlant, HeadingStepFollowsTheLag) {
  IdealPlant plant(OneRobotScene());
  Drive(plant, Hold(0.0, 2.0), 0.25, 0.001);
  EXPECT_NEAR(plant.states().theta[0], 2.0 * (1.0 - std::exp(-10.0 * 0.25)),
              kRk4StepResponseTolerance);
}

TEST(IdealPlant, Rk4ErrorShrinksSixteenfoldWhenDtHalves) {
  // Non-autonomous and non-linear: disturbances in t and a turning robot.
  const auto final_x = [](double dt) {
    IdealPlant plant(OneRobotScene("sin(3*t)", "cos(2*t)"));
    Drive(plant, Hold(2.0, 1.5), 1.0, dt);
    return std::array<double, 2>{plant.states().x[0], plant.states().y[0]};
  };
  const auto reference = final_x(1e-4);
  const auto coarse = final_x(0.02), fine = final_x(0.01);
  const double coarse_error = std::hypot(coarse[0] - reference[0], coarse[1] - reference[1]);
  const double fine_error = std::hypot(fine[0] - reference[0], fine[1] - reference[1]);
  const double ratio = coarse_error / fine_error;
  EXPECT_GT(ratio, 14.0);
  EXPECT_LT(ratio, 18.0);
}

TEST(IdealPlant, DisturbanceEntersSpeedAndHeadingDynamics) {
  IdealPlant plant(OneRobotScene("1", "-2"));
  Drive(plant, Hold(0.0, 0.0), 0.5, 0.001);
  // V̇ = −10 V + 1 → V = (1 − e^{−5}) / 10; θ likewise with −2.
  EXPECT_NEAR(plant.states().v[0], (1.0 - std::exp(-5.0)) / 10.0, kRk4StepResponseTolerance);
  EXPECT_NEAR(plant.states().theta[0], -2.0 * (1.0 - std::exp(-5.0)) / 10.0,
              kRk4StepResponseTolerance);
}

TEST(IdealPlant, MeasuredHeadingRateIsTheTrueRateUnderTheCommand) {
  IdealPlant plant(OneRobotScene("0", "sin(t)"));
  std::vector<double> rates(2, 0.0);
  plant.MeasureHeadingRates(0, 1, Hold(0.0, 0.4), 0.7, &rates);
  EXPECT_NEAR(rates[0], 10.0 * 0.4 + std::sin(0.7), kRk4StepResponseTolerance);
  EXPECT_EQ(rates[1], 0.0);  // not asked for
}

// The contract every backend keeps, whatever realises the commands: each registered backend
// (run/backends.h), so that a new one is held to it without a line here.
std::vector<std::string> BackendNames() {
  std::vector<std::string> names;
  for (const Backend& backend : Backends()) names.push_back(backend.name);
  return names;
}

class PlantContract : public ::testing::TestWithParam<std::string> {
 protected:
  static std::unique_ptr<Plant> Build(const Scene& scene) {
    return FindBackend(GetParam(), "backend").build(scene).plant;
  }
};

TEST_P(PlantContract, HeldCommandsDriveForward) {
  const std::unique_ptr<Plant> plant = Build(OneRobotScene());
  Drive(*plant, Hold(1.0, 0.0), 1.0, 0.001);
  EXPECT_GT(plant->states().x[0], 0.5);
  EXPECT_NEAR(plant->states().y[0], 0.0, 1e-3);
  EXPECT_NEAR(plant->states().v[0], 1.0, 0.01);
}

TEST_P(PlantContract, HeadingIsContinuousAcrossPlusMinusPi) {
  const std::unique_ptr<Plant> plant = Build(OneRobotScene());
  Commands commands = Hold(0.5, 0.0);
  double previous = plant->states().theta[0];
  for (int k = 0; k < 3000; ++k) {
    commands.theta_cmd[0] = plant->states().theta[0] + 0.5;  // turn left, forever
    plant->Advance(commands, k * 0.001, 0.001);
    const double theta = plant->states().theta[0];
    ASSERT_LT(std::abs(theta - previous), 0.1) << "jump at step " << k;
    previous = theta;
  }
  EXPECT_GT(previous, 4.0);  // went past π without wrapping
}

TEST_P(PlantContract, ResetIsReproducible) {
  const std::unique_ptr<Plant> plant = Build(OneRobotScene("sin(t)", "cos(t)"));
  Drive(*plant, Hold(1.0, 0.5), 0.5, 0.001);
  const RobotStates first = plant->states();
  plant->Reset();
  EXPECT_EQ(plant->states().x[0], 0.0);
  Drive(*plant, Hold(1.0, 0.5), 0.5, 0.001);
  EXPECT_EQ(plant->states().x, first.x);
  EXPECT_EQ(plant->states().theta, first.theta);
}

INSTANTIATE_TEST_SUITE_P(Backends, PlantContract, ::testing::ValuesIn(BackendNames()),
                         [](const ::testing::TestParamInfo<std::string>& backend) {
                           return backend.param;
                         });

}  // namespace
}  // namespace formation
