// MuJoCo, the third engine (physics/mujoco_plant.h), on what it is held to so far: the same
// bytes on any number of threads and runs, its worlds rebuilt as robots move between them,
// every shipped robot compiled, and the body going where its wheels roll (MuJoCo 2.2.2's own
// velocity servos let it run 2.5 times faster than that: physics/mujoco_world.h).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/number_format.h"
#include "model/robot_model.h"
#include "physics/mujoco_plant.h"
#include "physics/wheel_replay.h"
#include "run/run_scene.h"
#include "scene/scene_loader.h"

namespace formation {
namespace {

const std::string kSource = FORMATION_SOURCE_DIR;

std::string Read(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

Scene OneDrivenRobot(double dt) {
  return ParseScene("name: two\ntime: {duration: 20.0, dt: " + FormatNumber(dt) +
                        ", log_every: 0.01}\n"
                        "leader: {name: a, start: {x: 0, y: 0, v: 1, theta: 0}, path: {x: \"t\", "
                        "y: \"0\"}}\nfollowers:\n  - {name: b, distance: 1, angle: 0, start: {x: "
                        "-10, y: 10, v: 0, theta: 0}}\n",
                    "two.yaml");
}

// Wheels held at 1 m/s, and along an arc: the body ends where exact kinematics of its wheels
// put it, within the bound the other engines' bodies are held to against their own targets.
TEST(MujocoPlant, HeldWheelTargetsDriveTheBodyWhereItsWheelsRoll) {
  const RobotModel model = LoadRobotModel(kSource + "/models/diffbot.yaml");
  for (const double turn : {0.0, 0.5}) {
    const double v = 1.0, r = model.wheel_radius, half = 0.5 * model.track;
    RecordedDrive drive;
    drive.v0 = v;
    drive.h = 0.001;
    drive.targets.assign(12000, {(v - turn * half) / r, (v + turn * half) / r});
    MujocoPlant plant(OneDrivenRobot(0.001));
    double x = 0.0, y = 0.0, theta = 0.0;
    std::string fault;
    plant.ReplayWheelTargets(drive, &x, &y, &theta, &fault);
    ASSERT_EQ(fault, "");
    const ReplayGap gap = GapTo(ReplayOnKinematics(drive, model), x, y, theta);
    EXPECT_NEAR(gap.travelled, 12.0, 1e-6);
    EXPECT_LT(gap.drift_per_metre, kReplayDriftBound) << "turn " << turn;
    if (turn > 0) {
      EXPECT_LT(gap.turn_error, kReplayTurnBound);
    }
  }
}

// A crowd that regroups into other worlds as it moves: the same bytes on one thread and two,
// and again.
TEST(MujocoPlant, ACrowdGivesTheSameBytesOnAnyNumberOfThreadsAndRuns) {
  std::string yaml =
      "name: crowd\ntime: {duration: 4, dt: 0.01, log_every: 0.01}\n"
      "leader: {name: l, start: {x: 0, y: 0, v: 0.5, theta: 0}, path: {x: \"0.5*t\", y: "
      "\"0\"}}\nfollowers:\n";
  for (int i = 1; i <= 16; ++i) {
    yaml += "  - {name: f" + std::to_string(i) + ", distance: " + FormatNumber(0.6 * i) +
            ", angle: " + FormatNumber(i % 2 ? 0.3 : -0.3) + ", start: {x: " +
            FormatNumber(-0.7 * i) + ", y: " + FormatNumber(i % 2 ? 0.6 : -0.6) + "}}\n";
  }
  const Scene scene = ParseScene(yaml, "crowd.yaml");
  std::string first;
  for (const int threads : {1, 2, 1}) {
    const std::string dir = ::testing::TempDir() + "mujoco_crowd_" + std::to_string(threads);
    RunRequest request;
    request.scene = &scene;
    request.backend = "mujoco";
    request.out_dir = dir;
    request.overwrite = true;
    request.threads = threads;
    const RunResult result = RunScene(request);
    ASSERT_EQ(result.summary.status, RunStatus::kOk) << result.summary.message;
    const std::string logs = Read(dir + "/trajectory.csv") + Read(dir + "/tracker.csv");
    ASSERT_GT(logs.size(), 1000u);
    if (first.empty()) {
      first = logs;
      EXPECT_NE(result.summary.plant_report.find("\"mujoco_worlds_compiled\""),
                std::string::npos);
    } else {
      EXPECT_EQ(logs, first) << threads << " threads";
    }
  }
}

// Every robot the project ships, model files and URDFs, as MuJoCo takes it.
TEST(MujocoPlant, EveryShippedRobotCompiles) {
  for (const char* model :
       {"diffbot.yaml", "turtlebot3_burger/turtlebot3_burger.urdf",
        "turtlebot3_waffle_pi/turtlebot3_waffle_pi.urdf", "pioneer3dx/pioneer3dx.urdf"}) {
    const Scene scene = ParseScene(
        "name: one\nmodel: \"" + kSource + "/models/" + model +
            "\"\nleader: {name: a, start: {x: 0, y: 0}, path: {x: \"t\", y: \"0\"}}\n"
            "followers:\n  - {name: b, distance: 2, angle: 0, start: {x: -3, y: 0}}\n",
        "one.yaml");
    EXPECT_NO_THROW(MujocoPlant::CheckScene(scene)) << model;
    MujocoPlant plant(scene);
    EXPECT_EQ(plant.fault(), "") << model;
  }
}

// Every shipped scene runs on MuJoCo: its first 5 s end ok (no fault, no refusal), in full, and
// the plant says it was MuJoCo's.
TEST(MujocoPlant, EveryShippedSceneRuns) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenes;
    Scene scene = LoadSceneFile(entry.path().string());
    TimeConfig time = scene.time;
    time.duration = std::min(time.duration, 5.0);
    OverrideTime(time, "test", &scene);
    RunRequest request;
    request.scene = &scene;
    request.backend = "mujoco";
    const RunResult result = RunScene(request);
    ASSERT_EQ(result.summary.status, RunStatus::kOk)
        << entry.path() << ": " << result.summary.message;
    EXPECT_NE(result.summary.plant_report.find("\"mujoco_solver\": \"newton\""),
              std::string::npos)
        << entry.path();
    EXPECT_NEAR(result.summary.simulated_time, time.duration, 1e-9) << entry.path();
  }
  EXPECT_GE(scenes, 15);
}

}  // namespace
}  // namespace formation
