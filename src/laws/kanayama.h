#pragma once
// `kanayama`: the tracking law of Kanayama, Kimura, Miyazaki and Noguchi (1990), the classic
// baseline formation-control papers compare against, applied to each robot's slot target
// (formation/targets.h) like the paper's law. It knows nothing of the lags or the
// disturbance bound: that is the point of comparing it with the robust law.
//
// For a robot at (x, y, θ) with slot target p_d, ṗ_d, p̈_d:
//   v_r = |ṗ_d|;  if v_r ≥ v_min: θ_r = atan2(ṗ_d,y, ṗ_d,x), ω_r = (ṗ_d × p̈_d) / v_r²
//                 else θ_r = the θ_r of the previous step (first: the start heading), ω_r = 0
//   Δ = p_d − p;  e_x = cos θ Δx + sin θ Δy;  e_y = −sin θ Δx + cos θ Δy
//   e_θ = atan2(sin(θ_r − θ), cos(θ_r − θ))
//   V = v_r cos e_θ + k_x e_x;  ω = ω_r + v_r (k_y e_y + k_θ sin e_θ)
//   Vc = V, θc = θ + ω/λθ (so that θ̇ = ω without disturbance), then the limits every law
//   has: Vc ∈ [−v_max, v_max], Vc ≥ 0 under direction: forward, ω/λθ ∈ [−ω_max/λθ, ω_max/λθ].
// Its memory is θ_r.

#include <limits>
#include <vector>

#include "formation/law_api.h"

namespace formation {

/// Gains and limits of one robot's kanayama law (the gains' defaults are the keys' in
/// KanayamaDefinition, DefaultKanayamaGains()).
struct KanayamaGains {
  double k_x = 0.0;      ///< [1/s]
  double k_y = 0.0;      ///< [1/m²]
  double k_theta = 0.0;  ///< [1/m]
  double v_min = 0.05;   ///< below this |ṗ_d| the reference heading is held [m/s]
  double v_max = std::numeric_limits<double>::infinity();      ///< |Vc| limit [m/s]; inf = none
  double omega_max = std::numeric_limits<double>::infinity();  ///< |ω| limit [rad/s]; inf = none
  bool forward_only = false;
  double lambda_theta = 10.0;  ///< the heading lag λθ the command is mapped through [1/s]
};

/// One robot's command.
struct KanayamaCommand {
  double v_cmd = 0.0;
  double theta_cmd = 0.0;
  double theta_r = 0.0;  ///< the reference heading, kept as memory
};

/// The kanayama command of a robot at (x, y, θ) tracking `target`, with the θ_r kept from the
/// previous step.
KanayamaCommand KanayamaStep(double x, double y, double theta, const TrackingTarget& target,
                             const KanayamaGains& gains, double kept_theta_r);

/// The law's entry: name, keys (k_x, k_y, k_theta), its factory. Its memory is θ_r.
LawDefinition KanayamaDefinition();

/// The gains of a robot that gives none of kanayama's keys (a scene's v_min and no limits).
KanayamaGains DefaultKanayamaGains();

}  // namespace formation
