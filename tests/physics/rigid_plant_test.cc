#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/number_format.h"
#include "formation/formation_controller.h"
#include "model/robot_model.h"
#include "physics/bullet_plant.h"
#include "physics/mujoco_plant.h"
#include "physics/ode_plant.h"
#include "physics/wheel_replay.h"
#include "plant/ideal_plant.h"
#include "run/run_scene.h"
#include "scene/scene_loader.h"
#include "sim/simulator.h"
#include "sim/trajectory_csv.h"
#include "test_util.h"

namespace formation {
namespace {

namespace fs = std::filesystem;
using testing::FreshTempDirectory;
using testing::ReadFile;

// Departure of the body from the unclamped lag model over 2 s, as a share of the step: the
// measured envelope (tools/physics_envelope, README table) with margin. Small steps only: the
// large ones are out of the robot's reach (traction and motor limits) by design.
constexpr double kSpeedStepHalf = 0.005;     // 0 -> 0.5 m/s, measured 0.04 %
constexpr double kSpeedStepOne = 0.02;       // 0 -> 1 m/s, measured 1.0 %
constexpr double kHeadingStepSmall = 0.035;  // 0.5 rad at rest or at 1 m/s, measured 2.4 %
// Turning in place must not push the robot along (the centre of mass sits on the axle line).
constexpr double kTurnInPlaceCreep = 0.01;    // [m/s]
constexpr double kKinematicsRelative = 0.01;  // of the distance travelled

// Robot a at the origin and robot b far away (or where asked), both at rest unless told.
// The control period dt, with the automatic physics rate (1000 Hz at the default 1 ms).
Scene TwoRobots(const std::string& b_start = "{x: -10, y: 10, v: 0, theta: 0}",
                const std::string& a_start = "{x: 0, y: 0, v: 0, theta: 0}", double dt = 0.001) {
  return ParseScene(R"yaml(
name: two
time: {duration: 5.0, dt: )yaml" +
                        FormatNumber(dt) +
                        R"yaml(, log_every: 0.01}
leader: {name: a, start: )yaml" +
                        a_start + R"yaml(, path: {x: "t", y: "0"}}
followers:
  - {name: b, distance: 1, angle: 0, start: )yaml" +
                        b_start + R"yaml(}
)yaml",
                    "two.yaml");
}

std::unique_ptr<RigidBodyPlant> MakePlant(const std::string& engine, const Scene& scene,
                                          int worlds = 0) {
  if (engine == "ode") return std::make_unique<OdePlant>(scene, worlds);
  if (engine == "mujoco") return std::make_unique<MujocoPlant>(scene, worlds);
  return std::make_unique<BulletPlant>(scene, worlds);
}

Commands Hold(double v_cmd, double theta_cmd) {
  Commands commands;
  commands.v_cmd = {v_cmd, 0.0};
  commands.theta_cmd = {theta_cmd, 0.0};
  return commands;
}

// Holds `commands` on robot a for 2 s: the RMS departure of its V (or θ) from the unclamped
// lag model (tracker.csv's v_lag, theta_lag), and the extremes of its speed.
struct StepResponse {
  double rms = 0.0;
  double min_v = 1e9, max_v = -1e9;  // [m/s]
};

StepResponse Respond(RigidBodyPlant& plant, const Commands& commands, bool heading,
                     double dt = 0.001) {
  StepResponse response;
  double sum = 0.0;
  const long steps = std::lround(2.0 / dt);
  for (long k = 1; k <= steps; ++k) {
    plant.Advance(commands, static_cast<double>(k - 1) * dt, dt);
    const TrackerSample& sample = plant.tracker()[0];
    const double error =
        heading ? plant.states().theta[0] - sample.theta_lag : plant.states().v[0] - sample.v_lag;
    sum += error * error;
    response.min_v = std::min(response.min_v, plant.states().v[0]);
    response.max_v = std::max(response.max_v, plant.states().v[0]);
  }
  response.rms = std::sqrt(sum / static_cast<double>(steps));
  return response;
}

// Every test of this file runs on each physics engine: they are about the robot, the tracker
// and the bookkeeping every engine shares (physics/rigid_plant.h), not about one engine.
class PhysicsEngine : public ::testing::TestWithParam<std::string> {
 protected:
  std::unique_ptr<RigidBodyPlant> MakePlant(const Scene& scene, int worlds = 0) const {
    return formation::MakePlant(GetParam(), scene, worlds);
  }
};

INSTANTIATE_TEST_SUITE_P(Engines, PhysicsEngine, ::testing::Values("bullet", "ode", "mujoco"),
                         [](const ::testing::TestParamInfo<std::string>& engine) {
                           return engine.param;
                         });

TEST_P(PhysicsEngine, SpeedStepsFollowTheLagModel) {
  for (const auto& [target, bound] : {std::pair{0.5, kSpeedStepHalf}, {1.0, kSpeedStepOne}}) {
    const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(TwoRobots());
    RigidBodyPlant& plant = *plant_owned;
    const StepResponse response = Respond(plant, Hold(target, 0.0), false);
    EXPECT_LT(response.rms, bound * target) << "step to " << target << " m/s";
    // The lag model's own V after 2 s is target·(1 − e^−20): the body got there too.
    EXPECT_NEAR(plant.states().v[0], target, 0.01 * target);
    EXPECT_NEAR(plant.states().y[0], 0.0, 1e-3);
    EXPECT_NEAR(plant.states().theta[0], 0.0, 1e-3);
  }
}

TEST_P(PhysicsEngine, HeadingStepAtRestTurnsInPlace) {
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(TwoRobots());
  RigidBodyPlant& plant = *plant_owned;
  const StepResponse response = Respond(plant, Hold(0.0, 0.5), true);
  EXPECT_LT(response.rms, kHeadingStepSmall * 0.5) << "rms " << response.rms;
  EXPECT_NEAR(plant.states().theta[0], 0.5, 0.005);
  // In place: no drive forwards or backwards, and the axle midpoint stays put.
  EXPECT_LT(std::max(-response.min_v, response.max_v), kTurnInPlaceCreep);
  EXPECT_LT(std::hypot(plant.states().x[0], plant.states().y[0]), 0.01);
}

TEST_P(PhysicsEngine, HeadingStepWhileDrivingFollowsTheLagModel) {
  const std::unique_ptr<RigidBodyPlant> plant_owned =
      MakePlant(TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 1, theta: 0}"));
  RigidBodyPlant& plant = *plant_owned;
  const StepResponse response = Respond(plant, Hold(1.0, 0.5), true);
  EXPECT_LT(response.rms, kHeadingStepSmall * 0.5) << "rms " << response.rms;
  EXPECT_NEAR(plant.states().theta[0], 0.5, 0.005);
  // The speed dips while the wheels' traction goes to turning, then comes back.
  EXPECT_GT(response.min_v, 0.9);
  EXPECT_NEAR(plant.states().v[0], 1.0, 0.01);
}

TEST_P(PhysicsEngine, HardTurnAtTopSpeedDoesNotTip) {
  // 3 m/s and a −2 rad heading step: the old default robot (COM 13 cm up, friction 1.2) rolled
  // over at 0.63 s. The robot slides instead: half-track / COM height 2.1 > friction 0.9.
  const std::unique_ptr<RigidBodyPlant> plant_owned =
      MakePlant(TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 3, theta: 0}"));
  RigidBodyPlant& plant = *plant_owned;
  for (long k = 0; k < 2000; ++k) {
    plant.Advance(Hold(3.0, -2.0), static_cast<double>(k) * 0.001, 0.001);
    ASSERT_EQ(plant.fault(), "") << "at step " << k;
  }
  EXPECT_LT(plant.RobotFacts()[0].max_tilt_deg, 5.0) << plant.ReportJson();
}

// Drives both backends with the same commands; returns the final position gap and distance.
void DriveBoth(const std::string& engine, const Scene& scene, double turn_rate, double* gap,
               double* travelled) {
  const std::unique_ptr<RigidBodyPlant> bullet_owned = MakePlant(engine, scene);
  RigidBodyPlant& bullet = *bullet_owned;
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

TEST_P(PhysicsEngine, StraightDriveMatchesUnicycleKinematics) {
  double gap = 0, travelled = 0;
  DriveBoth(GetParam(),
            TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 1, theta: 0}"), 0.0, &gap,
            &travelled);
  EXPECT_GT(travelled, 4.9);
  EXPECT_LT(gap, kKinematicsRelative * travelled) << "gap " << gap;
}

TEST_P(PhysicsEngine, ConstantCurvatureTurnMatchesUnicycleKinematics) {
  double gap = 0, travelled = 0;
  DriveBoth(GetParam(),
            TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 1, theta: 0}"), 0.5, &gap,
            &travelled);
  EXPECT_LT(gap, kKinematicsRelative * travelled) << "gap " << gap;
}

