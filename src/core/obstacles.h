#pragma once
// Where a robot's footprint meets the scene's obstacles, in the floor plane: what the ideal
// model reports (it has no bodies) and what the physics backends check at the start. A
// footprint is the circle of the robot model's footprint radius around the axle midpoint.

#include <string>
#include <vector>

#include "scene/scene.h"

namespace formation {

/// Signed distance [m] from (x, y) to the outline of `obstacle` on the floor: negative inside.
double DistanceToObstacle(const Obstacle& obstacle, double x, double y);

/// Index of the first obstacle that a footprint of `radius` at (x, y) overlaps, or −1.
int OverlappedObstacle(const std::vector<Obstacle>& obstacles, double x, double y, double radius);

/// Refuses (InputError) a robot whose footprint (radius[i] for robot i) overlaps an obstacle
/// at its start, naming both and their lines.
void CheckStartsClearOfObstacles(const Scene& scene, const std::vector<double>& radius);

}  // namespace formation
