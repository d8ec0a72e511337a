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
#include "app/logged_runs.h"
#include "app/processes.h"
#include "common/error.h"
#include "render/frame_recorder.h"
#include "run/identify.h"
#include "run/run_directory.h"

namespace formation {
namespace fs = std::filesystem;

namespace {

// The ghosts at sample k; a ghost run that ended earlier (a fault) stays where it stopped.
std::vector<GhostState> GhostsAt(size_t k, const std::vector<LoggedRun>& runs,
                                 std::vector<FrameState>* states) {
  states->clear();
  states->reserve(runs.size());
  std::vector<GhostState> ghosts;
  for (size_t g = 1; g < runs.size(); ++g) {
    const LoggedRun& run = runs[g];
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
  const LoggedRuns logged = ReadLoggedRuns(dir, options.model_path);
  const Scene& scene = logged.scene;
  const std::vector<LoggedSample>& samples = logged.runs[0].samples;
  FramesOptions frames = options.frames;
  if (frames.directory.empty()) frames.directory = (dir / "frames").string();
  RefuseFramesInRunDirectory(frames.directory, dir);
  for (const LoggedRun& run : logged.runs) {
    if (logged.main_dir != dir) RefuseFramesInRunDirectory(frames.directory, dir / run.backend);
  }
  DirectoryLock frames_claim;
  const std::unique_ptr<FrameRecorder> recording =
      RecordFrames(scene, frames, !options.quiet, RunBackend(logged.main_dir), &frames_claim);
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
    ok = recorder.RecordState(ToFrameState(samples[k]), GhostsAt(k, logged.runs, &ghost_states));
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