// Drives robot a at 1 m/s for 12 s, straight, on a circle and on an S-curve, with control and
// physics steps of dt, against the replay of its wheel targets.
void ExpectTheBodyGoesWhereItsWheelTargetsSay(const std::string& engine, double dt) {
  const RobotModel model = LoadRobotModel(FORMATION_SOURCE_DIR "/models/diffbot.yaml");
  for (const ReplayDrive& drive : ReplayDrives()) {
    const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(
        engine, TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 1, theta: 0}", dt));
    RigidBodyPlant& plant = *plant_owned;
    ASSERT_DOUBLE_EQ(plant.physics_rate() * dt, 1.0);
    const ReplayGap gap =
        DriveAndReplay(plant, model, 1.0, drive.heading, dt, std::lround(12.0 / dt));
    ASSERT_EQ(gap.fault, "") << drive.name;
    EXPECT_GT(gap.travelled, 11.9) << drive.name;
    EXPECT_LT(gap.drift_per_metre, kReplayDriftBound) << drive.name << " at dt " << dt;
    if (std::string(drive.name) != "straight") {  // NaN fails: a curve must have turned
      EXPECT_LT(gap.turn_error, kReplayTurnBound) << drive.name << " at dt " << dt;
    }
  }
}

TEST_P(PhysicsEngine, TheBodyGoesWhereItsWheelTargetsSayOnStraightCircleAndSCurveDrives) {
  ExpectTheBodyGoesWhereItsWheelTargetsSay(GetParam(), 0.001);  // measured 0.01 % or less
}

