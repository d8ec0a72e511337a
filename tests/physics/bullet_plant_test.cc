#include "physics/bullet_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "formation/sliding_mode.h"
#include "plant/ideal_plant.h"
#include "scene/scene_loader.h"
#include "sim/simulator.h"
#include "sim/trajectory_csv.h"

namespace formation {
namespace {

// Acceptance bounds of the physics issue.
constexpr double kStepResponseRms = 0.03;     // of the step size
constexpr double kKinematicsRelative = 0.01;  // of the distance travelled

// Robot a at the origin and robot b far away (or where asked), both at rest unless told.
Scene TwoRobots(const std::string& b_start = "{x: -10, y: 10, v: 0, theta: 0}",
                const std::string& a_start = "{x: 0, y: 0, v: 0, theta: 0}") {
  return ParseScene(R"yaml(
name: two
time: {duration: 5.0, dt: 0.001, log_every: 0.01}
leader: {name: a, start: )yaml" +
                        a_start + R"yaml(, path: {x: "t", y: "0"}}
followers:
  - {name: b, distance: 1, angle: 0, start: )yaml" +
                        b_start + R"yaml(}
)yaml",
                    "two.yaml");
}

Commands Hold(double v_cmd, double theta_cmd) {
  Commands commands;
  commands.v_cmd = {v_cmd, 0.0};
  commands.theta_cmd = {theta_cmd, 0.0};
  return commands;
}

// RMS over [0, duration] of the difference between robot 0's V (or θ) and `expected(t)`.
double StepResponseRms(BulletPlant& plant, const Commands& commands, bool heading, double duration,
                       double (*expected)(double)) {
  double sum = 0.0;
  const long steps = std::lround(duration / 0.001);
  for (long k = 1; k <= steps; ++k) {
    plant.Advance(commands, static_cast<double>(k - 1) * 0.001, 0.001);
    const double value = heading ? plant.states().theta[0] : plant.states().v[0];
    const double error = value - expected(static_cast<double>(k) * 0.001);
    sum += error * error;
  }
  return std::sqrt(sum / static_cast<double>(steps));
}

TEST(BulletPlant, SpeedStepFollowsTheLagModel) {
  BulletPlant plant(TwoRobots());
  const double rms = StepResponseRms(plant, Hold(1.0, 0.0), false, 1.0,
                                     [](double t) { return 1.0 - std::exp(-10.0 * t); });
  EXPECT_LT(rms, kStepResponseRms * 1.0) << "rms " << rms;
  RecordProperty("rms_fraction_of_step", std::to_string(rms));
  EXPECT_NEAR(plant.states().y[0], 0.0, 1e-3);
}

TEST(BulletPlant, HeadingStepFollowsTheLagModel) {
  BulletPlant plant(TwoRobots());
  const double rms = StepResponseRms(plant, Hold(0.0, 0.5), true, 1.0,
                                     [](double t) { return 0.5 * (1.0 - std::exp(-10.0 * t)); });
  EXPECT_LT(rms, kStepResponseRms * 0.5) << "rms " << rms;
  RecordProperty("rms_fraction_of_step", std::to_string(rms / 0.5));
}

TEST(BulletPlant, HeadingStepWhileDrivingFollowsTheLagModel) {
  BulletPlant plant(TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 1, theta: 0}"));
  const double rms = StepResponseRms(plant, Hold(1.0, 0.5), true, 1.0,
                                     [](double t) { return 0.5 * (1.0 - std::exp(-10.0 * t)); });
  EXPECT_LT(rms, kStepResponseRms * 0.5) << "rms " << rms;
  RecordProperty("rms_fraction_of_step", std::to_string(rms / 0.5));
}

// Drives both backends with the same commands; returns the final position gap and distance.
void DriveBoth(const Scene& scene, double turn_rate, double* gap, double* travelled) {
  BulletPlant bullet(scene);
  IdealPlant ideal(scene);
  Commands commands = Hold(1.0, 0.0);
  *travelled = 0.0;
  for (long k = 0; k < 5000; ++k) {
    const double t = static_cast<double>(k) * 0.001;
    // θc leading by ω/λθ gives the lag model a steady turn rate ω.
    commands.theta_cmd[0] = turn_rate * t + turn_rate / 10.0;
    const double x0 = ideal.states().x[0], y0 = ideal.states().y[0];
    bullet.Advance(commands, t, 0.001);
    ideal.Advance(commands, t, 0.001);
    *travelled += std::hypot(ideal.states().x[0] - x0, ideal.states().y[0] - y0);
  }
  *gap = std::hypot(bullet.states().x[0] - ideal.states().x[0],
                    bullet.states().y[0] - ideal.states().y[0]);
}

TEST(BulletPlant, StraightDriveMatchesUnicycleKinematics) {
  double gap = 0, travelled = 0;
  DriveBoth(TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 1, theta: 0}"), 0.0, &gap,
            &travelled);
  EXPECT_GT(travelled, 4.9);
  EXPECT_LT(gap, kKinematicsRelative * travelled) << "gap " << gap;
}

