#include "sim/simulator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include "common/error.h"
#include "common/number_format.h"
#include "formation_version.h"
#include "scene/law_schema.h"
#include "sim/links.h"

namespace formation {
namespace {

// A state beyond this has left any experiment; treat it as divergence, not a result.
constexpr double kDivergenceBound = 1e6;  // [m], [m/s] and [rad]
// Robots per part of the per-robot work when it is spread over threads: a part must be worth
// the threads' meeting (a few microseconds) at ~75 ns per robot and step.
constexpr int kRobotsPerPart = 512;

// Per-robot running sums behind RobotMetrics.
struct MetricsAccumulator {
  std::vector<double> error_squared_sum;  // Σ|e|² over the last quarter [m²]
  std::vector<long> last_unsettled_step;  // last k with |e| ≥ kSettledError; −1 = none
  std::vector<double> max_abs_v_cmd;      // [m/s]
  std::vector<long> backwards_steps;
  std::vector<double> final_error;  // [m]
  std::vector<double> vbar_sign;    // at the previous step
  std::vector<long> vbar_sign_flips;
  std::vector<long> last_flip_step;  // −1 = none
  // Steps of each robot's last kChatterFlipsPerSecond flips (a ring, empty until it flips),
  // and the first time it exceeded the rate [s] (NaN = never). One element per robot, so
  // that parts of the formation can be added up on different threads.
  std::vector<std::vector<long>> recent_flips;
  std::vector<double> chatter_time;
  long quarter_steps = 0;

  explicit MetricsAccumulator(int count)
      : error_squared_sum(count, 0.0),
        last_unsettled_step(count, -1),
        max_abs_v_cmd(count, 0.0),
        backwards_steps(count, 0),
        final_error(count, 0.0),
        vbar_sign(count, 0.0),
        vbar_sign_flips(count, 0),
        last_flip_step(count, -1),
        recent_flips(count),
        chatter_time(count, std::numeric_limits<double>::quiet_NaN()) {}

  bool chattered(int i) const { return !std::isnan(chatter_time[i]); }

  // Step k of the robots [begin, end); CountStep once per step.
  void CountStep(bool in_last_quarter) { quarter_steps += in_last_quarter; }
  void Add(int begin, int end, long k, double dt, bool in_last_quarter, const RobotStates& states,
           const ControlOutput& control) {
    for (int i = begin; i < end; ++i) {
      if (k > 0 && control.vbar_sign[i] != vbar_sign[i]) AddFlip(i, k, dt);
      vbar_sign[i] = control.vbar_sign[i];
    }
    for (int i = begin; i < end; ++i) {
      const double ex = states.x[i] - control.x_ref[i];
      const double ey = states.y[i] - control.y_ref[i];
      const double e2 = ex * ex + ey * ey;
      if (in_last_quarter) error_squared_sum[i] += e2;
      if (e2 >= kSettledError * kSettledError) last_unsettled_step[i] = k;
      max_abs_v_cmd[i] = std::max(max_abs_v_cmd[i], std::abs(control.commands.v_cmd[i]));
      backwards_steps[i] += states.v[i] < -kBackwardsSpeed;
      final_error[i] = e2;
    }
  }

