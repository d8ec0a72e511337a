#pragma once
// What the controllers computed at one control instant, and from what: the commands, the
// desired positions and what each follower knew of the robot it follows. The step loop logs it;
// every sink (trajectory.csv, tracker.csv, frames) reads it.

#include <vector>

#include "core/robot_state.h"

namespace formation {

/// What each follower knew of the robot it follows at one instant (FollowedRobot, one array
/// per field, indexed by the follower). NaN for the leader, once FormationTargets::Start has
/// run (its age stays 0).
struct FollowedStates {
  std::vector<double> x, y, v, theta;   ///< [m], [m], [m/s], [rad]
  std::vector<double> v_cmd, theta_cmd;  ///< its command (Vc, θc) [m/s], [rad]
  std::vector<double> v_dot;             ///< [m/s²]
  std::vector<double> heading_rate;      ///< [rad/s]
  std::vector<double> age;               ///< how long ago the message used was sent [s]

  void Resize(int count) {
    for (std::vector<double>* field :
         {&x, &y, &v, &theta, &v_cmd, &theta_cmd, &v_dot, &heading_rate, &age}) {
      field->assign(count, 0.0);
    }
  }
};

/// The derivatives of each robot's slot target at one instant: ṗ_d, p̈_d (world frame), the
/// same for every law (one array per field, indexed by robot). p_d itself is
/// ControlOutput::x_ref, y_ref. And the slot itself, d and φ in the followed robot's frame
/// and their rates (NaN for the leader; written once for a fixed shape, formation/targets.h).
struct SlotTargets {
  std::vector<double> vx, vy;  ///< ṗ_d [m/s]
  std::vector<double> ax, ay;  ///< p̈_d [m/s²]
  std::vector<double> distance, angle;            ///< d [m], φ [rad]
  std::vector<double> distance_rate, angle_rate;  ///< ḋ [m/s], φ̇ [rad/s]

  void Resize(int count) {
    for (std::vector<double>* field :
         {&vx, &vy, &ax, &ay, &distance, &angle, &distance_rate, &angle_rate}) {
      field->assign(count, 0.0);
    }
  }
};

/// What the controllers worked from when sensors are noisy or links late (perceived.csv):
/// each robot's measurement of itself and the slot it steered for. Empty otherwise, when they
/// are the true state and the true slots.
struct Perception {
  RobotStates measured;
  std::vector<double> x_ref, y_ref;  ///< the desired position each robot steered for [m]
};

/// Commands and desired positions for all robots at one instant, and the inputs they came from.
struct ControlOutput {
  Commands commands;
  /// The desired position p_d each law tracked, until the step loop replaces the followers'
  /// by their true slots for the logs (when sensors are noisy or links late).
  std::vector<double> x_ref;         ///< [m]
  std::vector<double> y_ref;         ///< [m]
  std::vector<double> vbar_sign;     ///< sign of the V̄ each robot used (±1)
  std::vector<double> heading_rate;  ///< the θ̇ each robot measured and broadcast [rad/s]
  std::vector<double> turn_rate_cmd;  ///< ω_c of turn-rate laws, before the seam makes θc
  SlotTargets targets;               ///< ṗ_d and p̈_d of what each law tracked
  FollowedStates followed;
  Perception perceived;

  void Resize(int count) {
    commands.Resize(count), x_ref.assign(count, 0.0), y_ref.assign(count, 0.0);
    vbar_sign.assign(count, 1.0), heading_rate.assign(count, 0.0);
    turn_rate_cmd.assign(count, 0.0);
    targets.Resize(count), followed.Resize(count);
  }
};

}  // namespace formation
