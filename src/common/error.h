#pragma once
// The project's error tools (see ../shared/STYLE.md "Errors"):
//  - InputError: bad user input (a scene, a model file, a command-line value). Thrown once,
//    caught only by main(), which prints it and exits non-zero.
//  - OutputError: an output place that cannot be written; main() exits 4.
//  - FORMATION_DEMAND: a broken invariant of our own code. Aborts in every build.
// Numerical trouble during a run is neither: it ends the run with a status (sim/run_status.h).

#include <stdexcept>
#include <string>

namespace formation {

/// Bad user input. what() names the file, line, key path, value and the broken constraint,
/// e.g. "scenes/a.yaml:12:5: followers[1].distance = -1. Violated constraint: distance > 0".
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// An output that cannot be written: a directory that cannot be made or written into. Like
/// InputError caught only by main(), which exits 4 (the exit code of a run whose logs could
/// not be written), whichever command it was.
class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& message) : std::runtime_error(message) {}
};

/// `value` in double quotes for a message, cut to its first 60 characters (and its length)
/// when longer than 80: a 2 MB name or expression must not become a 2 MB error line.
std::string Quoted(const std::string& value);

/// Prints the failed condition with its file and line, then aborts.
[[noreturn]] void AbortOnFailedDemand(const char* condition, const char* file, int line,
                                      const std::string& detail);

}  // namespace formation

/// Aborts with condition, file and line when `condition` is false, in every build type.
#define FORMATION_DEMAND(condition)                                                         \
  do {                                                                                      \
    if (!(condition)) ::formation::AbortOnFailedDemand(#condition, __FILE__, __LINE__, ""); \
  } while (false)