  void AddFlip(int i, long k, double dt) {
    ++vbar_sign_flips[i];
    last_flip_step[i] = k;
    std::vector<long>& ring = recent_flips[i];
    const size_t slot = static_cast<size_t>(vbar_sign_flips[i] - 1) % kChatterFlipsPerSecond;
    if (ring.size() < static_cast<size_t>(kChatterFlipsPerSecond)) {
      ring.push_back(k);
      return;
    }
    // ring[slot] is the flip kChatterFlipsPerSecond flips ago: this one is one more within
    // a second when that one is less than a second back.
    if (static_cast<double>(k - ring[slot]) * dt < 1.0 && !chattered(i)) {
      chatter_time[i] = static_cast<double>(k) * dt;
    }
    ring[slot] = k;
  }
};

// The largest magnitude of the robots [begin, end)'s states and commands; NaN when one is NaN.
double WorstMagnitude(int begin, int end, const RobotStates& states, const ControlOutput& control) {
  // One pass with no branches per robot.
  double worst = 0.0;
  for (int i = begin; i < end; ++i) {
    const double m = std::max({std::abs(states.x[i]), std::abs(states.y[i]), std::abs(states.v[i]),
                               std::abs(states.theta[i]), std::abs(control.commands.v_cmd[i]),
                               std::abs(control.commands.theta_cmd[i])});
    worst = std::max(worst, m);
    // std::max drops NaN depending on argument order; catch it explicitly.
    if (m != m) worst = m;
  }
  return worst;
}

// Finds the first robot and variable that is non-finite or beyond kDivergenceBound (once
// WorstMagnitude said there is one).
std::string FindBadValue(const Scene& scene, const RobotStates& states,
                         const ControlOutput& control) {
  const int count = states.size();
  for (int i = 0; i < count; ++i) {
    const std::pair<const char*, double> values[] = {{"x", states.x[i]},
                                                     {"y", states.y[i]},
                                                     {"v", states.v[i]},
                                                     {"theta", states.theta[i]},
                                                     {"v_cmd", control.commands.v_cmd[i]},
                                                     {"theta_cmd", control.commands.theta_cmd[i]}};
    for (const auto& [variable, value] : values) {
      if (!std::isfinite(value) || std::abs(value) > kDivergenceBound) {
        return "robot " + scene.robots[i].name + ": " + variable + " = " + FormatNumber(value) +
               (std::isfinite(value) ? " (diverged beyond 1e6)" : " (non-finite)");
      }
    }
  }
  return "a value went non-finite";
}

}  // namespace

bool Perceives(const Scene& scene) { return !Sensors(scene).exact() || !Links(scene).ideal(); }

long StepCount(const TimeConfig& time) { return std::lround(time.duration / time.dt); }
long LogStride(const TimeConfig& time) { return std::lround(time.log_every / time.dt); }

struct Simulator::Impl {
  const Scene& scene;
  const FormationController& controller;
  Plant& plant;
  RunOptions options;
  std::chrono::steady_clock::time_point wall_start = std::chrono::steady_clock::now();
  int count = 0;
  double dt = 0.0;
  long steps = 0, log_stride = 1, progress_stride = 1, last_quarter_start = 0;
  RunSummary summary;
  RunState state;
  Links links;
  Sensors sensors;
  bool perceiving = false;
  MetricsAccumulator metrics;
  // A law that must run on one thread (a Python law) takes the whole formation with it.
  WorkerPool* level_workers = nullptr;
  bool done = false;
  bool finished = false;

  Impl(const Scene& scene_in, const FormationController& controller_in, Plant& plant_in,
       const RunOptions& options_in)
      : scene(scene_in),
        controller(controller_in),
        plant(plant_in),
        options(options_in),
        count(static_cast<int>(scene_in.robots.size())),
        dt(scene_in.time.dt),
        steps(StepCount(scene_in.time)),
        log_stride(LogStride(scene_in.time)),
        // Progress (and with it the Python bindings' check for Ctrl-C) at least every 1000
        // steps.
        progress_stride(std::clamp(steps / 200, 1L, 1000L)),
        last_quarter_start(std::lround(0.75 * static_cast<double>(steps))),
        links(scene_in),
        sensors(scene_in),
        metrics(static_cast<int>(scene_in.robots.size())) {
    summary.backend = plant.backend();
    summary.scene_name = scene.name;
    summary.scene_source = scene.source_path;
    summary.scene_hash = scene.source_hash;
    summary.version = kFormationVersion;
    summary.dt = dt;
    summary.duration = scene.time.duration;
    summary.warnings = scene.warnings;
    summary.laws = controller.LawOrigins();
    for (std::string& warning : plant.StartWarnings()) {
      summary.warnings.push_back(std::move(warning));
    }
    state.control.Resize(count);
    controller.Start(&state.control);
    try {
      state.memory = controller.InitialMemory();
    } catch (const LawError& error) {
      summary.status = RunStatus::kError;
      summary.message = error.what();
      done = true;
    }
    state.links = links.InitialState();
    state.noise = sensors.InitialState();
    perceiving = !sensors.exact() || !links.ideal();
    level_workers = controller.thread_safe() ? options.workers : nullptr;
    plant.Reset();
    plant.UseWorkers(options.workers);
  }

