#include "app/command_support.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/number_format.h"
#include "formation/laws.h"
#include "render/frame_recorder.h"
#include "run/backends.h"
#include "run/identify.h"
#include "run/run_directory.h"
#include "scene/law_schema.h"
#include "scene/scene_loader.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

// Frame options as the recorder takes them; throws InputError for a bad size or camera.
FrameSequenceOptions SequenceOptions(const FramesOptions& frames, bool progress) {
  FrameSequenceOptions sequence;
  sequence.directory = frames.directory;
  sequence.fps = frames.fps;
  sequence.fast_png = !frames.small_png;
  sequence.encoder_threads = frames.encoder_threads;
  sequence.progress = progress;
  sequence.render.camera = ParseCameraKind(frames.camera, "--camera");
  sequence.gl = ParseGlBackend(frames.gl, "--gl");
  int width = 0, height = 0;
  char extra = 0;
  if (std::sscanf(frames.size.c_str(), "%dx%d%c", &width, &height, &extra) != 2) {
    throw InputError("--size " + frames.size + ": expected WIDTHxHEIGHT, e.g. 1280x720");
  }
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw InputError("--size " + frames.size + ": width and height must be in [16, 8192]");
  }
  sequence.render.width = width;
  sequence.render.height = height;
  return sequence;
}

}  // namespace

void PrintWarnings(const Scene& scene) {
  for (const std::string& warning : scene.warnings) {
    std::fprintf(stderr, "warning: %s: %s\n", scene.source_path.c_str(), warning.c_str());
  }
}

std::string DefaultRunDirectory(const std::string& scene_path) {
  return (fs::path("runs") / fs::path(scene_path).stem()).string();
}

int ExitCodeOf(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return kExitOk;
    case RunStatus::kUnstable:
      return kExitUnstable;
    case RunStatus::kInterrupted:
      return kExitInterrupted;
    case RunStatus::kWriteFailed:
      return kExitWriteFailed;
    case RunStatus::kError:
      return kExitBadInput;  // the user's law is at fault, like a bad scene
  }
  return kExitUnstable;
}

void RefuseFramesInRunDirectory(const fs::path& frames, const fs::path& run) {
  const auto normal = [](const fs::path& path) {
    std::error_code ignored;
    fs::path result = fs::weakly_canonical(fs::absolute(path), ignored).lexically_normal();
    return result.has_filename() ? result : result.parent_path();  // "runs/x/" is "runs/x"
  };
  if (normal(frames) == normal(run)) {
    throw InputError(frames.string() +
                     ": frames go in a directory of their own, not the run's (e.g. " +
                     (run / "frames").string() + ")");
  }
}

int ThreadsFor(int requested) {
  if (requested > 0) return requested;
  return CoreCount();
}

std::unique_ptr<FrameRecorder> RecordFrames(const Scene& scene, const FramesOptions& frames,
                                            bool progress, const std::string& label,
                                            DirectoryLock* claim) {
  *claim = ClaimForNewResult(frames.directory, DirectoryKind::kFrames, Existing::kReplace);
  if (!claim->held()) {
    // The directory could not be made: say why, before the recorder's check of free space.
    std::error_code error;
    fs::create_directories(frames.directory, error);
    throw OutputError(frames.directory + ": cannot create the directory: " +
                      (error ? error.message() : std::string("it could not be locked")));
  }
  auto recorder = std::make_unique<FrameRecorder>(scene, SequenceOptions(frames, progress), label);
  const std::string error =
      BeginResult(frames.directory, DirectoryKind::kFrames, Existing::kReplace);
  if (!error.empty()) throw OutputError(error);
  return recorder;
}

void PrintFrames(const FrameRecorder& recorder, const std::string& directory, double wall) {
  std::fprintf(stderr,
               "wrote %d frames to %s in %.2f s (%.1f frames/s; render %.1f ms/frame, "
               "encode %.1f ms/frame on the encoder threads; %s)\n",
               recorder.frames(), directory.c_str(), wall, recorder.frames() / std::max(wall, 1e-9),
               1e3 * recorder.render_seconds() / std::max(1, recorder.frames()),
               1e3 * recorder.encode_seconds() / std::max(1, recorder.frames()),
               recorder.gl_description().c_str());
}

void ShowRunProgress(ProgressBar* bar, double fraction, double duration) {
  if (!bar->Due()) return;
  char detail[64];
  std::snprintf(detail, sizeof(detail), "t = %.1f / %.1f s", fraction * duration, duration);
  bar->Update(fraction, detail);
}

Scene LoadSceneWithOverrides(const SceneOptions& options) {
  const std::shared_ptr<const LawCatalog> laws =
      RequestLaws(options.plugins, options.python_law_entries);
  std::vector<SceneOverride> overrides;
  for (const std::string& text : options.set) overrides.push_back(ParseSetOption(text));
  TimeOverride time;
  time.duration = options.duration;
  time.dt = options.dt;
  time.log_every = options.log_every;
  time.origin = "command line (--duration/--dt/--log-every)";
  Scene scene = LoadSceneFile(options.scene_path, overrides, time, laws);
  scene.model_path = options.model_path;
  // Recorded with the --set overrides, so that the resolved scene.yaml says what changed.
  if (options.duration) scene.overrides.push_back("--duration " + FormatNumber(*options.duration));
  if (options.dt) scene.overrides.push_back("--dt " + FormatNumber(*options.dt));
  if (options.log_every) {
    scene.overrides.push_back("--log-every " + FormatNumber(*options.log_every));
  }
  return scene;
}

