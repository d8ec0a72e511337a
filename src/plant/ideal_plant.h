#pragma once
// The ideal backend: every robot is the paper's model (1) with the disturbances of Section
// III-B, integrated exactly as the discrete scheme says:
//
//   ẋ = V cos θ,  ẏ = V sin θ,  V̇ = λv (Vc − V) + w_v(t),  θ̇ = λθ (θc − θ) + w_θ(t)
//
// Commands are held over [t, t + dt] and each step is one classic RK4 step of dt, with the
// disturbance evaluated at the stage times t, t + dt/2 and t + dt.

#include <vector>

#include "core/disturbance.h"
#include "plant/plant.h"
#include "scene/scene.h"

namespace formation {

class IdealPlant final : public Plant {
 public:
  /// Builds the robots of `scene` at their start states. Throws InputError on a bad
  /// disturbance expression.
  explicit IdealPlant(const Scene& scene);

  std::string backend() const override { return "ideal"; }
  void Reset() override;
  const RobotStates& states() const override { return states_; }
  /// The true rate of model (1) at t under the command just computed: λθ(θc − θ) + w_θ(t).
  void MeasureHeadingRates(int begin, int end, const Commands& commands, double t,
                           std::vector<double>* rates) override;
  void Advance(const Commands& commands, double t, double dt) override;

 private:
  RobotStates start_;
  RobotStates states_;
  std::vector<double> lambda_v_;      // [1/s]
  std::vector<double> lambda_theta_;  // [1/s]
  DisturbanceTable disturbances_;
  std::vector<int> group_;            // disturbance group of each robot
  // Disturbances at the three RK4 stage times, one value per robot, reused every step.
  std::vector<double> wv_start_, wv_mid_, wv_end_, wt_start_, wt_mid_, wt_end_;
};

}  // namespace formation
