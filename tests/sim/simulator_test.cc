#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/lanes.h"
#include "plant/ideal_plant.h"
#include "run/backends.h"
#include "scene/law_schema.h"
#include "scene/overrides.h"
#include "scene/scene_loader.h"
#include "sim/trajectory_csv.h"
#include "test_scenes.h"
#include "test_util.h"

namespace formation {
namespace {

// Keeps the last logged sample and counts samples.
class LastSampleSink final : public TrajectorySink {
 public:
  bool Record(double t, const RobotStates& states, const ControlOutput& control) override {
    last_t = t, last_states = states, last_control = control, ++samples;
    return true;
  }
  std::string error() const override { return ""; }
  double last_t = -1.0;
  RobotStates last_states;
  ControlOutput last_control;
  int samples = 0;
};

RunSummary RunIdeal(const Scene& scene, TrajectorySink* sink) {
  const FormationController controller(scene);
  // Built as the ideal backend builds it: with the models' footprints when there are obstacles.
  const BuiltPlant built = FindBackend("ideal", "test").build(scene);
  RunOptions options;
  options.sink = sink;
  return Simulate(scene, controller, *built.plant, options);
}

// Formation distance and angle of robot i in the frame of robot l (NOTES.md).
void MeasuredSlot(const RobotStates& s, int i, int l, double* distance, double* angle) {
  const double c = std::cos(s.theta[l]), sn = std::sin(s.theta[l]);
  const double dx = s.x[l] - s.x[i], dy = s.y[l] - s.y[i];
  const double rx = c * dx + sn * dy, ry = -sn * dx + c * dy;
  *distance = std::hypot(rx, ry);
  *angle = std::atan2(ry, rx);
}

std::string ShippedScene(const std::string& name) {
  return std::string(FORMATION_SOURCE_DIR) + "/scenes/" + name;
}

TEST(Simulator, PaperSceneConvergesToTheSquare) {
  const Scene scene = LoadSceneFile(ShippedScene("paper_square.yaml"));
  LastSampleSink sink;
  const RunSummary summary = RunIdeal(scene, &sink);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  EXPECT_DOUBLE_EQ(sink.last_t, 60.0);
  EXPECT_EQ(sink.samples, 6001);
  constexpr double kDistanceTolerance = 0.01;  // [m], the acceptance bound
  constexpr double kAngleTolerance = 0.01;     // [rad]
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(summary.robots[i].final_error, 0.01) << scene.robots[i].name;
    if (i == 0) continue;
    double distance = 0, angle = 0;
    MeasuredSlot(sink.last_states, i, 0, &distance, &angle);
    EXPECT_NEAR(distance, scene.robots[i].distance, kDistanceTolerance) << scene.robots[i].name;
    EXPECT_NEAR(angle, scene.robots[i].angle, kAngleTolerance) << scene.robots[i].name;
  }
}

TEST(Simulator, EveryShippedSceneConverges) {
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ShippedScene(""))) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenes;
    Scene scene = LoadSceneFile(entry.path().string());
    // A scene of the baseline law (which does not reject the disturbance: docs/studies.md)
    // runs as shipped within 0.2 m, and with the paper's law converges like the others.
    if (scene.robots[0].controller.law != kDefaultLaw) {
      const RunSummary baseline = RunIdeal(scene, nullptr);
      ASSERT_EQ(baseline.status, RunStatus::kOk) << entry.path() << ": " << baseline.message;
      for (const RobotMetrics& robot : baseline.robots) {
        EXPECT_LT(robot.final_error, 0.2) << entry.path() << " " << robot.name;
      }
      scene = LoadSceneFile(entry.path().string(),
                            {ParseSetOption("controller.law=" + std::string(kDefaultLaw))});
    }
    const RunSummary summary = RunIdeal(scene, nullptr);
    ASSERT_EQ(summary.status, RunStatus::kOk) << entry.path() << ": " << summary.message;
    // Late links and noisy sensors keep followers off their true slots by design; their
    // scenes have tests of their own (cli_test) with the bounds they can meet.
    const bool degraded =
        std::any_of(scene.robots.begin(), scene.robots.end(),
                    [](const RobotSpec& r) { return !r.link.ideal() || !r.sensing.exact(); });
    if (degraded) continue;
    // The string of followers of followers is shipped to show where a chain breaks (depth 4
    // under the paper's law); its study's test checks that (sweep_test.cc).
    if (entry.path().filename() == "string_8.yaml") continue;
    for (const RobotMetrics& robot : summary.robots) {
      EXPECT_LT(robot.final_error, 0.05) << entry.path() << " " << robot.name;
      EXPECT_GE(robot.settling_time, 0.0) << entry.path() << " " << robot.name;
    }
  }
  EXPECT_GE(scenes, 6);
}

