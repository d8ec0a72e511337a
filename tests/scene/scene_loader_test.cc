#include "scene/scene_loader.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "scene/law_schema.h"
#include "test_scenes.h"

namespace formation {
namespace {

using testing::kPaperSquareYaml;

// Parses `yaml` expecting an InputError whose message contains every fragment.
void ExpectError(const std::string& yaml, const std::vector<std::string>& fragments) {
  try {
    ParseScene(yaml, "bad.yaml");
    FAIL() << "no error for:\n" << yaml;
  } catch (const InputError& error) {
    const std::string message = error.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << "message \"" << message << "\" lacks \"" << fragment << "\"";
    }
  }
}

// The paper scene with one text replaced, for targeted breakage.
std::string PaperWith(const std::string& from, const std::string& to) {
  std::string yaml = kPaperSquareYaml;
  const size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return yaml.replace(at, from.size(), to);
}

// A request's laws are its own: a scene read with a catalog that adds a law keeps it (its
// keys read, checked and written back), while the built-in catalog, and so the next request,
// still refuses the name.
TEST(SceneLoader, ALawAddedToOneRequestIsUnknownToTheNext) {
  LawSchema hold;
  hold.name = "hold";
  hold.description = "holds speed and heading";
  hold.origin = "test";
  hold.keys = {{"gain", 1.0, 0.0, 10.0, false, "1/s", "a gain"}};
  auto mine = std::make_shared<LawCatalog>(*BuiltInLaws());
  mine->Add(hold);
  const std::string yaml = PaperWith("{name: f1,", "{name: f1, controller: {law: hold, gain: 2},");
  const Scene scene = ParseScene(yaml, "mine.yaml", {}, {}, mine);
  EXPECT_EQ(scene.laws, mine);
  EXPECT_EQ(scene.robots[1].controller.law, "hold");
  EXPECT_EQ(scene.robots[1].controller.params(), std::vector<double>{2.0});
  EXPECT_NE(ResolvedSceneYaml(scene).find("law: hold, gain: 2"), std::string::npos)
      << ResolvedSceneYaml(scene);
  const Scene again = ParseScene(ResolvedSceneYaml(scene), "again.yaml", {}, {}, mine);
  EXPECT_EQ(again.robots[1].controller.params(), std::vector<double>{2.0});
  ExpectError(yaml, {"bad.yaml:", "controller.law", "\"hold\": unknown law; available: "
                                                    "sliding_mode, kanayama, lpsi"});
  EXPECT_EQ(BuiltInLaws()->Find("hold"), nullptr);
  EXPECT_EQ(BuiltInLaws()->Names(), "sliding_mode, kanayama, lpsi");
  // The bounds of the added law are its own, checked like a built-in law's.
  EXPECT_THROW(ParseScene(PaperWith("{name: f1,", "{name: f1, controller: {law: hold, gain: 11},"),
                          "mine.yaml", {}, {}, mine),
               InputError);
  EXPECT_THROW(mine->Add([] {
                 LawSchema clash;
                 clash.name = "kanayama";
                 return clash;
               }()),
               InputError);
}

// Each backend's own physics keys come from its declaration (src/backends/): read with their
// defaults, checked against their bounds, and written back by the resolved scene.
TEST(SceneLoader, ReadsEachBackendsOwnPhysicsKeysFromItsDeclaration) {
  const Scene defaults = ParseScene(kPaperSquareYaml, "paper.yaml");
  EXPECT_EQ(defaults.physics.param("bullet", "solver_iterations"), 10.0);
  EXPECT_EQ(defaults.physics.param("ode", "ode_solver"), 0.0);  // step
  EXPECT_EQ(defaults.physics.param("ode", "ode_iterations"), 20.0);
  EXPECT_EQ(PhysicsConfig{}.param("ode", "ode_iterations"), 20.0);  // a scene made in code
  EXPECT_THROW((void)defaults.physics.param("ideal", "solver_iterations"), std::out_of_range);
  EXPECT_THROW((void)defaults.physics.param("ode", "solver_iterations"), std::out_of_range);
  const std::string yaml =
      std::string(kPaperSquareYaml) +
      "physics: {solver_iterations: 7, ode_solver: quick, ode_iterations: 33}\n";
  const Scene scene = ParseScene(yaml, "physics.yaml");
  EXPECT_EQ(scene.physics.param("bullet", "solver_iterations"), 7.0);
  EXPECT_EQ(scene.physics.param("ode", "ode_solver"), 1.0);
  EXPECT_EQ(scene.physics.param("ode", "ode_iterations"), 33.0);
  const std::string resolved = ResolvedSceneYaml(scene);
  EXPECT_NE(resolved.find("solver_iterations: 7, ode_solver: quick, ode_iterations: 33"),
            std::string::npos)
      << resolved;
  EXPECT_EQ(ParseScene(resolved, "again.yaml").physics.backend_params, scene.physics.backend_params);
  ExpectError(std::string(kPaperSquareYaml) + "physics: {ode_iterations: 1001}\n",
              {"bad.yaml:", "physics.ode_iterations", "a whole number in [1, 1000]"});
  ExpectError(std::string(kPaperSquareYaml) + "physics: {ode_solver: fast}\n",
              {"physics.ode_solver", "step", "quick"});
  ExpectError(std::string(kPaperSquareYaml) + "physics: {chrono_iterations: 3}\n",
              {"physics.chrono_iterations"});
  // MuJoCo's keys, as declared in backends/mujoco.h.
  EXPECT_EQ(defaults.physics.param("mujoco", "mujoco_solver"), 0.0);  // newton
  EXPECT_EQ(defaults.physics.param("mujoco", "mujoco_iterations"), 100.0);
  EXPECT_EQ(defaults.physics.param("mujoco", "mujoco_cone"), 0.0);  // pyramidal
  const Scene mujoco = ParseScene(std::string(kPaperSquareYaml) +
                                      "physics: {mujoco_solver: pgs, mujoco_cone: elliptic}\n",
                                  "mujoco.yaml");
  EXPECT_EQ(mujoco.physics.param("mujoco", "mujoco_solver"), 2.0);
  EXPECT_EQ(mujoco.physics.param("mujoco", "mujoco_cone"), 1.0);
  ExpectError(std::string(kPaperSquareYaml) + "physics: {mujoco_cone: round}\n",
              {"physics.mujoco_cone", "pyramidal", "elliptic"});
}

TEST(SceneLoader, ReadsThePaperScene) {
  const Scene scene = ParseScene(kPaperSquareYaml, "paper.yaml");
  EXPECT_EQ(scene.name, "paper-square");
  ASSERT_EQ(scene.robots.size(), 4u);
  EXPECT_EQ(scene.robots[0].name, "leader");
  EXPECT_EQ(scene.robots[0].follows, "");
  EXPECT_EQ(scene.robots[3].follows, "leader");
  EXPECT_DOUBLE_EQ(scene.robots[2].angle, -0.7853981634);
  EXPECT_DOUBLE_EQ(scene.robots[3].start.theta, -0.3);
  EXPECT_EQ(scene.path.x, "-5*sin(t/5)");
  EXPECT_EQ(scene.robots[1].disturbance.theta, "sin(t)");
  EXPECT_EQ(scene.robots[1].controller.param("switch"), 0.0);  // tanh
  EXPECT_TRUE(std::isinf(scene.robots[1].controller.v_max));
  EXPECT_TRUE(scene.warnings.empty());
}

TEST(SceneLoader, RobotOverridesOnlyTheKeysItGives) {
  const Scene scene =
      ParseScene(PaperWith("start: {x: 5.0, y: -2.0, v: 0.3, theta: -0.3}}",
                           "start: {x: 5.0, y: -2.0, v: 0.3, theta: -0.3},\n"
                           "     controller: {k: 6.0, v_max: 2.0}, robot: {lambda_v: 3.0}}"),
                 "override.yaml");
  const RobotSpec& f3 = scene.robots[3];
  EXPECT_DOUBLE_EQ(f3.controller.param("k"), 6.0);
  EXPECT_DOUBLE_EQ(f3.controller.v_max, 2.0);
  EXPECT_DOUBLE_EQ(f3.controller.param("lambda"), 5.0);  // inherited
  EXPECT_DOUBLE_EQ(f3.lag.lambda_v, 3.0);
  EXPECT_DOUBLE_EQ(f3.lag.lambda_theta, 10.0);          // inherited
  EXPECT_DOUBLE_EQ(scene.robots[2].controller.param("k"), 4.0);  // others untouched
}

TEST(SceneLoader, DefaultsApplyWhenSectionsAreAbsent) {
  const Scene scene = ParseScene(testing::kStraightLineYaml, "straight.yaml");
  const RobotSpec& f1 = scene.robots[1];
  EXPECT_DOUBLE_EQ(f1.controller.param("lambda"), 5.0);  // SlidingModeDefinition's default
  EXPECT_DOUBLE_EQ(f1.lag.lambda_v, LagParams{}.lambda_v);
  EXPECT_EQ(f1.disturbance.v, "0");
}

TEST(SceneLoader, AcceptsConstantExpressionsForNumbers) {
  const Scene scene = ParseScene(PaperWith("angle: 0.0,", "angle: pi/4,"), "pi.yaml");
  EXPECT_DOUBLE_EQ(scene.robots[3].angle, M_PI / 4);
}

TEST(SceneLoader, DistanceAndAngleMayBeExpressionsInTime) {
  const Scene scene =
      ParseScene(PaperWith("distance: 2.0, angle: 0.0,",
                           "distance: \"2 + 0.5*tanh(t - 20)\", angle: \"0.1*sin(t)\","),
                 "shape.yaml");
  const RobotSpec& f3 = scene.robots[3];
  EXPECT_EQ(f3.distance_expression, "2 + 0.5*tanh(t - 20)");
  EXPECT_EQ(f3.angle_expression, "0.1*sin(t)");
  EXPECT_DOUBLE_EQ(f3.distance, 2 + 0.5 * std::tanh(-20.0));  // the values at t = 0
  EXPECT_DOUBLE_EQ(f3.angle, 0.0);
  EXPECT_TRUE(scene.robots[1].distance_expression.empty());  // plain numbers stay numbers
  EXPECT_TRUE(scene.warnings.empty());
  // The resolved scene keeps the expressions and reads back to the same.
  const std::string resolved = ResolvedSceneYaml(scene);
  EXPECT_NE(resolved.find("distance: \"2 + 0.5*tanh(t - 20)\""), std::string::npos) << resolved;
  EXPECT_EQ(ParseScene(resolved, "resolved.yaml").robots[3].angle_expression, "0.1*sin(t)");
}

TEST(SceneLoader, APiecewiseShapeIsAcceptedWithAWarning) {
  const Scene scene =
      ParseScene(PaperWith("distance: 2.0,", "distance: \"t < 30 ? 2 : 2.5\","), "step.yaml");
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("followers[2].distance = \"t < 30 ? 2 : 2.5\" switches"),
            std::string::npos)
      << scene.warnings[0];
  EXPECT_NE(scene.warnings[0].find("a step in d is a step in the slot"), std::string::npos);
}

