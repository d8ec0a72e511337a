#pragma once
// `lpsi`: the l-ψ control of Desai, Ostrowski and Kumar, "Modeling and control of formations
// of nonholonomic mobile robots", IEEE Trans. Robotics and Automation 17(6), 2001: the classic
// distance-angle law, and the paper's direct peer. A follower law: it steers a control point
// c = p + δ e(θ) ahead of the axle so that its distance l and bearing ψ, seen from the robot
// followed, converge to the slot's, and commands a turn rate. It knows nothing of the lags or
// the disturbances.
//
// With e(a) = (cos a, sin a), J e(a) = (−sin a, cos a), wrap to (−π, π], and what the follower
// received of the robot it follows: p_L, θ_L, v_L (speed) and ω_L (heading rate):
//   r = R(θ_L)ᵀ (c − p_L);  l = |r|, ψ = atan2(−r_y, −r_x), so that r = −l e(ψ)
//   q = −d e(φ) (the slot in the followed robot's frame), q̇ from ḋ and φ̇
//   u = q + (δ, 0): the slot shifted by δ along the followed robot's heading, so that the
//       axle centre lies on the slot when the two headings agree
//   l* = |u|, ψ* = atan2(−u_y, −u_x);  l̇* = (u · q̇)/l*,  ψ̇* = (u × q̇)/l*²
//   l̇ = l̇* + k_l (l* − l),  ψ̇ = ψ̇* + k_psi wrap(ψ* − ψ);  α = θ_L + ψ
//   ċ* = v_L e(θ_L) − ω_L l J e(α) − l̇ e(α) − l ψ̇ J e(α)
//   v = e(θ) · ċ*,  ω = (J e(θ) · ċ*)/δ
// then kanayama's limits: v ∈ [−v_max, v_max], v ≥ 0 under direction: forward,
// ω ∈ [−ω_max, ω_max]. Its output is the turn rate ω (LawOutput::kTurnRate).

#include <limits>
#include <vector>

#include "formation/law_api.h"

namespace formation {

/// What one lpsi follower knows at a control instant: its own pose, what it received of the
/// robot it follows, and its slot.
struct LpsiInputs {
  double x = 0.0, y = 0.0, theta = 0.0;                              ///< p [m], θ [rad]
  double leader_x = 0.0, leader_y = 0.0, leader_theta = 0.0;         ///< p_L [m], θ_L [rad]
  double leader_v = 0.0, leader_heading_rate = 0.0;                  ///< v_L [m/s], ω_L [rad/s]
  double distance = 1.0, angle = 0.0;                                ///< d [m], φ [rad]
  double distance_rate = 0.0, angle_rate = 0.0;                      ///< ḋ [m/s], φ̇ [rad/s]
};

/// One follower's gains (the defaults are the keys' in LpsiDefinition) and limits.
struct LpsiGains {
  double k_l = 0.0;     ///< [1/s]
  double k_psi = 0.0;   ///< [1/s]
  double offset = 0.0;  ///< δ [m]
  double v_max = std::numeric_limits<double>::infinity();      ///< |v| limit [m/s]
  double omega_max = std::numeric_limits<double>::infinity();  ///< |ω| limit [rad/s]
  bool forward_only = false;
};

/// (v, ω): the l-ψ command, limits applied.
struct LpsiCommand {
  double v_cmd = 0.0;      ///< [m/s]
  double turn_rate = 0.0;  ///< ω_c [rad/s]
};

/// The l-ψ command of the equations above.
LpsiCommand LpsiStep(const LpsiInputs& in, const LpsiGains& gains);

/// The law's entry: name, keys (k_l, k_psi, offset), turn-rate output, follower only.
LawDefinition LpsiDefinition();

}  // namespace formation
