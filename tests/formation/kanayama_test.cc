// The kanayama law against cases computed by hand, and mixed laws in one formation.

#include "laws/kanayama.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "formation/formation_controller.h"
#include "run/run_scene.h"
#include "scene/scene_loader.h"
#include "test_scenes.h"

namespace formation {
namespace {

constexpr double kPi = 3.14159265358979323846;

TrackingTarget Target(double x, double y, double vx, double vy, double ax, double ay) {
  TrackingTarget target;
  target.x = x, target.y = y, target.vx = vx, target.vy = vy, target.ax = ax, target.ay = ay;
  return target;
}

TEST(Kanayama, StraightLineWithACrossTrackError) {
  // p_d = (t, 0) at t = 0; the robot 0.1 m to its left, heading along it: e_x = 0,
  // e_y = −0.1, e_θ = 0, so V = v_r = 1 and ω = v_r k_y e_y = −0.4.
  const KanayamaCommand command =
      KanayamaStep(0.0, 0.1, 0.0, Target(0, 0, 1, 0, 0, 0), DefaultKanayamaGains(), 0.0);
  EXPECT_DOUBLE_EQ(command.v_cmd, 1.0);
  EXPECT_DOUBLE_EQ(command.theta_cmd, -0.4 / 10.0);
  EXPECT_DOUBLE_EQ(command.theta_r, 0.0);
}

TEST(Kanayama, AlongTrackErrorAndHeadingError) {
  // The target 0.5 m ahead along the robot's heading θ = 0.2, moving at 2 m/s along
  // θ_r = 0.2 + 0.3: e_x = 0.5, e_y = 0, e_θ = 0.3.
  const double theta = 0.2, theta_r = 0.5;
  const TrackingTarget target = Target(0.5 * std::cos(theta), 0.5 * std::sin(theta),
                                       2 * std::cos(theta_r), 2 * std::sin(theta_r), 0, 0);
  const KanayamaCommand command = KanayamaStep(0.0, 0.0, theta, target, DefaultKanayamaGains(), 0.0);
  EXPECT_NEAR(command.v_cmd, 2.0 * std::cos(0.3) + 2.0 * 0.5, 1e-12);
  EXPECT_NEAR(command.theta_cmd, theta + 2.0 * (4.0 * std::sin(0.3)) / 10.0, 1e-12);
  EXPECT_NEAR(command.theta_r, theta_r, 1e-12);
}

TEST(Kanayama, CircleFeedsForwardItsTurnRate) {
  // A target on a circle of radius 2 at 1 m/s, at (2, 0) heading +y: p̈_d = (−0.5, 0) and
  // ω_r = (ẋ ÿ − ẏ ẍ)/v_r² = 0.5 rad/s. A robot on it turns at exactly that.
  KanayamaGains gains = DefaultKanayamaGains();
  gains.lambda_theta = 4.0;
  const KanayamaCommand command =
      KanayamaStep(2.0, 0.0, kPi / 2, Target(2, 0, 0, 1, -0.5, 0), gains, 0.0);
  EXPECT_NEAR(command.v_cmd, 1.0, 1e-12);
  EXPECT_NEAR(command.theta_cmd, kPi / 2 + 0.5 / 4.0, 1e-12);
}

TEST(Kanayama, BelowVMinTheReferenceHeadingIsHeld) {
  // |ṗ_d| = 0.01 < v_min = 0.05: θ_r is the kept 0.3 and ω_r = 0 whatever p̈_d says.
  const KanayamaCommand command =
      KanayamaStep(0.0, 0.0, 0.0, Target(0, 0, 0.01, 0, 0, 7), DefaultKanayamaGains(), 0.3);
  EXPECT_DOUBLE_EQ(command.theta_r, 0.3);
  EXPECT_NEAR(command.v_cmd, 0.01 * std::cos(0.3), 1e-15);
  EXPECT_NEAR(command.theta_cmd, 0.01 * 4.0 * std::sin(0.3) / 10.0, 1e-15);
  // At v_min it takes the target's heading.
  const KanayamaCommand moving =
      KanayamaStep(0.0, 0.0, 0.0, Target(0, 0, 0, 0.05, 0, 0), DefaultKanayamaGains(), 0.3);
  EXPECT_NEAR(moving.theta_r, kPi / 2, 1e-15);
}

TEST(Kanayama, HeadingErrorWrapsAcrossPi) {
  // θ_r just below π and θ just above −π point almost the same way: e_θ = −0.002, not
  // 2π − 0.002.
  const double theta = -kPi + 0.001;
  const TrackingTarget target = Target(0, 0, std::cos(kPi - 0.001), std::sin(kPi - 0.001), 0, 0);
  const KanayamaCommand command = KanayamaStep(0.0, 0.0, theta, target, DefaultKanayamaGains(), 0.0);
  EXPECT_NEAR(command.v_cmd, std::cos(0.002), 1e-12);
  EXPECT_NEAR(command.theta_cmd - theta, 4.0 * std::sin(-0.002) / 10.0, 1e-12);
  // And a heading that went round twice is the same heading.
  const KanayamaCommand wound =
      KanayamaStep(0.0, 0.0, theta + 4 * kPi, target, DefaultKanayamaGains(), 0.0);
  EXPECT_NEAR(wound.theta_cmd - (theta + 4 * kPi), 4.0 * std::sin(-0.002) / 10.0, 1e-9);
}

TEST(Kanayama, LimitsAreTheSlidingModeLaws) {
  KanayamaGains gains = DefaultKanayamaGains();
  gains.v_max = 0.5;
  gains.omega_max = 1.0;
  // Far ahead: V = 1 + 2·10 clamps to 0.5; far to the left: ω clamps to 1.0 (θc − θ = 0.1).
  const KanayamaCommand ahead =
      KanayamaStep(0.0, 0.0, 0.0, Target(10, 0, 1, 0, 0, 0), gains, 0.0);
  EXPECT_DOUBLE_EQ(ahead.v_cmd, 0.5);
  const KanayamaCommand left = KanayamaStep(0.0, 0.0, 0.0, Target(0, 10, 1, 0, 0, 0), gains, 0.0);
  EXPECT_DOUBLE_EQ(left.theta_cmd, 0.1);
  // Behind, under direction: forward: V ≥ 0.
  gains.forward_only = true;
  const KanayamaCommand behind =
      KanayamaStep(0.0, 0.0, 0.0, Target(-10, 0, 1, 0, 0, 0), gains, 0.0);
  EXPECT_DOUBLE_EQ(behind.v_cmd, 0.0);
}

std::string MixedYaml(const std::string& f1_controller) {
  return R"yaml(
name: mixed
time: {duration: 20, dt: 0.001, log_every: 0.01}
leader:
  name: leader
  start: {x: 0, y: 0, v: 0.5, theta: 0.3}
  path: {x: "2*sin(t/4)", y: "t/4"}
followers:
  - {name: f1, distance: 1, angle: 0.5, start: {x: -1, y: 0.3, v: 0, theta: 0}, )yaml" +
         f1_controller + R"yaml(}
  - {name: f2, distance: 1, angle: -0.5, start: {x: -0.5, y: -1, v: 0, theta: 0.2}}
  - {name: f3, follows: f1, distance: 1, angle: 0, start: {x: -2, y: 0.3, v: 0, theta: 0}}
)yaml";
}

TEST(Kanayama, MixedLawsEachRobotRunsItsOwn) {
  const Scene mixed = ParseScene(MixedYaml("controller: {law: kanayama, k_x: 3}"), "mixed.yaml");
  EXPECT_EQ(mixed.robots[1].controller.law, "kanayama");
  EXPECT_EQ(mixed.robots[1].controller.params(), (std::vector<double>{3.0, 4.0, 4.0}));
  const Scene plain = ParseScene(MixedYaml("controller: {}"), "plain.yaml");
  const FormationController controller(mixed);
  EXPECT_EQ(controller.law_name(0), "sliding_mode");
  EXPECT_EQ(controller.law_name(1), "kanayama");
  EXPECT_EQ(controller.law_name(2), "sliding_mode");
  RunRequest request;
  request.keep_logs_in_memory = true;
  request.scene = &mixed;
  const RunResult mixed_run = RunScene(request);
  request.scene = &plain;
  const RunResult plain_run = RunScene(request);
  ASSERT_EQ(mixed_run.summary.status, RunStatus::kOk) << mixed_run.summary.message;
  ASSERT_EQ(plain_run.summary.status, RunStatus::kOk);
  // f2 follows the leader, which runs the same law in both: its run is the same to the bit.
  // f1 runs another law, so it and f3 (which follows it) move otherwise, and all stay near
  // their slots: kanayama, which does not know the speed lag, within centimetres on this
  // curve (its robots' rms error is 0.04-0.11 m here), the sliding-mode law within 5 mm.
  EXPECT_EQ(mixed_run.summary.robots[2].final_error, plain_run.summary.robots[2].final_error);
  EXPECT_NE(mixed_run.summary.robots[1].final_error, plain_run.summary.robots[1].final_error);
  for (const RobotMetrics& robot : mixed_run.summary.robots) {
    EXPECT_LT(robot.rms_error_last_quarter, robot.name == "f1" || robot.name == "f3" ? 0.2 : 0.005)
        << robot.name;
  }
}

TEST(Kanayama, ResolvedSceneKeepsTheLawAndItsKeys) {
  const Scene mixed = ParseScene(MixedYaml("controller: {law: kanayama, k_theta: 2.5}"), "m.yaml");
  const std::string resolved = ResolvedSceneYaml(mixed);
  EXPECT_NE(resolved.find("law: kanayama"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("k_theta: 2.5"), std::string::npos) << resolved;
  const Scene again = ParseScene(resolved, "resolved.yaml");
  EXPECT_EQ(again.robots[1].controller.law, "kanayama");
  EXPECT_EQ(again.robots[1].controller.params(), mixed.robots[1].controller.params());
  // The same text after the first line, which names the source.
  const std::string again_text = ResolvedSceneYaml(again);
  EXPECT_EQ(again_text.substr(again_text.find('\n')), resolved.substr(resolved.find('\n')));
}

std::string LoadError(const std::string& yaml) {
  try {
    ParseScene(yaml, "bad.yaml");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no error)";
}

TEST(Kanayama, KeysOfAnotherLawAreErrorsNamingTheLaw) {
  // A sliding-mode gain on a kanayama robot.
  EXPECT_NE(LoadError(MixedYaml("controller: {law: kanayama, lambda: 3}"))
                .find("followers[0].controller.lambda: is a key of law sliding_mode, not of "
                      "law kanayama"),
            std::string::npos)
      << LoadError(MixedYaml("controller: {law: kanayama, lambda: 3}"));
  // A kanayama gain on a sliding-mode robot.
  EXPECT_NE(LoadError(MixedYaml("controller: {k_x: 3}"))
                .find("controller.k_x: is a key of law kanayama, not of law sliding_mode"),
            std::string::npos);
  // Bounds, unknown laws and typos.
  EXPECT_NE(LoadError(MixedYaml("controller: {law: kanayama, k_y: 0}"))
                .find("k_y: = 0. Violated constraint: k_y in (0, 1e6] 1/m²"),
            std::string::npos)
      << LoadError(MixedYaml("controller: {law: kanayama, k_y: 0}"));
  EXPECT_NE(LoadError(MixedYaml("controller: {law: pid}"))
                .find("bad.yaml:9:"),
            std::string::npos);
  EXPECT_NE(LoadError(MixedYaml("controller: {law: pid}"))
                .find("controller.law: = \"pid\": unknown law; available: sliding_mode, kanayama"),
            std::string::npos)
      << LoadError(MixedYaml("controller: {law: pid}"));
  EXPECT_NE(LoadError(MixedYaml("controller: {law: kanayama, kx: 1}")).find("did you mean 'k_x'"),
            std::string::npos);
}

TEST(Kanayama, ATopLevelLawAppliesToEveryRobotAndARobotMaySwitchBack) {
  const std::string yaml =
      "controller: {law: kanayama, k_x: 1.5, v_max: 2}\n" +
      MixedYaml("controller: {law: sliding_mode, k: 3}").substr(1);
  const Scene scene = ParseScene(yaml, "top.yaml");
  EXPECT_EQ(scene.robots[0].controller.law, "kanayama");
  EXPECT_EQ(scene.robots[0].controller.params()[0], 1.5);
  EXPECT_EQ(scene.robots[1].controller.law, "sliding_mode");
  EXPECT_EQ(scene.robots[1].controller.param("k"), 3.0);
  EXPECT_EQ(scene.robots[1].controller.v_max, 2.0);  // the shared keys are inherited
  EXPECT_EQ(scene.robots[1].controller.params().size(), 5u);  // the paper's law's own keys
}

TEST(Kanayama, ALawsKeysMayBeGivenUnderItsNameWhicheverLawIsChosen) {
  // Scene-wide: the paper's law with its gains, and kanayama's gains for the robots that run
  // it; f1 switches to kanayama and inherits them; its own block sets one more.
  const std::string yaml =
      "controller: {lambda: 3, kanayama: {k_x: 1.5, k_y: 2}}\n" +
      MixedYaml("controller: {law: kanayama, k_theta: 7, sliding_mode: {k: 9}}").substr(1);
  const Scene scene = ParseScene(yaml, "namespaced.yaml");
  EXPECT_EQ(scene.robots[0].controller.law, "sliding_mode");
  EXPECT_EQ(scene.robots[0].controller.param("lambda"), 3.0);
  EXPECT_EQ(scene.robots[1].controller.law, "kanayama");
  EXPECT_EQ(scene.robots[1].controller.params(), (std::vector<double>{1.5, 2.0, 7.0}));
  // Kept for the paper's law, unused here.
  EXPECT_EQ(scene.robots[1].controller.param("k", "sliding_mode"), 9.0);
  // The message for a flat key of another law says how to give it.
  EXPECT_NE(LoadError(MixedYaml("controller: {law: kanayama, k: 3}"))
                .find("write it as followers[0].controller.sliding_mode.k"),
            std::string::npos)
      << LoadError(MixedYaml("controller: {law: kanayama, k: 3}"));
  EXPECT_NE(LoadError(MixedYaml("controller: {kanayama: {k: 3}}"))
                .find("followers[0].controller.kanayama.k: unknown key"),
            std::string::npos)
      << LoadError(MixedYaml("controller: {kanayama: {k: 3}}"));
}

}  // namespace
}  // namespace formation