TEST(SceneLoader, ResolvedSceneReadsBackIdentically) {
  const Scene scene = ParseScene(PaperWith("controller: {lambda: 5.0,",
                                           "controller: {v_max: 3.0, omega_max: 20, lambda: 5.0,"),
                                 "paper.yaml");
  const std::string resolved = ResolvedSceneYaml(scene);
  const Scene again = ParseScene(resolved, "resolved.yaml");
  EXPECT_EQ(ResolvedSceneYaml(again).substr(resolved.find('\n')),
            resolved.substr(resolved.find('\n')));
  EXPECT_DOUBLE_EQ(again.robots[2].controller.v_max, 3.0);
  EXPECT_DOUBLE_EQ(again.robots[2].start.theta, -0.2);
  EXPECT_EQ(again.path.y, "t/5");
}

TEST(SceneLoader, RobotsAreInDependencyOrderWithTheIndexOfTheRobotTheyFollow) {
  // c is listed before b, which it follows: the loader puts b first.
  const Scene scene = ParseScene(R"yaml(
name: order
leader: {name: a, start: {x: 0, y: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: c, follows: b, distance: 1, angle: 0, start: {x: -2, y: 0}}
  - {name: b, distance: 1, angle: 0, start: {x: -1, y: 0}}
)yaml",
                                 "order.yaml");
  ASSERT_EQ(scene.robots.size(), 3u);
  EXPECT_EQ(scene.robots[1].name, "b");
  EXPECT_EQ(scene.robots[2].name, "c");
  EXPECT_EQ(scene.robots[0].follows_index, -1);
  EXPECT_EQ(scene.robots[1].follows_index, 0);
  EXPECT_EQ(scene.robots[2].follows_index, 1);
}

