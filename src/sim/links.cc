#include "sim/links.h"

namespace formation {

Links::Links(const Scene& scene) {
  for (const RobotSpec& robot : scene.robots) {
    follows_.push_back(robot.follows.empty() ? -1 : robot.follows_index);
    lambda_v_.push_back(robot.lag.lambda_v);
  }
}

void Links::Deliver(LevelRange range, const RobotStates& sent, const Commands& commands,
                    const std::vector<double>& heading_rates, FollowedStates* received) const {
  // Gathered into contiguous arrays, so that the controller's follower loop vectorises.
  for (int i = range.begin; i < range.end; ++i) {
    const int l = follows_[i];
    received->x[i] = sent.x[l];
    received->y[i] = sent.y[l];
    received->v[i] = sent.v[l];
    received->theta[i] = sent.theta[l];
    received->v_dot[i] = lambda_v_[l] * (commands.v_cmd[l] - sent.v[l]);
    received->heading_rate[i] = heading_rates[l];
  }
}

}  // namespace formation
