#include "physics/wheel_replay.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace formation {

void ReplayWheels(double left, double right, double wheel_radius, double track, double h,
                  WheelReplay* replay) {
  const double v = 0.5 * wheel_radius * (left + right);
  const double w = wheel_radius * (right - left) / track;
  const double theta = replay->theta;
  if (std::abs(w * h) > 1e-9) {
    replay->x += v / w * (std::sin(theta + w * h) - std::sin(theta));
    replay->y -= v / w * (std::cos(theta + w * h) - std::cos(theta));
  } else {  // straight, to within rounding
    replay->x += v * h * std::cos(theta);
    replay->y += v * h * std::sin(theta);
  }
  replay->theta += w * h;
  replay->travelled += std::abs(v) * h;
  replay->turned += std::abs(w) * h;
}

const std::array<ReplayDrive, 3>& ReplayDrives() {
  static const std::array<ReplayDrive, 3> drives = {{
      {"straight", [](double) { return 0.0; }},
      {"circle", [](double t) { return 0.5 * t + 0.05; }},  // θc leads by ω/λθ
      {"S-curve", [](double t) { return 0.8 * std::sin(0.5 * t); }},
  }};
  return drives;
}

RecordedDrive DriveAndRecord(RigidBodyPlant& plant, double v_cmd,
                             const std::function<double(double)>& heading, double dt, long steps,
                             std::string* fault) {
  // The targets are logged once per control step: one physics step each, or steps are lost.
  FORMATION_DEMAND(std::abs(plant.physics_rate() * dt - 1.0) < 1e-9);
  Commands commands;
  const size_t robots = plant.states().x.size();
  commands.v_cmd.assign(robots, 0.0);
  commands.theta_cmd.assign(robots, 0.0);
  commands.v_cmd[0] = v_cmd;
  for (size_t i = 1; i < robots; ++i) commands.theta_cmd[i] = plant.states().theta[i];
  RecordedDrive drive;
  drive.x0 = plant.states().x[0];
  drive.y0 = plant.states().y[0];
  drive.theta0 = plant.states().theta[0];
  drive.v0 = plant.states().v[0];
  drive.h = dt;
  for (long k = 0; k < steps && plant.fault().empty(); ++k) {
    const double t = static_cast<double>(k) * dt;
    commands.theta_cmd[0] = heading(t);
    plant.Advance(commands, t, dt);
    const TrackerSample& sample = plant.tracker()[0];
    drive.targets.push_back({sample.wheel_left_target, sample.wheel_right_target});
  }
  drive.x = plant.states().x[0];
  drive.y = plant.states().y[0];
  drive.theta = plant.states().theta[0];
  *fault = plant.fault();
  return drive;
}

WheelReplay ReplayOnKinematics(const RecordedDrive& drive, const RobotModel& model) {
  WheelReplay replay{drive.x0, drive.y0, drive.theta0};
  for (const auto& [left, right] : drive.targets) {
    ReplayWheels(left, right, model.wheel_radius, model.track, drive.h, &replay);
  }
  return replay;
}

ReplayGap GapTo(const WheelReplay& reference, double x, double y, double theta) {
  ReplayGap gap;
  gap.travelled = reference.travelled;
  gap.drift_per_metre =
      std::hypot(x - reference.x, y - reference.y) / std::max(reference.travelled, 1e-9);
  gap.turn_error =
      reference.turned >= 0.5 ? std::abs(theta - reference.theta) / reference.turned : std::nan("");
  return gap;
}

ReplayGap BodyAgainstReplay(RigidBodyPlant& replayer, const RecordedDrive& drive,
                            const RobotModel& model) {
  double x = 0.0, y = 0.0, theta = 0.0;
  std::string fault;
  replayer.ReplayWheelTargets(drive, &x, &y, &theta, &fault);
  // The distance and the turn of the kinematic replay; the ends are the two bodies'.
  WheelReplay reference = ReplayOnKinematics(drive, model);
  reference.x = x;
  reference.y = y;
  reference.theta = theta;
  ReplayGap gap = GapTo(reference, drive.x, drive.y, drive.theta);
  gap.fault = fault;
  return gap;
}

ReplayGap DriveAndReplay(RigidBodyPlant& plant, const RobotModel& model, double v_cmd,
                         const std::function<double(double)>& heading, double dt, long steps) {
  std::string fault;
  const RecordedDrive drive = DriveAndRecord(plant, v_cmd, heading, dt, steps, &fault);
  ReplayGap gap = GapTo(ReplayOnKinematics(drive, model), drive.x, drive.y, drive.theta);
  gap.fault = fault;
  return gap;
}

}  // namespace formation
