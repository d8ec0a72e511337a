#pragma once
// The step loop, written once for every backend.
//
//   plant.Reset(); memory = controller.InitialMemory()
//   for k = 0, 1, …, steps:                    t_k = k·dt, steps = duration/dt
//     states = plant.states()                  sample the states at t_k
//     for each dependency level (leader first, then followers of followers):
//       controller.ComputeLevel(..., &memory)  commands at t_k (zero-order hold); each
//                                              robot's direction s of low_speed: hysteresis
//       plant.MeasureHeadingRates(...)         what the next level's followers see
//     check the states and commands            non-finite or diverged -> status unstable
//     update the metrics                       errors, reversing, sign flips of V̄
//     if k is a multiple of the log stride: sink.Record(t_k, ...)
//     if k == steps: stop
//     plant.Advance(commands, t_k, dt)         hold the commands over [t_k, t_k + dt]
//     if plant.fault(): status unstable        a body flipped, left the ground, ...
//
// So a logged row at t_k holds the state at t_k and the command computed from it.

#include <atomic>
#include <functional>
#include <vector>

#include "core/trajectory_sink.h"
#include "formation/sliding_mode.h"
#include "plant/plant.h"
#include "scene/scene.h"
#include "sim/run_summary.h"

namespace formation {

/// Options of one run.
struct RunOptions {
  TrajectorySink* sink = nullptr;  ///< where logged samples go; null = no log
  /// Called now and then with the fraction of the run done, from the simulating thread.
  std::function<void(double fraction)> progress;
  /// Set from a signal handler to end the run early with status interrupted.
  const std::atomic<bool>* stop_requested = nullptr;
};

/// Runs `scene` on `plant` with `controller` and returns the summary (status, metrics, timing).
/// `plant` and `controller` must have been built from `scene`.
RunSummary Simulate(const Scene& scene, const FormationController& controller, Plant& plant,
                    const RunOptions& options);

/// Number of control steps of a scene: duration / dt, rounded.
long StepCount(const TimeConfig& time);
/// Control steps between logged samples: log_every / dt, rounded.
long LogStride(const TimeConfig& time);

}  // namespace formation
