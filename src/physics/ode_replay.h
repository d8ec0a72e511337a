#pragma once
// A second rigid-body engine for checking the first: the wheel targets a Bullet robot was
// given (physics/recorded_drive.h), replayed on the same robot built in the Open Dynamics
// Engine. ODE solves its contacts and motors differently (a direct LCP solve, friction
// pyramids, its own joint motors), so where both engines put the robot, the physics is the
// robot's and not one solver's artefact. The kinematic replay (physics/wheel_replay.h) says
// where a robot without slip would be; this one says what another engine makes of the same
// body, wheels and floor. The ODE robot knows nothing of Bullet's: it reads only the record.

#include <string>

#include "model/robot_model.h"
#include "physics/recorded_drive.h"
#include "physics/wheel_replay.h"

namespace formation {

/// Where the ODE robot ended.
struct OdeReplayEnd {
  double x = 0.0, y = 0.0, theta = 0.0;  ///< axle midpoint [m], unwrapped heading [rad]
  double max_tilt = 0.0;                 ///< of the chassis, over the drive [deg]
  std::string fault;                     ///< non-empty if the replay went unstable
};

/// Builds `model` in ODE on a flat floor of friction `ground_friction` (multiplied with the
/// wheels', as Bullet does), at `drive`'s start and speed, and steps it at the drive's physics
/// step with each wheel's velocity motor (torque limit max_torque) at the recorded targets.
OdeReplayEnd ReplayInOde(const RecordedDrive& drive, const RobotModel& model,
                         double ground_friction);

/// Where the recorded body ended against where ReplayInOde put the robot, per metre driven and
/// radian turned by the kinematic replay; `fault` is the ODE replay's.
ReplayGap BodyAgainstOde(const RecordedDrive& drive, const RobotModel& model,
                         double ground_friction);

}  // namespace formation
