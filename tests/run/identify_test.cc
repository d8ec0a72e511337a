#include "run/identify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

const std::string kModels = std::string(FORMATION_SOURCE_DIR) + "/models/";

// The ideal backend is a robot whose lags are known: the ones it is given.
TEST(Identify, RecoversTheLagsOfARobotWhoseLagsAreKnown) {
  for (const auto& [lambda_v, lambda_theta] : {std::pair{7.0, 4.0}, {2.5, 12.0}}) {
    IdentifyRequest request;
    request.model = kModels + "diffbot.yaml";
    request.backend = "ideal";
    request.lambda_v = lambda_v;
    request.lambda_theta = lambda_theta;
    const Identification id = IdentifyRobot(request);
    EXPECT_NEAR(id.lambda_v, lambda_v, 0.05 * lambda_v);
    EXPECT_NEAR(id.lambda_theta, lambda_theta, 0.05 * lambda_theta);
    ASSERT_EQ(id.steps.size(), 10u);
    for (const StepResponse& step : id.steps) {
      EXPECT_NEAR(step.lambda_fit, step.heading ? lambda_theta : lambda_v,
                  0.05 * (step.heading ? lambda_theta : lambda_v));
      EXPECT_LT(step.rms_fit, 0.005);  // a first-order lag is what it is
    }
    EXPECT_TRUE(id.ladder.empty());
    EXPECT_FALSE(std::isfinite(id.v_max));  // the paper's model has no limits
    EXPECT_DOUBLE_EQ(id.largest_speed_step, id.top_speed);
    EXPECT_DOUBLE_EQ(id.largest_heading_step, 2.0);
  }
}

// The Burger under Bullet: its wheels give 0.22 m/s and 2.75 rad/s in place, which the body
// reaches; a 2 rad heading step at 5/s asks 10 rad/s, which it cannot follow.
TEST(Identify, FindsAPhysicsRobotsLimitsAndTheStepsItCannotFollow) {
  IdentifyRequest request;
  request.model = kModels + "turtlebot3_burger/turtlebot3_burger.urdf";
  request.backend = "bullet";
  const Identification id = IdentifyRobot(request);
  EXPECT_NEAR(id.v_max, 0.22, 0.05 * 0.22);
  EXPECT_NEAR(id.omega_max, 2.75, 0.05 * 2.75);
  ASSERT_FALSE(id.ladder.empty());
  // Its heading follows a 1 rad step within 5 % at 3/s but not at 5/s, nor a 2 rad step at 3/s.
  EXPECT_DOUBLE_EQ(id.request_theta, 3.0);
  EXPECT_DOUBLE_EQ(id.largest_heading_step, 1.0);
  // The heading ladder stops at the first rung whose reference step it does not follow; the
  // speed ladder climbs on.
  size_t tried = 0;
  while (tried < id.ladder.size() && !std::isnan(id.ladder[tried].heading_share)) ++tried;
  ASSERT_GE(tried, 2u);
  EXPECT_GT(id.ladder[tried - 1].heading_share, kFollowedShare);
  EXPECT_LE(id.ladder[tried - 2].heading_share, kFollowedShare);
  EXPECT_DOUBLE_EQ(id.ladder[tried - 2].lambda_request, id.request_theta);
  EXPECT_GT(id.ladder.size(), tried);
  EXPECT_LT(id.largest_heading_step, 2.0);
  for (const StepResponse& step : id.steps) {
    if (step.heading && step.size == 2.0) {
      EXPECT_GT(step.rms_request, kFollowedShare);
    }
  }
}

// The same Burger under the other two engines: the wheels' limits reached, and the same
// largest heading step followed (its body is the same; what differs is the engines' contacts).
TEST(Identify, TheOtherEnginesFindTheBurgersLimitsToo) {
  for (const char* engine : {"ode", "mujoco"}) {
    IdentifyRequest request;
    request.model = kModels + "turtlebot3_burger/turtlebot3_burger.urdf";
    request.backend = engine;
    const Identification id = IdentifyRobot(request);
    EXPECT_NEAR(id.v_max, 0.22, 0.05 * 0.22) << engine;
    EXPECT_NEAR(id.omega_max, 2.75, 0.05 * 2.75) << engine;
    EXPECT_DOUBLE_EQ(id.largest_heading_step, 1.0) << engine;
  }
}

