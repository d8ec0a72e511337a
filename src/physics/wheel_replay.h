#pragma once
// An ideal reference for checking a physics backend: the wheel speed targets a physics robot
// was given, replayed on exact differential-drive kinematics (wheels exactly at their targets
// over each physics step, rolling without slip). Where the body ends against the replay, per
// metre driven, is what slip, servo error and solver artefacts added; a body that does what its
// wheels were told keeps within a fraction of a percent. BodyAgainstReplay replays the same
// record on another engine's body (RigidBodyPlant::ReplayWheelTargets).

#include <array>
#include <functional>
#include <string>

#include "physics/recorded_drive.h"
#include "physics/rigid_plant.h"

namespace formation {

/// The ideal differential drive's pose and what it has covered.
struct WheelReplay {
  double x = 0.0, y = 0.0, theta = 0.0;  ///< axle midpoint [m], heading [rad], world frame
  double travelled = 0.0;                ///< path length [m]
  double turned = 0.0;                   ///< heading turned through, ∫|ω| dt [rad]
};

/// Advances `replay` by h [s] with the wheels held at `left`, `right` [rad/s], along the arc.
void ReplayWheels(double left, double right, double wheel_radius, double track, double h,
                  WheelReplay* replay);

/// What a replay of the wheel targets may leave between a body and the replay (issue 14's
/// bounds, whatever the engine): of the distance driven, and of the heading turned through.
constexpr double kReplayDriftBound = 0.003;  // 0.3 %/m
constexpr double kReplayTurnBound = 0.006;   // 0.6 %

/// How far a body ended from the replay of its wheel targets.
struct ReplayGap {
  double drift_per_metre = 0.0;  ///< position gap / distance travelled
  /// |heading gap| / heading turned through; NaN when the replay turned through < 0.5 rad.
  double turn_error = 0.0;
  double travelled = 0.0;  ///< [m]
  std::string fault;       ///< the plant's, if the drive ended early
};

/// A heading command for a drive at 1 m/s.
struct ReplayDrive {
  const char* name;
  double (*heading)(double t);  ///< θc(t) [rad]
};

/// The drives the replay is checked on: straight, a circle (the lag model turns at 0.5 rad/s)
/// and an S-curve (θc = 0.8 sin 0.5t). Only the last two turn enough for a turn error.
const std::array<ReplayDrive, 3>& ReplayDrives();

/// Drives robot 0 of `plant` for `steps` control steps of dt, each exactly one physics step,
/// at speed command v_cmd and heading command heading(t), and records its wheel targets.
/// `fault` gets the plant's if the drive ended early (the record then ends there).
RecordedDrive DriveAndRecord(RigidBodyPlant& plant, double v_cmd,
                             const std::function<double(double)>& heading, double dt, long steps,
                             std::string* fault);

/// `drive`'s wheel targets replayed on `model`'s exact kinematics from its start.
WheelReplay ReplayOnKinematics(const RecordedDrive& drive, const RobotModel& model);

/// How far the pose (x, y, theta) is from where `reference` ended, per metre it travelled and
/// per radian it turned through.
ReplayGap GapTo(const WheelReplay& reference, double x, double y, double theta);

/// Where `replayer`'s robot 0 ends given `drive`'s wheel targets (another engine's, through
/// RigidBodyPlant::ReplayWheelTargets) against where the recorded body ended, per metre driven
/// and radian turned by the kinematic replay of `model`. `replayer` must be just built from a
/// scene whose robot 0 starts where the drive did; `fault` is the replay's.
ReplayGap BodyAgainstReplay(RigidBodyPlant& replayer, const RecordedDrive& drive,
                            const RobotModel& model);

/// DriveAndRecord, then the body's end against ReplayOnKinematics. Robot 0 uses `model`.
ReplayGap DriveAndReplay(RigidBodyPlant& plant, const RobotModel& model, double v_cmd,
                         const std::function<double(double)>& heading, double dt, long steps);

}  // namespace formation
