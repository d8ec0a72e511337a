// Real robots from the command line: URDF models in validate and run, package:// meshes found
// through --model-path, `formation identify`, and the shipped real-robot scenes.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

using testing::ReadFile;
using testing::RunFormation;

const std::string kSource = FORMATION_SOURCE_DIR;

TEST(RobotsCli, ValidatePrintsWhatItUnderstoodOfEachModel) {
  const auto result = RunFormation("validate " + kSource + "/scenes/mixed_pioneer_turtlebots.yaml");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* fact :
       {"model pioneer3dx (", "for pioneer:", "model turtlebot3_waffle_pi (", "for waffle:",
        "model turtlebot3_burger (", "for burger_left, burger_right:", "mass 1.006 kg",
        "wheels: radius 0.033 m, track 0.16 m", "motors 1.5 N m and 6.667 rad/s",
        "top speed 0.22 m/s, top yaw rate in place 2.75 rad/s", "top speed 1.2 m/s",
        "from: wheels.max_speed 6.66666666667: joint 'wheel_left_joint' <limit velocity>",
        "casters: (-0.177, 0.064) m ball 0.005 m touching"}) {
    EXPECT_NE(result.output.find(fact), std::string::npos) << fact << "\n" << result.output;
  }
}

TEST(RobotsCli, ValidateTakesAUrdfAlone) {
  const auto result = RunFormation("validate " + kSource + "/models/pioneer3dx/pioneer3dx.urdf");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("robot model \"pioneer3dx\" is valid"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("top speed 1.2 m/s, top yaw rate in place 7.273 rad/s"),
            std::string::npos)
      << result.output;
  const auto broken =
      RunFormation("validate " + kSource + "/tests/bad_input/models/three_wheels.urdf");
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.output.find("three_wheels.urdf: 3 candidate wheels"), std::string::npos)
      << broken.output;
  EXPECT_NE(result.output.find("bullet backend: takes it"), std::string::npos) << result.output;
}

// A copy of the shipped Burger with `replacements` (from, to, from, to, ...) made in its URDF.
fs::path AlteredBurger(const std::string& name, const std::vector<std::string>& replacements) {
  const fs::path dir = testing::FreshTempDirectory("robots_cli_" + name);
  fs::create_directories(dir);
  fs::copy(fs::path(kSource) / "models" / "turtlebot3_burger", dir / "burger",
           fs::copy_options::recursive);
  const fs::path urdf = dir / "burger" / "turtlebot3_burger.urdf";
  std::string text = ReadFile(urdf);
  for (size_t k = 0; k + 1 < replacements.size(); k += 2) {
    for (size_t at = text.find(replacements[k]); at != std::string::npos;
         at = text.find(replacements[k], at + replacements[k + 1].size())) {
      text.replace(at, replacements[k].size(), replacements[k + 1]);
    }
  }
  std::ofstream(urdf, std::ios::trunc) << text;
  return urdf;
}

// validate refuses what a run refuses: a robot no physics backend can run is an error, one that
// some backend refuses a warning naming it.
TEST(RobotsCli, ValidateRefusesARobotNoPhysicsBackendCanRun) {
  const std::string limits = R"(effort="1.5" velocity="6.66666666667")";
  // 9000 N m on 28 g wheels: Bullet's chassis flips, ODE's does not.
  const fs::path strong = AlteredBurger("strong", {limits, R"(effort="9000" velocity="9000")"});
  const auto some = RunFormation("validate " + strong.string());
  EXPECT_EQ(some.exit_code, 0) << some.output;
  EXPECT_NE(some.output.find("warning: --backend bullet would refuse it: " + strong.string() +
                             ": under bullet the robot failed"),
            std::string::npos)
      << some.output;
  EXPECT_NE(some.output.find("ode backend: takes it"), std::string::npos) << some.output;
  // And on a 10 g chassis, both flip.
  const fs::path light = AlteredBurger(
      "light", {limits, R"(effort="9000" velocity="9000")", R"(<mass value="0.83"/>)",
                R"(<mass value="0.01"/>)"});
  const auto none = RunFormation("validate " + light.string());
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find(light.string() + ": no physics backend can run this robot"),
            std::string::npos)
      << none.output;
  // A scene whose model cannot be read: the ideal run needs none, but every physics backend
  // refuses it, so validate does.
  const fs::path dir = light.parent_path().parent_path();
  std::ofstream(dir / "scene.yaml")
      << "name: missing-model\nmodel: no_such_robot.yaml\n"
         "time: {duration: 1.0, dt: 0.01, log_every: 0.01}\n"
         "leader: {name: l, start: {x: 0, y: 0}, path: {x: t, y: '0'}}\n"
         "followers:\n  - {name: f, distance: 1, angle: 0, start: {x: -1, y: 0}}\n";
  const auto scene = RunFormation("validate " + (dir / "scene.yaml").string());
  EXPECT_EQ(scene.exit_code, 1) << scene.output;
  EXPECT_NE(scene.output.find("a robot model of the scene cannot be used by any physics backend"),
            std::string::npos)
      << scene.output;
}

