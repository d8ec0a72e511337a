#pragma once
// The `formation` command line's subcommands, as plain functions that main() calls. Each
// returns the process exit code; bad input is thrown as InputError for main() to report.

#include <atomic>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "formation/laws.h"

namespace formation {

/// Exit codes of the `formation` command.
enum ExitCode : int {
  kExitOk = 0,
  kExitBadInput = 1,     ///< a scene, option or file was wrong; nothing was run
  kExitUnstable = 3,     ///< the run went non-finite or diverged; the log so far is kept
  kExitWriteFailed = 4,  ///< an output could not be written
  kExitInterrupted = 130,
};

/// Which scene, and the time settings the command line overrides.
struct SceneOptions {
  std::string scene_path;
  std::optional<double> duration;    ///< overrides time.duration [s]
  std::optional<double> dt;          ///< overrides time.dt [s]
  std::optional<double> log_every;   ///< overrides time.log_every [s]
  std::vector<std::string> set;      ///< --set KEY=VALUE, applied in order
  std::vector<std::string> plugins;  ///< --plugin LIB.so, loaded before the scene is read
  std::vector<std::string> python_laws;    ///< --python-law NAME=FILE.py:CLASS, as given
  std::map<std::string, LawFactory> laws;  ///< their laws, from the Python front end
  std::vector<LawSchema> python_law_entries;  ///< and their catalog entries
  std::vector<std::string> model_path;  ///< package:// folders (Scene::model_path)
};

/// Frame image sequences (`--frames` of run, and `render`).
struct FramesOptions {
  std::string directory;          ///< "" = no frames (run) / RUN_DIR/frames (render)
  double fps = 30.0;              ///< frames per simulated second
  std::string size = "1280x720";  ///< WIDTHxHEIGHT [px]
  std::string camera = "top";     ///< top | chase | fixed
  bool small_png = false;         ///< default libpng compression instead of the fast one
  int encoder_threads = 0;        ///< PNG encoder threads; 0 = one less than the cores
  std::string video;              ///< "" or an .mp4 to assemble with ffmpeg
  std::string gl = "auto";        ///< auto | osmesa | egl
};

/// Options of `formation run`.
struct RunCommandOptions {
  FramesOptions frames;
  SceneOptions scene;
  std::string backend = "ideal";  ///< a registered backend's name (run/backends.h)
  std::string out_dir;            ///< "" = runs/<scene file stem>
  bool force = false;             ///< overwrite a directory that holds a run
  int threads = 0;                ///< for a large formation's per-robot work; 0 = the cores
  bool quiet = false;             ///< no progress bar, no result line
  bool report = false;            ///< also write DIR/report.html (`formation report`)
  const std::atomic<bool>* stop_requested = nullptr;
};

/// `formation run`: simulates a scene and writes trajectory.csv, summary.json and scene.yaml.
int RunCommand(const RunCommandOptions& options);

/// Options of `formation compare`.
struct CompareCommandOptions {
  SceneOptions scene;
  std::vector<std::string> backends = {"ideal", "bullet"};  ///< the first is the reference
  std::string out_dir;                                      ///< "" = runs/<scene file stem>_compare
  bool force = false;
  int threads = 0;  ///< as RunCommandOptions::threads
  bool quiet = false;
  bool report = false;  ///< also write DIR/report.html
  const std::atomic<bool>* stop_requested = nullptr;
};

/// `formation compare`: runs the scene on each backend into DIR/<backend>, writes each one's
/// comparison against the first (CompareScene) and prints a table per comparison and the
/// engines' verdict.
int CompareCommand(const CompareCommandOptions& options);

/// The backends of a comparison directory in its order: the reference (comparison.json's
/// "first"), the second, then each with a comparison_<backend>.json; empty when `dir` is not a
/// comparison whose runs all have a trajectory.csv.
std::vector<std::string> ComparisonBackends(const std::filesystem::path& dir);

/// Options of `formation render`.
struct RenderCommandOptions {
  std::string run_dir;  ///< a run or a comparison directory
  FramesOptions frames;
  std::vector<std::string> model_path;  ///< package:// folders (Scene::model_path)
  bool quiet = false;
  const std::atomic<bool>* stop_requested = nullptr;
};

/// `formation render`: frames of a run (or comparison: physics solid, ideal translucent) from
/// its directory, without running it again.
int RenderCommand(const RenderCommandOptions& options);

/// Options of `formation identify`.
struct IdentifyCommandOptions {
  std::string model;                ///< a model file (YAML or URDF)
  std::string backend = "bullet";
  double lambda_v = 0.0;            ///< the lags to drive it with, when given
  double lambda_theta = 0.0;
  bool lambda_v_given = false;      ///< neither given: a ladder of lags
  bool lambda_theta_given = false;
  std::string out_dir;              ///< "" = runs/identify_<model file stem>
  std::vector<std::string> model_path;  ///< package:// folders (Scene::model_path)
  bool force = false;
  bool quiet = false;
  const std::atomic<bool>* stop_requested = nullptr;
};

/// `formation identify`: fits the paper's lags and limits to a robot driven through steps.
int IdentifyCommand(const IdentifyCommandOptions& options);

/// `formation validate`: loads and checks a scene, prints what it holds and any warnings.
int ValidateCommand(const SceneOptions& options);

/// Options of `formation sweep`.
struct SweepCommandOptions {
  std::string sweep_path;
  std::string out_dir;  ///< "" = runs/<sweep file stem>
  int jobs = 0;         ///< 0 = one per core
  std::string shard;    ///< "I/N" or ""
  bool dry_run = false;
  bool force = false;
  bool quiet = false;
  std::vector<std::string> set;
  // --slurm: write and submit a job array instead of running here.
  bool slurm = false;
  int shards = 0;  ///< array tasks; 0 = min(cases, 16)
  std::string partition;
  std::string time_limit;            ///< Slurm --time, e.g. 01:00:00
  int array_parallelism = 0;         ///< at most this many tasks at once; 0 = no limit
  int cpus_per_task = 0;             ///< 0 = the --jobs value, else 1
  bool report = false;               ///< also write DIR/report.html once the tables are written
  std::vector<std::string> plugins;  ///< --plugin LIB.so, loaded before the sweep is read
  std::vector<std::string> python_laws;    ///< --python-law NAME=FILE.py:CLASS, as given
  std::map<std::string, LawFactory> laws;  ///< their laws (a copy per case), from Python
  std::vector<LawSchema> python_law_entries;  ///< and their catalog entries
  std::vector<std::string> model_path;  ///< package:// folders (Scene::model_path)
  const std::atomic<bool>* stop_requested = nullptr;
};

/// `formation sweep`: runs (or, with --slurm, submits) every case of a sweep file and writes
/// results.csv and points.csv.
int SweepCommand(const SweepCommandOptions& options);

/// `formation collect`: rebuilds a sweep's tables from the cases done so far.
int CollectCommand(const std::string& sweep_dir, const std::shared_ptr<const LawCatalog>& laws);

/// The request's laws: the built-in ones, each --plugin's (loaded) and the Python laws'
/// entries. Throws InputError naming the plug-in.
std::shared_ptr<const LawCatalog> RequestLaws(const std::vector<std::string>& plugins,
                                              const std::vector<LawSchema>& python_laws);

/// `formation plot`: draws the figures of a run directory (PNG) with matplotlib; `quiet`
/// leaves out the list of files written.
int PlotCommand(const std::string& run_dir, bool quiet = false);

/// Options of `formation report`.
struct ReportCommandOptions {
  std::string dir;          ///< a run, comparison or sweep directory
  std::string out;          ///< "" = DIR/report.html
  std::string gl = "auto";  ///< the GL context for the strip of frames
  std::vector<std::string> model_path;  ///< package:// folders (Scene::model_path)
  bool open = false;  ///< print the page's URL and open it in the desktop's browser
  double at = -1.0;   ///< with open: the replay's moment in the URL (#t=) [s]; < 0 for none
  bool quiet = false;
  const std::atomic<bool>* stop_requested = nullptr;  ///< set (by a signal) to stop early
};

/// `formation report`: one self-contained HTML page of a run, comparison or sweep directory.
/// Draws the figures it needs (when missing or older than the logs) and a strip of frames,
/// then lays the page out (src/plot/report.py).
int ReportCommand(const ReportCommandOptions& options);

/// For --report: after a command that ended with `exit_code`, writes DIR/report.html when
/// the command left results (ok or unstable); returns the exit code to end with.
/// `model_path`: the request's package:// folders, for the strip of frames.
int ReportAfter(const std::string& dir, int exit_code, const std::string& gl, bool quiet,
                const std::vector<std::string>& model_path);


}  // namespace formation
