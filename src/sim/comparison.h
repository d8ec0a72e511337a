#pragma once
// Comparing two runs of one scene (ideal model against physics): the position and heading
// deviation of every robot at every logged sample, per-robot maximum and RMS, and plain
// sentences for each way the second run's outcome differs in kind from the first's.

#include <string>
#include <vector>

#include "scene/scene.h"
#include "sim/run_summary.h"
#include "sim/simulator.h"

namespace formation {

/// Keeps the logged samples of a run in memory (x, y, θ of every robot).
class RecordingSink final : public TrajectorySink {
 public:
  bool Record(double t, const RobotStates& states, const ControlOutput& control) override;
  std::string error() const override { return ""; }

  std::vector<double> t;             ///< sample times [s]
  std::vector<RobotStates> samples;  ///< states at each sample
};

/// Deviation of one robot between the two runs (second minus first).
struct RobotDeviation {
  std::string name;
  double max_position = 0.0;    ///< max |p_b − p_a| over the common samples [m]
  double rms_position = 0.0;    ///< RMS of |p_b − p_a| [m]
  double max_heading = 0.0;     ///< max |θ_b − θ_a| [rad]
  double final_position = 0.0;  ///< at the last common sample [m]
};

/// `comparison.csv` text (t,robot,dx,dy,dpos,dtheta; second minus first) and the per-robot
/// deviations, over the samples both runs reached, and the qualitative differences.
struct Comparison {
  std::string csv;
  std::vector<RobotDeviation> robots;
  long samples = 0;
  /// One sentence per qualitative departure of run b from run a: a robot driving backwards
  /// most of the run on one backend only, a follower ending on the mirrored side of the robot
  /// it follows, a robot settling on one backend only, collisions, obstacles hit or driven
  /// through, a fault, sustained saturation, direction chatter. Empty when there is none.
  std::vector<std::string> differences;
  /// How many of them say the formation ended in another mode than in run a: a robot reversing
  /// on one backend only, a follower on another side of the robot it follows, a robot settling
  /// on one backend only. The others (faults, saturation, chatter, collisions) are about how.
  long mode_differences = 0;
  /// Per sentence of `differences`, what run b does that run a does not, in words without
  /// backend names ("f2 reverses", "robots collide"); "" for a sentence about run a alone.
  std::vector<std::string> kinds;
  bool has_obstacles = false;  ///< the scene has obstacles: report contacts with them
};

/// Compares run `b` against run `a` of `scene`; `summary_a` and `summary_b` are their
/// summaries.
Comparison CompareRuns(const Scene& scene, const RecordingSink& a, const RecordingSink& b,
                       const RunSummary& summary_a, const RunSummary& summary_b);

/// Which departures from the reference are physics and which are one engine's: `engines`
/// (two or more physics backends) each compared against the same reference run.
struct EngineComparison {
  std::vector<std::string> engines;
  /// A departure every engine shows ("f2 reverses under bullet and ode: physics, not one
  /// engine") or only some show ("f2 reverses under bullet but not under ode: this departure
  /// depends on the engine"), in the order they first appear.
  std::vector<std::string> sentences;
  long engine_dependent = 0;  ///< how many of them only some engines show
  /// Each engine after the first against the first: how far their robots are apart.
  std::vector<Comparison> between;
};

/// `against_reference[k]` is engine k's run compared against the reference, `between[k - 1]`
/// engine k's against engine 0's.
EngineComparison CompareEngines(const std::vector<std::string>& engines,
                                const std::vector<const Comparison*>& against_reference,
                                std::vector<Comparison> between);

/// engines.json: the sentences and the engines' deviations from the first engine.
std::string EnginesJson(const EngineComparison& engines);

/// comparison.json: the deviations and both runs' summaries side by side.
std::string ComparisonJson(const Comparison& comparison, const RunSummary& a, const RunSummary& b);

}  // namespace formation