// A TurtleBot3-like package laid out as ROS has it, its meshes named package://, found only
// with --model-path; run under Bullet from the URDF.
TEST(RobotsCli, PackageMeshesComeFromTheModelPath) {
  const fs::path root = testing::FreshTempDirectory("robots_cli_packages");
  fs::create_directories(root / "share" / "tb3_description" / "meshes");
  fs::create_directories(root / "robot");
  const std::string shipped = kSource + "/models/turtlebot3_burger/";
  for (const char* mesh : {"turtlebot3_burger_base.obj", "turtlebot3_burger_wheel.obj"}) {
    fs::copy_file(shipped + "meshes/" + mesh, root / "share" / "tb3_description" / "meshes" / mesh);
  }
  std::string urdf = ReadFile(shipped + "turtlebot3_burger.urdf");
  for (size_t at; (at = urdf.find("\"meshes/")) != std::string::npos;) {
    urdf.replace(at, 8, "\"package://tb3_description/meshes/");
  }
  std::ofstream(root / "robot" / "burger.urdf") << urdf;
  std::ofstream(root / "robot" / "scene.yaml")
      << "name: package-burger\ntime: {duration: 2, dt: 0.001}\nmodel: burger.urdf\n"
         "controller: {v_max: 0.2, omega_max: 2.0}\nrobot: {lambda_v: 5, lambda_theta: 2}\n"
         "leader: {name: a, start: {x: 0, y: 0, v: 0.1}, path: {x: \"0.1*t\", y: \"0\"}}\n"
         "followers:\n  - {name: b, distance: 0.5, angle: 0, start: {x: -0.5, y: 0, v: 0.1}}\n";
  const std::string scene = (root / "robot" / "scene.yaml").string();
  const auto without = RunFormation("run " + scene + " --backend bullet -q --out " +
                                    (root / "without").string());
  EXPECT_EQ(without.exit_code, 1) << without.output;
  EXPECT_NE(without.output.find("package 'tb3_description'"), std::string::npos) << without.output;
  EXPECT_NE(without.output.find("scene.yaml:3"), std::string::npos) << without.output;
  const auto with = RunFormation("run " + scene + " --backend bullet --model-path " +
                                 (root / "share").string() + " --out " + (root / "with").string());
  ASSERT_EQ(with.exit_code, 0) << with.output;
  EXPECT_NE(with.output.find("package-burger [bullet]: ok"), std::string::npos) << with.output;
}

