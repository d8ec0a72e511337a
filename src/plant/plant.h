#pragma once
// The one interface between the formation layer and a plant backend. The simulator drives
// every backend through it the same way; the formation layer never sees which one it is.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "common/worker_pool.h"
#include "core/robot_state.h"

namespace formation {

/// What a backend knows of one robot's run beyond its states (NaN where it has no such thing).
struct PlantRobotFacts {
  double saturated_fraction = std::numeric_limits<double>::quiet_NaN();  ///< at a motor limit
  double max_tilt_deg = std::numeric_limits<double>::quiet_NaN();        ///< [deg]
  long collisions = 0;                 ///< robot-robot collisions it took part in
  double first_collision_time = -1.0;  ///< [s]; −1 = none
  long obstacle_collisions = 0;        ///< collisions with obstacles (bodies)
  /// Time its footprint overlapped an obstacle (the ideal model, which has no bodies) [s].
  double obstacle_overlap_time = 0.0;
  double first_obstacle_time = -1.0;  ///< first obstacle collision or overlap [s]; −1 = none
};

/// A plant: robots that take (Vc, θc) commands, held for one control period at a time.
class Plant {
 public:
  virtual ~Plant() = default;

  /// Short backend name written into logs and summaries ("ideal", "bullet", "ode").
  virtual std::string backend() const = 0;

  /// Puts every robot back at its start state (the simulator's t = 0).
  virtual void Reset() = 0;

  /// Measured states of all robots at the current instant t (the simulator owns t).
  virtual const RobotStates& states() const = 0;

  /// Called once at each control instant t before the MeasureHeadingRates calls for t, which
  /// parts of a level may then make at once from several threads.
  virtual void BeginInstant(double /*t*/) {}

  /// Heading rates θ̇ [rad/s] of robots [begin, end) at the current instant t, as their gyros
  /// report them, given the commands just computed for them (NOTES.md: a follower uses the
  /// measured rate of the robot it follows). Writes (*rates)[i] for i in [begin, end).
  virtual void MeasureHeadingRates(int begin, int end, const Commands& commands, double t,
                                   std::vector<double>* rates) = 0;

  /// Holds `commands` over [t, t + dt] and advances every robot to t + dt.
  virtual void Advance(const Commands& commands, double t, double dt) = 0;

  /// Threads the plant may spread its per-robot work over (Advance, and MeasureHeadingRates
  /// being called for parts of a level at once), with the same results; null = none. A plant
  /// that cannot split its work ignores them.
  virtual void UseWorkers(WorkerPool* /*workers*/) {}

  /// Why the plant cannot go on, or "" while it is healthy (a body that flipped, left the
  /// ground or went non-finite). The simulator checks it after every Advance.
  virtual std::string fault() const { return ""; }

  /// Per-robot facts of the run so far, indexed like the scene's robots; empty when the
  /// backend has none (the ideal model without obstacles: no motors, no tilt, no contact).
  virtual std::vector<PlantRobotFacts> RobotFacts() const { return {}; }

  /// Backend facts for summary.json as a JSON object (saturation, collisions, rates, ...).
  virtual std::string ReportJson() const { return "{}"; }

  /// Wall time spent in parts of the backend so far [s], e.g. {"physics", 1.9}, for
  /// timing.json (kept out of ReportJson so that summary.json repeats byte for byte).
  virtual std::vector<std::pair<std::string, double>> WallTimes() const { return {}; }

  /// What a user should know before the run starts, about this backend with this scene (e.g.
  /// starts the backend will handle worse than the ideal model); the simulator adds these to
  /// the summary's warnings first.
  virtual std::vector<std::string> StartWarnings() const { return {}; }

  /// What a user should know about the run so far (e.g. robots too weak for their
  /// commands); the simulator adds these to the summary's warnings at the end.
  virtual std::vector<std::string> RunWarnings() const { return {}; }
};

}  // namespace formation