TEST(SceneLoader, MissingKeyNamesFileLineAndKey) {
  ExpectError(PaperWith("distance: 2.0, ", ""),
              {"bad.yaml:", "followers[2]", "missing required key 'distance'"});
  ExpectError(PaperWith("name: paper-square\n", ""), {"missing required key 'name'"});
}

TEST(SceneLoader, UnknownKeySuggestsTheNearestOne) {
  ExpectError(
      PaperWith("distance: 2.0,", "distanse: 2.0, distance: 2.0,"),
      {"bad.yaml:16:16:", "followers[2].distanse", "unknown key", "did you mean 'distance'"});
}

TEST(SceneLoader, WrongTypeIsReported) {
  ExpectError(PaperWith("distance: 2.0,", "distance: two,"),
              {"followers[2].distance", "\"two\"", "expected a number"});
  ExpectError(PaperWith("time: {duration: 60.0, dt: 0.001, log_every: 0.01}", "time: 60"),
              {"time", "expected a mapping"});
  ExpectError(PaperWith("switch: tanh", "switch: smooth"), {"controller.switch", "tanh or sign"});
}

TEST(SceneLoader, NonFiniteNumbersAreRejected) {
  ExpectError(PaperWith("x: 5.0, y: -2.0", "x: .nan, y: -2.0"), {"followers[2].start.x", "finite"});
  ExpectError(PaperWith("k: 4.0", "k: .inf"), {"controller.k", "finite"});
}

