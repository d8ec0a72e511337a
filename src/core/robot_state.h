#pragma once
// The paper's variables, shared by the formation layer and every plant backend. Plain data in
// structure-of-arrays form (index = robot index in Scene::robots), so loops over many robots
// vectorise.

#include <vector>

namespace formation {

/// Measured states of all robots at one instant (world frame).
struct RobotStates {
  std::vector<double> x;      ///< [m]
  std::vector<double> y;      ///< [m]
  std::vector<double> v;      ///< forward speed [m/s]; negative when driving backwards
  std::vector<double> theta;  ///< heading [rad], continuous (never wrapped)

  void Resize(int count) {
    x.assign(count, 0.0), y.assign(count, 0.0), v.assign(count, 0.0), theta.assign(count, 0.0);
  }
  int size() const { return static_cast<int>(x.size()); }
};

/// Commands of all robots, held by the plant over one control period.
struct Commands {
  std::vector<double> v_cmd;      ///< Vc, commanded speed [m/s]
  std::vector<double> theta_cmd;  ///< θc, commanded absolute heading [rad]

  void Resize(int count) { v_cmd.assign(count, 0.0), theta_cmd.assign(count, 0.0); }
};

}  // namespace formation