// 100 Hz, the lowest automatic rate (a control period of 10 ms): the step responses keep the
// tolerances of 1000 Hz and the body its wheels' path (measured at the default 10 iterations:
// 1.1 %, 2.0 %, 2.1 %; replay 0.23 %/m on the S-curve, 0.09 % of the turn at most).
TEST_P(PhysicsEngine, AtTheLowestAutomaticRateTheBodyStillFollowsTheLagModelAndItsWheels) {
  constexpr double kDt = 0.01;
  {
    const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(
        TwoRobots("{x: -10, y: 10, v: 0, theta: 0}", "{x: 0, y: 0, v: 0, theta: 0}", kDt));
    RigidBodyPlant& plant = *plant_owned;
    EXPECT_DOUBLE_EQ(plant.physics_rate(), 100.0);
    const StepResponse response = Respond(plant, Hold(1.0, 0.0), false, kDt);
    EXPECT_LT(response.rms, kSpeedStepOne) << "speed step, rms " << response.rms;
    EXPECT_NEAR(plant.states().v[0], 1.0, 0.01);
  }
  for (const double v0 : {0.0, 1.0}) {
    const std::unique_ptr<RigidBodyPlant> plant_owned =
        MakePlant(TwoRobots("{x: -10, y: 10, v: 0, theta: 0}",
                            "{x: 0, y: 0, v: " + FormatNumber(v0) + ", theta: 0}", kDt));
    RigidBodyPlant& plant = *plant_owned;
    const StepResponse response = Respond(plant, Hold(v0, 0.5), true, kDt);
    EXPECT_LT(response.rms, kHeadingStepSmall * 0.5) << "heading step at " << v0 << " m/s";
    EXPECT_NEAR(plant.states().theta[0], 0.5, 0.005);
  }
  ExpectTheBodyGoesWhereItsWheelTargetsSay(GetParam(), kDt);
}

TEST(WheelReplay, OppositeWheelsTurnInPlaceAndEqualWheelsDriveStraight) {
  WheelReplay replay;
  // 0.1 m wheels on a 0.3 m track: ±3 rad/s turns at 2 rad/s, for π/2 s.
  for (int k = 0; k < 1000; ++k) ReplayWheels(-3.0, 3.0, 0.1, 0.3, M_PI / 2000, &replay);
  EXPECT_NEAR(replay.theta, M_PI, 1e-12);
  EXPECT_NEAR(std::hypot(replay.x, replay.y), 0.0, 1e-12);
  EXPECT_NEAR(replay.turned, M_PI, 1e-12);
  ReplayWheels(10.0, 10.0, 0.1, 0.3, 2.0, &replay);
  EXPECT_NEAR(replay.x, -2.0, 1e-12);
  EXPECT_NEAR(replay.travelled, 2.0, 1e-12);
}

TEST(WheelReplay, UnequalWheelsFollowTheArcExactly) {
  WheelReplay replay;
  // v = 1 m/s, ω = 0.5 rad/s: a circle of radius 2 about (0, 2), in one step or in many.
  WheelReplay stepped;
  ReplayWheels(9.25, 10.75, 0.1, 0.3, M_PI, &replay);
  for (int k = 0; k < 100; ++k) ReplayWheels(9.25, 10.75, 0.1, 0.3, M_PI / 100, &stepped);
  EXPECT_NEAR(replay.x, 2.0 * std::sin(0.5 * M_PI), 1e-12);
  EXPECT_NEAR(replay.y, 2.0 - 2.0 * std::cos(0.5 * M_PI), 1e-12);
  EXPECT_NEAR(stepped.x, replay.x, 1e-12);
  EXPECT_NEAR(stepped.y, replay.y, 1e-12);
}