TEST(RobotsCli, IdentifyWritesTheFitAndABlockForAScene) {
  const fs::path out = testing::FreshTempDirectory("robots_cli_identify");
  const auto result =
      RunFormation("identify " + kSource + "/models/diffbot.yaml --backend ideal --lambda-v 6 "
                   "--lambda-theta 3 -q --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("robot: {lambda_v: 6, lambda_theta: 3}"), std::string::npos)
      << result.output;
  EXPECT_NE(ReadFile(out / "identified.yaml").find("robot: {lambda_v: 6, lambda_theta: 3}"),
            std::string::npos);
  const std::string json = ReadFile(out / "identify.json");
  const size_t at = json.find("\"lambda_v\": ");
  ASSERT_NE(at, std::string::npos) << json;
  EXPECT_NEAR(std::stod(json.substr(at + 12)), 6.0, 0.05 * 6.0) << json;
  EXPECT_NE(json.find("\"v_max\": null"), std::string::npos) << json;
  const std::string csv = ReadFile(out / "identify.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "step,kind,size,lambda_request,lambda_fit,t,body,fitted,requested");
  EXPECT_GT(fs::file_size(out / "identify.png"), 10000u);
  EXPECT_FALSE(fs::exists(out / "unfinished.json"));
  // A second identification does not replace the first without --force.
  const auto again = RunFormation("identify " + kSource + "/models/diffbot.yaml --backend ideal "
                                  "--lambda-v 6 --lambda-theta 3 -q --out " + out.string());
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("already holds an identification"), std::string::npos)
      << again.output;
  const auto half = RunFormation("identify " + kSource + "/models/diffbot.yaml --lambda-v 6 -q");
  EXPECT_EQ(half.exit_code, 1);
  EXPECT_NE(half.output.find("--lambda-v and --lambda-theta go together"), std::string::npos);
}

// Lags identify cannot drive a robot with, and a robot that cannot move, are refused (exit 1)
// saying why: nothing is fitted that the body did not show, nothing reaches the figure that
// it cannot draw, and no directory is written.
TEST(RobotsCli, IdentifyRefusesWhatItCannotFit) {
  const fs::path out = testing::FreshTempDirectory("robots_cli_identify_refused");
  const std::string diffbot = "identify " + kSource + "/models/diffbot.yaml --backend ideal -q";
  struct Case {
    std::string options, says;
  };
  const std::vector<Case> cases = {
      {"--lambda-v 1e9 --lambda-theta 1e9",
       "--lambda-v = 1e+09: a lag is a number in (0, 1e6] 1/s"},
      {"--lambda-v 1e4 --lambda-theta 1e4",
       "--lambda-v = 1e+04/s: faster than identify resolves at its control period of 1 ms"},
      {"--lambda-v nan", "--lambda-v = nan: a lag is a number in (0, 1e6] 1/s"},
      {"--lambda-v -1 --lambda-theta 3", "--lambda-v = -1: a lag is a number in (0, 1e6] 1/s"},
      {"--lambda-v 6 --lambda-theta 0", "--lambda-theta = 0: a lag is a number in (0, 1e6] 1/s"},
  };
  for (const Case& each : cases) {
    const auto result = RunFormation(diffbot + " " + each.options + " --out " + out.string());
    EXPECT_EQ(result.exit_code, 1) << each.options << "\n" << result.output;
    EXPECT_NE(result.output.find(each.says), std::string::npos) << result.output;
    EXPECT_LT(result.output.size(), 400u) << result.output;  // no 310-digit number
    EXPECT_FALSE(fs::exists(out)) << each.options;
  }
  // A TurtleBot3 Burger whose wheels have no torque does not move: no fitted lag, no block.
  const fs::path dir = testing::FreshTempDirectory("robots_cli_identify_stuck");
  fs::create_directories(dir);
  const fs::path burger = fs::path(kSource) / "models" / "turtlebot3_burger";
  fs::copy(burger, dir / "turtlebot3_burger", fs::copy_options::recursive);
  const fs::path urdf = dir / "turtlebot3_burger" / "turtlebot3_burger.urdf";
  std::string text = ReadFile(urdf);
  for (size_t at = text.find("effort=\"1.5\""); at != std::string::npos;
       at = text.find("effort=\"1.5\"", at)) {
    text.replace(at, 12, "effort=\"1e-9\"");
  }
  std::ofstream(urdf, std::ios::trunc) << text;
  const auto stuck = RunFormation("identify " + urdf.string() + " --backend bullet -q --out " +
                                  (dir / "out").string());
  EXPECT_EQ(stuck.exit_code, 1) << stuck.output;
  EXPECT_NE(stuck.output.find("under bullet the robot did not move: a speed step of"),
            std::string::npos)
      << stuck.output;
  EXPECT_EQ(stuck.output.find("For a scene"), std::string::npos) << stuck.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "identify.json"));
}

// Mixed formations converge on every engine, and the TurtleBot3 square holds its formation:
// within 1 cm of every slot after 40 s (the scenes run on to 90 and 120 s).
TEST(RobotsCli, TheRealRobotScenesConvergeOnEveryBackend) {
  for (const char* scene : {"turtlebot3_square", "mixed_pioneer_turtlebots"}) {
    const fs::path out = testing::FreshTempDirectory(std::string("robots_cli_") + scene);
    const auto result = RunFormation("compare " + kSource + "/scenes/" + scene +
                                     ".yaml --backends ideal,bullet,ode,mujoco --duration 40 --out " +
                                     out.string());
    ASSERT_EQ(result.exit_code, 0) << result.output;
    for (const char* backend : {"ideal", "bullet", "ode", "mujoco"}) {
      const std::string summary = ReadFile(out / backend / "summary.json");
      EXPECT_NE(summary.find("\"status\": \"ok\""), std::string::npos) << scene << backend;
    }
    EXPECT_NE(result.output.find("No engine departs in kind from ideal."), std::string::npos)
        << result.output;
    // Every robot ends within 1 cm of its slot under each engine.
    for (const char* backend : {"bullet", "ode", "mujoco"}) {
      const std::string summary = ReadFile(out / backend / "summary.json");
      for (size_t at = summary.find("\"final_error\": "); at != std::string::npos;
           at = summary.find("\"final_error\": ", at + 1)) {
        EXPECT_LT(std::stod(summary.substr(at + 15)), 0.01) << scene << " " << backend;
      }
    }
  }
}

}  // namespace
}  // namespace formation