  // One pass of the loop of simulator.h at step state.step; sets `done` when the run is over.
  // Its stages, in order; each returns false when it ended the run. Step is their only caller:
  // inlined into it, they cost nothing over one function (measured: 2-3 % of a short 4-robot
  // run when they were calls).
  void Step();
  [[gnu::always_inline]] inline const RobotStates& Sense();
  [[gnu::always_inline]] inline bool CommunicateAndCompute(long k, double t,
                                                           const RobotStates& measured);
  [[gnu::always_inline]] inline bool Log(long k, double t);
  [[gnu::always_inline]] inline bool GoesOn(long k, double t);
  [[gnu::always_inline]] inline void Advance(double t);
  // Ends the run with `status` and `message`, keeping what was logged.
  void Stop(RunStatus status, std::string message);
  RunSummary Finish();
};

void Simulator::Impl::Stop(RunStatus status, std::string message) {
  summary.status = status;
  summary.message = std::move(message);
  done = true;
}

// What each robot measures of itself at t_k (the true state with exact sensors).
const RobotStates& Simulator::Impl::Sense() {
  const RobotStates& truth = plant.states();
  if (sensors.exact()) return truth;
  RobotStates& measured = state.control.perceived.measured;
  sensors.Measure(truth, &state.noise, &measured);
  return measured;
}

// Level by level: a follower receives what the robot it follows broadcast after computing its
// command at this instant, with its measured heading rate. Each robot reads what the robots of
// earlier levels computed and writes only its own elements, so the robots of one level may be
// computed in parts on several threads. A law that fails, or numbers that diverge, end the run.
bool Simulator::Impl::CommunicateAndCompute(long k, double t, const RobotStates& measured) {
  ControlOutput& control = state.control;
  const RobotStates& truth = plant.states();
  std::mutex law_error_mutex;
  std::string law_error;
  std::atomic<bool> diverged{false};
  std::atomic<bool> law_failed{false};
  plant.BeginInstant(t);
  for (size_t level = 0; level < controller.levels().size() && !law_failed; ++level) {
    const LevelRange range = controller.levels()[level];
    ForEachPart(level_workers, range.begin, range.end, kRobotsPerPart, [&](int begin, int end) {
      if (level > 0) {
        links.Deliver({begin, end}, k, measured, control.commands, control.heading_rate,
                      &state.links, &control.followed);
      }
      try {
        controller.ComputeRobots(static_cast<int>(level), begin, end, t, measured,
                                 &state.memory, &control);
      } catch (const LawError& error) {
        const std::lock_guard<std::mutex> lock(law_error_mutex);
        if (!law_failed) law_error = error.what();
        law_failed = true;
        return;
      }
      if (options.commands) options.commands(t, begin, end, &control.commands);
      plant.MeasureHeadingRates(begin, end, control.commands, t, &control.heading_rate);
      if (!sensors.exact()) sensors.MeasureRates(begin, end, &state.noise, &control.heading_rate);
      // Numerical trouble, found by the part that computed the robot (every robot once).
      if (!(WorstMagnitude(begin, end, truth, control) <= kDivergenceBound)) diverged = true;
    });
  }
  if (law_failed) {
    Stop(RunStatus::kError, law_error);
    return false;
  }
  // Which robot and variable is found again on one thread, so the message does not depend on
  // the parts.
  if (diverged) {
    Stop(RunStatus::kUnstable,
         "unstable at t = " + FormatTime(t) + " s: " + FindBadValue(scene, truth, control));
    return false;
  }
  return true;
}

// Ground truth and what the controllers used. With noisy sensors or late links the slots a
// follower steered for are not its true slots; errors are measured from the true.
bool Simulator::Impl::Log(long k, double t) {
  ControlOutput& control = state.control;
  const RobotStates& truth = plant.states();
  if (perceiving) {
    // What the controllers used goes only to the logged instants' sinks; with exact sensors
    // the measurement is the truth itself.
    if (k % log_stride == 0) {
      if (sensors.exact()) control.perceived.measured = truth;
      control.perceived.x_ref = control.x_ref;
      control.perceived.y_ref = control.y_ref;
    }
    controller.TrueReferences(t, truth, &control);
  }
  const bool in_last_quarter = k >= last_quarter_start;
  ForEachPart(options.workers, 0, count, kRobotsPerPart, [&](int begin, int end) {
    metrics.Add(begin, end, k, dt, in_last_quarter, truth, control);
  });
  metrics.CountStep(in_last_quarter);
  summary.steps = k;
  summary.simulated_time = t;
  if (options.sink && k % log_stride == 0 && !options.sink->Record(t, truth, control)) {
    Stop(RunStatus::kWriteFailed, options.sink->error());
    return false;
  }
  return true;
}

// Whether the run goes on past t_k: not after the last step, nor once a stop is requested.
bool Simulator::Impl::GoesOn(long k, double t) {
  if (k == steps) {
    done = true;
    return false;
  }
  if (options.stop_requested && options.stop_requested->load(std::memory_order_relaxed)) {
    Stop(RunStatus::kInterrupted, "interrupted at t = " + FormatTime(t) + " s");
    return false;
  }
  if (options.progress && k % progress_stride == 0) {
    options.progress(static_cast<double>(k) / static_cast<double>(steps));
  }
  return true;
}

// The plant holds the commands over [t_k, t_k + dt]; a fault it finds ends the run.
void Simulator::Impl::Advance(double t) {
  plant.Advance(state.control.commands, t, dt);
  if (const std::string fault = plant.fault(); !fault.empty()) {
    Stop(RunStatus::kUnstable, "unstable after t = " + FormatTime(t) + " s: " + fault);
    return;
  }
  ++state.step;
}

void Simulator::Impl::Step() {
  const long k = state.step;
  const double t = state.t = static_cast<double>(k) * dt;
  const RobotStates& measured = Sense();
  if (!CommunicateAndCompute(k, t, measured) || !Log(k, t) || !GoesOn(k, t)) return;
  Advance(t);
}

RunSummary Simulator::Impl::Finish() {
  finished = true;
  summary.links = links.Report(scene, state.links);
  summary.plant_report = plant.ReportJson();
  summary.plant_wall_times = plant.WallTimes();
  for (std::string& warning : plant.RunWarnings()) summary.warnings.push_back(std::move(warning));
  for (int i = 0; i < count; ++i) {
    if (!metrics.chattered(i)) continue;
    const double time = metrics.chatter_time[i];
    summary.warnings.push_back(
        "robot " + scene.robots[i].name + ": the sign of V̄ flipped more than " +
        std::to_string(kChatterFlipsPerSecond) + " times within a second (first at t = " +
        FormatTime(time) + " s; " + std::to_string(metrics.vbar_sign_flips[i]) +
        " flips in all): its heading command chatters near V = 0" + ChatterHint(scene, i));
  }

  // Metrics over the steps completed.
  const std::vector<PlantRobotFacts> facts = plant.RobotFacts();
  for (int i = 0; i < count; ++i) {
    const RobotSpec& robot = scene.robots[i];
    RobotMetrics m;
    m.name = robot.name;
    m.follows = robot.follows;
    m.law = robot.controller.law;
    m.distance = robot.distance;
    m.angle = robot.angle;
    m.distance_expression = robot.distance_expression;
    m.angle_expression = robot.angle_expression;
    m.final_error = std::sqrt(metrics.final_error[i]);
    m.rms_error_last_quarter =
        metrics.quarter_steps > 0
            ? std::sqrt(metrics.error_squared_sum[i] / static_cast<double>(metrics.quarter_steps))
            : std::nan("");
    const long unsettled = metrics.last_unsettled_step[i];
    m.settling_time = unsettled >= summary.steps ? -1.0 : static_cast<double>(unsettled + 1) * dt;
    m.max_abs_v_cmd = metrics.max_abs_v_cmd[i];
    m.backwards_fraction =
        static_cast<double>(metrics.backwards_steps[i]) / static_cast<double>(summary.steps + 1);
    m.vbar_sign_flips = metrics.vbar_sign_flips[i];
    m.vbar_chatter = metrics.chattered(i);
    if (static_cast<size_t>(i) < facts.size()) m.plant = facts[i];
    m.last_vbar_sign_flip_time =
        metrics.last_flip_step[i] < 0 ? -1.0 : static_cast<double>(metrics.last_flip_step[i]) * dt;
    summary.robots.push_back(m);
  }
  summary.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  summary.real_time_factor = summary.simulated_time / std::max(summary.wall_time, 1e-9);
  plant.UseWorkers(nullptr);  // the pool may not outlive the run
  return summary;
}


Simulator::Simulator(const Scene& scene, const FormationController& controller, Plant& plant,
                     const RunOptions& options)
    : impl_(std::make_unique<Impl>(scene, controller, plant, options)) {}

Simulator::~Simulator() {
  if (!impl_->finished) impl_->plant.UseWorkers(nullptr);  // the pool may not outlive the run
}

bool Simulator::done() const { return impl_->done; }

void Simulator::Step() {
  FORMATION_DEMAND(!impl_->done);
  impl_->Step();
}

const RunState& Simulator::state() const { return impl_->state; }

const RobotStates& Simulator::truth() const { return impl_->plant.states(); }

void Simulator::Stop(RunStatus status, const std::string& message) {
  if (impl_->done) return;
  impl_->summary.status = status;
  impl_->summary.message = message;
  impl_->done = true;
}

RunSummary Simulator::Finish() {
  FORMATION_DEMAND(!impl_->finished);
  return impl_->Finish();
}

RunSummary Simulate(const Scene& scene, const FormationController& controller, Plant& plant,
                    const RunOptions& options) {
  Simulator simulator(scene, controller, plant, options);
  while (!simulator.done()) simulator.Step();
  return simulator.Finish();
}

}  // namespace formation
