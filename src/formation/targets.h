#pragma once
// The formation layer's first half: where each robot should be. The leader's slot target is
// its path; a follower's is its slot in the frame of the robot it follows, from what it
// received of that robot (NOTES.md "Desired positions"). Computed once, the same for every
// law (formation/law_api.h).
//
// Follower targets, q = −d (cos φ, sin φ) in the followed robot ℓ's frame, with ℓ's state,
// its command at the same instant and its measured heading rate θ̇_ℓ:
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

/// A follower's slot as the scene gives it: d, φ and their rates ḋ, φ̇ (LawInputs::slot_*).
struct SlotValues {
  double distance = 0.0, angle = 0.0;            ///< d [m], φ [rad]
  double distance_rate = 0.0, angle_rate = 0.0;  ///< ḋ [m/s], φ̇ [rad/s]
};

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
  /// q, q̇ and q̈ at t [s]; and d, φ, ḋ, φ̇ into *values when given (the rates by the same
  /// central differences).
  SlotMotion At(double t, SlotValues* values = nullptr) const;

 private:
  double d0_, phi0_;
  std::optional<Expression> distance_, angle_;
};

/// The robots [begin, end) of one dependency level (Scene keeps robots in dependency order).
struct LevelRange {
  int begin = 0;
  int end = 0;
};

/// Every robot's slot target, level by level: level 0 is the leader, level n the robots that
/// follow one of level n−1.
class FormationTargets {
 public:
  explicit FormationTargets(const Scene& scene);

  /// The robots of each dependency level.
  const std::vector<LevelRange>& levels() const { return levels_; }
  /// Index of the robot that `robot` follows; −1 for the leader.
  int follows(int robot) const { return follows_[robot]; }

  /// Writes what does not change over a run into *out (sized for the scene): every follower's
  /// d and φ of a fixed shape (rates 0), NaN for the leader's slot and what it received.
  void Start(ControlOutput* out) const;

  /// Computes the targets of the robots [begin, end) of `levels()[level]` at t [s] into
  /// out->x_ref, y_ref (p_d) and out->targets (ṗ_d, p̈_d; d, φ and their rates of followers
  /// whose shape changes), followers' from what they received (out->followed). Writes only
  /// their elements, so parts of a level may be computed on different threads.
  void Compute(int level, int begin, int end, double t, ControlOutput* out) const;

  /// Sets every robot's desired position at t in *out to its true slot: the leader's path, a
  /// follower's slot from the true state of the robot it follows (what the logs and metrics
  /// compare against when sensors are noisy or links late).
  void TrueReferences(double t, const RobotStates& truth, ControlOutput* out) const;

 private:
  LeaderPath path_;
  std::vector<LevelRange> levels_;
  std::vector<int> follows_;
  std::vector<double> slot_x_;  // q in the followed robot's frame [m] (at t = 0 if it moves)
  std::vector<double> slot_y_;
  std::vector<double> distance_, angle_;  // d, φ (at t = 0 if it moves); NaN for the leader
  // The followers whose shape changes over time, by robot index, and per level the range of
  // them in `moving_`: the vectorised loop takes them as fixed, then they are redone.
  std::vector<std::pair<int, SlotShape>> moving_;
  std::vector<std::pair<size_t, size_t>> moving_of_level_;
};

}  // namespace formation
