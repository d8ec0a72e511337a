#pragma once
// What one robot was told and where it went: the wheel speed targets a physics robot's tracker
// gave at each physics step, with its start and end. What replays the targets
// (physics/wheel_replay.h on exact kinematics, RigidBodyPlant::ReplayWheelTargets on any
// engine's body) reads it; no engine's types are in it.

#include <array>
#include <vector>

namespace formation {

struct RecordedDrive {
  double x0 = 0.0, y0 = 0.0, theta0 = 0.0;     ///< start: axle midpoint [m], heading [rad]
  double v0 = 0.0;                             ///< start speed along the heading [m/s]
  double h = 0.0;                              ///< physics step [s]
  std::vector<std::array<double, 2>> targets;  ///< (left, right) wheel targets per step [rad/s]
  double x = 0.0, y = 0.0, theta = 0.0;  ///< where the body ended (theta unwrapped) [m], [rad]
};

}  // namespace formation
