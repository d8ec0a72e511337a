#pragma once
// The ideal backend: every robot is the paper's model (1) with the disturbances of Section
// III-B, integrated exactly as the discrete scheme says:
//
//   ẋ = V cos θ,  ẏ = V sin θ,  V̇ = λv (Vc − V) + w_v(t),  θ̇ = λθ (θc − θ) + w_θ(t)
//
// Commands are held over [t, t + dt] and each step is one classic RK4 step of dt, with the
// disturbance evaluated at the stage times t, t + dt/2 and t + dt.
//
// The robots have no bodies: they drive through obstacles. What it reports instead is, per
// robot, the time its footprint (a circle of the robot model's footprint radius) overlapped
// one, sampled at every control instant.

#include <limits>
#include <string>
#include <vector>

#include "core/disturbance.h"
#include "plant/plant.h"
#include "scene/scene.h"

namespace formation {

class IdealPlant final : public Plant {
 public:
  /// Builds the robots of `scene` at their start states, with `footprint_radius` per robot
  /// [m] (needed when the scene has obstacles). Throws InputError on a bad disturbance
  /// expression or a start on an obstacle.
  explicit IdealPlant(const Scene& scene, std::vector<double> footprint_radius = {});

  std::string backend() const override { return "ideal"; }
  void Reset() override;
  const RobotStates& states() const override { return states_; }
  /// The true rate of model (1) at t under the command just computed: λθ(θc − θ) + w_θ(t).
  void BeginInstant(double t) override;
  void MeasureHeadingRates(int begin, int end, const Commands& commands, double t,
                           std::vector<double>* rates) override;
  void Advance(const Commands& commands, double t, double dt) override;
  void UseWorkers(WorkerPool* workers) override { workers_ = workers; }
  /// With obstacles: each robot's time overlapping them; otherwise none.
  std::vector<PlantRobotFacts> RobotFacts() const override;
  std::string ReportJson() const override;
  std::vector<std::string> RunWarnings() const override;

 private:
  // RK4 over [t, t + dt] for the robots [begin, end), with stage_disturbances_ set.
  void AdvanceRobots(int begin, int end, const Commands& commands, double dt);

  RobotStates start_;
  RobotStates states_;
  std::vector<double> lambda_v_;      // [1/s]
  std::vector<double> lambda_theta_;  // [1/s]
  DisturbanceTable disturbances_;
  // The disturbances at the instant of BeginInstant, which heading-rate measurements then
  // only read (the table's cache is not for threads).
  double instant_ = std::numeric_limits<double>::quiet_NaN();
  std::vector<DisturbanceValue> instant_disturbances_;
  WorkerPool* workers_ = nullptr;
  std::vector<DisturbanceValue> stage_disturbances_[3];  // at t, t + dt/2, t + dt
  std::vector<int> group_;                               // disturbance group of each robot
  // Disturbances at the three RK4 stage times, one value per robot, reused every step.
  std::vector<double> wv_start_, wv_mid_, wv_end_, wt_start_, wt_mid_, wt_end_;
  // Obstacles: the footprints and, per robot, control instants spent overlapping one.
  std::vector<Obstacle> obstacles_;
  std::vector<std::string> names_;
  std::vector<double> footprint_radius_;
  std::vector<long> overlap_steps_;
  std::vector<double> first_overlap_time_;  // [s]; −1 = none
  double dt_ = 0.0;
  void RecordOverlaps(double t);
};

}  // namespace formation
