#pragma once
// The step loop, written once for every backend, in explicit stages:
//
//   plant.Reset(); memory = controller.InitialMemory()
//   for k = 0, 1, …, steps:                    t_k = k·dt, steps = duration/dt
//     sense:   measured = plant.states()       what each robot measures of itself at t_k
//     for each dependency level (leader first, then followers of followers):
//       communicate: links.Deliver(...)        what each follower received from the robot it
//                                              follows (its broadcast after computing at t_k)
//       compute: controller.ComputeRobots(...) slot targets, then each robot's law: commands
//                                              at t_k from measurements and received messages
//                                              only (zero-order hold), and the laws' memory
//       sense:   plant.MeasureHeadingRates(...) the heading rate the level broadcasts
//       (a level's robots in parts on RunOptions::workers, when it has many)
//     check the states and commands            non-finite or diverged -> status unstable
//     log:     metrics; sink.Record(t_k, ...)  ground truth and what the controllers used
//                                              (control.perceived, when it is not the truth),
//                                              every log stride
//     if k == steps: stop
//     advance: plant.Advance(commands, t_k, dt) hold the commands over [t_k, t_k + dt]
//     if plant.fault(): status unstable        a body flipped, left the ground, ...
//
// The run's changing state is one plain struct (RunState) beside the read-only Scene.
// So a logged row at t_k holds the state at t_k and the command computed from it.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/worker_pool.h"
#include "core/trajectory_sink.h"
#include "formation/formation_controller.h"
#include "plant/plant.h"
#include "scene/scene.h"
#include "sim/links.h"
#include "sim/run_summary.h"
#include "sim/sensors.h"

namespace formation {

/// What changes during a run (like MuJoCo's mjData beside the read-only mjModel): the step,
/// the controllers' output (with what they measured and received) and memory, the links.
struct RunState {
  long step = 0;   ///< k
  double t = 0.0;  ///< t_k [s]
  ControlOutput control;
  ControllerMemory memory;
  std::vector<LinkState> links;     ///< per follower: messages in flight and held
  std::vector<SeededRandom> noise;  ///< per robot: its sensor noise stream
};

/// True when the scene's sensors are noisy or a link is not ideal: what the controllers used
/// then differs from the truth, and the run also logs it (perceived.csv).
bool Perceives(const Scene& scene);

/// Options of one run.
struct RunOptions {
  TrajectorySink* sink = nullptr;  ///< where logged samples go; null = no log
  /// Called now and then with the fraction of the run done, from the simulating thread.
  std::function<void(double fraction)> progress;
  /// Set from a signal handler to end the run early with status interrupted.
  const std::atomic<bool>* stop_requested = nullptr;
  /// Threads for the per-robot work of large formations (the controller, the checks and
  /// metrics, and the plant where it can); null = the calling thread only. The results are
  /// the same bytes either way.
  WorkerPool* workers = nullptr;
  /// Called after the laws computed the commands of robots [begin, end) at t, before the
  /// level's heading rates are measured and broadcast: may replace some of them (commands
  /// given from outside, Simulation::step). Null = none.
  std::function<void(double t, int begin, int end, Commands* commands)> commands;
};

/// A run of `scene` on `plant` with `controller`, one pass of the loop above at a time (the
/// step-by-step API: Python's Simulation). `scene`, `controller`, `plant` and whatever
/// `options` point to must outlive it; plant and controller must have been built from scene.
class Simulator {
 public:
  Simulator(const Scene& scene, const FormationController& controller, Plant& plant,
            const RunOptions& options);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// One pass at k = state().step: sense, communicate and compute the commands at t_k, check,
  /// log, then (unless k is the last step or the run stopped) advance the plant to t_k + dt.
  /// duration/dt + 1 passes make a run. Must not be called once done().
  void Step();
  /// True once the last step was computed and logged, or the run stopped (status not ok).
  bool done() const;
  /// The run's changing state: state().step is the next k, and state().control what was
  /// computed at the last pass (commands, slot targets, what was received).
  const RunState& state() const;
  /// The true state of every robot now (at t = state().step · dt once advanced).
  const RobotStates& truth() const;
  /// Ends the run early with `status` and `message` (e.g. closed from Python before the end).
  void Stop(RunStatus status, const std::string& message);
  /// The summary of the steps taken (status, metrics, warnings, wall time). Once.
  RunSummary Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs `scene` on `plant` with `controller` to the end and returns the summary (status,
/// metrics, timing): Simulator stepped until done. `plant` and `controller` must have been
/// built from `scene`.
RunSummary Simulate(const Scene& scene, const FormationController& controller, Plant& plant,
                    const RunOptions& options);

/// Number of control steps of a scene: duration / dt, rounded.
long StepCount(const TimeConfig& time);
/// Control steps between logged samples: log_every / dt, rounded.
long LogStride(const TimeConfig& time);

}  // namespace formation
