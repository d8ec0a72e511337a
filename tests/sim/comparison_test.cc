#include "sim/comparison.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scene/scene_loader.h"

namespace formation {
namespace {

Scene TwoRobots() {
  return ParseScene(R"yaml(
name: two
time: {duration: 1.0, dt: 0.01, log_every: 0.01}
leader: {name: a, start: {x: 0, y: 0}, path: {x: "t", y: "0"}}
followers:
  - {name: b, distance: 1, angle: 0, start: {x: -1, y: 0}}
)yaml",
                    "two.yaml");
}

// One sample: leader at the origin heading +x at speed v_a, the follower at (x_b, 0).
void Add(RecordingSink* sink, double t, double v_a, double x_b) {
  RobotStates states;
  states.x = {0.0, x_b};
  states.y = {0.0, 0.0};
  states.v = {v_a, 1.0};
  states.theta = {0.0, 0.0};
  sink->Record(t, states, ControlOutput{});
}

RunSummary Summary(const std::string& backend, double backwards, double settling,
                   double final_error = 0.001) {
  RunSummary summary;
  summary.backend = backend;
  for (const char* name : {"a", "b"}) {
    RobotMetrics m;
    m.name = name;
    m.backwards_fraction = backwards;
    m.settling_time = settling;
    m.final_error = final_error;
    summary.robots.push_back(m);
  }
  return summary;
}

TEST(Comparison, TheSameOutcomeListsNoDifference) {
  RecordingSink a, b;
  Add(&a, 0.0, 1.0, -1.0);
  Add(&b, 0.0, 1.0, -1.01);
  const Comparison comparison =
      CompareRuns(TwoRobots(), a, b, Summary("ideal", 0.0, 0.5), Summary("bullet", 0.0, 0.6));
  EXPECT_TRUE(comparison.differences.empty()) << comparison.differences[0];
  EXPECT_EQ(comparison.mode_differences, 0);
  EXPECT_NEAR(comparison.robots[1].max_position, 0.01, 1e-12);
}

TEST(Comparison, AReversingLeaderAndAMirroredFollowerAreNamed) {
  RecordingSink a, b;
  Add(&a, 0.0, 1.0, -1.0);   // follower behind a leader driving forwards
  Add(&b, 0.0, -1.0, -1.0);  // the same place, but the leader drives backwards: it is ahead
  const Comparison comparison =
      CompareRuns(TwoRobots(), a, b, Summary("ideal", 0.0, 0.5), Summary("bullet", 0.9, -1.0));
  ASSERT_GE(comparison.differences.size(), 3u);
  EXPECT_EQ(comparison.differences[0],
            "a drives backwards 90 % of the run under bullet, 0 % under ideal.");
  EXPECT_EQ(comparison.differences[2].rfind("b ends on the mirrored side of a (ahead of it", 0), 0u)
      << comparison.differences[2];
  EXPECT_NE(comparison.differences.back().find("settles within 5 cm of its slot under ideal"),
            std::string::npos)
      << comparison.differences.back();
  // Reversing, the other side and settling are each a different formation mode.
  EXPECT_EQ(comparison.mode_differences, static_cast<long>(comparison.differences.size()));
}

TEST(Comparison, AFollowerOnAnotherSideButNotInItsSlotIsNotCalledMirrored) {
  RecordingSink a, b;
  Add(&a, 0.0, 1.0, -1.0);
  Add(&b, 0.0, -1.0, -1.0);
  const Comparison comparison =
      CompareRuns(TwoRobots(), a, b, Summary("ideal", 0.0, 0.5), Summary("bullet", 0.9, -1.0, 0.7));
  bool found = false;
  for (const std::string& sentence : comparison.differences) {
    EXPECT_EQ(sentence.find("mirrored"), std::string::npos) << sentence;
    found |= sentence.rfind("b ends on another side of a (ahead of it", 0) == 0 &&
             sentence.find("it ends 0.7 m from its slot under bullet") != std::string::npos;
  }
  EXPECT_TRUE(found) << ::testing::PrintToString(comparison.differences);
}

TEST(Comparison, ANonFiniteSampleIsNeverNoDifference) {
  RecordingSink a, b;
  Add(&a, 0.0, 1.0, -1.0);
  Add(&b, 0.0, 1.0, std::nan(""));
  Add(&a, 0.01, 1.0, -1.0);
  Add(&b, 0.01, 1.0, -1.0);
  const Comparison comparison =
      CompareRuns(TwoRobots(), a, b, Summary("ideal", 0.0, 0.5), Summary("bullet", 0.0, 0.5));
  EXPECT_TRUE(std::isnan(comparison.robots[1].max_position));
  EXPECT_NE(ComparisonJson(comparison, Summary("ideal", 0, 0.5), Summary("bullet", 0, 0.5))
                .find("\"max_position_deviation\": null"),
            std::string::npos);
}

TEST(Comparison, AFaultIsNamedFirst) {
  RecordingSink a, b;
  Add(&a, 0.0, 1.0, -1.0);
  Add(&b, 0.0, 1.0, -1.0);
  RunSummary bullet = Summary("bullet", 0.0, 0.5);
  bullet.status = RunStatus::kUnstable;
  bullet.simulated_time = 0.5;
  bullet.message = "robot b (bullet): the chassis flipped (tilt 61°)";
  const Comparison comparison = CompareRuns(TwoRobots(), a, b, Summary("ideal", 0.0, 0.5), bullet);
  ASSERT_FALSE(comparison.differences.empty());
  EXPECT_EQ(comparison.differences[0],
            "The bullet run ended unstable at t = 0.5 s: robot b (bullet): the chassis flipped "
            "(tilt 61°)");
  EXPECT_EQ(comparison.mode_differences, 0) << "a fault is not a formation mode";
}

// The engines' verdict from each engine's comparison with the reference: a departure every
// engine shows is the physics', one that only some show names them and is the engine's.
TEST(CompareEngines, SaysWhichDeparturesEveryEngineShowsAndWhichOnlySome) {
  Comparison bullet, ode, mujoco;
  bullet.robots = {RobotDeviation{"f2"}};
  bullet.kinds = {"f2 reverses", "", "robots collide"};
  ode.kinds = {"robots collide"};
  mujoco.kinds = {"robots collide", "f2 reverses"};
  const EngineComparison verdict =
      CompareEngines({"bullet", "ode", "mujoco"}, {&bullet, &ode, &mujoco}, {});
  ASSERT_EQ(verdict.sentences.size(), 2u);
  EXPECT_EQ(verdict.sentences[0],
            "f2 reverses under bullet and mujoco but not under ode: this departure depends on "
            "the engine.");  // a robot's name keeps its case
  EXPECT_EQ(verdict.sentences[1],
            "Robots collide under bullet, ode and mujoco: a departure of "
            "the physics, not of one engine.");
  EXPECT_EQ(verdict.engine_dependent, 1);
  // Engines that agree in every kind: no sentence at all.
  Comparison calm_a, calm_b;
  EXPECT_TRUE(CompareEngines({"bullet", "ode"}, {&calm_a, &calm_b}, {}).sentences.empty());
}

}  // namespace
}  // namespace formation
