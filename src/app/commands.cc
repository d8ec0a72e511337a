#include "app/commands.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>

#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "common/test_hold.h"
#include "formation/formation_controller.h"
#include "formation/laws.h"
#include "formation_version.h"
#include "model/model_cache.h"
#include "render/frame_recorder.h"
#include "run/backends.h"
#include "run/identify.h"
#include "run/run_directory.h"
#include "run/run_scene.h"
#include "scene/law_schema.h"
#include "scene/scene_loader.h"
#include "sim/comparison.h"
#include "sim/simulator.h"
#include "sim/trajectory_csv.h"
#include "sim/trajectory_reader.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

// Runs shorter than this (wall time) finish before a progress bar would help.
constexpr double kProgressDelay = 0.5;  // [s]
// And then redrawn at most this often.
constexpr double kProgressInterval = 0.1;  // [s]

// A one-line progress bar on stderr, shown only on a terminal and once the run is slow
// enough to need one.
class ProgressBar {
 public:
  ProgressBar(bool enabled, double duration)
      : enabled_(enabled && isatty(STDERR_FILENO)),
        duration_(duration),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressBar() { Finish(); }

  void Update(double fraction) {
    if (!enabled_) return;
    const double elapsed = Elapsed();
    if (elapsed < kProgressDelay || elapsed < last_shown_ + kProgressInterval) return;
    last_shown_ = elapsed;
    const int width = 30;
    const int filled = static_cast<int>(fraction * width);
    const double remaining = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    std::fprintf(stderr, "\r[%.*s%*s] %3d%%  t = %.1f / %.1f s  eta %.1f s ", filled,
                 "##############################", width - filled, "",
                 static_cast<int>(fraction * 100.0), fraction * duration_, duration_, remaining);
    shown_ = true;
  }

  void Finish() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }

 private:
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool enabled_;
  bool shown_ = false;
  double last_shown_ = 0.0;  // [s] since the start
  double duration_;
  std::chrono::steady_clock::time_point start_;
};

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

// Frames get a directory of their own: their timing.json would replace a run's.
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

// --threads: 0 = one per core.
int ThreadsFor(int requested) {
  if (requested > 0) return requested;
  return CoreCount();
}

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

// A recorder of a new sequence of frames in its claimed directory: the frames of an earlier
// sequence go once the recorder has checked its options, so a refused one removes nothing.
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

