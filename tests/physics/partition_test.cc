#include "physics/partition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>

namespace formation {
namespace {

// The definition itself: every pair, then the smallest index of each linked set.
std::vector<int> GroupsByEveryPair(const std::vector<double>& x, const std::vector<double>& y,
                                   const std::vector<double>& reach) {
  const int n = static_cast<int>(x.size());
  std::vector<int> group(static_cast<size_t>(n));
  std::iota(group.begin(), group.end(), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (std::hypot(x[i] - x[j], y[i] - y[j]) < reach[i] + reach[j] && group[j] < group[i]) {
          group[i] = group[j];
          changed = true;
        }
      }
    }
  }
  return group;
}

TEST(ContactGroups, RobotsWhoseReachesOverlapShareAGroupAndOthersDoNot) {
  // 0 and 1 are 1.0 apart with reaches 0.5 + 0.5: touching is not overlapping.
  EXPECT_EQ(ContactGroups({0, 1.0}, {0, 0}, {0.5, 0.5}), (std::vector<int>{0, 1}));
  EXPECT_EQ(ContactGroups({0, 0.999}, {0, 0}, {0.5, 0.5}), (std::vector<int>{0, 0}));
}

TEST(ContactGroups, LinksAreTransitiveAndAGroupIsNamedByItsSmallestIndex) {
  // A chain 3 - 0 - 2 - 1 along x, listed out of order; 4 far away.
  const std::vector<double> x = {1.0, 3.0, 2.0, 0.0, 50.0};
  EXPECT_EQ(ContactGroups(x, std::vector<double>(5, 0.0), std::vector<double>(5, 0.6)),
            (std::vector<int>{0, 0, 0, 0, 4}));
}

TEST(ContactGroups, ARobotWithANonFinitePositionIsAlone) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ContactGroups({0, nan, 0.1}, {0, 0, 0}, {1, 1, 1}), (std::vector<int>{0, 1, 0}));
  EXPECT_EQ(ContactGroups({0, 0.1}, {0, 0}, {1, std::numeric_limits<double>::infinity()}),
            (std::vector<int>{0, 1}));
}

TEST(ContactGroups, FarOutRobotsAreStillGroupedCorrectly) {
  EXPECT_EQ(ContactGroups({-1e300, 1e300, 1e300}, {0, 0, 0}, {1, 1, 1}),
            (std::vector<int>{0, 1, 1}));
}

TEST(ContactGroups, MatchesEveryPairOnRandomCrowdsOfMixedSizes) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> where(-20.0, 20.0), size(0.05, 0.6);
  for (int round = 0; round < 20; ++round) {
    const int n = 50 + 40 * round;
    std::vector<double> x(n), y(n), reach(n);
    for (int i = 0; i < n; ++i) x[i] = where(random), y[i] = where(random), reach[i] = size(random);
    ASSERT_EQ(ContactGroups(x, y, reach), GroupsByEveryPair(x, y, reach)) << n << " robots";
  }
}

// Checks that no group is split over worlds and returns the robots per world.
std::vector<int> Loads(const std::vector<int>& group_of, const std::vector<int>& world, int worlds) {
  std::map<int, int> world_of_group;
  std::vector<int> load(static_cast<size_t>(worlds), 0);
  for (size_t i = 0; i < world.size(); ++i) {
    EXPECT_GE(world[i], 0);
    EXPECT_LT(world[i], worlds);
    const auto [it, added] = world_of_group.emplace(group_of[i], world[i]);
    EXPECT_EQ(it->second, world[i]) << "group " << group_of[i] << " split";
    ++load[world[i]];
  }
  return load;
}

TEST(AssignWorlds, FirstAssignmentSpreadsGroupsEvenly) {
  const std::vector<int> none(4, -1);
  EXPECT_EQ(AssignWorlds({0, 1, 2, 3}, 2, none), (std::vector<int>{0, 1, 0, 1}));
  EXPECT_EQ(AssignWorlds({0, 1, 2, 3}, 1, none), (std::vector<int>{0, 0, 0, 0}));
  EXPECT_EQ(AssignWorlds({0, 0, 2, 3}, 2, none), (std::vector<int>{0, 0, 1, 1}));
  // More worlds than robots: some stay empty.
  EXPECT_EQ(AssignWorlds({0, 1}, 4, {-1, -1}), (std::vector<int>{0, 1}));
}

TEST(AssignWorlds, UnchangedGroupsStayWhereTheyAre) {
  const std::vector<int> previous = {1, 0, 1, 0, 1, 0};
  EXPECT_EQ(AssignWorlds({0, 1, 2, 3, 4, 5}, 2, previous), previous);
}

TEST(AssignWorlds, AMergedGroupJoinsTheWorldMostOfItsRobotsWereIn) {
  // 0, 1 and 2 meet: two of them were in world 1.
  const std::vector<int> world = AssignWorlds({0, 0, 0, 3, 4, 5}, 2, {1, 0, 1, 0, 1, 0});
  EXPECT_EQ(world[0], 1);
  EXPECT_EQ(world[1], 1);
  EXPECT_EQ(world[2], 1);
  // World 1 now holds 3 + robot 4, world 0 robots 3 and 5: a gap of 2 > 1, so one singleton moves.
  const std::vector<int> load = Loads({0, 0, 0, 3, 4, 5}, world, 2);
  EXPECT_EQ(load, (std::vector<int>{3, 3}));
  EXPECT_EQ(world[4], 0);
}

TEST(AssignWorlds, AGroupTooLargeToBalanceStaysWhole) {
  const std::vector<int> group = {0, 0, 0, 0, 0, 5};
  const std::vector<int> world = AssignWorlds(group, 2, std::vector<int>(6, -1));
  EXPECT_EQ(Loads(group, world, 2), (std::vector<int>{5, 1}));
}

TEST(AssignWorlds, RandomMergesAndSplitsKeepGroupsWholeAndWorldsBalanced) {
  std::mt19937 random(11);
  const int n = 300, worlds = 8;
  std::vector<int> previous(n, -1);
  for (int round = 0; round < 50; ++round) {
    // Groups of 1 to 4 consecutive robots, shuffled by a random relabelling of positions.
    std::vector<int> group(n);
    for (int i = 0; i < n;) {
      const int size = 1 + static_cast<int>(random() % 4);
      for (int k = i; k < std::min(n, i + size); ++k) group[k] = i;
      i += size;
    }
    const std::vector<int> world = AssignWorlds(group, worlds, previous);
    const std::vector<int> load = Loads(group, world, worlds);
    const auto [low, high] = std::minmax_element(load.begin(), load.end());
    // Within the tolerance, 300 / 64 = 4: a wider gap would have a group smaller than it to move.
    EXPECT_LE(*high - *low, 4) << "round " << round;
    EXPECT_EQ(AssignWorlds(group, worlds, previous), world) << "not deterministic";
    previous = world;
  }
}

}  // namespace
}  // namespace formation
