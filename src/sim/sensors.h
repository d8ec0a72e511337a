#pragma once
// The sense stage of the step loop: what each robot measures of itself at a control instant
// (scenes/README.md "sensing"). Independent Gaussian noise of the robot's standard deviations
// on x, y, θ and V, and on the heading rate it measures, drawn from the robot's own seeded
// stream in a fixed order; its law uses these values and it broadcasts them. Exact sensors
// (the default) measure the true state, without a copy.

#include <vector>

#include "common/random.h"
#include "core/robot_state.h"
#include "scene/scene.h"

namespace formation {

class Sensors {
 public:
  explicit Sensors(const Scene& scene);

  /// True when no robot has noise: the measurement is the true state itself.
  bool exact() const { return exact_; }
  /// Every robot's noise stream at t = 0.
  std::vector<SeededRandom> InitialState() const;

  /// *measured = truth plus each robot's noise on x, y, θ and V.
  void Measure(const RobotStates& truth, std::vector<SeededRandom>* random,
               RobotStates* measured) const;
  /// Adds each robot's noise to the heading rates of robots [begin, end) just measured.
  void MeasureRates(int begin, int end, std::vector<SeededRandom>* random,
                    std::vector<double>* rates) const;

 private:
  std::vector<SensingParams> sensing_;
  bool exact_ = true;
};

}  // namespace formation