// The outline of a chassis seen from above, at pose (x, y, θ) of its axle midpoint: the convex
// hull of its collision mesh's vertices on the floor (monotone chain), counter-clockwise.
std::vector<std::array<double, 2>> Footprint(const RobotModel& model, double x, double y,
                                             double theta) {
  std::vector<std::array<double, 2>> points;
  const std::vector<float>& p = model.chassis_mesh.positions;
  for (size_t k = 0; k + 2 < p.size(); k += 3) points.push_back({p[k], p[k + 1]});
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  const auto turn = [](const std::array<double, 2>& o, const std::array<double, 2>& a,
                       const std::array<double, 2>& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<std::array<double, 2>> hull(2 * points.size());
  size_t n = 0;
  for (int pass = 0; pass < 2; ++pass) {
    const size_t start = n;
    for (size_t k = 0; k < points.size(); ++k) {
      const std::array<double, 2>& q = points[pass == 0 ? k : points.size() - 1 - k];
      while (n >= start + 2 && turn(hull[n - 2], hull[n - 1], q) <= 0) --n;
      hull[n++] = q;
    }
    --n;  // the last point is the first of the other chain
  }
  hull.resize(n);
  const double c = std::cos(theta), s = std::sin(theta);
  for (std::array<double, 2>& q : hull) q = {x + c * q[0] - s * q[1], y + s * q[0] + c * q[1]};
  return hull;
}

// How deep two convex outlines overlap [m]: the least overlap of their shadows on the normals
// of their edges (separating axes); zero or less when they are apart.
double Overlap(const std::vector<std::array<double, 2>>& a,
               const std::vector<std::array<double, 2>>& b) {
  double least = 1e9;
  for (const auto* outline : {&a, &b}) {
    for (size_t k = 0; k < outline->size(); ++k) {
      const std::array<double, 2>& p = (*outline)[k];
      const std::array<double, 2>& q = (*outline)[(k + 1) % outline->size()];
      const double length = std::hypot(q[0] - p[0], q[1] - p[1]);
      const double nx = (q[1] - p[1]) / length, ny = -(q[0] - p[0]) / length;
      double a_min = 1e9, a_max = -1e9, b_min = 1e9, b_max = -1e9;
      for (const std::array<double, 2>& v : a) {
        a_min = std::min(a_min, nx * v[0] + ny * v[1]);
        a_max = std::max(a_max, nx * v[0] + ny * v[1]);
      }
      for (const std::array<double, 2>& v : b) {
        b_min = std::min(b_min, nx * v[0] + ny * v[1]);
        b_max = std::max(b_max, nx * v[0] + ny * v[1]);
      }
      least = std::min(least, std::min(a_max, b_max) - std::max(a_min, b_min));
    }
  }
  return least;
}

TEST(Footprints, OverlapIsTheDepthOfTheShallowestWayOut) {
  const RobotModel model = LoadRobotModel(FORMATION_SOURCE_DIR "/models/diffbot.yaml");
  // The diffbot's chassis reaches 0.17 m ahead of its axle and 0.29 m behind, 0.12 m aside.
  EXPECT_NEAR(Overlap(Footprint(model, 0, 0, 0), Footprint(model, 0.30, 0, M_PI)), 0.04, 1e-6);
  EXPECT_NEAR(Overlap(Footprint(model, 0, 0, 0), Footprint(model, 0.40, 0, M_PI)), -0.06, 1e-6);
  EXPECT_NEAR(Overlap(Footprint(model, 0, 0, 0), Footprint(model, 0, 0.20, 0)), 0.04, 1e-6);
}

TEST_P(PhysicsEngine, RobotsDrivenAtEachOtherDoNotPassThrough) {
  const RobotModel model = LoadRobotModel(FORMATION_SOURCE_DIR "/models/diffbot.yaml");
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(
      TwoRobots("{x: 2, y: 0, v: 1, theta: 3.141592653589793}", "{x: 0, y: 0, v: 1, theta: 0}"));
  RigidBodyPlant& plant = *plant_owned;
  Commands commands;
  commands.v_cmd = {1.0, 1.0};
  commands.theta_cmd = {0.0, M_PI};
  double deepest = -1.0;
  for (long k = 0; k < 3000 && plant.fault().empty(); ++k) {
    plant.Advance(commands, static_cast<double>(k) * 0.001, 0.001);
    const RobotStates& at = plant.states();
    deepest = std::max(deepest, Overlap(Footprint(model, at.x[0], at.y[0], at.theta[0]),
                                        Footprint(model, at.x[1], at.y[1], at.theta[1])));
  }
  // Pushing nose to nose with all their torque, the two may twist and slide past each other
  // (an engine that breaks the symmetry does), but their chassis go no deeper into each other
  // than a soft contact does: a centimetre, where passing through is tens.
  EXPECT_LT(deepest, 0.01) << "the chassis overlapped by " << deepest << " m";
  EXPECT_NE(plant.ReportJson().find("\"collisions\": {\"count\": 1"), std::string::npos)
      << plant.ReportJson();
}

// Robots in different worlds must not be able to touch: their footprints are apart.
void ExpectWorldsApart(const RigidBodyPlant& plant, const std::vector<double>& footprint,
                       double t) {
  const RobotStates& states = plant.states();
  for (size_t i = 0; i < footprint.size(); ++i) {
    for (size_t j = i + 1; j < footprint.size(); ++j) {
      if (plant.robot_worlds()[i] == plant.robot_worlds()[j]) continue;
      ASSERT_GT(std::hypot(states.x[i] - states.x[j], states.y[i] - states.y[j]),
                footprint[i] + footprint[j])
          << "robots " << i << " and " << j << " in worlds " << plant.robot_worlds()[i] << " and "
          << plant.robot_worlds()[j] << " at t = " << t;
    }
  }
}

TEST_P(PhysicsEngine, RobotsDrivenTogetherShareAWorldAndDrivenApartSplitWithTheContactRecorded) {
  const Scene scene =
      TwoRobots("{x: 3, y: 0, v: 0, theta: 3.141592653589793}", "{x: 0, y: 0, v: 0, theta: 0}");
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(scene, 2);
  RigidBodyPlant& plant = *plant_owned;  // two robots are one world by default
  const double footprint = LoadRobotModel(scene.robots[0].model).footprint_radius();
  ASSERT_NE(plant.robot_worlds()[0], plant.robot_worlds()[1]) << "3 m apart at rest";
  Commands commands;
  commands.theta_cmd = {0.0, M_PI};
  bool shared = false, split_again = false;
  for (long k = 0; k < 8000 && plant.fault().empty(); ++k) {
    const double t = static_cast<double>(k) * 0.001;
    // Towards each other for 3 s (they meet after about 1.5 s and push), then back apart.
    const double v = t < 3.0 ? 1.0 : -1.0;
    commands.v_cmd = {v, v};
    plant.Advance(commands, t, 0.001);
    ExpectWorldsApart(plant, {footprint, footprint}, t + 0.001);
    if (HasFailure()) return;
    const bool together = plant.robot_worlds()[0] == plant.robot_worlds()[1];
    shared |= together;
    split_again |= shared && !together;
  }
  ASSERT_TRUE(plant.fault().empty()) << plant.fault();
  EXPECT_TRUE(shared);
  EXPECT_TRUE(split_again);
  EXPECT_GT(plant.states().x[1] - plant.states().x[0], 2.0);
  const std::string report = plant.ReportJson();
  EXPECT_NE(report.find("\"collisions\": {\"count\": 1"), std::string::npos) << report;
  EXPECT_NE(report.find("\"worlds\": 2, \"world_moves\": 2"), std::string::npos) << report;
}

// Rows of robots each heading for the mirror image of its start across the leader's line, so
// that every row's robots meet in the middle: many robots crowd, collide and part again. They
// start driving at 0.5 m/s straight for the line: from rest, the law's heading commands swing
// for a second or more (the low-speed regime), and when the rows meet would be luck.
std::string CrossingRowsYaml(int followers, double duration) {
  std::string yaml = "name: crossing\ntime: {duration: " + std::to_string(duration) +
                     ", dt: 0.01, log_every: 0.01}\ncontroller: {v_max: 0.6}\n"
                     "leader: {name: leader, start: {x: 0, y: 0, v: 0, theta: 0},"
                     " path: {x: \"0.1*t\", y: \"0\"}}\nfollowers:\n";
  for (int i = 0; i < followers; ++i) {
    const double side = 1.0 * (i % 10 - 4.5), back = 1.0 + 1.0 * (i / 10);
    yaml += "  - {name: f" + std::to_string(i) +
            ", distance: " + std::to_string(std::hypot(back, side)) +
            ", angle: " + std::to_string(std::atan2(side, back)) +
            ", start: {x: " + std::to_string(-back) + ", y: " + std::to_string(side) +
            ", v: 0.5, theta: " + std::to_string(side > 0 ? -M_PI / 2 : M_PI / 2) + "}}\n";
  }
  return yaml;
}

// Checks at every logged instant that robots in different worlds are apart.
class WorldsApartCheck final : public TrajectorySink {
 public:
  WorldsApartCheck(const RigidBodyPlant& plant, std::vector<double> footprint)
      : plant_(plant), footprint_(std::move(footprint)) {}
  bool Record(double t, const RobotStates& /*states*/, const ControlOutput& /*control*/) override {
    ExpectWorldsApart(plant_, footprint_, t);
    ++checks_;
    return !::testing::Test::HasFailure();
  }
  std::string error() const override { return "robots in different worlds touch"; }
  long checks() const { return checks_; }

 private:
  const RigidBodyPlant& plant_;
  std::vector<double> footprint_;
  long checks_ = 0;
};

TEST_P(PhysicsEngine, ACrowdInManyWorldsCollidesAsInOneWorld) {
  const Scene scene = ParseScene(CrossingRowsYaml(39, 4.0), "crossing.yaml");
  const FormationController controller(scene);
  const double footprint = LoadRobotModel(scene.robots[0].model).footprint_radius();
  std::vector<long> collisions, robots_hit;
  std::vector<double> first;
  for (const int worlds : {1, 0}) {
    const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(scene, worlds);
    RigidBodyPlant& plant = *plant_owned;
    WorldsApartCheck check(plant, std::vector<double>(40, footprint));
    RunOptions options;
    options.sink = &check;
    const RunSummary summary = Simulate(scene, controller, plant, options);
    ASSERT_EQ(summary.status, RunStatus::kOk) << summary.message;
    EXPECT_EQ(check.checks(), 401);
    long count = 0, hit = 0;
    double earliest = 1e9;
    for (const PlantRobotFacts& robot : plant.RobotFacts()) {
      count += robot.collisions;
      hit += robot.collisions > 0;
      if (robot.collisions > 0) earliest = std::min(earliest, robot.first_collision_time);
    }
    collisions.push_back(count);
    robots_hit.push_back(hit);
    first.push_back(earliest);
    if (worlds == 0) {
      EXPECT_NE(plant.ReportJson().find("\"worlds\": 5"), std::string::npos);
      EXPECT_EQ(plant.ReportJson().find("\"world_moves\": 0,"), std::string::npos);
    }
  }
  // Contacts make a crowd chaotic: bit-level differences (the order of contacts in a world)
  // grow, so how often robots bump again differs between the two (102 and 76 collisions when
  // this was written, 28 and 27 robots hit, both first at 0.57 s). Which robots were hit and
  // the first contact do not.
  std::cerr << "collisions " << collisions[0] << " " << collisions[1] << ", robots hit "
            << robots_hit[0] << " " << robots_hit[1] << ", first " << first[0] << " " << first[1]
            << "\n";
  EXPECT_GT(collisions[0], 20);
  EXPECT_GT(collisions[1], 20);
  EXPECT_NEAR(static_cast<double>(robots_hit[1]), static_cast<double>(robots_hit[0]), 4.0);
  EXPECT_NEAR(first[1], first[0], 0.01);
}

// `scene` under `engine` on each of `thread_counts` (the first is the reference): its logs and
// summary the same bytes on every count. Returns the reference's summary.json, whose
// trajectory must hold more than `min_trajectory` bytes.
std::string ExpectTheSameBytesOnEveryThreadCount(const std::string& engine, const Scene& scene,
                                                 const std::string& name,
                                                 std::initializer_list<int> thread_counts,
                                                 size_t min_trajectory) {
  std::string trajectory, tracker, summary;
  for (const int threads : thread_counts) {
    const fs::path dir = FreshTempDirectory(engine + "_" + name + "_" + std::to_string(threads));
    RunRequest request;
    request.scene = &scene;
    request.backend = engine;
    request.out_dir = dir.string();
    request.threads = threads;
    const RunResult result = RunScene(request);
    EXPECT_EQ(result.summary.status, RunStatus::kOk) << result.summary.message;
    if (result.summary.status != RunStatus::kOk) return "";
    if (trajectory.empty()) {
      trajectory = ReadFile(dir / "trajectory.csv");
      tracker = ReadFile(dir / "tracker.csv");
      summary = ReadFile(dir / "summary.json");
      EXPECT_GT(trajectory.size(), min_trajectory);
      continue;
    }
    EXPECT_TRUE(ReadFile(dir / "trajectory.csv") == trajectory) << threads << " threads";
    EXPECT_TRUE(ReadFile(dir / "tracker.csv") == tracker) << threads << " threads";
    EXPECT_EQ(ReadFile(dir / "summary.json"), summary) << threads << " threads";
  }
  return summary;
}

TEST_P(PhysicsEngine, ACollidingCrowdOf200GivesTheSameBytesOnAnyNumberOfThreads) {
  const Scene scene = ParseScene(CrossingRowsYaml(199, 2.0), "crossing.yaml");
  const std::string summary =
      ExpectTheSameBytesOnEveryThreadCount(GetParam(), scene, "crowd_threads", {1, 2, 4}, 1000000u);
  // The crowd collides, and robots change worlds as they meet and part.
  EXPECT_EQ(summary.find("\"collisions\": {\"count\": 0"), std::string::npos);
  EXPECT_NE(summary.find("\"worlds\": 25"), std::string::npos);
  EXPECT_EQ(summary.find("\"world_moves\": 0,"), std::string::npos);
}

// Everything a large physics run can combine draws on state the worlds must not share: each
// robot's sensor noise and link losses, a moving slot, obstacles that every world holds a copy
// of. Robots hit the obstacles and change worlds on the way. (Whether they also hit one another
// is chaos here: the noise changes how they spin near V = 0; the crowd of 200 above collides.)
TEST_P(PhysicsEngine, ACrowdThatSensesTalksAndHitsObstaclesGivesTheSameBytesOnAnyNumberOfThreads) {
  std::string yaml = CrossingRowsYaml(47, 3.0);
  yaml +=
      "  - {name: mover, distance: \"1 + 0.5*t\", angle: \"0.3*t\","
      " start: {x: 0, y: -2, v: 0.3, theta: 0}}\n"
      "sensing: {position: 0.01, heading: 0.005, speed: 0.02, heading_rate: 0.01, seed: 3}\n"
      "communication: {period: 0.02, delay: 0.04, loss: 0.1, seed: 2}\n"
      "world:\n  obstacles:\n"
      "    - cylinder: {center: [-3.0, 0.0], radius: 0.15, height: 0.5}\n"
      "    - box: {center: [-1.0, 0.0], size: [0.2, 0.2, 0.4], yaw: 0.4}\n";
  const Scene scene = ParseScene(yaml, "crossing.yaml");
  const std::string summary = ExpectTheSameBytesOnEveryThreadCount(
      GetParam(), scene, "crowd_perceiving", {1, 2, 3}, 100000u);
  EXPECT_EQ(summary.find("\"obstacle_collisions\": {\"count\": 0"), std::string::npos);
  EXPECT_NE(summary.find("\"worlds\": 6"), std::string::npos);
  EXPECT_EQ(summary.find("\"world_moves\": 0,"), std::string::npos);
}

TEST_P(PhysicsEngine, OverlappingStartsAreRefused) {
  try {
    MakePlant(TwoRobots("{x: 0.3, y: 0, v: 0, theta: 0}"));
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("would overlap under --backend " + GetParam()),
              std::string::npos)
        << error.what();
  }
}

