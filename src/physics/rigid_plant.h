#pragma once
// What every rigid-body physics backend shares, whichever engine steps the bodies: every robot
// a differential-drive body (chassis, two wheels on velocity motors with a torque limit,
// frictionless casters) on a floor with the scene's obstacles, robots colliding with each
// other.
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
// Reset() rebuilds the engine's worlds from scratch, so runs repeat bit for bit.
//
// Threads: robots are stepped in separate engine worlds, robots that may touch within the next
// control period always in the same one (physics/partition.h), and the worlds on the threads of
// Plant::UseWorkers. The grouping never depends on the thread count, so neither do the results.
//
// An engine (physics/bullet_plant.h, physics/ode_plant.h) derives from RigidBodyPlant and
// provides only the engine's part: building the bodies, moving a robot between worlds, driving
// its wheels, stepping a world and reading a body back. Models, the tracker, the partition,
// faults, saturation, collisions, warnings and summary.json's plant section live here, once.

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/disturbance.h"
#include "model/model_cache.h"
#include "physics/body_reading.h"
#include "physics/recorded_drive.h"
#include "physics/tracker.h"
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

/// The disturbance as a push on the chassis (physics.disturbance force or both).
struct ChassisPush {
  double forward_force = 0.0;  ///< along the chassis x axis [N]
  double yaw_torque = 0.0;     ///< about the vertical [N m]
};

/// Robots of `scene` that start with |V| < ε under low_speed: paper (a body at rest measures V
/// of ±1e-4 m/s, so their V̄ would flip sign every control step), without building a plant.
std::vector<std::string> RigidBodyStartWarnings(const Scene& scene);

/// The robots' models of `scene` (SceneRobotModels: each file loaded once per process), after
/// the start checks every rigid-body backend makes: the models and meshes load, no two start
/// footprints overlap, no start is in an obstacle. Throws InputError naming the scene's file,
/// line and robots, and `engine`.
std::vector<SharedRobotModel> LoadAndCheckModels(const Scene& scene, const std::string& engine);

class RigidBodyPlant : public Plant {
 public:
  ~RigidBodyPlant() override;
  RigidBodyPlant(const RigidBodyPlant&) = delete;
  RigidBodyPlant& operator=(const RigidBodyPlant&) = delete;

  std::string backend() const final;
  void Reset() final;
  const RobotStates& states() const final;
  /// The chassis yaw rates (the gyros); the commands just computed play no part.
  void MeasureHeadingRates(int begin, int end, const Commands& commands, double t,
                           std::vector<double>* rates) final;
  /// Regroups the robots for the period dt (those that may touch in one world), then steps the
  /// worlds dt in physics steps, on the workers' threads when there are some.
  void Advance(const Commands& commands, double t, double dt) final;
  void UseWorkers(WorkerPool* workers) final;
  std::string fault() const final;
  std::string ReportJson() const final;
  std::vector<PlantRobotFacts> RobotFacts() const final;
  std::vector<std::pair<std::string, double>> WallTimes() const final;
  std::vector<std::string> StartWarnings() const final;
  /// Robots whose commands their model cannot realise: speeds above its top speed, or wheel
  /// speed or torque limits hit for more than 5 % of the run; chassis that tilted past 20°.
  std::vector<std::string> RunWarnings() const final;

  /// The tracker of every robot at the current instant.
  const std::vector<TrackerSample>& tracker() const;
  /// Physics steps per second [Hz].
  double physics_rate() const;
  /// The world each robot is in for the current control period. Robots in different worlds
  /// cannot touch before the next one.
  const std::vector<int>& robot_worlds() const;

  /// Where robot 0 ends when its wheels are given `drive`'s targets at each physics step (of
  /// drive.h, which must be the plant's), the other robots' wheels held still: the wheel
  /// targets another engine's tracker gave (physics/wheel_replay.h records them), on this
  /// engine's body, without a tracker. Call it on a plant just built (or Reset) from a scene
  /// whose robot 0 starts where the drive did. `*fault` gets the plant's, if it ended early.
  void ReplayWheelTargets(const RecordedDrive& drive, double* x, double* y, double* theta,
                          std::string* fault);

 protected:
  /// Loads and checks the models (LoadAndCheckModels) and sizes the worlds: `worlds` of them,
  /// or by default one per 8 robots, at least 1 and at most 128. The engine's constructor then
  /// calls Build().
  RigidBodyPlant(const Scene& scene, std::string engine, int worlds);

  /// Builds every robot at its start, the worlds, and puts each robot in its world.
  void Build();

  const Scene& scene() const;
  const RobotModel& model_of(int robot) const;
  double physics_step() const;
  int world_count() const;
  /// The robots in world `world`, ascending.
  const std::vector<int>& robots_in(int world) const;

  // The engine's part. Robots and worlds are indices; a world holds robots in ascending order.
  /// Destroys every world and body (before Build, and at the end).
  virtual void ClearWorlds() = 0;
  /// Builds every robot at its start pose and speed, wheels turning, in no world yet, and
  /// world_count() empty worlds with the floor (friction physics.ground_friction) and every
  /// obstacle.
  virtual void BuildWorlds() = 0;
  /// Puts robot `robot`, in no world, into world `world`.
  virtual void AddToWorld(int robot, int world) = 0;
  /// Takes robot `robot` out of world `world`, keeping its state.
  virtual void RemoveFromWorld(int robot, int world) = 0;
  /// The wheel targets (and the push, when not null) for the next physics step.
  virtual void DriveWheels(int robot, const WheelTargets& targets, const ChassisPush* push) = 0;
  /// One physics step of h of world `world`; `touching` gets the pairs in contact after it, in
  /// a deterministic order: robots 0, 1, ...; obstacle k as −2 − k. Runs on any thread,
  /// touching only the world's own robots.
  virtual void StepWorld(int world, double h, std::vector<std::pair<int, int>>* touching) = 0;
  /// Robot `robot`'s body after the last step of h (h = 0 at the start).
  virtual BodyReading ReadBody(int robot, double h) const = 0;
  /// The engine's fields of summary.json's plant section (`"key": value, ...`).
  virtual std::string EngineJson() const = 0;

 private:
  struct Impl;
  // Regroups the robots for a control period of dt and moves those whose world changes.
  void Partition(double dt);
  // One physics step of world c from t: drive(robot) gives each of its robots its wheel
  // targets (the tracker, or a replay), the engine steps, the robots are measured. Reads only
  // shared data and writes only its robots' and its own, so worlds run on any threads.
  template <typename Drive>
  void StepWorldAndRobots(int c, double t, const Drive& drive);
  std::unique_ptr<Impl> impl_;
};

}  // namespace formation