TEST(Simulator, StraightLineInItsSlotStaysThere) {
  // e = ė = 0 at t = 0 and a path with no curvature: nothing should move off the line.
  const Scene scene = ParseScene(testing::kStraightLineYaml, "straight.yaml");
  LastSampleSink sink;
  const RunSummary summary = RunIdeal(scene, &sink);
  ASSERT_EQ(summary.status, RunStatus::kOk);
  constexpr double kStraightTolerance = 1e-7;  // path derivatives by central differences
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(summary.robots[i].final_error, kStraightTolerance);
    EXPECT_NEAR(sink.last_states.v[i], 1.0, kStraightTolerance);
    EXPECT_NEAR(sink.last_states.theta[i], 0.0, kStraightTolerance);
  }
  EXPECT_NEAR(sink.last_states.x[0], 5.0, kStraightTolerance);
}

TEST(Simulator, ChainFollowersAreComputedAfterTheRobotTheyFollow) {
  std::string yaml = testing::kPaperSquareYaml;
  yaml.replace(yaml.find("name: f3,"), 9, "name: f3, follows: f2,");
  yaml.replace(yaml.find("distance: 2.0, angle: 0.0"), 25,
               "distance: 1.4142135624, angle: 0.7853981634");
  const Scene scene = ParseScene(yaml, "chain.yaml");
  const FormationController controller(scene);
  ASSERT_EQ(controller.levels().size(), 3u);
  EXPECT_EQ(controller.levels()[2].begin, 3);
  EXPECT_EQ(controller.levels()[2].end, 4);
  LastSampleSink sink;
  const RunSummary summary = RunIdeal(scene, &sink);
  ASSERT_EQ(summary.status, RunStatus::kOk);
  double distance = 0, angle = 0;
  MeasuredSlot(sink.last_states, 3, 2, &distance, &angle);
  EXPECT_NEAR(distance, 1.4142135624, 0.01);
}

TEST(Simulator, PoleInThePathIsRefusedBeforeTheRun) {
  std::string yaml = testing::kStraightLineYaml;
  yaml.replace(yaml.find("x: \"t\""), 6, "x: \"1/(t-1)\"");
  try {
    ParseScene(yaml, "pole.yaml");
    FAIL();
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("leader.path.x = \"1/(t-1)\" is inf at t = 1 s"), std::string::npos)
        << message;
  }
}

TEST(Simulator, DivergingGainsStopAsUnstable) {
  std::string yaml = testing::kPaperSquareYaml;
  yaml.replace(yaml.find("dt: 0.001, log_every: 0.01"), 26, "dt: 0.5, log_every: 0.5");
  yaml.replace(yaml.find("k: 4.0"), 6, "k: 1e6");
  const Scene scene = ParseScene(yaml, "huge.yaml");
  LastSampleSink sink;
  const RunSummary summary = RunIdeal(scene, &sink);
  EXPECT_EQ(summary.status, RunStatus::kUnstable);
  EXPECT_NE(summary.message.find("unstable at t ="), std::string::npos);
  EXPECT_NE(summary.message.find("robot "), std::string::npos) << summary.message;
  EXPECT_GT(sink.samples, 0);  // the log up to the trouble is kept
  EXPECT_LT(summary.simulated_time, 60.0);
}

using testing::ReadFile;

TEST(Simulator, SameSceneTwiceGivesByteIdenticalCsv) {
  const Scene scene = LoadSceneFile(ShippedScene("paper_square.yaml"));
  const std::string dir = ::testing::TempDir();
  for (const char* name : {"first.csv", "second.csv"}) {
    TrajectoryCsvWriter writer(scene, dir + name);
    ASSERT_EQ(RunIdeal(scene, &writer).status, RunStatus::kOk);
    ASSERT_TRUE(writer.Close());
  }
  const std::string first = ReadFile(dir + "first.csv");
  EXPECT_GT(first.size(), 1000000u);
  EXPECT_EQ(first, ReadFile(dir + "second.csv"));
}