TEST_P(PhysicsEngine, HeadingIsUnwrappedAndRateIsTheChassisYawRate) {
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(TwoRobots());
  RigidBodyPlant& plant = *plant_owned;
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

std::string RunToCsv(const std::string& engine, const Scene& scene, const std::string& path) {
  const FormationController controller(scene);
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(engine, scene);
  RigidBodyPlant& plant = *plant_owned;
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

TEST_P(PhysicsEngine, SameSceneTwiceGivesByteIdenticalCsv) {
  Scene scene =
      LoadSceneFile(std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square_limited.yaml");
  TimeConfig time = scene.time;
  time.duration = 3.0;
  OverrideTime(time, "test", &scene);
  const std::string first =
      RunToCsv(GetParam(), scene, ::testing::TempDir() + GetParam() + "_first.csv");
  EXPECT_GT(first.size(), 10000u);
  EXPECT_EQ(first, RunToCsv(GetParam(), scene, ::testing::TempDir() + GetParam() + "_second.csv"));
}

TEST_P(PhysicsEngine, AWarningThatHoldsForManyRobotsIsOneLineNamingTheWorst) {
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
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(scene);
  RigidBodyPlant& plant = *plant_owned;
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

// Where each follower ends relative to the robot it follows, in that robot's direction of
// travel (its heading, turned round when it drives backwards): (ahead?, left?).
std::vector<std::pair<bool, bool>> Sides(const Scene& scene, const RobotStates& states) {
  std::vector<std::pair<bool, bool>> sides;
  for (size_t i = 1; i < scene.robots.size(); ++i) {
    const int l = scene.robots[i].follows_index;
    const double travel = states.theta[l] + (states.v[l] < 0.0 ? M_PI : 0.0);
    const double dx = states.x[i] - states.x[l], dy = states.y[i] - states.y[l];
    sides.push_back({std::cos(travel) * dx + std::sin(travel) * dy > 0.0,
                     std::cos(travel) * dy - std::sin(travel) * dx > 0.0});
  }
  return sides;
}

TEST_P(PhysicsEngine, LimitedPaperSceneWithHysteresisConvergesOnTheIdealRunsSides) {
  // The shipped scene with low_speed: hysteresis and ε = 0.5 m/s. (At ε = 0.05 this start
  // turns the leader's braking into reversing under physics and the square forms mirrored:
  // the law's low-speed heading gain 1/(λθ ε) is beyond what the body can follow;
  // docs/controller.md.)
  std::ifstream file(std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square_limited.yaml");
  std::stringstream text;
  text << file.rdbuf();
  std::string yaml = text.str();
  const auto replace = [&yaml](const std::string& from, const std::string& to) {
    const size_t at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
  };
  replace("  v_min: 0.05\n", "  v_min: 0.5\n  low_speed: hysteresis\n");
  replace("duration: 60.0", "duration: 30.0");
  const Scene scene = ParseScene(yaml, "paper_square_limited_hysteresis.yaml");
  const FormationController controller(scene);
  const std::unique_ptr<RigidBodyPlant> bullet_owned = MakePlant(scene);
  RigidBodyPlant& bullet = *bullet_owned;
  IdealPlant ideal(scene);
  for (Plant* plant : {static_cast<Plant*>(&bullet), static_cast<Plant*>(&ideal)}) {
    const RunSummary summary = Simulate(scene, controller, *plant, RunOptions{});
    ASSERT_EQ(summary.status, RunStatus::kOk) << plant->backend() << ": " << summary.message;
    for (const RobotMetrics& robot : summary.robots) {
      EXPECT_LT(robot.final_error, 0.05) << plant->backend() << " " << robot.name;
    }
  }
  // Not the mirrored square: every follower on the same side of the robot it follows.
  EXPECT_EQ(Sides(scene, bullet.states()), Sides(scene, ideal.states()));
}

// A robot held at Vc = 0, θc = 0 under constant disturbances w_v = `w` [m/s²], w_θ = 0.5 rad/s
// applied where `where` says; its (V, θ) after 2 s.
std::pair<double, double> HeldUnderDisturbance(const std::string& engine, const std::string& where,
                                               double w) {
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
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(engine, scene);
  RigidBodyPlant& plant = *plant_owned;
  const double duration = w > 10 ? 0.2 : 2.0;
  for (long k = 0; k < std::lround(duration / 0.001); ++k) {
    plant.Advance(Hold(0.0, 0.0), static_cast<double>(k) * 0.001, 0.001);
  }
  return {plant.states().v[0], plant.states().theta[0]};
}

TEST_P(PhysicsEngine, DisturbanceInTheModelMovesTheBodyAsTheLagModelSays) {
  // Steady state of V̇ = λv(0 − V) + w_v and θ̇ = λθ(0 − θ) + w_θ with λ = 10: w/10.
  const auto [v, theta] = HeldUnderDisturbance(GetParam(), "model", 0.5);
  EXPECT_NEAR(v, 0.05, 0.005);
  EXPECT_NEAR(theta, 0.05, 0.005);
}

TEST_P(PhysicsEngine, DisturbanceAsAForceIsRejectedByTheWheelServosWithinTheirTorque) {
  const auto [v, theta] = HeldUnderDisturbance(GetParam(), "force", 0.5);
  EXPECT_LT(std::abs(v), 0.005);
  EXPECT_LT(std::abs(theta), 0.005);
  // Both: the model's share moves it as above, the force's share is rejected.
  const auto [v_both, theta_both] = HeldUnderDisturbance(GetParam(), "both", 0.5);
  EXPECT_NEAR(v_both, 0.05, 0.005);
  EXPECT_NEAR(theta_both, 0.05, 0.005);
}

TEST_P(PhysicsEngine, DisturbanceForceBeyondTractionPushesTheBody) {
  // 200 m/s² on a ~10 kg robot: 2 kN against ~100 N of traction.
  const auto [v, theta] = HeldUnderDisturbance(GetParam(), "force", 200.0);
  EXPECT_GT(v, 5.0);
  (void)theta;
}

// A run of `scene` on `engine` that must end in a fault: its summary, and the log it kept.
std::pair<RunSummary, std::string> FaultyRun(const std::string& engine, const std::string& yaml,
                                             const std::string& name) {
  const Scene scene = ParseScene(yaml, name);
  const FormationController controller(scene);
  const std::unique_ptr<RigidBodyPlant> plant_owned = MakePlant(engine, scene);
  RigidBodyPlant& plant = *plant_owned;
  const std::string path = ::testing::TempDir() + engine + "_" + name + ".csv";
  TrajectoryCsvWriter log(scene, path);
  RunOptions options;
  options.sink = &log;
  const RunSummary summary = Simulate(scene, controller, plant, options);
  EXPECT_TRUE(log.Close());
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return {summary, text.str()};
}

// The time of the last row of a trajectory.csv text.
double LastLoggedTime(const std::string& csv) {
  const size_t last_row = csv.rfind('\n', csv.size() - 2);
  return std::stod(csv.substr(last_row + 1));
}

// A run that ended in a fault: status unstable, `fragment` in its message, and its log kept up
// to the last finite state.
void ExpectFaultWithLogKept(const RunSummary& summary, const std::string& csv,
                            const std::string& fragment) {
  ASSERT_EQ(summary.status, RunStatus::kUnstable) << summary.message;
  EXPECT_NE(summary.message.find(fragment), std::string::npos) << summary.message;
  EXPECT_NEAR(LastLoggedTime(csv), summary.simulated_time, 0.011);
}

// The follower starts at 3 m/s facing 86° away from its slot: the hard turn at speed rolls the
// tippy robot over on every engine. (Started straight ahead, it rolled on Bullet and ODE and
// tilted to 7° on MuJoCo: the catching up alone is too near the edge to be the engines' test.)
TEST_P(PhysicsEngine, ARobotThatRollsOverEndsTheRunAsUnstableAndKeepsTheLog) {
  const std::string model = std::string(FORMATION_SOURCE_DIR) + "/tests/physics/models/tippy.yaml";
  const auto [summary, csv] = FaultyRun(GetParam(), R"yaml(
name: tipping
time: {duration: 5.0, dt: 0.001, log_every: 0.01}
model: ")yaml" + model + R"yaml("
leader: {name: a, start: {x: 0, y: 0, v: 3, theta: 0}, path: {x: "3*t", y: "-3*cos(t)"}}
followers:
  - {name: b, distance: 1, angle: 0, start: {x: -3, y: 0, v: 3, theta: 1.5}}
)yaml",
                                        "tipping");
  ExpectFaultWithLogKept(summary, csv, "the chassis flipped (tilt");
  EXPECT_NE(summary.plant_report.find("\"max_tilt_deg\": 6"), std::string::npos)
      << summary.plant_report;
  bool warned = false;
  for (const std::string& warning : summary.warnings) {
    warned |= warning.find("(model tippy): its chassis tilted up to 6") != std::string::npos &&
              warning.find(": it rolled over") != std::string::npos;
  }
  EXPECT_TRUE(warned) << ::testing::PrintToString(summary.warnings);
  EXPECT_LT(summary.simulated_time, 5.0);
}

// Bullet only: at 30 m/s a chassis goes 3 cm into the other in one physics step, and Bullet's
// penetration recovery throws it up; ODE's box contacts push the two apart along the floor
// (the run ends ok). What an engine makes of an impact at 9 times the top speed is the
// engine's; the airborne fault itself is the shared code's (physics/rigid_plant.cc).
TEST(BulletPlant, ARobotThrownOffTheGroundEndsTheRunAsUnstableAndKeepsTheLog) {
  // Launched at 30 m/s (far beyond its top speed) into a parked robot 1 m ahead.
  const auto [summary, csv] = FaultyRun("bullet", R"yaml(
name: crash
time: {duration: 2.0, dt: 0.001, log_every: 0.01}
leader: {name: a, start: {x: 0, y: 0, v: 0, theta: 0}, path: {x: "0", y: "0"}}
followers:
  - {name: b, distance: 1, angle: 0, start: {x: -1.0, y: 0.05, v: 30, theta: 0}}
)yaml",
                                        "crash");
  ExpectFaultWithLogKept(summary, csv, "(bullet): the chassis left the ground (");
  EXPECT_LT(summary.simulated_time, 0.2);
}

TEST_P(PhysicsEngine, ABodyStateThatGoesNonFiniteEndsTheRunAsUnstableAndKeepsTheLog) {
  // 1e308 m/s² as a force on a 9 kg chassis overflows to infinity at t = 0.5 s.
  const auto [summary, csv] = FaultyRun(GetParam(), R"yaml(
name: overflow
time: {duration: 2.0, dt: 0.001, log_every: 0.01}
physics: {disturbance: force}
leader: {name: a, start: {x: 0, y: 0}, path: {x: "t", y: "0"},
         disturbance: {v: "t < 0.5 ? 0 : 1e308"}}
followers:
  - {name: b, distance: 1, angle: 0, start: {x: -1, y: 0}}
)yaml",
                                        "overflow");
  ExpectFaultWithLogKept(summary, csv,
                         "robot a (" + GetParam() + "): the body state went non-finite");
  EXPECT_NEAR(summary.simulated_time, 0.5, 0.002);
}

}  // namespace
}  // namespace formation
