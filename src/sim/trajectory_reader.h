#pragma once
// Reading trajectory.csv back (for `formation render`): the logged samples of a run, in the
// scene's robot order. Numbers were written to round-trip, so they read back exactly.

#include <string>
#include <vector>

#include "core/robot_state.h"
#include "scene/scene.h"

namespace formation {

/// One logged instant.
struct LoggedSample {
  double t = 0.0;  ///< [s]
  RobotStates states;
  std::vector<double> x_ref, y_ref;  ///< desired positions [m]
};

/// Reads `path` written for `scene`. Throws InputError naming the file and line when it is not
/// such a file (header, robot names, missing rows, bad numbers).
std::vector<LoggedSample> ReadTrajectoryCsv(const std::string& path, const Scene& scene);

}  // namespace formation