// The paper's limited square asks 20 rad/s of the diffbot, which under Bullet turns in place at
// about 17 rad/s (its wheels slip: 23 rad/s at the wheels).
TEST(Identify, ThePaperScenesYawLimitIsAboveWhatTheDiffbotTurnsInPlaceUnderBullet) {
  const Scene scene = LoadSceneFile(FORMATION_SOURCE_DIR "/scenes/paper_square_limited.yaml");
  bool said = false;
  for (const std::string& warning : RealisedLagWarnings(scene, FindBackend("bullet", "test"))) {
    const size_t at = warning.find("controller.omega_max = 20 rad/s is above the yaw rate in "
                                   "place identified for model diffbot under bullet, ");
    if (at == std::string::npos) continue;
    said = true;
    const double identified = std::stod(warning.substr(warning.find(", ", at + 60) + 2));
    EXPECT_GT(identified, 15.5) << warning;
    EXPECT_LT(identified, 18.5) << warning;
  }
  EXPECT_TRUE(said);
  // And its lags of 10/s are more than a 1 rad heading step follows within 5 %, on every engine.
  for (const char* engine : {"bullet", "ode", "mujoco"}) {
    bool lag_said = false;
    for (const std::string& warning : RealisedLagWarnings(scene, FindBackend(engine, "test"))) {
      lag_said = lag_said || warning.find("robot.lambda_theta = 10/s is more than model diffbot "
                                          "realises under " + std::string(engine)) !=
                                 std::string::npos;
    }
    EXPECT_TRUE(lag_said) << engine;
  }
}

TEST(Identify, AScenesLagsAboveWhatItsModelRealisesAreWarned) {
  Scene scene = ParseScene(R"yaml(
name: too-fast
time: {duration: 1, dt: 0.001}
robot: {lambda_v: 5, lambda_theta: 20}
controller: {v_max: 0.5, omega_max: 2.0}
model: )yaml" + kModels + R"yaml(turtlebot3_burger/turtlebot3_burger.urdf
leader: {name: a, start: {x: 0, y: 0}, path: {x: "0.1*t", y: "0"}}
followers:
  - {name: b, distance: 0.5, angle: 0, start: {x: -0.5, y: 0}}
)yaml",
                           "too_fast.yaml");
  const std::vector<std::string> warnings =
      RealisedLagWarnings(scene, FindBackend("bullet", "test"));
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("robots a, b: robot.lambda_theta = 20/s"), std::string::npos)
      << warnings[0];
  EXPECT_NE(warnings[0].find("turtlebot3_burger"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("controller.v_max = 0.5 m/s is above the top speed identified"),
            std::string::npos)
      << warnings[1];
  EXPECT_NE(warnings[1].find("0.22 m/s"), std::string::npos) << warnings[1];
  // Within what it realises: no warning; on the ideal model never.
  scene.robots[0].lag.lambda_theta = scene.robots[1].lag.lambda_theta = 2.0;
  scene.robots[0].controller.v_max = scene.robots[1].controller.v_max = 0.2;
  EXPECT_TRUE(RealisedLagWarnings(scene, FindBackend("bullet", "test")).empty());
  scene.robots[0].lag.lambda_theta = 50.0;
  EXPECT_TRUE(RealisedLagWarnings(scene, FindBackend("ideal", "test")).empty());
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

// A model file deep in folders (a path of 200 characters and more, with a quote and a
// backslash in a folder's name) is identified as any other: the path reaches the robot's
// scene whole.
TEST(Identify, AModelFileOfALongPathIsIdentified) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(::testing::TempDir()) / "identify_long_path";
  fs::remove_all(dir);
  for (int i = 0; i < 8; ++i) dir /= "a folder with a long name, \"quoted\" \\ " + std::to_string(i);
  fs::create_directories(dir);
  for (const char* file : {"diffbot.yaml", "diffbot_chassis.obj", "diffbot_wheel.obj"}) {
    fs::copy_file(kModels + file, dir / file);
  }
  ASSERT_GT((dir / "diffbot.yaml").string().size(), 200u);
  IdentifyRequest request;
  request.model = (dir / "diffbot.yaml").string();
  request.backend = "ideal";
  request.lambda_v = 5.0;
  request.lambda_theta = 5.0;
  const Identification id = IdentifyRobot(request);
  EXPECT_NEAR(id.lambda_v, 5.0, 0.25);
}

}  // namespace
}  // namespace formation
