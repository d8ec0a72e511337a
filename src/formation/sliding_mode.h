#pragma once
// The formation layer: the sliding-mode tracking law of NOTES.md, applied to the leader (which
// tracks its path) and to every follower (which tracks its slot in the frame of the robot it
// follows). It speaks only the paper's variables: states (x, y, V, θ) in, (Vc, θc) out. It
// never knows which plant backend realises its commands.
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
//
// Follower targets (NOTES.md "Desired positions"), q = −d (cos φ, sin φ) in the followed robot ℓ's
// frame, with ℓ's state, its command at the same instant and its measured heading rate θ̇_ℓ:
//   p_d = p_ℓ + R(θ_ℓ) q
//   ṗ_d = V_ℓ (cos θ_ℓ, sin θ_ℓ) + θ̇_ℓ R(θ_ℓ) J q + R(θ_ℓ) q̇
//   p̈_d = R(θ_ℓ) (V̇_ℓ, V_ℓ θ̇_ℓ) − θ̇_ℓ² R(θ_ℓ) q + 2 θ̇_ℓ R(θ_ℓ) J q̇ + R(θ_ℓ) q̈,
//   V̇_ℓ = λv_ℓ (Vc_ℓ − V_ℓ),  θ̈_ℓ taken as 0
// where q̇ and q̈ are zero for a fixed shape and, when d(t) or φ(t) are expressions in t,
// central differences of q(t) with h = 5e-4 s (as for the leader's path).

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/control_output.h"
#include "core/reference_path.h"
#include "core/robot_state.h"
#include "input/expression.h"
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

/// What a follower knows of the robot it follows at one control instant (NOTES.md).
struct FollowedRobot {
  double x = 0.0;             ///< [m]
  double y = 0.0;             ///< [m]
  double v = 0.0;             ///< [m/s]
  double theta = 0.0;         ///< [rad]
  double v_dot = 0.0;         ///< nominal V̇ = λv (Vc − V) [m/s²]
  double heading_rate = 0.0;  ///< measured θ̇ [rad/s]
};

/// A follower's slot q in the followed robot's frame, and its derivatives q̇, q̈ (zero for a
/// fixed shape).
struct SlotMotion {
  double x = 0.0, y = 0.0;    ///< q [m]
  double vx = 0.0, vy = 0.0;  ///< q̇ [m/s]
  double ax = 0.0, ay = 0.0;  ///< q̈ [m/s²]
};

/// The target of a follower whose slot moves as `slot` in `followed`'s frame.
TrackingTarget SlotTarget(const FollowedRobot& followed, const SlotMotion& slot);

/// q(t) = −d(t) (cos φ(t), sin φ(t)) and its derivatives for a follower whose distance and
/// angle may be expressions in t.
class SlotShape {
 public:
  /// `distance` and `angle` are expressions in t, or "" for the constants `d0` and `phi0`.
  SlotShape(double d0, double phi0, const std::string& distance, const std::string& angle);
  /// True when d and φ are constant: q̇ = q̈ = 0.
  bool fixed() const { return !distance_ && !angle_; }
  /// q only (the true slot the logs compare against).
  void Position(double t, double* qx, double* qy) const;
  /// q, q̇ and q̈ at t [s].
  SlotMotion At(double t) const;

 private:
  double d0_, phi0_;
  std::optional<Expression> distance_, angle_;
};

/// What the law remembers between control instants: each robot's direction s of
/// low_speed: hysteresis (±1). The controller itself stays a const function of its inputs.
struct ControllerMemory {
  std::vector<double> direction;  ///< s per robot (±1)
};

/// The robots [begin, end) of one dependency level (Scene keeps robots in dependency order).
struct LevelRange {
  int begin = 0;
  int end = 0;
};

/// The law for a whole scene. Robots are computed level by level: level 0 is the leader, level
/// n the robots that follow one of level n−1, so each follower uses the command its followed
/// robot computed at the same instant.
class FormationController {
 public:
  explicit FormationController(const Scene& scene);

  /// The robots of each dependency level.
  const std::vector<LevelRange>& levels() const { return levels_; }
  /// Index of the robot that `robot` follows; −1 for the leader.
  int follows(int robot) const { return follows_[robot]; }

  /// The memory at t = 0: each robot's s is the sign of its start speed (+1 for 0).
  ControllerMemory InitialMemory() const;

  /// Computes the commands and desired positions of the robots [begin, end) of
  /// `levels()[level]` at time t [s] from `states` (what each robot measured of itself) and,
  /// for followers, what they received from the robot they follow (out->followed, filled by
  /// the communicate stage), and updates their directions in *memory. It reads nothing of
  /// other robots and writes only their elements, so parts of a level may be computed on
  /// different threads.
  void ComputeRobots(int level, int begin, int end, double t, const RobotStates& states,
                     ControllerMemory* memory, ControlOutput* out) const;

  /// Replaces the followers' desired positions at t in *out by their true slots: from the
  /// true states of the robots they follow (what the logs and metrics compare against when
  /// sensors are noisy or links late). The leader's stays its path.
  void TrueReferences(double t, const RobotStates& truth, ControlOutput* out) const;

 private:
  LeaderPath path_;
  std::vector<LevelRange> levels_;
  std::vector<int> follows_;
  std::vector<double> slot_x_;  // q in the followed robot's frame [m] (at t = 0 if it moves)
  std::vector<double> slot_y_;
  // The followers whose shape changes over time, by robot index, and per level the range of
  // them in `moving_`: the vectorised loop takes them as fixed, then they are redone.
  std::vector<std::pair<int, SlotShape>> moving_;
  std::vector<std::pair<size_t, size_t>> moving_of_level_;
  // Per-robot gains, one array per field so the follower loop vectorises (ControllerParams
  // and LagParams of robot i, field by field).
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
