#include "laws/kanayama.h"

#include <algorithm>
#include <cmath>

#include <memory>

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

namespace {

class KanayamaLaw final : public Law {
 public:
  explicit KanayamaLaw(const std::vector<LawRobot>& robots) {
    for (const LawRobot& robot : robots) {
      const size_t i = static_cast<size_t>(robot.index);
      if (i >= gains_.size()) gains_.resize(i + 1), start_theta_.resize(i + 1, 0.0);
      KanayamaGains& gains = gains_[i];
      gains.k_x = robot.params.at(0), gains.k_y = robot.params.at(1);
      gains.k_theta = robot.params.at(2);
      gains.v_min = robot.v_min, gains.v_max = robot.v_max, gains.omega_max = robot.omega_max;
      gains.forward_only = robot.forward_only;
      gains.lambda_theta = robot.lambda_theta;
      start_theta_[i] = robot.start_theta;
    }
  }
  int memory_width() const override { return 1; }
  void InitialMemory(int robot, double* memory) const override {
    memory[0] = start_theta_[static_cast<size_t>(robot)];
  }
  void Compute(const LawInputs& in, const int* robots, int count, double* memory,
               const LawOutputs& out) const override {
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

 private:
  std::vector<KanayamaGains> gains_;  // indexed by robot index
  std::vector<double> start_theta_;
};

}  // namespace

LawDefinition KanayamaDefinition() {
  LawDefinition definition;
  definition.name = "kanayama";
  definition.description =
      "Kanayama et al. (1990) tracking law, a classic baseline that knows nothing of the lags "
      "or disturbances";
  definition.keys = {
      {"k_x", 2.0, 0.0, 1e6, false, "1/s", "gain on the along-track error e_x"},
      {"k_y", 4.0, 0.0, 1e6, false, "1/m²", "gain on the cross-track error e_y"},
      {"k_theta", 4.0, 0.0, 1e6, false, "1/m", "gain on sin of the heading error e_θ"},
  };
  definition.make = [](const std::vector<LawRobot>& robots) -> std::unique_ptr<Law> {
    return std::make_unique<KanayamaLaw>(robots);
  };
  return definition;
}

KanayamaGains DefaultKanayamaGains() {
  const LawDefinition definition = KanayamaDefinition();
  KanayamaGains gains;
  gains.k_x = definition.keys.at(0).default_value;
  gains.k_y = definition.keys.at(1).default_value;
  gains.k_theta = definition.keys.at(2).default_value;
  return gains;
}

}  // namespace formation
