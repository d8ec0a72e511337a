// The communicate stage: periods, delays and losses of the links, against hand-computed cases.

#include "sim/links.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.h"
#include "scene/scene_loader.h"
#include "test_scenes.h"

namespace formation {
namespace {

Scene TwoRobots(const std::string& communication) {
  return ParseScene(testing::TwoRobotsYaml("communication: " + communication), "link.yaml");
}

// Steps the link `steps` times with the leader's x equal to the step number, and returns the
// x the follower received at each step.
std::vector<double> ReceivedX(const Scene& scene, long steps, std::vector<LinkState>* state) {
  const Links links(scene);
  *state = links.InitialState();
  RobotStates sent;
  sent.Resize(2);
  Commands commands;
  commands.Resize(2);
  std::vector<double> rates(2, 0.0);
  FollowedStates received;
  received.Resize(2);
  std::vector<double> x;
  for (long k = 0; k < steps; ++k) {
    sent.x[0] = static_cast<double>(k);
    sent.v[0] = 1.0;
    commands.v_cmd[0] = 2.0;
    links.Deliver({1, 2}, k, sent, commands, rates, state, &received);
    x.push_back(received.x[1]);
  }
  return x;
}

TEST(Links, APeriodicDelayedLinkDeliversWhenTheHandCountSays) {
  // Sent at k = 0, 3, 6, ...; usable 3 steps later (delay 2.5 ms rounds up to the next
  // instant); before the first delivery the t = 0 message.
  const Scene scene = TwoRobots("{period: 0.003, delay: 0.0025}");
  std::vector<LinkState> state;
  const std::vector<double> x = ReceivedX(scene, 30, &state);
  for (long k = 0; k < 30; ++k) {
    const long newest = k < 6 ? 0 : 3 * ((k - 3) / 3);
    EXPECT_EQ(x[static_cast<size_t>(k)], static_cast<double>(newest)) << "k = " << k;
  }
  EXPECT_EQ(state[1].sent, 10);
  EXPECT_EQ(state[1].delivered, 9);  // the one sent at k = 27 is still in flight
  EXPECT_EQ(state[1].max_age_steps, 5);
}

TEST(Links, AnIdealLinkIsTheSameInstant) {
  const Scene scene = TwoRobots("{}");
  std::vector<LinkState> state;
  const std::vector<double> x = ReceivedX(scene, 10, &state);
  for (long k = 0; k < 10; ++k) EXPECT_EQ(x[static_cast<size_t>(k)], static_cast<double>(k));
  EXPECT_TRUE(Links(scene).ideal());
}

TEST(Links, TheSpeedChangeComesFromTheMessage) {
  const Scene scene = TwoRobots("{delay: 0.002}");
  const Links links(scene);
  std::vector<LinkState> state = links.InitialState();
  RobotStates sent;
  sent.Resize(2);
  Commands commands;
  commands.Resize(2);
  std::vector<double> rates(2, 0.5);
  FollowedStates received;
  received.Resize(2);
  sent.v[0] = 1.0;
  commands.v_cmd[0] = 2.0;
  links.Deliver({1, 2}, 0, sent, commands, rates, &state, &received);
  EXPECT_DOUBLE_EQ(received.v_dot[1], 10.0 * (2.0 - 1.0));  // λv = 10
  EXPECT_EQ(received.heading_rate[1], 0.5);
}

TEST(Links, LossesHappenAtTheirRateAndRepeatWithTheSeed) {
  const Scene scene = TwoRobots("{loss: 0.3, seed: 5}");
  std::vector<LinkState> first, again, other;
  ReceivedX(scene, 10001, &first);
  ReceivedX(scene, 10001, &again);
  ReceivedX(TwoRobots("{loss: 0.3, seed: 6}"), 10001, &other);
  // 10^4 messages after t = 0: mean 3000, σ = √(10⁴·0.3·0.7) ≈ 46; 4σ either side.
  EXPECT_NEAR(static_cast<double>(first[1].lost), 3000.0, 4 * 46.0);
  EXPECT_EQ(first[1].lost + first[1].delivered, first[1].sent);
  EXPECT_EQ(again[1].lost, first[1].lost);
  EXPECT_EQ(again[1].max_age_steps, first[1].max_age_steps);
  EXPECT_NE(other[1].lost, first[1].lost);
}

TEST(Links, APeriodThatIsNoWholeNumberOfControlPeriodsIsRefused) {
  try {
    TwoRobots("{period: 0.0025}");
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("communication.period = 0.0025. Violated constraint: "
                        "a whole number of control periods"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace formation