TEST(BulletPlant, ConstantCurvatureTurnMatchesUnicycleKinematics) {
  double gap = 0, travelled = 0;
  DriveBoth(TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 1, theta: 0}"), 0.5, &gap,
            &travelled);
  EXPECT_LT(gap, kKinematicsRelative * travelled) << "gap " << gap;
}

TEST(BulletPlant, RobotsDrivenAtEachOtherDoNotPassThrough) {
  BulletPlant plant(
      TwoRobots("{x: 2, y: 0, v: 1, theta: 3.141592653589793}", "{x: 0, y: 0, v: 1, theta: 0}"));
  Commands commands;
  commands.v_cmd = {1.0, 1.0};
  commands.theta_cmd = {0.0, M_PI};
  double closest = 10.0;
  for (long k = 0; k < 3000 && plant.fault().empty(); ++k) {
    plant.Advance(commands, static_cast<double>(k) * 0.001, 0.001);
    closest = std::min(closest, plant.states().x[1] - plant.states().x[0]);
  }
  // Noses are 0.17 m ahead of the axles: two chassis cannot bring the axles closer than 0.34 m.
  EXPECT_GT(closest, 0.3);
  EXPECT_NE(plant.ReportJson().find("\"collisions\": {\"count\": 1"), std::string::npos)
      << plant.ReportJson();
}

TEST(BulletPlant, OverlappingStartsAreRefused) {
  try {
    BulletPlant plant(TwoRobots("{x: 0.3, y: 0, v: 0, theta: 0}"));
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("would overlap"), std::string::npos) << error.what();
  }
}

TEST(BulletPlant, HeadingIsUnwrappedAndRateIsTheChassisYawRate) {
  BulletPlant plant(TwoRobots());
  Commands commands = Hold(0.0, 0.0);
  std::vector<double> rates(2, 0.0);
  for (long k = 0; k < 2000; ++k) {
    commands.theta_cmd[0] = plant.states().theta[0] + 0.5;  // ~5 rad/s, forever
    plant.Advance(commands, static_cast<double>(k) * 0.001, 0.001);
  }
  plant.MeasureHeadingRates(0, 1, commands, 2.0, &rates);
  EXPECT_GT(plant.states().theta[0], 7.0);  // past 2π, not wrapped
  EXPECT_NEAR(rates[0], 5.0, 0.5);
}