std::string LawsLine(const Scene& scene) {
  constexpr size_t kListed = 8;
  std::vector<std::pair<std::string, std::vector<std::string>>> laws;
  bool only_default = true;
  for (const RobotSpec& robot : scene.robots) {
    only_default = only_default && robot.controller.law == kDefaultLaw;
    auto it = std::find_if(laws.begin(), laws.end(),
                           [&](const auto& law) { return law.first == robot.controller.law; });
    if (it == laws.end()) it = laws.insert(laws.end(), {robot.controller.law, {}});
    it->second.push_back(robot.name);
  }
  if (only_default) return "";
  std::string line = "laws:";
  for (size_t l = 0; l < laws.size(); ++l) {
    const std::vector<std::string>& names = laws[l].second;
    line += std::string(l ? ", " : " ") + laws[l].first + " (";
    for (size_t i = 0; i < std::min(names.size(), kListed); ++i) line += (i ? ", " : "") + names[i];
    if (names.size() > kListed) line += ", ... " + std::to_string(names.size() - kListed) + " more";
    line += ")";
  }
  return line;
}

void PrintResult(const Scene& scene, const RunSummary& summary, const fs::path& out) {
  if (summary.robots.empty()) {  // it never started: nothing was run or written
    std::fprintf(stderr, "formation: %s [%s]: %s\n", scene.name.c_str(), summary.backend.c_str(),
                 summary.message.c_str());
    return;
  }
  // Each robot of a small formation; of a large one the first few and the worst.
  constexpr size_t kListed = 8;
  std::string errors;
  const auto add = [&errors](const RobotMetrics& robot) {
    char text[96];
    std::snprintf(text, sizeof(text), "%.3g m", robot.final_error);
    errors += (errors.empty() ? "" : ", ") + robot.name + " " + text;
  };
  const size_t robots = summary.robots.size();
  for (size_t i = 0; i < std::min(robots, kListed); ++i) add(summary.robots[i]);
  if (robots > kListed) {
    // NaN (a robot that went non-finite) counts as the worst.
    size_t worst = 0;
    for (size_t i = 1; i < robots; ++i) {
      const double e = summary.robots[i].final_error, w = summary.robots[worst].final_error;
      if (std::isnan(e) || (!std::isnan(w) && e > w)) worst = i;
    }
    errors += ", ... (" + std::to_string(robots - kListed) + " more; the largest: ";
    const std::string before = errors;
    errors.clear();
    add(summary.robots[worst]);
    errors = before + errors + ")";
  }
  // An unstable run's last logged state is the last finite one, before the step that failed.
  const bool unstable = summary.status == RunStatus::kUnstable;
  std::fprintf(stderr,
               "%s [%s]: %s%s at t = %g s; %s; %s|e|%s: %s; wall %.3f s (%.0fx real time); "
               "wrote %s\n",
               scene.name.c_str(), summary.backend.c_str(), RunStatusName(summary.status),
               unstable ? "; last finite state" : "", summary.simulated_time,
               SettledText(summary).c_str(), unstable ? "" : "final ", unstable ? " there" : "",
               errors.c_str(),
               summary.wall_time, summary.real_time_factor, out.c_str());
  if (const std::string laws = LawsLine(scene); !laws.empty()) {
    std::fprintf(stderr, "  %s\n", laws.c_str());
  }
  if (!summary.message.empty()) std::fprintf(stderr, "%s\n", summary.message.c_str());
}

std::string JsonStringField(const fs::path& path, const std::string& key) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string quoted = "\"" + key + "\": \"";
  const size_t at = text.find(quoted);
  if (at == std::string::npos) return "";
  const size_t end = text.find('"', at + quoted.size());
  return end == std::string::npos ? "" : text.substr(at + quoted.size(), end - at - quoted.size());
}

std::string RunBackend(const fs::path& run_dir) {
  return JsonStringField(run_dir / "summary.json", "backend");
}

std::vector<std::string> ComparisonBackends(const fs::path& dir) {
  const fs::path comparison = dir / "comparison.json";
  std::vector<std::string> backends = {JsonStringField(comparison, "first"),
                                       JsonStringField(comparison, "second")};
  if (backends[0].empty() || backends[1].empty()) return {};
  for (const Backend& backend : Backends()) {
    if (fs::exists(dir / ("comparison_" + backend.name + ".json")))
      backends.push_back(backend.name);
  }
  for (const std::string& backend : backends) {
    if (!fs::exists(dir / backend / "trajectory.csv")) return {};
  }
  return backends;
}

std::shared_ptr<const LawCatalog> RequestLaws(const std::vector<std::string>& plugins,
                                              const std::vector<LawSchema>& python_laws) {
  if (python_laws.empty()) return LawCatalogWith(plugins);
  auto laws = std::make_shared<LawCatalog>(*LawCatalogWith(plugins));
  for (const LawSchema& law : python_laws) laws->Add(law);
  return laws;
}

}  // namespace formation