TEST(SceneLoader, NonPositiveTimesAreRejected) {
  ExpectError(PaperWith("dt: 0.001", "dt: -0.001"), {"time.dt", "-0.001", "dt > 0"});
  ExpectError(PaperWith("duration: 60.0", "duration: 0"), {"time.duration", "duration > 0"});
  ExpectError(PaperWith("duration: 60.0, dt: 0.001", "duration: 0.1, dt: 0.5"), {"dt <= duration"});
  ExpectError(PaperWith("log_every: 0.01", "log_every: 0.0015"), {"log_every", "whole multiple"});
  ExpectError(PaperWith("duration: 60.0", "duration: 60.0005"), {"whole number of dt"});
}

TEST(SceneLoader, GainsMustBePositive) {
  ExpectError(PaperWith("lambda_v: 10.0", "lambda_v: 0"),
              {"robot.lambda_v", "Violated constraint: lambda_v in (0, 1e6] 1/s"});
  ExpectError(PaperWith("distance: 2.0", "distance: -2.0"),
              {"followers[2].distance", "distance in (0, 1e7] m"});
}

TEST(SceneLoader, BadExpressionIsReportedWithItsText) {
  ExpectError(PaperWith("x: \"-5*sin(t/5)\"", "x: \"-5*sin(t/5\""),
              {"leader.path.x", "-5*sin(t/5", "not a valid expression"});
  ExpectError(PaperWith("v: \"sin(t)\"", "v: \"sin(s)\""),
              {"disturbance.v", "sin(s)", "not a valid expression"});
}

TEST(SceneLoader, DuplicateNamesAreRejected) {
  ExpectError(PaperWith("name: f2", "name: f1"), {"followers[1].name", "duplicate robot name"});
}

TEST(SceneLoader, UnknownFollowsIsRejected) {
  ExpectError(PaperWith("name: f3,", "name: f3, follows: f9,"),
              {"followers[2].follows", "\"f9\"", "no robot has this name"});
}

