#pragma once
// The paper's law, `sliding_mode`: the sliding-mode tracking law of NOTES.md, applied to the
// leader (which tracks its path) and to every follower (which tracks its slot in the frame of
// the robot it follows), each from its slot target (formation/targets.h). It speaks only the
// paper's variables: states (x, y, V, θ) in, (Vc, θc) out.
//
// Tracking law (NOTES.md "Sliding-mode tracking law"; errata 1 and 2 applied):
//   e = p − p_d,  s = ė + λ e,  σ = tanh(β ·) or sign
//   a* = p̈_d − λ ė − k σ(s)                       (componentwise)
//   [a_t; a_n] = R(θ)ᵀ a*
//   Vc = V + a_t / λv,   θc = θ + a_n / (λθ V̄)
//   optional limits: Vc ∈ [−v_max, v_max], θc − θ ∈ [−ω_max/λθ, ω_max/λθ]
//
// V̄, the speed the heading command divides by (Remark 1; docs/controller.md says why there
// are three forms):
//   low_speed: paper       V̄ = V if |V| ≥ ε else ε·sgn(V), sgn(0) = +1
//   low_speed: hysteresis  V̄ = V if |V| ≥ ε else ε·s, where the robot's direction s is
//                          +1 once V ≥ ε, −1 once V ≤ −ε, and kept in between (s starts as
//                          the sign of the start speed, +1 for 0)
//   direction: forward     Vc = max(Vc, 0) after the v_max clamp, V̄ = V if V ≥ ε else ε
// The sign of V̄ is the direction the robot steers for; ControlOutput::vbar_sign reports it.

#include <limits>
#include <vector>

#include "formation/law_api.h"

namespace formation {

/// One robot's gains, limits and lags (the defaults are the keys' in SlidingModeDefinition,
/// DefaultSlidingModeGains()).
struct SlidingModeGains {
  double lambda = 0.0;        ///< sliding-surface slope λ [1/s]
  double k = 0.0;             ///< switching gain [m/s²]
  bool use_sign = false;      ///< switch: sign (else tanh)
  double switch_slope = 0.0;  ///< β of tanh(β s) [s/m]
  double v_min = 0.05;        ///< ε, the |V| floor [m/s]
  double v_max = std::numeric_limits<double>::infinity();      ///< |Vc| limit [m/s]
  double omega_max = std::numeric_limits<double>::infinity();  ///< |λθ(θc−θ)| limit [rad/s]
  bool hysteresis = false;    ///< low_speed: hysteresis (else paper)
  bool forward = false;       ///< direction: forward
  double lambda_v = 10.0, lambda_theta = 10.0;  ///< the lags it inverts [1/s]
};

/// One robot's command.
struct RobotCommand {
  double v_cmd = 0.0;      ///< Vc [m/s]
  double theta_cmd = 0.0;  ///< θc [rad], absolute
  double vbar_sign = 1.0;  ///< sign of the V̄ used (±1); under hysteresis, the robot's new s
};

/// The sliding-mode command for a robot at (x, y, V, θ) tracking `target` (NOTES.md), with
/// `direction` the robot's kept direction s (±1; used by low_speed: hysteresis only).
RobotCommand SlidingModeCommand(double x, double y, double v, double theta,
                                const TrackingTarget& target, const SlidingModeGains& gains,
                                double direction = 1.0);

/// The law's entry: keys lambda, k, switch (tanh | sign), switch_slope, low_speed (paper |
/// hysteresis); its factory; its warnings. Its memory is each robot's direction s of
/// low_speed: hysteresis (±1), initially the sign of its start speed (+1 for 0).
LawDefinition SlidingModeDefinition();

/// The gains of a robot that gives none of its keys (no limits, lags 10/s).
SlidingModeGains DefaultSlidingModeGains();

}  // namespace formation
