#pragma once
// The physics backend: every robot a differential-drive rigid-body system in Bullet (a
// btMultiBody: chassis with its convex-hull collision shape, two wheels on revolute joints
// driven by velocity motors with a torque limit, passive ball casters, each one constraint
// row against the floor: physics/caster_contact.h) on a static floor,
// gravity on, robots colliding with each other.
//
// The formation layer's commands reach the wheels through the low-level tracker
// (physics/tracker.h), run at every physics step. What the formation layer measures is the
// axle midpoint (the unicycle's point): its position, its forward speed, the chassis heading
// (unwrapped) and, for followers, the chassis yaw rate.
//
// Faults end a run (Plant::fault): a chassis tilted past 60° has flipped, one more than 0.15 m
// above its resting height has left the ground, a non-finite body state. Each robot's largest
// tilt is reported, and a run warns when it passed 20°.
//
// Rates: a control period dt holds PhysicsStepsPerControl() physics steps (scene.physics).
// Reset() rebuilds the Bullet worlds from scratch, so runs repeat bit for bit.
//
// Threads: robots are stepped in separate Bullet worlds, robots that may touch within the
// next control period always in the same one (physics/partition.h), and the worlds on the
// threads of Plant::UseWorkers. The grouping never depends on the thread count, so neither do
// the results.

#include <memory>
#include <string>
#include <vector>

#include "model/robot_model.h"
#include "plant/plant.h"
#include "scene/scene.h"

namespace formation {

/// What the tracker of one robot is doing at the current instant (tracker.csv).
struct TrackerSample {
  double v_model = 0.0;             ///< tracker's lag model speed V_m [m/s], after anti-windup
  double theta_model = 0.0;         ///< tracker's lag model heading θ_m [rad], after anti-windup
  double wheel_left_target = 0.0;   ///< [rad/s]
  double wheel_right_target = 0.0;  ///< [rad/s]
  double wheel_left = 0.0;          ///< measured [rad/s]
  double wheel_right = 0.0;         ///< measured [rad/s]
  /// The unclamped lag model of eq. (1) from the robot's start under the same held commands
  /// and disturbances: what the ideal robot would have done with these commands.
  double v_lag = 0.0;      ///< [m/s]
  double theta_lag = 0.0;  ///< [rad]
  bool clamped = false;    ///< the tracker's model was held to the body at the last step
};

/// BulletPlant::StartWarnings of `scene`, without building a plant (for `validate`).
std::vector<std::string> BulletStartWarnings(const Scene& scene);

class BulletPlant final : public Plant {
 public:
  /// Loads the robots' models and builds the worlds: `cells` of them, or by default one per 8
  /// robots, at least 1 and at most 16. Throws InputError for a bad model file or mesh, or robots
  /// whose start footprints overlap.
  explicit BulletPlant(const Scene& scene, int cells = 0);
  ~BulletPlant() override;
  /// What the constructor checks (models, meshes, overlapping starts), without building the
  /// world: for `validate`, so that a 50 000-robot scene is checked in seconds. Throws
  /// InputError like the constructor.
  static void CheckScene(const Scene& scene);

  std::string backend() const override { return "bullet"; }
  void Reset() override;
  const RobotStates& states() const override;
  /// The chassis yaw rates (the gyros); the commands just computed play no part.
  void MeasureHeadingRates(int begin, int end, const Commands& commands, double t,
                           std::vector<double>* rates) override;
  /// Regroups the robots for the period dt (those that may touch in one world), then steps the
  /// worlds dt in physics steps, on the workers' threads when there are some.
  void Advance(const Commands& commands, double t, double dt) override;
  void UseWorkers(WorkerPool* workers) override;
  std::string fault() const override;
  std::string ReportJson() const override;
  std::vector<PlantRobotFacts> RobotFacts() const override;
  std::vector<std::pair<std::string, double>> WallTimes() const override;
  /// Robots that start with |V| < ε under low_speed: paper: a body at rest measures V of
  /// ±1e-4 m/s, so their V̄ would flip sign every control step.
  std::vector<std::string> StartWarnings() const override;
  /// Robots whose commands their model cannot realise: speeds above its top speed, or wheel
  /// speed or torque limits hit for more than 5 % of the run.
  std::vector<std::string> RunWarnings() const override;

  /// The tracker of every robot at the current instant.
  const std::vector<TrackerSample>& tracker() const;
  /// Physics steps per second [Hz].
  double physics_rate() const;
  /// The world each robot is in for the current control period. Robots in different worlds
  /// cannot touch before the next one.
  const std::vector<int>& cells() const;

 private:
  struct Impl;
  static void LoadAndCheck(Impl& impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace formation
