// `formation report`: makes what the page shows (figures, a strip of frames), then has
// src/plot/report.py lay it out as one self-contained HTML file.

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/commands.h"
#include "app/logged_runs.h"
#include "app/processes.h"
#include "common/error.h"
#include "common/number_format.h"
#include "common/output_file.h"
#include "formation_version.h"
#include "model/model_cache.h"
#include "render/replay_scene.h"
#include "run/run_directory.h"
#include "scene/scene_loader.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

constexpr int kStripFrames = 6;           // at t = 0, T/5, ..., T
constexpr char kStripSize[] = "960x540";  // shown at half size, sharp on high-DPI screens

// True when `output` is missing or older than `input` (as make decides).
bool Stale(const fs::path& output, const fs::path& input) {
  std::error_code error;
  const auto made = fs::last_write_time(output, error);
  if (error) return true;
  const auto source = fs::last_write_time(input, error);
  return !error && made < source;
}

// Draws a run or comparison directory's figures unless they are newer than its log.
void PlotIfStale(const fs::path& dir, const fs::path& figure, const fs::path& log) {
  if (!Stale(figure, log)) return;
  if (PlotCommand(dir.string(), /*quiet=*/true) != kExitOk) {
    throw InputError(dir.string() + ": the figures could not be drawn (see above)");
  }
}

// Renders kStripFrames evenly spaced frames of a run or comparison into `strip`.
// Returns kExitOk or kExitInterrupted.
int RenderStrip(const fs::path& dir, const fs::path& main_dir, const fs::path& strip,
                const ReportCommandOptions& options) {
  const Scene scene = LoadRunSceneFile((main_dir / "scene.yaml").string());
  RenderCommandOptions render;
  render.model_path = options.model_path;
  render.run_dir = dir.string();
  render.frames.directory = strip.string();
  // Frame j is the first sample at or after j / fps: a hair above (n − 1) / T puts the
  // last frame on the last sample, t = T.
  render.frames.fps = std::min(1000.0, (kStripFrames - 1) / scene.time.duration * (1.0 + 1e-12));
  render.frames.size = kStripSize;
  render.frames.gl = options.gl;
  render.quiet = true;
  render.stop_requested = options.stop_requested;
  const int status = RenderCommand(render);
  if (status == kExitInterrupted) return status;
  if (status != kExitOk) {
    throw InputError(dir.string() + ": the strip of frames could not be rendered");
  }
  return kExitOk;
}

// What the page's 3-D replay draws (render/replay_scene.h), written to `path`.
void WriteReplay(const fs::path& dir, const ReportCommandOptions& options, const fs::path& path) {
  const LoggedRuns logged = ReadLoggedRuns(dir, options.model_path);
  std::vector<ReplayRun> runs;
  for (const LoggedRun& run : logged.runs) {
    ReplayRun replay{run.backend, run.label, run.opacity, run.lightness, {}};
    replay.samples.reserve(run.samples.size());
    for (const LoggedSample& sample : run.samples) replay.samples.push_back(ToFrameState(sample));
    runs.push_back(std::move(replay));
  }
  const std::string json = ReplayJson(logged.scene, SceneRobotModels(logged.scene), runs);
  const std::string error = WriteFileAtomically(path.string(), json);
  if (!error.empty()) throw InputError(error);
}

// The page as a file:// URL, every byte but the unreserved ones and '/' percent-encoded.
std::string FileUrl(const fs::path& page, double at) {
  std::string url = "file://";
  for (const unsigned char c : fs::absolute(page).lexically_normal().string()) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      url += static_cast<char>(c);
    } else {
      char escaped[4];
      std::snprintf(escaped, sizeof(escaped), "%%%02X", c);
      url += escaped;
    }
  }
  if (at >= 0.0) url += "#t=" + FormatNumber(at);
  return url;
}

// Prints the page's URL; opens it with xdg-open where there is a desktop to show it on.
void OpenPage(const fs::path& page, double at) {
  const std::string url = FileUrl(page, at);
  std::printf("%s\n", url.c_str());
  std::fflush(stdout);
  const auto set = [](const char* name) {
    const char* value = std::getenv(name);
    return value && *value;
  };
  const bool desktop = set("DISPLAY") || set("WAYLAND_DISPLAY");
  const std::string opener = FindProgram("xdg-open");
  if (!desktop || opener.empty()) {
    std::fprintf(stderr, "formation: report --open: %s; open the URL above in a browser\n",
                 !desktop ? "no desktop here (neither DISPLAY nor WAYLAND_DISPLAY is set)"
                          : "xdg-open is not installed (apt-get install xdg-utils)");
    return;
  }
  if (Spawn({opener, url}, /*quiet=*/true) != 0) {
    std::fprintf(stderr, "formation: report --open: xdg-open could not open the page; open the "
                         "URL above in a browser\n");
  }
}

bool Stopped(const std::atomic<bool>* stop_requested) {
  return stop_requested && stop_requested->load();
}

