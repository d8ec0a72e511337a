#include "laws/lpsi.h"

#include <algorithm>
#include <cmath>
#include <memory>

namespace formation {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Into (−π, π].
double Wrap(double angle) {
  double wrapped = std::remainder(angle, 2.0 * kPi);
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

class LpsiLaw final : public Law {
 public:
  explicit LpsiLaw(const std::vector<LawRobot>& robots) {
    for (const LawRobot& robot : robots) {
      if (static_cast<size_t>(robot.index) >= gains_.size()) gains_.resize(robot.index + 1);
      LpsiGains& gains = gains_[static_cast<size_t>(robot.index)];
      gains.k_l = robot.params.at(0);
      gains.k_psi = robot.params.at(1);
      gains.offset = robot.params.at(2);
      gains.v_max = robot.v_max;
      gains.omega_max = robot.omega_max;
      gains.forward_only = robot.forward_only;
    }
  }

  void Compute(const LawInputs& in, const int* robots, int count, double* /*memory*/,
               const LawOutputs& out) const override {
    for (int r = 0; r < count; ++r) {
      const int i = robots[r];
      LpsiInputs robot;
      robot.x = in.x[i], robot.y = in.y[i], robot.theta = in.theta[i];
      robot.leader_x = in.received_x[i], robot.leader_y = in.received_y[i];
      robot.leader_theta = in.received_theta[i];
      robot.leader_v = in.received_v[i];
      robot.leader_heading_rate = in.received_heading_rate[i];
      robot.distance = in.slot_distance[i], robot.angle = in.slot_angle[i];
      robot.distance_rate = in.slot_distance_rate[i], robot.angle_rate = in.slot_angle_rate[i];
      const LpsiCommand command = LpsiStep(robot, gains_[static_cast<size_t>(i)]);
      out.v_cmd[i] = command.v_cmd;
      out.turn_rate_cmd[i] = command.turn_rate;
    }
  }

 private:
  std::vector<LpsiGains> gains_;  // indexed by robot index
};

}  // namespace

LpsiCommand LpsiStep(const LpsiInputs& in, const LpsiGains& gains) {
  const double delta = gains.offset;
  const double c_theta = std::cos(in.theta), s_theta = std::sin(in.theta);
  const double c_l = std::cos(in.leader_theta), s_l = std::sin(in.leader_theta);
  // The control point, seen from the robot followed: r = R(θ_L)ᵀ (c − p_L) = −l e(ψ).
  const double cx = in.x + delta * c_theta - in.leader_x;
  const double cy = in.y + delta * s_theta - in.leader_y;
  const double rx = c_l * cx + s_l * cy;
  const double ry = -s_l * cx + c_l * cy;
  const double l = std::hypot(rx, ry);
  const double psi = std::atan2(-ry, -rx);
  // The slot q = −d e(φ), its rate, and the target u = q + (δ, 0).
  const double c_phi = std::cos(in.angle), s_phi = std::sin(in.angle);
  const double qx = -in.distance * c_phi, qy = -in.distance * s_phi;
  const double qdx = -in.distance_rate * c_phi + in.distance * in.angle_rate * s_phi;
  const double qdy = -in.distance_rate * s_phi - in.distance * in.angle_rate * c_phi;
  const double ux = qx + delta, uy = qy;
  const double l_star = std::hypot(ux, uy);
  const double psi_star = std::atan2(-uy, -ux);
  const double l_star_rate = (ux * qdx + uy * qdy) / l_star;
  const double psi_star_rate = (ux * qdy - uy * qdx) / (l_star * l_star);
  const double l_rate = l_star_rate + gains.k_l * (l_star - l);
  const double psi_rate = psi_star_rate + gains.k_psi * Wrap(psi_star - psi);
  const double alpha = in.leader_theta + psi;
  const double c_a = std::cos(alpha), s_a = std::sin(alpha);
  // ċ* = v_L e(θ_L) − ω_L l J e(α) − l̇ e(α) − l ψ̇ J e(α), J e(α) = (−sin α, cos α).
  const double turn = in.leader_heading_rate * l + l * psi_rate;
  const double cdx = in.leader_v * c_l + turn * s_a - l_rate * c_a;
  const double cdy = in.leader_v * s_l - turn * c_a - l_rate * s_a;
  double v = c_theta * cdx + s_theta * cdy;
  double omega = (-s_theta * cdx + c_theta * cdy) / delta;
  if (std::isfinite(gains.v_max)) v = std::clamp(v, -gains.v_max, gains.v_max);
  if (gains.forward_only) v = std::max(v, 0.0);
  if (std::isfinite(gains.omega_max)) omega = std::clamp(omega, -gains.omega_max, gains.omega_max);
  return {v, omega};
}

LawDefinition LpsiDefinition() {
  LawDefinition definition;
  definition.name = "lpsi";
  definition.description =
      "Desai, Ostrowski & Kumar (2001) l-psi control, the classic distance-angle law (a "
      "follower law; it commands a turn rate)";
  definition.keys = {
      {"k_l", 1.0, 0.0, 1e6, false, "1/s", "gain on the distance error l* − l"},
      {"k_psi", 1.0, 0.0, 1e6, false, "1/s", "gain on the bearing error ψ* − ψ"},
      {"offset", 0.1, 0.0, 10.0, false, "m", "δ, the control point ahead of the axle"},
  };
  definition.make = [](const std::vector<LawRobot>& robots) -> std::unique_ptr<Law> {
    return std::make_unique<LpsiLaw>(robots);
  };
  definition.output = LawOutput::kTurnRate;
  definition.follower_only = true;
  return definition;
}

}  // namespace formation
