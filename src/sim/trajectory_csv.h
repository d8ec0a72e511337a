#pragma once
// trajectory.csv: one row per robot per logged sample, columns
//   t,robot,x,y,v,theta,v_cmd,theta_cmd,x_ref,y_ref,e_x,e_y,distance,angle
// with e = p − p_ref and (distance, angle) measured in the frame of the followed robot ℓ,
// r = R(θ_ℓ)ᵀ (p_ℓ − p): distance = |r|, angle = atan2(r_y, r_x); empty for the leader.
// Numbers are the shortest text that reads back to the same double, formatted on a background
// thread (BackgroundCsvFile). perceived.csv, below, logs what the controllers used instead.

#include <string>
#include <vector>

#include "common/background_csv.h"
#include "core/trajectory_sink.h"
#include "scene/scene.h"

namespace formation {

/// The formation distance and angle of a robot at (x, y) in the frame of the robot it follows,
/// at (x_l, y_l) heading θ_l: r = R(θ_l)ᵀ (p_l − p), distance = |r|, angle = atan2(r_y, r_x).
void MeasuredFormation(double x, double y, double x_l, double y_l, double theta_l, double* distance,
                       double* angle);

/// The exact header line of trajectory.csv (without newline).
extern const char kTrajectoryCsvHeader[];

/// Writes trajectory.csv as the run goes.
class TrajectoryCsvWriter final : public TrajectorySink {
 public:
  /// Opens `path` for writing. Throws InputError when it cannot.
  TrajectoryCsvWriter(const Scene& scene, const std::string& path);

  /// Queues one sample; false once writing has failed (see error()).
  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  std::string error() const override { return file_.error(); }
  /// Writes everything queued and closes the file; false (and error()) on failure.
  bool Close() override { return file_.Close(); }

 private:
  void FormatSample(const double* sample, std::string* text) const;

  std::vector<std::string> names_;
  std::vector<int> follows_;  // −1 for the leader
  BackgroundCsvFile file_;    // after what its formatter reads, so it is destroyed first
};

/// trajectory.csv's columns in memory, one element per row (robot per sample), with the same
/// numbers as the file: for the Python bindings, which hand them to NumPy without a copy.
struct TrajectoryColumns final : public TrajectorySink {
  explicit TrajectoryColumns(const Scene& scene);
  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  std::string error() const override { return ""; }

  std::vector<int> follows;  ///< per robot: the index of the robot it follows, −1 for the leader
  std::vector<double> t;
  std::vector<int> robot;  ///< index in the scene's robots
  std::vector<double> x, y, v, theta, v_cmd, theta_cmd, x_ref, y_ref, e_x, e_y;
  std::vector<double> distance, angle;  ///< NaN for the leader (empty in the file)
};

/// The exact header line of perceived.csv (without newline).
extern const char kPerceivedCsvHeader[];

/// Writes perceived.csv, what each controller worked from when Perceives(scene): at the same
/// samples as trajectory.csv, per robot
///   t,robot,x,y,v,theta,heading_rate,x_ref,y_ref,message_age
/// its measurement of itself, the heading rate it measured and broadcast, the desired position
/// it steered for, and the age of the message from the robot it follows [s] (empty for the
/// leader).
class PerceivedCsvWriter final : public TrajectorySink {
 public:
  /// Opens `path` for writing. Throws InputError when it cannot.
  PerceivedCsvWriter(const Scene& scene, const std::string& path);

  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  std::string error() const override { return file_.error(); }
  bool Close() override { return file_.Close(); }

 private:
  void FormatSample(const double* sample, std::string* text) const;

  std::vector<std::string> names_;
  std::vector<int> follows_;  // −1 for the leader
  BackgroundCsvFile file_;    // after what its formatter reads, so it is destroyed first
};

}  // namespace formation