// A fresh temporary directory, removed when this goes out of scope.
class TemporaryDirectory {
 public:
  TemporaryDirectory() {
    std::string pattern = (fs::temp_directory_path() / "formation_report_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw InputError("cannot create a temporary directory");
    path_ = pattern;
  }
  ~TemporaryDirectory() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

int ReportCommand(const ReportCommandOptions& options) {
  const fs::path dir = options.dir;
  const fs::path out = options.out.empty() ? dir / "report.html" : fs::path(options.out);
  const DirectoryLock claim = ClaimToAddTo(dir.string());
  const bool comparison = fs::exists(dir / "comparison.json");
  const bool sweep = !comparison && fs::exists(dir / "sweep.yaml");
  const bool run = !comparison && !sweep && fs::exists(dir / "summary.json");
  if (!comparison && !sweep && !run) {
    throw InputError(dir.string() +
                     ": not a run, comparison or sweep directory (no summary.json, "
                     "comparison.json or sweep.yaml)");
  }
  if (sweep && !fs::exists(dir / "results.csv")) {
    throw InputError(dir.string() + ": the sweep has no results.csv yet; `formation collect " +
                     dir.string() + "` makes one from the cases done so far");
  }
  const auto interrupted = [&out] {
    std::fprintf(stderr, "formation: interrupted; %s was not written\n", out.c_str());
    return kExitInterrupted;
  };
  // A damaged log or summary is refused before any figure is drawn from it.
  if (!sweep && RunPythonScript("report.py", kFormationReportScript, {"--check", dir.string()}) ==
                    kExitBadInput) {
    return kExitBadInput;
  }
  TemporaryDirectory strip;
  std::vector<std::string> arguments = {dir.string(), out.string()};
  try {
    if (sweep) {
      // plot_sweep.py draws one figure per metric and key (and a map for two keys): all are
      // redrawn when any is older than the results.
      fs::path oldest = dir / "sweep_success_fraction.png";  // a name it never writes: missing
      std::error_code error;
      for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("sweep_", 0) != 0 || entry.path().extension() != ".png") continue;
        if (!fs::exists(oldest) ||
            entry.last_write_time(error) < fs::last_write_time(oldest, error)) {
          oldest = entry.path();
        }
      }
      PlotIfStale(dir, oldest, dir / "results.csv");
    } else {
      // A comparison's second backend is its main run (drawn solid).
      const std::vector<std::string> backends =
          comparison ? ComparisonBackends(dir) : std::vector<std::string>();
      const fs::path main_dir = backends.empty() ? dir : dir / backends[1];
      if (fs::exists(main_dir / "trajectory.csv")) {  // not when only summaries were written
        PlotIfStale(dir, dir / "trajectories.png", main_dir / "trajectory.csv");
        if (comparison) {
          for (const std::string& backend : backends) {
            PlotIfStale(dir / backend, dir / backend / "trajectories.png",
                        dir / backend / "trajectory.csv");
          }
        }
        if (RenderStrip(dir, main_dir, strip.path() / "frames", options) == kExitInterrupted) {
          return interrupted();
        }
        arguments.insert(arguments.end(), {"--strip", (strip.path() / "frames").string()});
        WriteReplay(dir, options, strip.path() / "replay.json");
        arguments.insert(arguments.end(), {"--replay", (strip.path() / "replay.json").string()});
      }
    }
  } catch (const InputError&) {
    // A plot script stopped by the same Ctrl-C fails; say what happened instead.
    if (!Stopped(options.stop_requested)) throw;
    return interrupted();
  }
  // A page that report.py finished is whole (written to a temporary name and renamed).
  const int status = RunPythonScript("report.py", kFormationReportScript, arguments);
  if (status != 0) {
    if (Stopped(options.stop_requested)) return interrupted();
    // A damaged file of the directory: report.py said which, and where.
    if (status == kExitBadInput) return kExitBadInput;
    std::fprintf(stderr, "formation: %s could not be written\n", out.c_str());
    return kExitWriteFailed;
  }
  if (!options.quiet) std::fprintf(stderr, "wrote %s\n", out.c_str());
  if (options.open) OpenPage(out, options.at);
  return kExitOk;
}

int ReportAfter(const std::string& dir, int exit_code, const std::string& gl, bool quiet,
                const std::vector<std::string>& model_path) {
  if (exit_code != kExitOk && exit_code != kExitUnstable) return exit_code;
  ReportCommandOptions report;
  report.model_path = model_path;
  report.dir = dir;
  report.gl = gl;
  report.quiet = quiet;
  try {
    const int written = ReportCommand(report);
    return exit_code == kExitOk ? written : exit_code;
  } catch (const InputError& error) {
    std::fprintf(stderr, "formation: report: %s\n", error.what());
    return exit_code == kExitOk ? kExitWriteFailed : exit_code;
  }
}

}  // namespace formation
