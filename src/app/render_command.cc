// `formation render`: frames of a run or comparison directory.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/command_support.h"
#include "app/commands.h"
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

namespace {

FrameState ToFrameState(const LoggedSample& sample) {
  FrameState state;
  state.t = sample.t;
  for (int i = 0; i < sample.states.size(); ++i) {
    state.robots.push_back({sample.states.x[i], sample.states.y[i], sample.states.theta[i],
                            sample.x_ref[i], sample.y_ref[i]});
  }
  return state;
}

// The backends drawn translucent beside the solid one, each with its logged samples.
struct GhostRun {
  std::vector<LoggedSample> samples;
  std::string label;  // "ideal model", "ode half": which is which in the frames
  float opacity = 0.35f;
  float lightness = 0.0f;  // below 0: darker, which of several engines' ghosts is which
};

// Every backend of a comparison but the second (drawn solid): the reference faintest.
std::vector<GhostRun> ReadGhostRuns(const fs::path& dir, const std::vector<std::string>& backends,
                                    const Scene& scene) {
  std::vector<GhostRun> ghosts;
  for (size_t b = 0; b < backends.size(); ++b) {
    if (b == 1) continue;
    GhostRun ghost;
    ghost.samples = ReadTrajectoryCsv((dir / backends[b] / "trajectory.csv").string(), scene);
    // A backend that is not an engine is a model: "ideal model".
    const std::vector<Backend>& registered = Backends();
    const bool model = std::any_of(registered.begin(), registered.end(), [&](const Backend& each) {
      return each.name == backends[b] && !each.physics_engine;
    });
    ghost.label = model ? backends[b] + " model" : backends[b];
    ghost.opacity = b == 0 ? 0.35f : 0.6f;
    ghosts.push_back(std::move(ghost));
  }
  // With more than one ghost, which is which: the reference faint, the further backends half
  // translucent, the second of them darker, any third darker still.
  if (ghosts.size() > 1) {
    const char* const words[] = {" faint", " half", " dark", " darker"};
    for (size_t g = 0; g < ghosts.size(); ++g) {
      ghosts[g].label += words[std::min<size_t>(g, 3)];
      if (g >= 2) ghosts[g].lightness = g == 2 ? -0.45f : -0.75f;
    }
  }
  return ghosts;
}

// The ghosts at sample k; a ghost run that ended earlier (a fault) stays where it stopped.
std::vector<GhostState> GhostsAt(size_t k, const std::vector<GhostRun>& runs,
                                 std::vector<FrameState>* states) {
  states->clear();
  states->reserve(runs.size());
  std::vector<GhostState> ghosts;
  for (const GhostRun& run : runs) {
    if (run.samples.empty()) continue;
    states->push_back(ToFrameState(run.samples[std::min(k, run.samples.size() - 1)]));
    ghosts.push_back({&states->back(), run.label, run.opacity, run.lightness});
  }
  return ghosts;
}

}  // namespace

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
  const std::vector<GhostRun> ghost_runs = ReadGhostRuns(dir, backends, scene);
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
  const auto start = std::chrono::steady_clock::now();
  bool ok = true;
  bool interrupted = false;
  std::vector<FrameState> ghost_states;
  for (size_t k = 0; k < samples.size() && ok; ++k) {
    if (options.stop_requested && options.stop_requested->load()) {
      interrupted = true;
      break;
    }
    ok = recorder.RecordState(ToFrameState(samples[k]), GhostsAt(k, ghost_runs, &ghost_states));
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
