#pragma once
// The formation testbed's law SDK: the seam between the formation layer and a formation law,
// header-only, with nothing but the standard library. The built-in laws (sliding_mode,
// kanayama) are written against it too, and a plug-in law is one shared library that
// includes it (docs/laws.md; examples/plugin_law/).
//
// At each control instant t_k the formation layer goes through the formation's dependency
// levels (level 0 the leader, level n the robots that follow one of level n−1). For each
// level it
//   1. delivers to each follower what the robot it follows broadcast (over its link),
//   2. computes every robot's slot target p_d, ṗ_d, p̈_d (the leader's from its path, a
//      follower's from what it received; the same for every law),
//   3. calls Compute of each law for that law's robots of the level (a turn-rate law's ω_c
//      becomes θc = θ + ω_c/λθ),
// and holds the commands (Vc, θc) over [t_k, t_k + dt]. A law sees only these
// inputs: never the plant, never the true state.
//
// A plug-in law:
//
//   #include <formation/law_api.h>
//   class PurePursuit : public formation::Law {
//    public:
//     explicit PurePursuit(const std::vector<formation::LawRobot>& robots) { ... }
//     void Compute(const formation::LawInputs& in, const int* robots, int count,
//                  double* memory, const formation::LawOutputs& out) const override { ... }
//   };
//   FORMATION_REGISTER_LAW(PurePursuit, "pure_pursuit", "pure pursuit of the slot",
//                          {{"lookahead", 0.5, 0.0, 100.0, false, "m", "look-ahead distance"}})
//
// built as a shared library and loaded with `formation run scene.yaml --plugin liblaw.so`,
// it is used by robots whose scene says `controller: {law: pure_pursuit, lookahead: 0.8}`.

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace formation {

/// Version of this interface; a plug-in built against another is refused.
/// Version of this interface; a plug-in built against another is refused. 2: laws are told
/// their formation (follows, slot_*), the leader's received_* are NaN, turn-rate laws.
constexpr int kLawApiVersion = 2;

/// What a law's Compute writes as its second command (LawDefinition::output).
enum class LawOutput {
  kHeading,   ///< θc [rad], absolute: LawOutputs::theta_cmd
  kTurnRate,  ///< ω_c [rad/s]: LawOutputs::turn_rate_cmd; the seam sets θc = θ + ω_c/λθ
};

/// A tracking target: p_d, ṗ_d, p̈_d (world frame), as a slot target or the leader's path gives
/// them at one instant.
struct TrackingTarget {
  double x = 0.0;   ///< [m]
  double y = 0.0;   ///< [m]
  double vx = 0.0;  ///< [m/s]
  double vy = 0.0;  ///< [m/s]
  double ax = 0.0;  ///< [m/s²]
  double ay = 0.0;  ///< [m/s²]
};

/// What a law is given at one control instant for the robots of one dependency level. Every
/// array is indexed by robot index (the scene's robots in dependency order: the leader is 0);
/// a law reads the elements of the robots it is called for.
struct LawInputs {
  double t = 0.0;  ///< t_k [s]
  int level = 0;   ///< 0 = the leader; n = followers of robots of level n − 1

  /// What each robot measured of itself (its sensors; the truth with exact sensors).
  const double* x = nullptr;      ///< [m]
  const double* y = nullptr;      ///< [m]
  const double* v = nullptr;      ///< forward speed V [m/s]
  const double* theta = nullptr;  ///< heading θ [rad], continuous

  /// What each follower received from the robot it follows (NaN for the leader): that robot's
  /// measured state, its command, its nominal V̇ = λv (Vc − V) and measured θ̇.
  const double* received_x = nullptr;             ///< [m]
  const double* received_y = nullptr;             ///< [m]
  const double* received_v = nullptr;             ///< [m/s]
  const double* received_theta = nullptr;         ///< [rad]
  const double* received_v_cmd = nullptr;         ///< Vc [m/s]
  const double* received_theta_cmd = nullptr;     ///< θc [rad]
  const double* received_v_dot = nullptr;         ///< [m/s²]
  const double* received_heading_rate = nullptr;  ///< [rad/s]

  /// Each robot's slot target: p_d, ṗ_d, p̈_d (world frame).
  const double* target_x = nullptr;   ///< [m]
  const double* target_y = nullptr;   ///< [m]
  const double* target_vx = nullptr;  ///< [m/s]
  const double* target_vy = nullptr;  ///< [m/s]
  const double* target_ax = nullptr;  ///< [m/s²]
  const double* target_ay = nullptr;  ///< [m/s²]

  /// Each robot's place in the formation. `follows` is the index of the robot it follows (−1
  /// for the leader). Its slot is q = −d (cos φ, sin φ) in the frame of that robot (x ahead, y
  /// to the left), with d and φ now, from the scene's expressions when the formation changes
  /// shape, and their rates ḋ, φ̇ (0 for a fixed shape). NaN for the leader.
  const int* follows = nullptr;
  const double* slot_distance = nullptr;       ///< d [m]
  const double* slot_angle = nullptr;          ///< φ [rad]
  const double* slot_distance_rate = nullptr;  ///< ḋ [m/s]
  const double* slot_angle_rate = nullptr;     ///< φ̇ [rad/s]
};

/// Where a law writes its robots' commands (indexed like LawInputs).
struct LawOutputs {
  double* v_cmd = nullptr;      ///< Vc [m/s]
  double* theta_cmd = nullptr;  ///< θc [rad], absolute (a heading law's)
  /// ω_c [rad/s] (a turn-rate law's, LawOutput::kTurnRate): the seam then sets
  /// θc = θ + ω_c/λθ with θ the heading in LawInputs, so that θ̇ = ω_c at t_k without
  /// disturbance.
  double* turn_rate_cmd = nullptr;
  /// The sign (±1) of the speed the heading command divides by, for the chatter metrics of
  /// laws that have one (sliding_mode's V̄); 1 before Compute, and a law without one leaves it.
  double* vbar_sign = nullptr;
};

/// What a law knows of one of its robots before the run.
struct LawRobot {
  int index = 0;  ///< its robot index
  std::string name;
  std::string key_path;  ///< "leader" or "followers[2]": where the scene gives it, for messages
  int follows = -1;      ///< the index of the robot it follows; −1 for the leader
  bool followed = false;  ///< some robot follows it
  double start_x = 0.0, start_y = 0.0, start_v = 0.0, start_theta = 0.0;  ///< at t = 0
  double lambda_v = 10.0, lambda_theta = 10.0;  ///< the lag rates of its model (1) [1/s]
  /// The limits every law has (controller.v_min, v_max, omega_max, direction); v_max and
  /// omega_max are infinite when not given.
  double v_min = 0.05;
  double v_max = std::numeric_limits<double>::infinity();
  double omega_max = std::numeric_limits<double>::infinity();
  bool forward_only = false;  ///< direction: forward (Vc ≥ 0)
  /// The values of the law's own keys, in the order the law declared them.
  std::vector<double> params;
};

/// One law, for the robots of a scene that use it.
class Law {
 public:
  virtual ~Law() = default;

  /// Called at the start of each run that uses the law, before InitialMemory and the first
  /// Compute (one law object may serve several runs in turn, e.g. both of a comparison).
  virtual void Reset() {}

  /// Doubles of memory the formation layer keeps per robot between control instants (so a
  /// run repeats, and memory goes with the run's state). 0: the law keeps none.
  virtual int memory_width() const { return 0; }
  /// Writes robot `robot`'s memory at t = 0 (memory_width() doubles).
  virtual void InitialMemory(int /*robot*/, double* /*memory*/) const {}
  /// True when Compute may be called for parts of a level from several threads at once (it
  /// then must write only its robots' elements). False: one call per level, on one thread.
  virtual bool thread_safe() const { return true; }

  /// Computes the commands of `robots` (`count` ascending robot indices of in.level, all of
  /// this law) into `out`, and updates their memory: robot i's is memory[i * memory_width()]
  /// and the memory_width() − 1 doubles after it. Throw std::exception to end the run with
  /// status error and your message.
  virtual void Compute(const LawInputs& in, const int* robots, int count, double* memory,
                       const LawOutputs& out) const = 0;
};

/// The name Law had before (law API 1 and 2's first plug-ins): plug-ins written against it
/// still build.
using Controller = Law;

/// One scene key of a law: controller.<name>, default and bounds (min < value ≤ max, or
/// min ≤ value with min_inclusive). A key with `choices` takes one of those words instead
/// (`switch: tanh`): its value in LawRobot::params is the word's index, `default_value` the
/// default's index, and min and max are unused.
struct LawKey {
  LawKey() = default;
  /// A number key (what a braced list {"gain", 1.0, 0.0, 10.0, true, "1/s", "..."} makes).
  LawKey(std::string key_name, double default_number, double low, double high, bool low_inclusive,
         std::string key_unit, std::string help)
      : name(std::move(key_name)),
        default_value(default_number),
        min(low),
        max(high),
        min_inclusive(low_inclusive),
        unit(std::move(key_unit)),
        description(std::move(help)) {}
  /// A choice key: one of `words`, words[default_index] by default.
  static LawKey Choice(std::string key_name, std::vector<std::string> words, int default_index,
                       std::string help) {
    LawKey key;
    key.name = std::move(key_name);
    key.default_value = default_index;
    key.description = std::move(help);
    key.choices = std::move(words);
    return key;
  }

  std::string name;
  double default_value = 0.0;
  double min = 0.0;
  double max = 1e6;
  bool min_inclusive = false;
  std::string unit;         ///< e.g. "1/s"; "" = none
  std::string description;  ///< one line for --help
  std::vector<std::string> choices;  ///< the words of a choice key; empty for a number
};

/// What a law's `warnings` are asked about.
struct LawContext {
  double dt = 0.001;          ///< the control period [s]
  /// False: the scene as such (validate, every run). True: the extra risks of running it on a
  /// rigid-body engine, whose bodies at rest measure speeds of about ±1e-4 m/s.
  bool rigid_bodies = false;
};

/// A law as a plug-in registers it.
struct LawDefinition {
  int api_version = kLawApiVersion;
  std::string name;         ///< controller.law
  std::string description;  ///< one line for --help
  std::vector<LawKey> keys;
  /// Builds the law for its robots (LawRobot::params in the order of `keys`).
  std::function<std::unique_ptr<Law>(const std::vector<LawRobot>& robots)> make;
  LawOutput output = LawOutput::kHeading;  ///< what Compute writes beside Vc
  /// True for a law that only follows (it needs a robot to follow): a scene whose leader
  /// would run it is refused.
  bool follower_only = false;
  /// Optional: warnings about the settings of its robots (valid but suspicious), one line each.
  std::function<std::vector<std::string>(const std::vector<LawRobot>& robots,
                                         const LawContext& context)>
      warnings;
  /// Optional, for a law that reports vbar_sign: what to add when robot's heading command
  /// chatters (a setting that avoids it, e.g. " (controller.low_speed: hysteresis ...)"), or "".
  std::function<std::string(const LawRobot& robot)> chatter_hint;
};

}  // namespace formation