TEST(SceneLoader, CycleInFollowsIsRejected) {
  std::string yaml = PaperWith("name: f2,", "name: f2, follows: f3,");
  yaml = yaml.replace(yaml.find("name: f3,"), 9, "name: f3, follows: f2,");
  ExpectError(yaml, {"cycle in 'follows'", "f2 -> f3 -> f2"});
}

TEST(SceneLoader, EmptyFollowersIsRejected) {
  const std::string yaml =
      kPaperSquareYaml.substr(0, kPaperSquareYaml.find("followers:")) + "followers: []\n";
  ExpectError(yaml, {"followers", "at least one follower"});
}

TEST(SceneLoader, InvalidYamlIsReportedWithLine) {
  ExpectError("name: x\ntime: {duration: 1\n", {"bad.yaml:", "not valid YAML"});
}

TEST(SceneLoader, SignSwitchingOnAFollowedRobotWarns) {
  const Scene scene =
      ParseScene(PaperWith("path: {x: \"-5*sin(t/5)\", y: \"t/5\"}",
                           "path: {x: \"-5*sin(t/5)\", y: \"t/5\"}\n  controller: {switch: sign}"),
                 "sign.yaml");
  ASSERT_EQ(scene.warnings.size(), 1u);
  EXPECT_NE(scene.warnings[0].find("switch: sign"), std::string::npos);
}

TEST(SceneLoader, AWarningThatHoldsForManyRobotsIsOneLine) {
  std::string yaml =
      "name: many\ntime: {duration: 1.0, dt: 0.05, log_every: 0.05}\n"
      "leader: {name: leader, start: {x: 0, y: 0}, path: {x: \"t\", y: \"0\"}}\n"
      "followers:\n";
  for (int i = 1; i <= 50; ++i) {
    yaml += "  - {name: f" + std::to_string(i) +
            ", distance: 1, angle: 0, start: {x: " + std::to_string(-2 * i) + ", y: 0}}\n";
  }
  const Scene scene = ParseScene(yaml, "many.yaml");
  ASSERT_EQ(scene.warnings.size(), 1u);  // λ dt = 0.5 for all 51 robots
  EXPECT_NE(scene.warnings[0].find("leader (leader), followers[0] (f1), followers[1] (f2), "
                                   "followers[2] (f3) and 47 more: dt = 0.05 is coarse"),
            std::string::npos)
      << scene.warnings[0];
}

TEST(SceneLoader, AHugeValueIsShownCutShortInItsMessage) {
  const std::string name = "f," + std::string(5000, 'x');
  try {
    ParseScene(PaperWith("name: f1", "name: \"" + name + "\""), "bad.yaml");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("followers[0].name: = \"f,xxx"), std::string::npos) << message;
    EXPECT_NE(message.find("...\" (5002 characters): is 5002 characters long"), std::string::npos)
        << message;
    EXPECT_LT(message.size(), 300u);
  }
}

TEST(SceneLoader, MissingFileIsReported) {
  try {
    LoadSceneFile("/nonexistent/scene.yaml");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/scene.yaml: cannot open"),
              std::string::npos);
  }
}

