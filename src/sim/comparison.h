#pragma once
// Comparing two runs of one scene (ideal model against physics): the position and heading
// deviation of every robot at every logged sample, and per-robot maximum and RMS.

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

  std::vector<double> t;                   ///< sample times [s]
  std::vector<RobotStates> samples;        ///< states at each sample
};

/// Deviation of one robot between the two runs (second minus first).
struct RobotDeviation {
  std::string name;
  double max_position = 0.0;  ///< max |p_b − p_a| over the common samples [m]
  double rms_position = 0.0;  ///< RMS of |p_b − p_a| [m]
  double max_heading = 0.0;   ///< max |θ_b − θ_a| [rad]
  double final_position = 0.0;  ///< at the last common sample [m]
};

/// `comparison.csv` text (t,robot,dx,dy,dpos,dtheta; second minus first) and the per-robot
/// deviations, over the samples both runs reached.
struct Comparison {
  std::string csv;
  std::vector<RobotDeviation> robots;
  long samples = 0;
};

/// Compares run `b` against run `a` of `scene`.
Comparison CompareRuns(const Scene& scene, const RecordingSink& a, const RecordingSink& b);

/// comparison.json: the deviations and both runs' summaries side by side.
std::string ComparisonJson(const Comparison& comparison, const RunSummary& a,
                           const RunSummary& b);

}  // namespace formation
