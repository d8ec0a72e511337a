#include "formation/kanayama.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "scene/law_schema.h"

namespace formation {

KanayamaCommand KanayamaStep(double x, double y, double theta, const TrackingTarget& target,
                             const KanayamaGains& gains, double kept_theta_r) {
  const double v_r = std::hypot(target.vx, target.vy);
  double theta_r = kept_theta_r;
  double omega_r = 0.0;
  if (v_r >= gains.v_min) {
    theta_r = std::atan2(target.vy, target.vx);
    omega_r = (target.vx * target.ay - target.vy * target.ax) / (v_r * v_r);
  }
  const double s = std::sin(theta), c = std::cos(theta);
  const double dx = target.x - x, dy = target.y - y;
  const double e_x = c * dx + s * dy;
  const double e_y = -s * dx + c * dy;
  const double e_theta = std::atan2(std::sin(theta_r - theta), std::cos(theta_r - theta));
  double v = v_r * std::cos(e_theta) + gains.k_x * e_x;
  double omega = omega_r + v_r * (gains.k_y * e_y + gains.k_theta * std::sin(e_theta));
  if (std::isfinite(gains.v_max)) v = std::clamp(v, -gains.v_max, gains.v_max);
  if (gains.forward_only) v = std::max(v, 0.0);
  double increment = omega / gains.lambda_theta;
  if (std::isfinite(gains.omega_max)) {
    const double max_increment = gains.omega_max / gains.lambda_theta;
    increment = std::clamp(increment, -max_increment, max_increment);
  }
  KanayamaCommand command;
  command.v_cmd = v;
  command.theta_cmd = theta + increment;
  command.theta_r = theta_r;
  return command;
}

KanayamaLaw::KanayamaLaw(const Scene& scene, const std::vector<int>& robots)
    : gains_(scene.robots.size()), start_theta_(scene.robots.size(), 0.0) {
  const std::shared_ptr<const LawSchema> schema = FindLawSchema("kanayama");
  FORMATION_DEMAND(schema && schema->keys.size() == 3);
  for (const int i : robots) {
    const RobotSpec& robot = scene.robots[static_cast<size_t>(i)];
    const ControllerParams& c = robot.controller;
    FORMATION_DEMAND(c.law == "kanayama" && c.params().size() == 3);
    KanayamaGains& gains = gains_[static_cast<size_t>(i)];
    gains.k_x = c.params()[0], gains.k_y = c.params()[1], gains.k_theta = c.params()[2];
    gains.v_min = c.v_min, gains.v_max = c.v_max, gains.omega_max = c.omega_max;
    gains.forward_only = c.direction == Direction::kForward;
    gains.lambda_theta = robot.lag.lambda_theta;
    start_theta_[static_cast<size_t>(i)] = robot.start.theta;
  }
}

void KanayamaLaw::InitialMemory(int robot, double* memory) const {
  memory[0] = start_theta_[static_cast<size_t>(robot)];
}

void KanayamaLaw::Compute(const LawInputs& in, const int* robots, int count, double* memory,
                          const LawOutputs& out) const {
  for (int r = 0; r < count; ++r) {
    const int i = robots[r];
    TrackingTarget target;
    target.x = in.target_x[i], target.y = in.target_y[i];
    target.vx = in.target_vx[i], target.vy = in.target_vy[i];
    target.ax = in.target_ax[i], target.ay = in.target_ay[i];
    const KanayamaCommand command =
        KanayamaStep(in.x[i], in.y[i], in.theta[i], target, gains_[static_cast<size_t>(i)],
                     memory[i]);
    out.v_cmd[i] = command.v_cmd;
    out.theta_cmd[i] = command.theta_cmd;
    memory[i] = command.theta_r;
  }
}

}  // namespace formation