TEST(SceneLoader, OverrideTimeChecksTheNewValues) {
  Scene scene = ParseScene(kPaperSquareYaml, "paper.yaml");
  TimeConfig time = scene.time;
  time.dt = 0.0;
  EXPECT_THROW(OverrideTime(time, "command line", &scene), InputError);
  time.dt = 0.002;
  time.duration = 2.0;
  OverrideTime(time, "command line", &scene);
  EXPECT_DOUBLE_EQ(scene.time.duration, 2.0);
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

TEST(SceneLoader, AbsurdlyManyFollowersAreRefusedWhileReading) {
  // Quoted keys: a count of the text `name:` would miss every one of them. The count stops at
  // the first entry past the limit, before the document is built.
  std::string yaml =
      "name: huge\nleader: {name: leader, start: {x: 0, y: 0}, path: {x: t, y: 0}}\n"
      "followers:\n";
  for (int i = 0; i < 100001; ++i) {
    yaml += "  - {\"name\": f" + std::to_string(i) +
            ", \"distance\": 1, \"angle\": 0, \"start\": {x: 0, y: 0}}\n";
  }
  ExpectError(yaml, {"bad.yaml:100004:5: followers: lists more than 100000 robots"});
}

TEST(PhysicsStepsPerControl, TheAutomaticRateIsTheFewestStepsOfAtMostTenMilliseconds) {
  PhysicsConfig automatic;
  const auto steps = [&](double dt, const PhysicsConfig& physics) {
    TimeConfig time;
    time.dt = dt;
    return PhysicsStepsPerControl(time, physics);
  };
  EXPECT_EQ(steps(0.001, automatic), 1);  // 1000 Hz
  EXPECT_EQ(steps(0.004, automatic), 1);  // 250 Hz
  EXPECT_EQ(steps(0.01, automatic), 1);   // 100 Hz
  EXPECT_EQ(steps(0.015, automatic), 2);  // 133 Hz
  EXPECT_EQ(steps(0.05, automatic), 5);   // 100 Hz
  PhysicsConfig given;
  given.rate = 300.0;
  EXPECT_EQ(steps(0.01, given), 3);
}

}  // namespace
}  // namespace formation

namespace formation {
namespace {

constexpr char kMergedScene[] = R"(name: merged
x-follower: &follower {distance: 1.5, start: {x: -1, y: 0, v: 0.5, theta: 0}, controller: {k: 6}}
leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0}, path: {x: "t", y: "0"}}
followers:
  - {<<: *follower, name: f1, angle: 1}
  - <<: *follower
    name: f2
    angle: -1
    distance: 2
)";

TEST(SceneLoader, MergeKeysCopyABaseAndTheEntryWins) {
  const Scene scene = ParseScene(kMergedScene, "merged.yaml");
  ASSERT_EQ(scene.robots.size(), 3u);
  EXPECT_DOUBLE_EQ(scene.robots[1].distance, 1.5);
  EXPECT_DOUBLE_EQ(scene.robots[2].distance, 2.0);  // its own key, not the base's
  EXPECT_DOUBLE_EQ(scene.robots[1].controller.param("k"), 6.0);
  EXPECT_DOUBLE_EQ(scene.robots[2].start.x, -1.0);
  // Copies: changing one robot's merged key leaves the other's alone.
  const Scene changed = ParseScene(kMergedScene, "merged.yaml",
                                   {ParseSetOption("followers[0].start.x=-3")});
  EXPECT_DOUBLE_EQ(changed.robots[1].start.x, -3.0);
  EXPECT_DOUBLE_EQ(changed.robots[2].start.x, -1.0);
}

TEST(SceneLoader, AMergedValueThatIsWrongIsNamedWhereTheBaseSaysIt) {
  std::string yaml = kMergedScene;
  yaml.replace(yaml.find("distance: 1.5"), 13, "distance: -1");
  ExpectError(yaml, {"bad.yaml:2:", ", merged at 5:6: followers[0].distance: = -1"});
}

TEST(SceneLoader, ALogIntervalLongerThanTheRunIsWarnedAbout) {
  const Scene scene = ParseScene(
      PaperWith("log_every: 0.01", "log_every: 100"), "paper.yaml",
      {ParseSetOption("time.duration=10")});
  bool warned = false;
  for (const std::string& warning : scene.warnings) {
    warned = warned || warning.find("the log holds t = 0 only") != std::string::npos;
  }
  EXPECT_TRUE(warned);
}

TEST(SceneLoader, TimeGivenOutsideTheFileBoundsTheExpressionCheck) {
  // exp(t*20) overflows at t = 35.5 s: refused for the file's 60 s, run for 2 s.
  const std::string yaml = PaperWith("v: \"sin(t)\"", "v: \"exp(t*20)\"");
  ExpectError(yaml, {"is inf at t = 35.49 s"});
  TimeOverride time;
  time.duration = 2.0;
  time.origin = "--duration";
  EXPECT_DOUBLE_EQ(ParseScene(yaml, "paper.yaml", {}, time).time.duration, 2.0);
}

}  // namespace
}  // namespace formation
