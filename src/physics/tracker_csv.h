#pragma once
// tracker.csv of a physics run (Bullet or ODE): at the same samples as trajectory.csv, per robot
//   t,robot,v_cmd,theta_cmd,v_model,theta_model,v,theta,
//   wheel_left_target,wheel_right_target,wheel_left,wheel_right,v_lag,theta_lag,clamped
// the commands, the tracker's lag model (after anti-windup), the body's speed and heading, the
// wheel speed targets and measured wheel speeds [rad/s], the unclamped lag model of eq. (1)
// under the same commands and disturbances (what the ideal robot would have done), and 1 when
// the tracker's model was held to the body at that step (the body could not follow).

#include <string>

#include "common/output_file.h"
#include "core/trajectory_sink.h"
#include "physics/rigid_plant.h"

namespace formation {

/// The exact header line of tracker.csv (without newline).
extern const char kTrackerCsvHeader[];

/// tracker.csv's columns after t and robot.
constexpr int kTrackerColumns = 13;

/// Writes tracker.csv from a rigid-body plant at each logged sample.
class TrackerCsvWriter final : public TrajectorySink {
 public:
  /// Opens `path`. Throws InputError when it cannot.
  TrackerCsvWriter(const Scene& scene, const RigidBodyPlant& plant, const std::string& path);
  ~TrackerCsvWriter() override;
  TrackerCsvWriter(const TrackerCsvWriter&) = delete;
  TrackerCsvWriter& operator=(const TrackerCsvWriter&) = delete;

  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  std::string error() const override { return file_.error(); }
  /// Flushes and closes; false (and error()) on failure.
  bool Close() override;

 private:
  const RigidBodyPlant& plant_;
  std::vector<std::string> names_;
  OutputFile file_;
  std::string buffer_;
};

/// tracker.csv's columns in memory, the same numbers.
class TrackerColumns final : public LogTableSink {
 public:
  explicit TrackerColumns(const RigidBodyPlant& plant);
  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  LogTable Take() override { return std::move(table_); }

 private:
  const RigidBodyPlant& plant_;
  LogTable table_;
};

}  // namespace formation
