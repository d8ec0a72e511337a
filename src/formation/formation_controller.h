#pragma once
// The formation layer for a whole scene: the slot targets (formation/targets.h), then each
// robot's law (formation/law_api.h, from the registry of formation/laws.h) on them, level by
// level, so each follower uses the command its followed robot computed at the same instant.
// One formation may mix laws; each law sees only its own robots.

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/control_output.h"
#include "core/robot_state.h"
#include "formation/law_api.h"
#include "formation/laws.h"
#include "formation/targets.h"
#include "scene/scene.h"

namespace formation {

/// What the laws remember between control instants: per law (in FormationController's
/// order), memory_width() doubles per robot of the scene (robot i's at i * width).
struct ControllerMemory {
  std::vector<std::vector<double>> laws;
};

/// A law failed (threw, or a law not built in gave a non-finite command): the run ends with
/// status error and this message.
class LawError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FormationController {
 public:
  /// Builds every law the scene's robots use: from `given` (laws passed with this run, by
  /// name, e.g. Python laws) first, then from the scene's catalog (Scene::laws). Throws
  /// InputError for a law that is in neither or cannot be built.
  explicit FormationController(const Scene& scene,
                               const std::map<std::string, LawFactory>& given = {});

  /// The robots of each dependency level.
  const std::vector<LevelRange>& levels() const { return targets_.levels(); }
  /// Index of the robot that `robot` follows; −1 for the leader.
  int follows(int robot) const { return targets_.follows(robot); }
  /// The law robot `robot` uses (controller.law).
  const std::string& law_name(int robot) const { return laws_[law_of_[robot]].name; }
  /// False when a law must be called on one thread, once per level (Python laws).
  bool thread_safe() const { return thread_safe_; }
  /// Each law the formation runs and where it came from ("built in", "--plugin PATH",
  /// "Python"), in the order robots first name them: what summary.json and scene.yaml record.
  std::vector<std::pair<std::string, std::string>> LawOrigins() const {
    std::vector<std::pair<std::string, std::string>> origins;
    for (const LawInUse& use : laws_) origins.emplace_back(use.name, use.origin);
    return origins;
  }

  /// Writes what stays the same over a run into *out (sized for the scene): once per run.
  void Start(ControlOutput* out) const { targets_.Start(out); }

  /// Resets every law (Law::Reset) and returns the memory at t = 0: once per run.
  ControllerMemory InitialMemory() const;

  /// Computes the targets and commands of the robots [begin, end) of `levels()[level]` at t
  /// [s] from `states` (what each robot measured of itself) and, for followers, what they
  /// received from the robot they follow (out->followed, filled by the communicate stage),
  /// and updates their memory. It reads nothing of other robots and writes only their
  /// elements, so parts of a level may be computed on different threads (when thread_safe()).
  /// Throws LawError when a law fails.
  void ComputeRobots(int level, int begin, int end, double t, const RobotStates& states,
                     ControllerMemory* memory, ControlOutput* out) const;

  /// Replaces the followers' desired positions at t by their true slots (FormationTargets).
  void TrueReferences(double t, const RobotStates& truth, ControlOutput* out) const {
    targets_.TrueReferences(t, truth, out);
  }

 private:
  struct LawInUse {
    std::string name;
    std::string origin;  // "built in", "--plugin PATH" or "Python"
    bool built_in = true;
    bool turn_rate = false;  // LawOutput::kTurnRate: θc is made from its ω_c
    std::unique_ptr<Law> law;
    int width = 0;
    std::vector<std::vector<int>> robots_of_level;  // ascending robot indices, per level
  };
  FormationTargets targets_;
  std::vector<LawInUse> laws_;
  std::vector<int> law_of_;  // per robot: its index in laws_
  std::vector<std::string> names_;
  std::vector<int> follows_;          // per robot, LawInputs::follows
  std::vector<double> lambda_theta_;  // per robot, for a turn rate's θc
  bool thread_safe_ = true;
};

}  // namespace formation
