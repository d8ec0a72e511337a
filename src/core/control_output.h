#pragma once
// What the controllers computed at one control instant, and from what: the commands, the
// desired positions and what each follower knew of the robot it follows. The step loop logs it;
// every sink (trajectory.csv, tracker.csv, frames) reads it.

#include <vector>

#include "core/robot_state.h"

namespace formation {

/// What each follower knew of the robot it follows at one instant (FollowedRobot, one array
/// per field, indexed by the follower). Unused for the leader.
struct FollowedStates {
  std::vector<double> x, y, v, theta;  ///< [m], [m], [m/s], [rad]
  std::vector<double> v_dot;           ///< [m/s²]
  std::vector<double> heading_rate;    ///< [rad/s]

  void Resize(int count) {
    for (std::vector<double>* field : {&x, &y, &v, &theta, &v_dot, &heading_rate}) {
      field->assign(count, 0.0);
    }
  }
};

/// Commands and desired positions for all robots at one instant, and the inputs they came from.
struct ControlOutput {
  Commands commands;
  std::vector<double> x_ref;      ///< desired x [m]
  std::vector<double> y_ref;      ///< desired y [m]
  std::vector<double> vbar_sign;  ///< sign of the V̄ each robot used (±1)
  FollowedStates followed;

  void Resize(int count) {
    commands.Resize(count), x_ref.assign(count, 0.0), y_ref.assign(count, 0.0);
    vbar_sign.assign(count, 1.0);
    followed.Resize(count);
  }
};

}  // namespace formation