std::string RunToCsv(const Scene& scene, const std::string& path) {
  const FormationController controller(scene);
  BulletPlant plant(scene);
  TrajectoryCsvWriter log(scene, path);
  RunOptions options;
  options.sink = &log;
  const RunSummary summary = Simulate(scene, controller, plant, options);
  EXPECT_TRUE(log.Close());
  EXPECT_EQ(summary.status, RunStatus::kOk) << summary.message;
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

TEST(BulletPlant, SameSceneTwiceGivesByteIdenticalCsv) {
  Scene scene =
      LoadSceneFile(std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square_limited.yaml");
  TimeConfig time = scene.time;
  time.duration = 3.0;
  OverrideTime(time, "test", &scene);
  const std::string first = RunToCsv(scene, ::testing::TempDir() + "bullet_first.csv");
  EXPECT_GT(first.size(), 10000u);
  EXPECT_EQ(first, RunToCsv(scene, ::testing::TempDir() + "bullet_second.csv"));
}

TEST(BulletPlant, AWarningThatHoldsForManyRobotsIsOneLineNamingTheWorst) {
  // Six followers 6-11 m from their slots, turning and speeding up at once: all six hold their
  // wheel motors at a limit most of the first 2 s.
  std::string yaml =
      "name: far\ntime: {duration: 2.0, dt: 0.001, log_every: 0.01}\n"
      "leader: {name: leader, start: {x: 0, y: 0}, path: {x: \"t\", y: \"0\"}}\nfollowers:\n";
  for (int i = 1; i <= 6; ++i) {
    yaml += "  - {name: f" + std::to_string(i) +
            ", distance: 1, angle: 0, start: {x: " + std::to_string(-5 - i) +
            ", y: " + std::to_string(i % 2 ? 2 * i : -2 * i) + "}}\n";
  }
  const Scene scene = ParseScene(yaml, "far.yaml");
  const FormationController controller(scene);
  BulletPlant plant(scene);
  const RunSummary summary = Simulate(scene, controller, plant, RunOptions{});
  int grouped = 0;
  for (const std::string& warning : summary.warnings) {
    EXPECT_EQ(warning.find("robot f"), std::string::npos) << "listed one by one: " << warning;
    if (warning.rfind("6 robots had their wheel motors at their speed or torque limit more than "
                      "5 % of the time (worst: f",
                      0) == 0) {
      ++grouped;
    }
  }
  EXPECT_EQ(grouped, 1) << ::testing::PrintToString(summary.warnings);
}

TEST(BulletPlant, LimitedPaperSceneConverges) {
  const Scene scene =
      LoadSceneFile(std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square_limited.yaml");
  const FormationController controller(scene);
  BulletPlant plant(scene);
  const RunSummary summary = Simulate(scene, controller, plant, RunOptions{});
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
  for (const RobotMetrics& robot : summary.robots) {
    EXPECT_LT(robot.final_error, 0.05) << robot.name;
  }
}

// A robot held at Vc = 0, θc = 0 under constant disturbances w_v = `w` [m/s²], w_θ = 0.5 rad/s
// applied where `where` says; its (V, θ) after 2 s.
std::pair<double, double> HeldUnderDisturbance(const std::string& where, double w) {
  const Scene scene = ParseScene(R"yaml(
name: disturbed
time: {duration: 5.0, dt: 0.001, log_every: 0.01}
physics: {disturbance: )yaml" + where +
                                     R"yaml(}
disturbance: {v: ")yaml" + std::to_string(w) +
                                     R"yaml(", theta: "0.5"}
leader: {name: a, start: {x: 0, y: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: b, distance: 1, angle: 0, start: {x: -10, y: 10}}
)yaml",
                                 "disturbed.yaml");
  BulletPlant plant(scene);
  const double duration = w > 10 ? 0.2 : 2.0;
  for (long k = 0; k < std::lround(duration / 0.001); ++k) {
    plant.Advance(Hold(0.0, 0.0), static_cast<double>(k) * 0.001, 0.001);
  }
  return {plant.states().v[0], plant.states().theta[0]};
}

TEST(BulletPlant, DisturbanceInTheModelMovesTheBodyAsTheLagModelSays) {
  // Steady state of V̇ = λv(0 − V) + w_v and θ̇ = λθ(0 − θ) + w_θ with λ = 10: w/10.
  const auto [v, theta] = HeldUnderDisturbance("model", 0.5);
  EXPECT_NEAR(v, 0.05, 0.005);
  EXPECT_NEAR(theta, 0.05, 0.005);
}

TEST(BulletPlant, DisturbanceAsAForceIsRejectedByTheWheelServosWithinTheirTorque) {
  const auto [v, theta] = HeldUnderDisturbance("force", 0.5);
  EXPECT_LT(std::abs(v), 0.005);
  EXPECT_LT(std::abs(theta), 0.005);
  // Both: the model's share moves it as above, the force's share is rejected.
  const auto [v_both, theta_both] = HeldUnderDisturbance("both", 0.5);
  EXPECT_NEAR(v_both, 0.05, 0.005);
  EXPECT_NEAR(theta_both, 0.05, 0.005);
}

TEST(BulletPlant, DisturbanceForceBeyondTractionPushesTheBody) {
  // 200 m/s² on a ~10 kg robot: 2 kN against ~100 N of traction.
  const auto [v, theta] = HeldUnderDisturbance("force", 200.0);
  EXPECT_GT(v, 5.0);
  (void)theta;
}

}  // namespace
}  // namespace formation
