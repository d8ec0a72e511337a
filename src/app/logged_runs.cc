#include "app/logged_runs.h"

#include <algorithm>

#include "app/command_support.h"
#include "common/error.h"
#include "run/backends.h"
#include "run/run_directory.h"
#include "scene/scene_loader.h"

namespace formation {
namespace fs = std::filesystem;

FrameState ToFrameState(const LoggedSample& sample) {
  FrameState state;
  state.t = sample.t;
  for (int i = 0; i < sample.states.size(); ++i) {
    state.robots.push_back({sample.states.x[i], sample.states.y[i], sample.states.theta[i],
                            sample.x_ref[i], sample.y_ref[i]});
  }
  return state;
}

LoggedRuns ReadLoggedRuns(const fs::path& dir, const std::vector<std::string>& model_path) {
  // A comparison: its second backend drawn solid, the reference and any further backend
  // translucent beside it.
  const std::vector<std::string> backends = ComparisonBackends(dir);
  LoggedRuns logged;
  logged.main_dir = backends.empty() ? dir : dir / backends[1];
  if (!fs::exists(logged.main_dir / "trajectory.csv") ||
      !fs::exists(logged.main_dir / "scene.yaml")) {
    throw InputError(dir.string() +
                     ": not a run or comparison directory (needs scene.yaml and "
                     "trajectory.csv, as `formation run` writes them)");
  }
  logged.scene = LoadRunSceneFile((logged.main_dir / "scene.yaml").string());
  logged.scene.model_path = model_path;
  LoggedRun main;
  main.backend = backends.empty() ? RunBackend(dir) : backends[1];
  main.label = main.backend;
  main.samples = ReadTrajectoryCsv((logged.main_dir / "trajectory.csv").string(), logged.scene);
  logged.runs.push_back(std::move(main));
  for (size_t b = 0; b < backends.size(); ++b) {
    if (b == 1) continue;
    LoggedRun ghost;
    ghost.backend = backends[b];
    ghost.samples =
        ReadTrajectoryCsv((dir / backends[b] / "trajectory.csv").string(), logged.scene);
    // A backend that is not an engine is a model: "ideal model".
    const std::vector<Backend>& registered = Backends();
    const bool model = std::any_of(registered.begin(), registered.end(), [&](const Backend& each) {
      return each.name == backends[b] && !each.physics_engine;
    });
    ghost.label = model ? backends[b] + " model" : backends[b];
    ghost.opacity = b == 0 ? 0.35f : 0.6f;
    logged.runs.push_back(std::move(ghost));
  }
  // With more than one ghost, which is which: the reference faint, the further backends half
  // translucent, the second of them darker, any third darker still.
  if (logged.runs.size() > 2) {
    const char* const words[] = {" faint", " half", " dark", " darker"};
    for (size_t g = 1; g < logged.runs.size(); ++g) {
      logged.runs[g].label += words[std::min<size_t>(g - 1, 3)];
      if (g >= 3) logged.runs[g].lightness = g == 3 ? -0.45f : -0.75f;
    }
  }
  return logged;
}

}  // namespace formation
