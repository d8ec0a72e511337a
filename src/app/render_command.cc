// `formation render`: frames of a run or comparison directory.
#include "app/commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/command_support.h"
#include "app/processes.h"
#include "common/error.h"
#include "render/frame_recorder.h"
#include "run/backends.h"
#include "run/identify.h"
#include "run/run_directory.h"
#include "scene/scene_loader.h"
#include "sim/trajectory_reader.h"

namespace formation {
namespace fs = std::filesystem;

int RenderCommand(const RenderCommandOptions& options) {
  const fs::path dir = options.run_dir;
  const DirectoryLock claim = ClaimToAddTo(dir.string());
  // A comparison: its second backend drawn solid, the reference and any further backend
  // translucent beside it.
  const std::vector<std::string> backends = ComparisonBackends(dir);
  const bool comparison = !backends.empty();
  const fs::path main_dir = comparison ? dir / backends[1] : dir;
  if (!fs::exists(main_dir / "trajectory.csv") || !fs::exists(main_dir / "scene.yaml")) {
    throw InputError(dir.string() +
                     ": not a run or comparison directory (needs scene.yaml and "
                     "trajectory.csv, as `formation run` writes them)");
  }
  Scene scene = LoadRunSceneFile((main_dir / "scene.yaml").string());
  scene.model_path = options.model_path;
  const std::vector<LoggedSample> samples =
      ReadTrajectoryCsv((main_dir / "trajectory.csv").string(), scene);
  std::vector<std::vector<LoggedSample>> ghost_runs;
  std::vector<std::string> ghost_names;
  for (size_t b = 0; b < backends.size(); ++b) {
    if (b == 1) continue;
    ghost_runs.push_back(ReadTrajectoryCsv((dir / backends[b] / "trajectory.csv").string(), scene));
    ghost_names.push_back(backends[b]);
  }
  FramesOptions frames = options.frames;
  if (frames.directory.empty()) frames.directory = (dir / "frames").string();
  RefuseFramesInRunDirectory(frames.directory, dir);
  for (const std::string& backend : backends) {
    RefuseFramesInRunDirectory(frames.directory, dir / backend);
  }
  DirectoryLock frames_claim;
  const std::unique_ptr<FrameRecorder> recording =
      RecordFrames(scene, frames, !options.quiet, RunBackend(main_dir), &frames_claim);
  FrameRecorder& recorder = *recording;
  const auto to_state = [](const LoggedSample& sample) {
    FrameState state;
    state.t = sample.t;
    for (int i = 0; i < sample.states.size(); ++i) {
      state.robots.push_back({sample.states.x[i], sample.states.y[i], sample.states.theta[i],
                              sample.x_ref[i], sample.y_ref[i]});
    }
    return state;
  };
  const auto start = std::chrono::steady_clock::now();
  bool ok = true;
  bool interrupted = false;
  for (size_t k = 0; k < samples.size() && ok; ++k) {
    if (options.stop_requested && options.stop_requested->load()) {
      interrupted = true;
      break;
    }
    const FrameState state = to_state(samples[k]);
    // A ghost run that ended earlier (a fault) stays where it stopped.
    std::vector<FrameState> ghost_states;
    std::vector<GhostState> ghosts;
    ghost_states.reserve(ghost_runs.size());
    for (size_t g = 0; g < ghost_runs.size(); ++g) {
      if (ghost_runs[g].empty()) continue;
      ghost_states.push_back(to_state(ghost_runs[g][std::min(k, ghost_runs[g].size() - 1)]));
      // A backend that is not an engine is a model: "ideal model".
      const auto& registered = Backends();
      const bool model =
          std::any_of(registered.begin(), registered.end(), [&](const Backend& each) {
            return each.name == ghost_names[g] && !each.physics_engine;
          });
      const std::string name = model ? ghost_names[g] + " model" : ghost_names[g];
      // With more than one ghost, which is which: the reference faintest.
      ghosts.push_back({&ghost_states.back(),
                        ghost_runs.size() == 1 ? name : name + (g == 0 ? " faint" : " half"),
                        g == 0 ? 0.35f : 0.6f});
    }
    ok = recorder.RecordState(state, ghosts);
  }
  ok = recorder.Finish() && ok;
  if (!ok) {
    std::fprintf(stderr, "formation: %s\n", recorder.error().c_str());
    return kExitWriteFailed;
  }
  if (!options.quiet) {
    PrintFrames(recorder, frames.directory,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  if (interrupted) {
    std::fprintf(stderr, "formation: interrupted; the %d frames written are whole\n",
                 recorder.frames());
    return kExitInterrupted;
  }
  return MakeVideo(frames);
}

}  // namespace formation