/// Defines the entry point of a plug-in law (one per shared library): `Class` has a
/// constructor from `const std::vector<formation::LawRobot>&`; the keys are a braced list of
/// formation::LawKey. The law writes θc (LawOutputs::theta_cmd).
#define FORMATION_REGISTER_LAW(Class, law_name, law_description, ...)                       \
  FORMATION_REGISTER_LAW_WITH_OUTPUT(Class, law_name, law_description,                      \
                                     formation::LawOutput::kHeading, __VA_ARGS__)

/// The same for a law that writes a turn rate ω_c (LawOutputs::turn_rate_cmd).
#define FORMATION_REGISTER_TURN_RATE_LAW(Class, law_name, law_description, ...)             \
  FORMATION_REGISTER_LAW_WITH_OUTPUT(Class, law_name, law_description,                      \
                                     formation::LawOutput::kTurnRate, __VA_ARGS__)

// The entry's name stays formation_law_plugin_v1 in every API version: it returns a
// LawDefinition whose first member is api_version, so a plug-in built against an older
// version is found and told to rebuild, not taken for a library without a law.
#define FORMATION_REGISTER_LAW_WITH_OUTPUT(Class, law_name, law_description, law_output, ...) \
  extern "C" __attribute__((visibility("default"))) formation::LawDefinition*               \
  formation_law_plugin_v1() {                                                                \
    static formation::LawDefinition definition{                                              \
        formation::kLawApiVersion, law_name, law_description,                                \
        std::vector<formation::LawKey> __VA_ARGS__,                                          \
        [](const std::vector<formation::LawRobot>& robots) -> std::unique_ptr<formation::Law> { \
          return std::make_unique<Class>(robots);                                            \
        },                                                                                   \
        law_output, false, {}, {}};                                                          \
    return &definition;                                                                      \
  }
