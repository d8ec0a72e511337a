#include "app/commands.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "formation/sliding_mode.h"
#include "formation_version.h"
#include "physics/bullet_plant.h"
#include "physics/tracker_csv.h"
#include "plant/ideal_plant.h"
#include "render/frame_recorder.h"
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

std::unique_ptr<Plant> MakePlant(const std::string& backend, const Scene& scene) {
  if (backend == "ideal") return std::make_unique<IdealPlant>(scene);
  if (backend == "bullet") return std::make_unique<BulletPlant>(scene);
  throw InputError("--backend " + backend + ": unknown backend; available: ideal, bullet");
}

// Writes `text` to `path` through a temporary file and a rename, so a reader never sees half
// a file.
void WriteFileAtomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file << text;
    file.flush();
    if (!file) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw InputError(path.string() + ": cannot write the file");
    }
  }
  fs::rename(temporary, path);
}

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
    if (elapsed < kProgressDelay) return;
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
  }
  return kExitUnstable;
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

// Runs argv[0] with argv; returns its exit status (or -1).
int Spawn(std::vector<std::string> arguments) {
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t child = 0;
  if (posix_spawn(&child, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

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
               "encode %.1f ms/frame on the encoder threads)\n",
               recorder.frames(), directory.c_str(), wall, recorder.frames() / std::max(wall, 1e-9),
               1e3 * recorder.render_seconds() / std::max(1, recorder.frames()),
               1e3 * recorder.encode_seconds() / std::max(1, recorder.frames()));
}

Scene LoadSceneWithOverrides(const SceneOptions& options) {
  Scene scene = LoadSceneFile(options.scene_path);
  if (options.duration || options.dt || options.log_every) {
    TimeConfig time = scene.time;
    if (options.duration) time.duration = *options.duration;
    if (options.dt) time.dt = *options.dt;
    if (options.log_every) time.log_every = *options.log_every;
    if (options.dt && !options.log_every && time.log_every < time.dt) time.log_every = time.dt;
    OverrideTime(time, "command line (--duration/--dt/--log-every)", &scene);
  }
  return scene;
}

// Refuses a run whose logs would not fit on the disk of `out`, with the estimate.
void CheckRoomForLogs(const Scene& scene, const std::string& backend, const fs::path& out) {
  // Bytes per logged row: measured on the shipped scenes (trajectory.csv ~190, tracker.csv
  // ~210), rounded up.
  const double row_bytes = backend == "bullet" ? 450.0 : 220.0;
  const double rows = static_cast<double>(StepCount(scene.time) / LogStride(scene.time) + 1) *
                      static_cast<double>(scene.robots.size());
  const double needed = rows * row_bytes;
  const double available = AvailableBytesFor(out.string());
  if (available >= 0 && needed > available) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  ".log_every = %g: the run would log about %.3g GB (%.3g rows) but only %.3g GB "
                  "are free for %s; log less often (time.log_every or --log-every) or shorten "
                  "the run",
                  scene.time.log_every, needed / 1e9, rows, available / 1e9, out.c_str());
    const std::string origin =
        scene.time_origin.empty() ? scene.source_path + ": time" : scene.time_origin;
    throw InputError(origin + text);
  }
}

// Refuses to overwrite a run unless forced, then makes the directory.
void PrepareDirectory(const fs::path& out, bool force) {
  if (fs::exists(out / "summary.json") && !force) {
    throw InputError(out.string() +
                     ": already holds a run (summary.json); pass --force to "
                     "overwrite it or --out to choose another directory");
  }
  std::error_code error;
  fs::create_directories(out, error);
  if (error) {
    throw InputError(out.string() + ": cannot create the run directory: " + error.message());
  }
  fs::remove(out / "summary.json", error);
  fs::remove(out / "timing.json", error);
}