// 1 + 48 + 48 robots in two levels (each robot of the second follows one of the first), with
// every switch and low-speed choice of the law among them and one slot that changes shape, so
// that the loops run their vector bodies and every select in them.
std::string WideTwoLevelYaml(const std::string& sensing = "") {
  std::string yaml =
      "name: lanes\ntime: {duration: 4.0, dt: 0.001, log_every: 0.01}\n"
      "controller: {v_max: 3.0, omega_max: 20.0}\n"
      "disturbance: {v: \"sin(t)\", theta: \"0.5*cos(t)\"}\n" +
      sensing +
      "leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0.78}, path: {x: \"-5*sin(t/5)\","
      " y: \"t/5\"}}\nfollowers:\n";
  const char* laws[] = {"{}", "{low_speed: hysteresis}", "{direction: forward}",
                        "{switch: sign, k: 2.0}"};
  for (int level = 0; level < 2; ++level) {
    for (int i = 0; i < 48; ++i) {
      const std::string name = (level == 0 ? "a" : "b") + std::to_string(i);
      const double angle = -1.5 + 3.0 * i / 47.0;
      const double distance = 1.0 + 0.05 * i;
      yaml +=
          "  - {name: " + name + (level == 0 ? std::string() : ", follows: a" + std::to_string(i)) +
          ", distance: " +
          (level == 1 && i == 5 ? std::string("\"1.2 + 0.3*sin(t)\"") : std::to_string(distance)) +
          ", angle: " + std::to_string(angle) +
          ", controller: " + laws[level == 0 ? i % 3 : i % 4] +
          ", start: {x: " + std::to_string(-3.0 * level - distance * std::cos(angle)) +
          ", y: " + std::to_string(0.2 * i - distance * std::sin(angle)) +
          ", v: " + std::to_string(0.02 * (i % 7) - 0.04) +
          ", theta: " + std::to_string(0.1 * (i % 5)) + "}}\n";
    }
  }
  return yaml;
}

TEST(Simulator, WideAndNarrowVectorLanesGiveTheSameBytes) {
  UseNarrowLanes(false);
  if (!WideLanes()) GTEST_SKIP() << "this CPU has no AVX2: there is one lane width to run";
  // Exact and noisy sensors (with a late, lossy link: the true slots are then computed apart).
  for (const std::string sensing : {"",
                                    "sensing: {position: 0.01, heading: 0.005}\n"
                                    "communication: {period: 0.02, delay: 0.05, loss: 0.1}\n"}) {
    SCOPED_TRACE(sensing);
    const Scene scene = ParseScene(WideTwoLevelYaml(sensing), "lanes.yaml");
    const std::string dir = ::testing::TempDir();
    for (const bool narrow : {false, true}) {
      UseNarrowLanes(narrow);
      ASSERT_EQ(WideLanes(), !narrow);
      TrajectoryCsvWriter writer(scene, dir + (narrow ? "narrow.csv" : "wide.csv"));
      ASSERT_EQ(RunIdeal(scene, &writer).status, RunStatus::kOk);
      ASSERT_TRUE(writer.Close());
    }
    UseNarrowLanes(false);
    const std::string wide = ReadFile(dir + "wide.csv");
    EXPECT_GT(wide.size(), 1000000u);
    EXPECT_TRUE(wide == ReadFile(dir + "narrow.csv"));
  }
}

TEST(Simulator, MetricsReportBackwardsDrivingAndPeakCommands) {
  // NOTES.md: unlimited, the rear follower of Section IV ends up reversing, and follower
  // speed commands peak in the hundreds of m/s.
  const Scene scene = LoadSceneFile(ShippedScene("paper_square.yaml"));
  const RunSummary summary = RunIdeal(scene, nullptr);
  EXPECT_GT(summary.robots[3].backwards_fraction, 0.2);
  EXPECT_GT(summary.robots[1].max_abs_v_cmd, 100.0);
  const Scene limited = LoadSceneFile(ShippedScene("paper_square_limited.yaml"));
  const RunSummary tame = RunIdeal(limited, nullptr);
  for (const RobotMetrics& robot : tame.robots) {
    EXPECT_LE(robot.max_abs_v_cmd, 3.0);
    EXPECT_EQ(robot.backwards_fraction, 0.0) << robot.name;
    EXPECT_LT(robot.settling_time, 10.0) << robot.name;
  }
}

}  // namespace
}  // namespace formation
