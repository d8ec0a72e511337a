#pragma once
// What a run reports: how it ended and, per robot, how well it kept its slot. Numerical
// trouble ends a run with a status here (like Ceres' Solver::Summary), never an exception.

#include <string>
#include <utility>
#include <vector>

#include "plant/plant.h"
#include "sim/links.h"

namespace formation {

/// How a run ended.
enum class RunStatus {
  kOk,           ///< reached the scene's duration
  kUnstable,     ///< a state or command went non-finite or diverged
  kInterrupted,  ///< stopped by SIGINT/SIGTERM/SIGHUP
  kWriteFailed,  ///< an output file could not be written (disk full, ...)
  kError,        ///< a law failed: it threw, or a law not built in gave a non-finite command
};

/// "ok", "unstable", "interrupted", "write_failed", "error".
const char* RunStatusName(RunStatus status);

/// A robot within this of its slot (|e|) is in it: the settling time and the comparison's
/// "settles" and "mirrored" use it.
constexpr double kSettledError = 0.05;  // [m]
/// More sign flips of V̄ than this within one second is chatter, not a manoeuvre: a robot
/// reversing on purpose flips a few times per second at most.
constexpr int kChatterFlipsPerSecond = 20;
/// A robot drives backwards when V is below −this [m/s]: a body pressed against a wall, or
/// at rest, jitters around V = 0 without going anywhere.
constexpr double kBackwardsSpeed = 0.01;

/// Per-robot formation metrics, over every control step of the run.
struct RobotMetrics {
  std::string name;
  std::string follows;    ///< "" for the leader
  std::string law;        ///< its controller.law
  double distance = 0.0;  ///< desired d [m] (followers)
  double angle = 0.0;     ///< desired φ [rad] (followers)
  /// d(t) and φ(t) as written when the formation changes shape; "" when constant.
  std::string distance_expression, angle_expression;
  double final_error = 0.0;             ///< |e| = |p − p_ref| at the last step [m]
  double rms_error_last_quarter = 0.0;  ///< RMS of |e| over t ≥ 0.75·duration [m]
  double settling_time = -1.0;  ///< first t after which |e| < kSettledError stays; −1 = never [s]
  double max_abs_v_cmd = 0.0;   ///< max |Vc| [m/s]
  double backwards_fraction = 0.0;  ///< fraction of steps with V < −kBackwardsSpeed
  long vbar_sign_flips = 0;  ///< control instants whose sign of V̄ differs from the previous one's
  double last_vbar_sign_flip_time = -1.0;  ///< t of the last such instant; −1 = none [s]
  bool vbar_chatter = false;  ///< more than kChatterFlipsPerSecond such flips within some second
  PlantRobotFacts plant;      ///< the backend's own facts (saturation, tilt, collisions)
};

/// The whole record of a run: its results go to summary.json, which repeats byte for byte
/// when the run is repeated; the wall-clock measurements go to timing.json.
struct RunSummary {
  std::string backend;
  bool physics_engine = false;  ///< a rigid-body engine's run (Backend::physics_engine)
  std::string scene_name;
  std::string scene_source;
  std::string scene_hash;
  std::string version;
  double dt = 0.0;                ///< control period [s]
  double duration = 0.0;          ///< requested simulated time [s]
  long steps = 0;                 ///< control steps completed
  double simulated_time = 0.0;    ///< simulated time reached [s]
  double wall_time = 0.0;         ///< [s]
  double real_time_factor = 0.0;  ///< simulated_time / wall_time
  RunStatus status = RunStatus::kOk;
  std::string message;  ///< why it stopped, when status != ok
  std::vector<std::string> warnings;
  /// Each law the run used and where it came from: "built in", "--plugin PATH", "Python".
  std::vector<std::pair<std::string, std::string>> laws;
  std::vector<RobotMetrics> robots;
  /// Per link that is not ideal: messages sent, delivered and lost, the largest age used.
  std::vector<LinkReport> links;
  std::string plant_report = "{}";  ///< the backend's own facts, a JSON object (Plant::ReportJson)
  /// Wall time inside parts of the backend [s], e.g. {"physics", 1.9} (Plant::WallTimes).
  std::vector<std::pair<std::string, double>> plant_wall_times;
  int threads = 1;  ///< threads the run was given (timing.json; the results do not depend on it)
};

/// summary.json: the run's results (non-finite numbers as null), no wall-clock times.
std::string SummaryJson(const RunSummary& summary);

/// How many robots settled within kSettledError, naming the first few that did not: "4 of 9
/// robots settled within 5 cm (not r4, r5, r6, r7, r8)", "all 4 robots settled within 5 cm".
/// A run that completed is not a formation that held: the result line, the sweep's rows and
/// Python's Run say this beside the status. "" for a run that never started.
std::string SettledText(const RunSummary& summary);
/// timing.json: wall time, real-time factor and the backend's wall time split.
std::string TimingJson(const RunSummary& summary);

}  // namespace formation
