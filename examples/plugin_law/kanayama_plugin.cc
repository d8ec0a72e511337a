// The kanayama baseline written again as a C++ plug-in, from the SDK alone (formation/law_api.h):
// it gives the built-in `kanayama` law's trajectory to the bit (tests/app/plugin_test.cc).
// Its memory is each robot's reference heading θ_r, kept by the formation layer.

#include <formation/law_api.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

class KanayamaPlugin : public formation::Law {
 public:
  explicit KanayamaPlugin(const std::vector<formation::LawRobot>& robots) {
    for (const formation::LawRobot& robot : robots) {
      if (static_cast<size_t>(robot.index) >= robots_.size()) robots_.resize(robot.index + 1);
      robots_[robot.index] = robot;
    }
  }

  int memory_width() const override { return 1; }
  void InitialMemory(int robot, double* memory) const override {
    memory[0] = robots_[robot].start_theta;
  }

  void Compute(const formation::LawInputs& in, const int* robots, int count, double* memory,
               const formation::LawOutputs& out) const override {
    for (int r = 0; r < count; ++r) {
      const int i = robots[r];
      const formation::LawRobot& robot = robots_[i];
      const double k_x = robot.params[0], k_y = robot.params[1], k_theta = robot.params[2];
      const double vx = in.target_vx[i], vy = in.target_vy[i];
      const double v_r = std::hypot(vx, vy);
      double theta_r = memory[i];
      double omega_r = 0.0;
      if (v_r >= robot.v_min) {
        theta_r = std::atan2(vy, vx);
        omega_r = (vx * in.target_ay[i] - vy * in.target_ax[i]) / (v_r * v_r);
      }
      memory[i] = theta_r;
      const double theta = in.theta[i];
      const double s = std::sin(theta), c = std::cos(theta);
      const double dx = in.target_x[i] - in.x[i], dy = in.target_y[i] - in.y[i];
      const double e_x = c * dx + s * dy;
      const double e_y = -s * dx + c * dy;
      const double e_theta = std::atan2(std::sin(theta_r - theta), std::cos(theta_r - theta));
      double v = v_r * std::cos(e_theta) + k_x * e_x;
      const double omega = omega_r + v_r * (k_y * e_y + k_theta * std::sin(e_theta));
      if (std::isfinite(robot.v_max)) v = std::clamp(v, -robot.v_max, robot.v_max);
      if (robot.forward_only) v = std::max(v, 0.0);
      double increment = omega / robot.lambda_theta;
      if (std::isfinite(robot.omega_max)) {
        const double limit = robot.omega_max / robot.lambda_theta;
        increment = std::clamp(increment, -limit, limit);
      }
      out.v_cmd[i] = v;
      out.theta_cmd[i] = theta + increment;
    }
  }

 private:
  std::vector<formation::LawRobot> robots_;  // by robot index
};

}  // namespace

FORMATION_REGISTER_LAW(KanayamaPlugin, "kanayama_plugin",
                       "Kanayama et al. (1990), written again as a plug-in (example)",
                       {{"k_x", 2.0, 0.0, 1e6, false, "1/s", "gain on e_x"},
                        {"k_y", 4.0, 0.0, 1e6, false, "1/m²", "gain on e_y"},
                        {"k_theta", 4.0, 0.0, 1e6, false, "1/m", "gain on sin e_θ"}})