void PrintResult(const Scene& scene, const RunSummary& summary, const fs::path& out) {
  std::string errors;
  for (const RobotMetrics& robot : summary.robots) {
    char text[96];
    std::snprintf(text, sizeof(text), "%s%s %.3g m", errors.empty() ? "" : ", ", robot.name.c_str(),
                  robot.final_error);
    errors += text;
  }
  // An unstable run's last logged state is the last finite one, before the step that failed.
  const bool unstable = summary.status == RunStatus::kUnstable;
  std::fprintf(stderr,
               "%s [%s]: %s%s at t = %g s; %s|e|%s: %s; wall %.3f s (%.0fx real time); "
               "wrote %s\n",
               scene.name.c_str(), summary.backend.c_str(), RunStatusName(summary.status),
               unstable ? "; last finite state" : "", summary.simulated_time,
               unstable ? "" : "final ", unstable ? " there" : "", errors.c_str(),
               summary.wall_time, summary.real_time_factor, out.c_str());
  if (!summary.message.empty()) std::fprintf(stderr, "%s\n", summary.message.c_str());
}

// Simulates `scene` on `plant` (built from it, so bad models fail before anything is
// written), writing scene.yaml, trajectory.csv (and tracker.csv for bullet) and summary.json
// into `out`, which must exist. `extra` also receives the samples.
RunSummary RunInto(const Scene& scene, Plant* plant, const fs::path& out, bool show_progress,
                   const std::atomic<bool>* stop_requested, TrajectorySink* extra,
                   FrameRecorder* frames = nullptr) {
  const FormationController controller(scene);
  WriteFileAtomically(out / "scene.yaml", ResolvedSceneYaml(scene));

  TrajectoryCsvWriter log(scene, (out / "trajectory.csv").string());
  std::unique_ptr<TrackerCsvWriter> tracker_log;
  std::vector<TrajectorySink*> sinks = {&log};
  if (auto* bullet = dynamic_cast<BulletPlant*>(plant)) {
    tracker_log =
        std::make_unique<TrackerCsvWriter>(scene, *bullet, (out / "tracker.csv").string());
    sinks.push_back(tracker_log.get());
  } else {
    std::error_code ignored;
    fs::remove(out / "tracker.csv", ignored);
  }
  if (extra) sinks.push_back(extra);
  if (frames) sinks.push_back(frames);
  TeeSink sink(sinks);
  ProgressBar progress(show_progress, scene.time.duration);
  RunOptions run_options;
  run_options.sink = &sink;
  run_options.progress = [&progress](double fraction) { progress.Update(fraction); };
  run_options.stop_requested = stop_requested;
  RunSummary summary = Simulate(scene, controller, *plant, run_options);
  progress.Finish();
  const bool logs_written = log.Close() && (!tracker_log || tracker_log->Close());
  const bool frames_written = !frames || frames->Finish();
  if (!logs_written && summary.status == RunStatus::kOk) {
    summary.status = RunStatus::kWriteFailed;
    summary.message = log.error().empty() ? tracker_log->error() : log.error();
  }
  if (!frames_written && summary.status == RunStatus::kOk) {
    summary.status = RunStatus::kWriteFailed;
    summary.message = frames->error();
  }
  WriteFileAtomically(out / "summary.json", SummaryJson(summary));
  WriteFileAtomically(out / "timing.json", TimingJson(summary));
  return summary;
}

}  // namespace

