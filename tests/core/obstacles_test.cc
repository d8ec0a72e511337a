#include "core/obstacles.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "scene/scene_loader.h"
#include "test_scenes.h"

namespace formation {
namespace {

Obstacle Box(double x, double y, double sx, double sy, double yaw) {
  Obstacle box;
  box.shape = Obstacle::Shape::kBox;
  box.x = x, box.y = y, box.size_x = sx, box.size_y = sy, box.yaw = yaw, box.height = 1;
  return box;
}

TEST(Obstacles, DistanceToABoxIsSignedAndFollowsItsYaw) {
  const Obstacle box = Box(1.0, 2.0, 2.0, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(DistanceToObstacle(box, 3.0, 2.0), 1.0);   // beyond the +x face
  EXPECT_DOUBLE_EQ(DistanceToObstacle(box, 1.0, 3.5), 1.0);   // beyond the +y face
  EXPECT_DOUBLE_EQ(DistanceToObstacle(box, 5.0, 6.5), 5.0);   // off a corner: a 3-4-5 triangle
  EXPECT_DOUBLE_EQ(DistanceToObstacle(box, 1.0, 2.0), -0.5);  // the centre: half the short edge
  // Turned by 90°, its long edge lies along y.
  const Obstacle turned = Box(1.0, 2.0, 2.0, 1.0, M_PI / 2);
  EXPECT_NEAR(DistanceToObstacle(turned, 1.0, 4.0), 1.0, 1e-12);
  EXPECT_NEAR(DistanceToObstacle(turned, 2.5, 2.0), 1.0, 1e-12);
}

TEST(Obstacles, DistanceToACylinderIsFromItsRim) {
  Obstacle cylinder;
  cylinder.shape = Obstacle::Shape::kCylinder;
  cylinder.x = -1, cylinder.y = 1, cylinder.radius = 0.5, cylinder.height = 1;
  EXPECT_DOUBLE_EQ(DistanceToObstacle(cylinder, 2.0, 5.0), 4.5);
  EXPECT_DOUBLE_EQ(DistanceToObstacle(cylinder, -1.0, 1.0), -0.5);
  EXPECT_EQ(OverlappedObstacle({Box(9, 9, 1, 1, 0), cylinder}, -1.0, 0.2, 0.31), 1);
  EXPECT_EQ(OverlappedObstacle({Box(9, 9, 1, 1, 0), cylinder}, -1.0, 0.2, 0.29), -1);
}

TEST(Obstacles, AStartOnAnObstacleIsRefusedWithBoth) {
  const Scene scene =
      ParseScene(testing::TwoRobotsYaml("world: {obstacles: [{cylinder: {center: [-1.2, 0.1], "
                                        "radius: 0.2, height: 0.5}}]}"),
                 "two.yaml");
  try {
    CheckStartsClearOfObstacles(scene, {0.3, 0.3});
    FAIL() << "not refused";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("followers[0].start (b)"), std::string::npos) << message;
    EXPECT_NE(message.find("two.yaml:3:21: world.obstacles[0]"), std::string::npos) << message;
    EXPECT_NE(message.find("0.024 m from its edge"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(CheckStartsClearOfObstacles(scene, {0.3, 0.02}));
}

TEST(Obstacles, TheResolvedSceneKeepsThem) {
  const Scene scene = ParseScene(
      testing::TwoRobotsYaml("world:\n  obstacles:\n    - box: {center: [5, 2], size: [1, 2, "
                             "0.5], yaw: 0.3}\n    - cylinder: {center: [-4, 3], radius: 0.4, "
                             "height: 1}"),
      "two.yaml");
  ASSERT_EQ(scene.obstacles.size(), 2u);
  const Scene again = ParseScene(ResolvedSceneYaml(scene), "resolved.yaml");
  ASSERT_EQ(again.obstacles.size(), 2u);
  EXPECT_EQ(again.obstacles[0].shape, Obstacle::Shape::kBox);
  EXPECT_DOUBLE_EQ(again.obstacles[0].size_y, 2.0);
  EXPECT_DOUBLE_EQ(again.obstacles[0].yaw, 0.3);
  EXPECT_EQ(again.obstacles[1].shape, Obstacle::Shape::kCylinder);
  EXPECT_DOUBLE_EQ(again.obstacles[1].radius, 0.4);
  const auto body = [](const std::string& yaml) { return yaml.substr(yaml.find("\nname:")); };
  EXPECT_EQ(body(ResolvedSceneYaml(again)), body(ResolvedSceneYaml(scene)));
  // No world, no world section: resolved scenes of today stay as they were.
  EXPECT_EQ(ResolvedSceneYaml(ParseScene(testing::TwoRobotsYaml(""), "two.yaml")).find("world"),
            std::string::npos);
}

}  // namespace
}  // namespace formation
