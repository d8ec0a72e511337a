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

#include <vector>

#include "core/reference_path.h"
#include "formation/law_api.h"
#include "scene/scene.h"

namespace formation {

/// One robot's command.
struct RobotCommand {
  double v_cmd = 0.0;      ///< Vc [m/s]
  double theta_cmd = 0.0;  ///< θc [rad], absolute
  double vbar_sign = 1.0;  ///< sign of the V̄ used (±1); under hysteresis, the robot's new s
};

/// The sliding-mode command for a robot at (x, y, V, θ) tracking `target` (NOTES.md), with
/// `direction` the robot's kept direction s (±1; used by low_speed: hysteresis only).
RobotCommand SlidingModeCommand(double x, double y, double v, double theta,
                                const TrackingTarget& target, const ControllerParams& gains,
                                const LagParams& lag, double direction = 1.0);

/// The sliding-mode law for the robots of a scene that use it (formation/law_api.h). Its memory
/// is each robot's direction s of low_speed: hysteresis (±1), initially the sign of its start
/// speed (+1 for 0).
class SlidingModeLaw : public Controller {
 public:
  SlidingModeLaw(const Scene& scene, const std::vector<int>& robots);
  int memory_width() const override { return 1; }
  void InitialMemory(int robot, double* memory) const override;
  void Compute(const LawInputs& in, const int* robots, int count, double* memory,
               const LawOutputs& out) const override;

 private:
  // Per-robot gains (indexed by robot index), one array per field so the loop vectorises.
  std::vector<double> lambda_, k_, switch_slope_, v_min_, v_max_, omega_max_;
  std::vector<double> use_sign_;    // 1 for switch: sign, 0 for tanh
  std::vector<double> hysteresis_;  // 1 for low_speed: hysteresis, 0 for paper
  std::vector<double> forward_;     // 1 for direction: forward, 0 for both
  std::vector<double> start_v_;     // start speed [m/s], for the initial direction
  std::vector<double> lambda_v_, lambda_theta_;
  ControllerParams Gains(int i) const;
  LagParams Lag(int i) const { return {lambda_v_[i], lambda_theta_[i]}; }
};

}  // namespace formation
