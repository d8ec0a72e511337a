// A formation law as a C++ plug-in: pure pursuit of the slot. Each robot steers along the arc
// through a goal point ahead of its slot target, g = p_d + T ṗ_d, at a speed that grows with
// the distance to it:
//   L = |g − p|,  α = atan2(g − p) − θ (wrapped),  V = v_r + k_v L cos α  (v_r = |ṗ_d|)
//   ω = 2 V sin α / L (the arc's curvature 2 sin α / L times V),  θc = θ + ω/λθ
// with the limits every law has (v_max, direction: forward, omega_max).
//
// Build it out of tree against an installed formation (README.md here), then
//   formation run scene.yaml --plugin ./build/libpure_pursuit.so
// with `controller: {law: pure_pursuit, lookahead: 0.1}` in the scene. A simple law, not a good
// one: on scenes/baseline_square.yaml it ends 0.05-0.7 m from the slots (kanayama: 0.06-0.17 m,
// the paper's law: 1 mm); it is here to show the SDK.

#include <formation/law_api.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

class PurePursuit : public formation::Law {
 public:
  explicit PurePursuit(const std::vector<formation::LawRobot>& robots) {
    for (const formation::LawRobot& robot : robots) {
      if (static_cast<size_t>(robot.index) >= robots_.size()) robots_.resize(robot.index + 1);
      robots_[robot.index] = robot;
    }
  }

  void Compute(const formation::LawInputs& in, const int* robots, int count, double*,
               const formation::LawOutputs& out) const override {
    for (int r = 0; r < count; ++r) {
      const int i = robots[r];
      const formation::LawRobot& robot = robots_[i];
      const double lookahead = robot.params[0], k_v = robot.params[1];
      const double goal_x = in.target_x[i] + lookahead * in.target_vx[i];
      const double goal_y = in.target_y[i] + lookahead * in.target_vy[i];
      const double dx = goal_x - in.x[i], dy = goal_y - in.y[i];
      const double distance = std::hypot(dx, dy);
      const double alpha = std::remainder(std::atan2(dy, dx) - in.theta[i], 2.0 * kPi);
      const double v_r = std::hypot(in.target_vx[i], in.target_vy[i]);
      double v = v_r + k_v * distance * std::cos(alpha);
      if (std::isfinite(robot.v_max)) v = std::clamp(v, -robot.v_max, robot.v_max);
      if (robot.forward_only) v = std::max(v, 0.0);
      const double omega = distance > 1e-9 ? 2.0 * v * std::sin(alpha) / distance : 0.0;
      double increment = omega / robot.lambda_theta;
      if (std::isfinite(robot.omega_max)) {
        const double limit = robot.omega_max / robot.lambda_theta;
        increment = std::clamp(increment, -limit, limit);
      }
      out.v_cmd[i] = v;
      out.theta_cmd[i] = in.theta[i] + increment;
    }
  }

 private:
  std::vector<formation::LawRobot> robots_;  // by robot index
};

}  // namespace

FORMATION_REGISTER_LAW(PurePursuit, "pure_pursuit",
                       "pure pursuit of a goal point ahead of the slot (example plug-in)",
                       {{"lookahead", 0.1, 0.0, 100.0, true, "s",
                         "how far ahead of the slot target the goal is, in time along ṗ_d"},
                        {"k_v", 3.0, 0.0, 1e6, true, "1/s", "speed gain on the distance to the goal"}})