int RunCommand(const RunCommandOptions& options) {
  // Everything that can be wrong with the input is checked before anything is written.
  const Scene scene = LoadSceneWithOverrides(options.scene);
  // A bad model or overlapping starts fail here.
  const std::unique_ptr<Plant> plant = MakePlant(options.backend, scene);
  const fs::path out =
      options.out_dir.empty() ? DefaultRunDirectory(options.scene.scene_path) : options.out_dir;
  CheckRoomForLogs(scene, options.backend, out);
  std::unique_ptr<FrameRecorder> frames;
  if (!options.frames.directory.empty()) {
    frames = std::make_unique<FrameRecorder>(scene, SequenceOptions(options.frames, false),
                                             options.backend);
  }
  PrepareDirectory(out, options.force);
  const std::vector<std::string> start_warnings = plant->StartWarnings();
  if (!options.quiet) {
    PrintWarnings(scene);
    for (const std::string& warning : start_warnings) {
      std::fprintf(stderr, "warning: %s\n", warning.c_str());
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const RunSummary summary = RunInto(scene, plant.get(), out, !options.quiet,
                                     options.stop_requested, nullptr, frames.get());
  if (!options.quiet || summary.status != RunStatus::kOk) PrintResult(scene, summary, out);
  // The summary's warnings: the scene's, the plant's start warnings, then those of the run.
  for (size_t i = scene.warnings.size() + start_warnings.size(); i < summary.warnings.size(); ++i) {
    if (!options.quiet) std::fprintf(stderr, "warning: %s\n", summary.warnings[i].c_str());
  }
  if (frames && !options.quiet) {
    PrintFrames(*frames, options.frames.directory,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  if (summary.status != RunStatus::kOk) return ExitCodeOf(summary.status);
  return frames ? MakeVideo(options.frames) : kExitOk;
}

int CompareCommand(const CompareCommandOptions& options) {
  const Scene scene = LoadSceneWithOverrides(options.scene);
  // Both plants first: a bad model or overlapping starts fail before anything runs.
  const std::unique_ptr<Plant> plants[2] = {MakePlant("ideal", scene), MakePlant("bullet", scene)};
  const fs::path out = options.out_dir.empty()
                           ? fs::path(DefaultRunDirectory(options.scene.scene_path) + "_compare")
                           : fs::path(options.out_dir);
  CheckRoomForLogs(scene, "bullet", out);
  if (fs::exists(out / "comparison.json") && !options.force) {
    throw InputError(out.string() +
                     ": already holds a comparison; pass --force to overwrite "
                     "it or --out to choose another directory");
  }
  if (!options.quiet) PrintWarnings(scene);
  RecordingSink ideal_record, bullet_record;
  RunSummary summaries[2];
  const char* backends[2] = {"ideal", "bullet"};
  RecordingSink* records[2] = {&ideal_record, &bullet_record};
  for (int b = 0; b < 2; ++b) {
    const fs::path dir = out / backends[b];
    PrepareDirectory(dir, true);
    summaries[b] =
        RunInto(scene, plants[b].get(), dir, !options.quiet, options.stop_requested, records[b]);
    if (!options.quiet || summaries[b].status != RunStatus::kOk) {
      PrintResult(scene, summaries[b], dir);
    }
  }
  const Comparison comparison =
      CompareRuns(scene, ideal_record, bullet_record, summaries[0], summaries[1]);
  WriteFileAtomically(out / "comparison.csv", comparison.csv);
  WriteFileAtomically(out / "comparison.json",
                      ComparisonJson(comparison, summaries[0], summaries[1]));
  if (!options.quiet) {
    std::printf("%s: bullet against ideal, %ld samples\n", scene.name.c_str(), comparison.samples);
    std::printf("  %-12s %12s %12s %12s %14s %14s\n", "robot", "max dpos [m]", "rms dpos [m]",
                "final dpos", "ideal |e| end", "bullet |e| end");
    for (size_t i = 0; i < comparison.robots.size(); ++i) {
      const RobotDeviation& d = comparison.robots[i];
      std::printf("  %-12s %12.4g %12.4g %12.4g %14.4g %14.4g\n", d.name.c_str(), d.max_position,
                  d.rms_position, d.final_position, summaries[0].robots[i].final_error,
                  summaries[1].robots[i].final_error);
    }
    if (comparison.differences.empty()) {
      std::printf("No qualitative difference: the same outcome on both backends.\n");
    } else {
      std::printf("Where physics departs from the ideal model:\n");
      for (const std::string& sentence : comparison.differences) {
        std::printf("  - %s\n", sentence.c_str());
      }
    }
    std::printf("wrote %s/{ideal,bullet,comparison.csv,comparison.json}\n", out.c_str());
  }
  for (const RunSummary& summary : summaries) {
    if (summary.status != RunStatus::kOk) return ExitCodeOf(summary.status);
  }
  return kExitOk;
}

int RenderCommand(const RenderCommandOptions& options) {
  const fs::path dir = options.run_dir;
  const bool comparison =
      fs::exists(dir / "ideal" / "trajectory.csv") && fs::exists(dir / "bullet" / "trajectory.csv");
  const fs::path main_dir = comparison ? dir / "bullet" : dir;
  if (!fs::exists(main_dir / "trajectory.csv") || !fs::exists(main_dir / "scene.yaml")) {
    throw InputError(dir.string() +
                     ": not a run or comparison directory (needs scene.yaml and "
                     "trajectory.csv, as `formation run` writes them)");
  }
  const Scene scene = LoadSceneFile((main_dir / "scene.yaml").string());
  const std::vector<LoggedSample> samples =
      ReadTrajectoryCsv((main_dir / "trajectory.csv").string(), scene);
  std::vector<LoggedSample> ghosts;
  if (comparison) ghosts = ReadTrajectoryCsv((dir / "ideal" / "trajectory.csv").string(), scene);
  FramesOptions frames = options.frames;
  if (frames.directory.empty()) frames.directory = (dir / "frames").string();
  FrameRecorder recorder(scene, SequenceOptions(frames, !options.quiet),
                         comparison                             ? std::string("bullet")
                         : fs::exists(main_dir / "tracker.csv") ? std::string("bullet")
                                                                : std::string("ideal"));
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
    if (comparison && k < ghosts.size()) {
      const FrameState ghost = to_state(ghosts[k]);
      ok = recorder.RecordState(state, &ghost);
    } else {
      ok = recorder.RecordState(state, nullptr);
    }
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

int ValidateCommand(const std::string& scene_path) {
  const Scene scene = LoadSceneFile(scene_path);
  // Build what a run would build, so expression and graph errors surface here too.
  const FormationController controller(scene);
  const IdealPlant plant(scene);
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
        std::printf(" %s (follows %s, d = %g m, angle = %g rad)", robot.name.c_str(),
                    robot.follows.c_str(), robot.distance, robot.angle);
      }
    }
    std::printf("\n");
  }
  PrintWarnings(scene);
  // The physics backend needs more than the ideal one: robot models and room for the bodies.
  try {
    BulletPlant::CheckScene(scene);
    const long steps = PhysicsStepsPerControl(scene.time, scene.physics);
    std::printf(
        "  bullet backend: ready, physics at %g Hz (%ld steps per control period), "
        "disturbances %s\n",
        static_cast<double>(steps) / scene.time.dt, steps,
        scene.physics.disturbance == PhysicsDisturbance::kModel ? "in the lag model"
        : scene.physics.disturbance == PhysicsDisturbance::kForce
            ? "as a force and torque on the chassis"
            : "in the lag model and as a force and torque on the chassis");
    for (const std::string& warning : BulletStartWarnings(scene)) {
      std::fprintf(stderr, "warning: %s: under --backend bullet: %s\n", scene.source_path.c_str(),
                   warning.c_str());
    }
  } catch (const InputError& error) {
    std::fprintf(stderr, "warning: --backend bullet would refuse this scene: %s\n", error.what());
  }
  return kExitOk;
}

int PlotCommand(const std::string& run_dir) {
  const bool is_comparison = fs::exists(fs::path(run_dir) / "ideal" / "trajectory.csv") &&
                             fs::exists(fs::path(run_dir) / "bullet" / "trajectory.csv");
  if (!is_comparison && !fs::exists(fs::path(run_dir) / "trajectory.csv")) {
    throw InputError(run_dir +
                     ": not a run or comparison directory (no trajectory.csv); make "
                     "one with `formation run SCENE --out " +
                     run_dir + "`");
  }
  const fs::path python = "/usr/bin/python3";
  if (!fs::exists(python)) {
    throw InputError(
        "formation plot needs /usr/bin/python3 with matplotlib: "
        "apt-get install python3-matplotlib");
  }
  // The script sits next to the executable (copied there by the build), else in the sources.
  std::error_code ignored;
  fs::path script = fs::read_symlink("/proc/self/exe", ignored).parent_path() / "plot_run.py";
  if (!fs::exists(script)) script = kFormationPlotScript;
  if (!fs::exists(script)) throw InputError(script.string() + ": plot script not found");
  const std::string python_text = python.string(), script_text = script.string();
  char* argv[] = {const_cast<char*>(python_text.c_str()), const_cast<char*>(script_text.c_str()),
                  const_cast<char*>(run_dir.c_str()), nullptr};
  pid_t child = 0;
  if (posix_spawn(&child, argv[0], nullptr, nullptr, argv, environ) != 0) {
    throw InputError("cannot start " + python_text);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? kExitOk : kExitBadInput;
}

}  // namespace formation
