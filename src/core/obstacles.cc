#include "core/obstacles.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/number_format.h"

namespace formation {

double DistanceToObstacle(const Obstacle& obstacle, double x, double y) {
  const double dx = x - obstacle.x, dy = y - obstacle.y;
  if (obstacle.shape == Obstacle::Shape::kCylinder) return std::hypot(dx, dy) - obstacle.radius;
  // The point in the box's own frame, folded into its first quadrant.
  const double c = std::cos(obstacle.yaw), s = std::sin(obstacle.yaw);
  const double u = std::abs(c * dx + s * dy) - 0.5 * obstacle.size_x;
  const double v = std::abs(-s * dx + c * dy) - 0.5 * obstacle.size_y;
  const double outside = std::hypot(std::max(u, 0.0), std::max(v, 0.0));
  return outside > 0.0 ? outside : std::max(u, v);
}

int OverlappedObstacle(const std::vector<Obstacle>& obstacles, double x, double y, double radius) {
  for (size_t k = 0; k < obstacles.size(); ++k) {
    if (DistanceToObstacle(obstacles[k], x, y) < radius) return static_cast<int>(k);
  }
  return -1;
}

void CheckStartsClearOfObstacles(const Scene& scene, const std::vector<double>& radius) {
  for (size_t i = 0; i < scene.robots.size(); ++i) {
    const RobotSpec& robot = scene.robots[i];
    const int k = OverlappedObstacle(scene.obstacles, robot.start.x, robot.start.y, radius[i]);
    if (k < 0) continue;
    const Obstacle& obstacle = scene.obstacles[static_cast<size_t>(k)];
    const double gap = DistanceToObstacle(obstacle, robot.start.x, robot.start.y);
    const auto metres = [](double value) { return FormatNumber(std::round(value * 1000) / 1000); };
    throw InputError(scene.source_path + (robot.line > 0 ? ":" + std::to_string(robot.line) : "") +
                     ": " + robot.key_path + ".start (" + robot.name +
                     ") puts its footprint (radius " + metres(radius[i]) + " m) on " +
                     obstacle.origin + " (its centre is " +
                     (gap < 0 ? "inside it" : metres(gap) + " m from its edge") +
                     "). Violated constraint: every robot starts clear of the obstacles");
  }
}

}  // namespace formation
