#pragma once
// Where the logged samples of a run go: trajectory.csv, a backend's own logs, frames, records
// in memory. Below every layer that writes one, so that backends and the renderer do not
// depend on the step loop.

#include <string>
#include <utility>
#include <vector>

#include "core/control_output.h"
#include "core/robot_state.h"

namespace formation {

/// Receives the logged samples of a run.
class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  /// One logged instant t [s]; returns false when the sample could not be stored (a full disk),
  /// which ends the run with status write_failed and `error()` as its message.
  virtual bool Record(double t, const RobotStates& states, const ControlOutput& control) = 0;
  virtual std::string error() const = 0;
  /// Finishes what the sink writes (flushes a file, waits for encoders) once the run is over;
  /// false (and error()) when something could not be stored. Sinks in memory have nothing to do.
  virtual bool Close() { return error().empty(); }
};

/// A backend's log kept in memory (tracker.csv's columns, for the Python bindings): one row
/// per robot per logged sample, the robot's index and numeric columns by name.
struct LogTable {
  std::vector<std::string> names;            ///< column names, after t and robot
  std::vector<double> t;                     ///< [s]
  std::vector<int> robot;                    ///< index in the scene's robots
  std::vector<std::vector<double>> columns;  ///< one per name, as long as t
};

/// A sink that fills a LogTable, handed over when the run is over.
class LogTableSink : public TrajectorySink {
 public:
  std::string error() const override { return ""; }
  virtual LogTable Take() = 0;
};

/// Forwards every sample to several sinks; fails when any of them fails.
class TeeSink final : public TrajectorySink {
 public:
  explicit TeeSink(std::vector<TrajectorySink*> sinks) : sinks_(std::move(sinks)) {}
  bool Record(double t, const RobotStates& states, const ControlOutput& control) override {
    for (TrajectorySink* sink : sinks_) {
      if (!sink->Record(t, states, control)) return false;
    }
    return true;
  }
  std::string error() const override {
    for (TrajectorySink* sink : sinks_) {
      if (!sink->error().empty()) return sink->error();
    }
    return "";
  }

 private:
  std::vector<TrajectorySink*> sinks_;
};

}  // namespace formation