// Finds `program` on PATH.
std::string FindProgram(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::string paths = path ? path : "/usr/bin:/bin";
  for (size_t start = 0; start <= paths.size();) {
    const size_t end = std::min(paths.find(':', start), paths.size());
    const fs::path candidate = fs::path(paths.substr(start, end - start)) / program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

}  // namespace

int Spawn(std::vector<std::string> arguments, bool quiet) {
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (quiet) posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t child = 0;
  const int started = posix_spawn(&child, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

namespace {

// Assembles the frames of `frames` into frames.video with ffmpeg, when asked.
int MakeVideo(const FramesOptions& frames) {
  if (frames.video.empty()) return kExitOk;
  const std::string ffmpeg = FindProgram("ffmpeg");
  if (ffmpeg.empty()) {
    std::fprintf(stderr,
                 "formation: --video %s: ffmpeg is not installed (apt-get install "
                 "ffmpeg); the frames are in %s\n",
                 frames.video.c_str(), frames.directory.c_str());
    return kExitWriteFailed;
  }
  char rate[32];
  std::snprintf(rate, sizeof(rate), "%g", frames.fps);
  const int status = Spawn({ffmpeg, "-y", "-loglevel", "error", "-framerate", rate, "-i",
                            (fs::path(frames.directory) / "frame_%05d.png").string(), "-c:v",
                            "libx264", "-pix_fmt", "yuv420p", frames.video});
  if (status != 0) {
    std::fprintf(stderr, "formation: ffmpeg failed (status %d) making %s\n", status,
                 frames.video.c_str());
    return kExitWriteFailed;
  }
  std::fprintf(stderr, "wrote %s\n", frames.video.c_str());
  return kExitOk;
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

Scene LoadSceneWithOverrides(const SceneOptions& options) {
  LoadPlugins(options.plugins);
  std::vector<SceneOverride> overrides;
  for (const std::string& text : options.set) overrides.push_back(ParseSetOption(text));
  TimeOverride time;
  time.duration = options.duration;
  time.dt = options.dt;
  time.log_every = options.log_every;
  time.origin = "command line (--duration/--dt/--log-every)";
  Scene scene = LoadSceneFile(options.scene_path, overrides, time);
  // Recorded with the --set overrides, so that the resolved scene.yaml says what changed.
  if (options.duration) scene.overrides.push_back("--duration " + FormatNumber(*options.duration));
  if (options.dt) scene.overrides.push_back("--dt " + FormatNumber(*options.dt));
  if (options.log_every) {
    scene.overrides.push_back("--log-every " + FormatNumber(*options.log_every));
  }
  return scene;
}

// "laws: kanayama (f1, f3), sliding_mode (leader, f2)", or "" when every robot runs the
// paper's law.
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

}  // namespace

int RunCommand(const RunCommandOptions& options) {
  // Everything that can be wrong with the input is checked before anything is written.
  const Scene scene = LoadSceneWithOverrides(options.scene);
  const fs::path out =
      options.out_dir.empty() ? DefaultRunDirectory(options.scene.scene_path) : options.out_dir;
  // Held for the whole command (its frames and report too); nothing is written yet.
  const DirectoryLock claim = ClaimForNewResult(
      out.string(), DirectoryKind::kRun, options.force ? Existing::kReplace : Existing::kRefuse);
  std::unique_ptr<FrameRecorder> frames;
  DirectoryLock frames_claim;
  if (!options.frames.directory.empty()) {
    RefuseFramesInRunDirectory(options.frames.directory, out);
    // The recorder makes its directory: the scene must pass the backend's checks first.
    FindBackend(options.backend, "--backend").check(scene);
    frames = RecordFrames(scene, options.frames, false, options.backend, &frames_claim);
  }
  ProgressBar progress(!options.quiet, scene.time.duration);
  RunRequest request;
  request.scene = &scene;
  request.backend = options.backend;
  request.out_dir = out.string();
  request.overwrite = options.force;
  if (frames) request.sinks.push_back(frames.get());
  request.started = [&](const std::vector<std::string>& start_warnings) {
    if (options.quiet) return;
    PrintWarnings(scene);
    for (const std::string& warning : start_warnings) {
      std::fprintf(stderr, "warning: %s\n", warning.c_str());
    }
  };
  request.progress = [&progress](double fraction) { progress.Update(fraction); };
  request.stop_requested = options.stop_requested;
  request.threads = ThreadsFor(options.threads);
  request.laws = options.scene.laws;
  const auto start = std::chrono::steady_clock::now();
  const RunResult result = RunScene(request);
  progress.Finish();
  const RunSummary& summary = result.summary;
  if (!options.quiet || summary.status != RunStatus::kOk) PrintResult(scene, summary, out);
  // The summary's warnings: the scene's, the plant's start warnings, then those of the run.
  for (size_t i = scene.warnings.size() + result.start_warning_count; i < summary.warnings.size();
       ++i) {
    if (!options.quiet) std::fprintf(stderr, "warning: %s\n", summary.warnings[i].c_str());
  }
  if (frames && !options.quiet) {
    PrintFrames(*frames, options.frames.directory,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  int exit_code = summary.status != RunStatus::kOk ? ExitCodeOf(summary.status)
                  : frames                         ? MakeVideo(options.frames)
                                                   : kExitOk;
  if (options.report)
    exit_code = ReportAfter(out.string(), exit_code, options.frames.gl, options.quiet);
  return exit_code;
}

int CompareCommand(const CompareCommandOptions& options) {
  const Scene scene = LoadSceneWithOverrides(options.scene);
  const fs::path out = options.out_dir.empty()
                           ? fs::path(DefaultRunDirectory(options.scene.scene_path) + "_compare")
                           : fs::path(options.out_dir);
  const DirectoryLock claim =
      ClaimForNewResult(out.string(), DirectoryKind::kComparison,
                        options.force ? Existing::kReplace : Existing::kRefuse);
  std::unique_ptr<ProgressBar> progress;
  CompareRequest request;
  request.scene = &scene;
  request.backends = options.backends;
  request.out_dir = out.string();
  request.overwrite = options.force;
  request.started = [&](const std::string& backend, const std::vector<std::string>&) {
    if (!options.quiet && backend == options.backends.front()) PrintWarnings(scene);
    progress = std::make_unique<ProgressBar>(!options.quiet, scene.time.duration);
  };
  request.progress = [&](const std::string&, double fraction) { progress->Update(fraction); };
  request.finished = [&](const std::string& backend, const RunResult& run) {
    if (progress) progress->Finish();
    if (!options.quiet || run.summary.status != RunStatus::kOk) {
      PrintResult(scene, run.summary, out / backend);
    }
  };
  request.stop_requested = options.stop_requested;
  request.threads = ThreadsFor(options.threads);
  request.laws = options.scene.laws;
  const CompareResult result = CompareScene(request);
  if (!options.quiet) {
    const RunSummary& reference = result.runs[0].summary;
    for (size_t k = 1; k < result.runs.size(); ++k) {
      const Comparison& comparison = result.comparisons[k - 1];
      const RunSummary& other = result.runs[k].summary;
      const std::string& a = result.backends[0];
      const std::string& b = result.backends[k];
      std::printf("%s: %s against %s, %ld samples\n", scene.name.c_str(), b.c_str(), a.c_str(),
                  comparison.samples);
      std::printf("  %-12s %-14s %12s %12s %12s %14s %14s\n", "robot", "law", "max dpos [m]",
                  "rms dpos [m]", "final dpos", (a + " |e| end").c_str(), (b + " |e| end").c_str());
      for (size_t i = 0; i < comparison.robots.size(); ++i) {
        const RobotDeviation& d = comparison.robots[i];
        std::printf("  %-12s %-14s %12.4g %12.4g %12.4g %14.4g %14.4g\n", d.name.c_str(),
                    scene.robots[i].controller.law.c_str(), d.max_position, d.rms_position,
                    d.final_position, reference.robots[i].final_error, other.robots[i].final_error);
      }
      if (comparison.differences.empty()) {
        std::printf("No qualitative difference: the same outcome under %s and %s.\n", a.c_str(),
                    b.c_str());
      } else {
        // Two backends, the ideal model first: the comparison as it has always read.
        if (result.backends.size() == 2 && !FindBackend(a, "--backends").physics_engine &&
            FindBackend(b, "--backends").physics_engine) {
          std::printf("Where physics departs from the ideal model:\n");
        } else {
          std::printf("Where %s departs from %s:\n", b.c_str(), a.c_str());
        }
        for (const std::string& sentence : comparison.differences) {
          std::printf("  - %s\n", sentence.c_str());
        }
      }
    }
    const EngineComparison& engines = result.engines;
    if (!engines.engines.empty()) {
      std::printf("Engines (%s) against %s:\n", NameList(engines.engines).c_str(),
                  result.backends[0].c_str());
      if (engines.sentences.empty()) {
        std::printf("  No engine departs in kind from %s.\n", result.backends[0].c_str());
      }
      for (const std::string& sentence : engines.sentences) {
        std::printf("  - %s\n", sentence.c_str());
      }
      for (size_t k = 0; k < engines.between.size(); ++k) {
        double max = 0.0, rms = 0.0;
        for (const RobotDeviation& d : engines.between[k].robots) {
          max = std::max(max, d.max_position);
          rms = std::max(rms, d.rms_position);
        }
        std::printf("  %s against %s: robots up to %.4g m apart (largest RMS %.4g m)\n",
                    engines.engines[k + 1].c_str(), engines.engines[0].c_str(), max, rms);
      }
    }
    std::string written;
    for (const std::string& backend : result.backends) written += backend + ",";
    written += "comparison.csv,comparison.json";
    for (size_t k = 2; k < result.backends.size(); ++k) {
      written += ",comparison_" + result.backends[k] + ".{csv,json}";
    }
    if (!engines.engines.empty()) written += ",engines.json";
    std::printf("wrote %s/{%s}\n", out.c_str(), written.c_str());
  }
  if (result.status == RunStatus::kWriteFailed) {
    std::fprintf(stderr, "formation: %s\n", result.message.c_str());
  }
  const int exit_code = result.status != RunStatus::kOk ? ExitCodeOf(result.status) : kExitOk;
  return options.report ? ReportAfter(out.string(), exit_code, "auto", options.quiet) : exit_code;
}

namespace {

// The first string value of `key` in the JSON file `path` (the project's own summaries, which
// write each key once on its line); "" when the file or the key is missing.
std::string JsonStringField(const fs::path& path, const std::string& key) {
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string quoted = "\"" + key + "\": \"";
  const size_t at = text.find(quoted);
  if (at == std::string::npos) return "";
  const size_t end = text.find('"', at + quoted.size());
  return end == std::string::npos ? "" : text.substr(at + quoted.size(), end - at - quoted.size());
}

// The backend a run directory's summary.json names (its frames are labelled with it); "" when
// it has none yet.
std::string RunBackend(const fs::path& run_dir) {
  return JsonStringField(run_dir / "summary.json", "backend");
}

}  // namespace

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
  const Scene scene = LoadRunSceneFile((main_dir / "scene.yaml").string());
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

namespace {

// Each model the scene's robots use, as the physics backends will read it (a model that does not
// load is reported by the backends' checks below).
void PrintModels(const Scene& scene) {
  std::vector<SharedRobotModel> models;
  try {
    models = SceneRobotModels(scene);
  } catch (const InputError&) {
    return;
  }
  for (size_t i = 0; i < models.size(); ++i) {
    bool seen = false;
    for (size_t j = 0; j < i; ++j) seen = seen || models[j] == models[i];
    if (seen) continue;
    std::string robots;
    int count = 0;
    for (size_t j = i; j < models.size(); ++j) {
      if (models[j] != models[i]) continue;
      if (++count <= 6) robots += (robots.empty() ? "" : ", ") + scene.robots[j].name;
    }
    if (count > 6) robots += " and " + std::to_string(count - 6) + " more";
    std::printf("  model %s (%s), for %s:\n", models[i]->name.c_str(),
                models[i]->source_path.c_str(), robots.c_str());
    for (const std::string& fact : ModelFacts(*models[i])) std::printf("    %s\n", fact.c_str());
  }
}

}  // namespace

int ValidateCommand(const SceneOptions& options) {
  HoldForTest("validating");
  // A URDF alone: what the physics backends would make of the robot.
  if (IsUrdfPath(options.scene_path)) {
    const SharedRobotModel model = CachedRobotModel(options.scene_path);
    std::printf("%s: robot model \"%s\" is valid (name it with model: in a scene):\n",
                options.scene_path.c_str(), model->name.c_str());
    for (const std::string& fact : ModelFacts(*model)) std::printf("  %s\n", fact.c_str());
    // What a run would refuse, validate refuses: the robot as each physics backend takes it.
    int refused = 0, engines = 0;
    for (const auto& [backend, why] : ModelRefusals(options.scene_path, {})) {
      ++engines;
      if (why.empty()) {
        std::printf("  %s backend: takes it\n", backend.c_str());
      } else {
        ++refused;
        std::fprintf(stderr, "warning: --backend %s would refuse it: %s\n", backend.c_str(),
                     why.c_str());
      }
    }
    if (engines > 0 && refused == engines) {
      std::fprintf(stderr,
                   "formation: error: %s: no physics backend can run this robot (above); a "
                   "run on it would be refused\n",
                   options.scene_path.c_str());
      return kExitBadInput;
    }
    return kExitOk;
  }
  const Scene scene = LoadSceneWithOverrides(options);
  const std::string& scene_path = options.scene_path;
  // Build what a run would build, so expression and graph errors surface here too.
  const FormationController controller(scene, options.laws);
  std::printf(
      "%s: scene \"%s\" is valid: %zu robots, %g s at dt = %g s (%ld steps), "
      "logged every %g s\n",
      scene_path.c_str(), scene.name.c_str(), scene.robots.size(), scene.time.duration,
      scene.time.dt, StepCount(scene.time), scene.time.log_every);
  for (size_t level = 0; level < controller.levels().size(); ++level) {
    // A level of thousands of robots is summarised: its first few, then a count.
    constexpr int kListedPerLevel = 12;
    const LevelRange range = controller.levels()[level];
    std::printf("  level %zu:", level);
    for (int i = range.begin; i < range.end; ++i) {
      if (i - range.begin == kListedPerLevel) {
        std::printf(" ... and %d more", range.end - i);
        break;
      }
      const RobotSpec& robot = scene.robots[i];
      if (robot.follows.empty()) {
        std::printf(" %s (leader)", robot.name.c_str());
      } else {
        const auto shape = [](double value, const std::string& expression) {
          if (!expression.empty()) return Quoted(expression);
          char text[32];
          std::snprintf(text, sizeof(text), "%g", value);
          return std::string(text);
        };
        std::printf(" %s (follows %s, d = %s m, angle = %s rad)", robot.name.c_str(),
                    robot.follows.c_str(), shape(robot.distance, robot.distance_expression).c_str(),
                    shape(robot.angle, robot.angle_expression).c_str());
      }
    }
    std::printf("\n");
  }
  const std::string laws = LawsLine(scene);
  std::printf("  %s\n", laws.empty() ? "laws: sliding_mode (every robot)" : laws.c_str());
  PrintWarnings(scene);
  PrintModels(scene);
  // The physics backend needs more than the ideal one: robot models and room for the bodies.
  // A model that no physics backend can use is an error; a backend that refuses for another
  // reason (bodies that would overlap) a warning.
  std::set<std::string> model_paths;
  for (const RobotSpec& robot : scene.robots) model_paths.insert(robot.model);
  int physics = 0, refused_for_a_model = 0;
  for (const Backend& backend : Backends()) {
    physics += backend.physics_engine ? 1 : 0;
    try {
      backend.check(scene);
      std::printf("  %s backend: ready, %s\n", backend.name.c_str(),
                  backend.describe(scene).c_str());
      std::vector<std::string> warnings = backend.start_warnings(scene);
      for (std::string& warning : RealisedLagWarnings(scene, backend)) {
        warnings.push_back(std::move(warning));
      }
      for (const std::string& warning : warnings) {
        std::fprintf(stderr, "warning: %s: under --backend %s: %s\n", scene.source_path.c_str(),
                     backend.name.c_str(), warning.c_str());
      }
    } catch (const InputError& error) {
      std::fprintf(stderr, "warning: --backend %s would refuse this scene: %s\n",
                   backend.name.c_str(), error.what());
      const std::string why = error.what();
      for (const std::string& path : model_paths) {
        if (!path.empty() && why.find(path + ":") != std::string::npos) {
          ++refused_for_a_model;
          break;
        }
      }
    }
  }
  if (physics > 0 && refused_for_a_model == physics) {
    std::fprintf(stderr,
                 "formation: error: %s: a robot model of the scene cannot be used by any physics "
                 "backend (above)\n",
                 scene.source_path.c_str());
    return kExitBadInput;
  }
  return kExitOk;
}

int RunPythonScript(const char* name, const char* source_path,
                    const std::vector<std::string>& arguments, bool quiet) {
  const fs::path python = "/usr/bin/python3";
  if (!fs::exists(python)) {
    throw InputError(std::string(name) +
                     " needs /usr/bin/python3 with matplotlib: apt-get install python3-matplotlib");
  }
  // The script sits next to the executable (copied there by the build), else in the sources.
  fs::path script = FormationExecutable().parent_path() / name;
  if (!fs::exists(script)) script = source_path;
  if (!fs::exists(script)) throw InputError(script.string() + ": script not found");
  std::vector<std::string> argv = {python.string(), script.string()};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  const int status = Spawn(argv, quiet);
  if (status < 0) throw InputError("cannot start " + python.string());
  return status;
}

int PlotCommand(const std::string& run_dir, bool quiet) {
  const DirectoryLock claim = ClaimToAddTo(run_dir);
  const bool is_sweep = fs::exists(fs::path(run_dir) / "sweep.yaml");
  // A comparison of any backends: comparison.json names them.
  const bool is_comparison = !ComparisonBackends(run_dir).empty();
  if (!is_sweep && !is_comparison && !fs::exists(fs::path(run_dir) / "trajectory.csv")) {
    throw InputError(run_dir +
                     ": not a run, comparison or sweep directory (no trajectory.csv or "
                     "sweep.yaml); make one with `formation run SCENE --out " +
                     run_dir + "`");
  }
  const int status =
      is_sweep ? RunPythonScript("plot_sweep.py", kFormationSweepPlotScript, {run_dir}, quiet)
               : RunPythonScript("plot_run.py", kFormationPlotScript, {run_dir}, quiet);
  return status == 0 ? kExitOk : kExitBadInput;
}

fs::path FormationExecutable() {
  if (const char* given = std::getenv("FORMATION_EXECUTABLE"); given && *given) return given;
  std::error_code ignored;
  return fs::read_symlink("/proc/self/exe", ignored);
}

void LoadPlugins(const std::vector<std::string>& plugins) {
  for (const std::string& plugin : plugins) LoadLawPlugin(plugin);
}

}  // namespace formation
