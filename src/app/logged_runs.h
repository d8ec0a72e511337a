#pragma once
// The logged runs of a run or comparison directory, read once for what draws them (`formation
// render`'s frames, the report's 3-D replay): the run drawn solid first, then the others as
// ghosts with the labels, opacities and shades that tell them apart.

#include <filesystem>
#include <string>
#include <vector>

#include "render/frame_scene.h"
#include "scene/scene.h"
#include "sim/trajectory_reader.h"

namespace formation {

/// One backend's trajectory and how it is drawn.
struct LoggedRun {
  std::string backend;  ///< "bullet"
  std::vector<LoggedSample> samples;
  std::string label;  ///< "ideal model faint", "ode half": which is which in a picture
  float opacity = 1.0f;
  float lightness = 0.0f;  ///< below 0: darker, which of several engines' ghosts is which
};

struct LoggedRuns {
  Scene scene;                     ///< the main run's scene.yaml, with the model path given
  std::filesystem::path main_dir;  ///< the run directory of runs[0]
  /// A run directory's one run; a comparison's second backend (drawn solid), then the
  /// reference (faintest) and the further backends.
  std::vector<LoggedRun> runs;
};

/// Reads `dir`'s scene and trajectories. Throws InputError when `dir` is not a run or
/// comparison directory with trajectories, or a log is damaged (naming file and line).
LoggedRuns ReadLoggedRuns(const std::filesystem::path& dir,
                          const std::vector<std::string>& model_path);

/// The instant a frame draws of a logged sample.
FrameState ToFrameState(const LoggedSample& sample);

}  // namespace formation
