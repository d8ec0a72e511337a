// The command line of the formation testbed: its options, and which command they run.

#include "app/command_line.h"

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <atomic>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "app/commands.h"
#include "common/error.h"
#include "common/number_format.h"
#include "formation/laws.h"
#include "formation_version.h"
#include "run/backends.h"
#include "run/run_scene.h"
#include "scene/law_schema.h"

namespace formation {
namespace {

std::atomic<bool> g_stop_requested{false};

// The first SIGINT/SIGTERM/SIGHUP (Ctrl-C, a job scheduler, a dropped SSH session) asks the
// step or frame loop to stop at its next check, so the run ends cleanly (summary written, logs
// flushed); a second one, for a user who does not want to wait for that, ends the process at
// once like the default action would.
void RequestStop(int signal) {
  if (g_stop_requested.exchange(true)) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}

// Catches `signal` unless the process started with it ignored: nohup ignores SIGHUP, a
// script's `trap '' INT` and a shell's background jobs ignore SIGINT, and those runs are
// meant to go on.
void StopOn(int signal) {
  struct sigaction inherited {};
  if (sigaction(signal, nullptr, &inherited) == 0 && inherited.sa_handler == SIG_IGN) return;
  std::signal(signal, RequestStop);
}

// A directory option given as '': refused instead of falling back to the default.
const CLI::Validator kNotEmpty(
    [](const std::string& value) {
      return value.empty() ? std::string(
                                 "an empty path; give a directory (or leave the option "
                                 "out for the default)")
                           : std::string();
    },
    "PATH");

std::string BackendHelp() {
  std::string help = "Plant backend:";
  for (const Backend& backend : Backends()) {
    std::string keys;
    for (const BackendKey& key : backend.keys) {
      keys += std::string(keys.empty() ? "; physics keys " : ", ") + key.name + " (" +
              (key.choices.empty()
                   ? FormatNumber(key.default_value)
                   : key.choices.at(static_cast<size_t>(key.default_value))) +
              ")";
    }
    help += " " + backend.name + " (" + backend.description + keys + ")";
  }
  return help;
}

// The laws a scene may name in controller.law, for the footers of the commands that run scenes.
std::string LawHelp() {
  std::string help = "Laws (controller.law; docs/laws.md):";
  for (const auto& law : BuiltInLaws()->laws()) {
    help += "\n  " + law->name + ": " + law->description;
    std::string keys;
    for (const LawKey& key : law->keys) {
      const std::string value =
          key.choices.empty()
              ? FormatNumber(key.default_value) + (key.unit.empty() ? "" : " " + key.unit)
              : LawKeyBounds(key) + ", default " + LawKeyText(key, key.default_value);
      keys += (keys.empty() ? "" : ", ") + key.name + " (" + value + ")";
    }
    if (!keys.empty()) help += "; keys " + keys;
  }
  return help +
         "\n  ... and laws loaded with --plugin LIB.so (the SDK: formation/law_api.h) or "
         "--python-law NAME=FILE.py:CLASS";
}

// --python-law given to the command line itself: the same command line again, in Python with
// the formation package (python/formation/_cli.py), which imports the laws and comes back to
// CommandLine with them. Returns only when Python cannot be started.
int RunUnderPython(int argc, char** argv) {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  // The build tree's package sits beside the executable; an installed one is on sys.path.
  if (!error && std::filesystem::is_directory(self.parent_path() / "python" / "formation")) {
    const std::string package = (self.parent_path() / "python").string();
    const char* path = std::getenv("PYTHONPATH");
    const std::string joined = path && *path ? package + ":" + path : package;
    setenv("PYTHONPATH", joined.c_str(), 1);
  }
  if (!error) setenv("FORMATION_EXECUTABLE", self.c_str(), 1);
  std::vector<char*> arguments = {const_cast<char*>(FORMATION_PYTHON), const_cast<char*>("-c"),
                                  const_cast<char*>("import sys, formation._cli as cli; "
                                                    "sys.exit(cli.main(sys.argv[1:]))")};
  for (int i = 1; i < argc; ++i) arguments.push_back(argv[i]);
  arguments.push_back(nullptr);
  // The interpreter the package was built for (a python3 of a venv earlier on PATH could not
  // import its NumPy).
  execvp(FORMATION_PYTHON, arguments.data());
  std::fprintf(stderr,
               "formation: error: --python-law runs the command in Python 3 with the formation "
               "package, and %s could not be started: %s\n",
               FORMATION_PYTHON, std::strerror(errno));
  return kExitBadInput;
}

std::vector<std::string> BackendNameList() {
  std::vector<std::string> names;
  for (const Backend& backend : Backends()) names.push_back(backend.name);
  return names;
}

// `formation collect`'s options.
struct CollectOptions {
  std::string dir;
  std::vector<std::string> plugins;
  std::vector<std::string> python_laws;
};

// The options every command that reads scenes has for the laws they may name.
void AddPluginOption(CLI::App* command, std::vector<std::string>* plugins) {
  command
      ->add_option("--plugin", *plugins,
                   "Load a formation law from a shared library built with the law SDK "
                   "(formation/law_api.h, FORMATION_REGISTER_LAW; repeatable); scenes then "
                   "name it in controller.law")
      ->allow_extra_args(false);
}

void AddPythonLawOption(CLI::App* command, std::vector<std::string>* laws) {
  command
      ->add_option("--python-law", *laws,
                   "A formation law written in Python, NAME=FILE.py:CLASS (repeatable): the "
                   "class is made once per run, as formation.run(..., laws={NAME: CLASS()}), "
                   "and scenes name it in controller.law. Needs python3 with the formation "
                   "package, only when given")
      ->allow_extra_args(false);
}

// A scene file and what the command line changes in it.
void AddSceneOptions(CLI::App* command, SceneOptions* scene) {
  command
      ->add_option("scene", scene->scene_path, "Scene file (YAML), e.g. scenes/paper_square.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--duration", scene->duration, "Override time.duration [s]");
  command->add_option("--dt", scene->dt, "Override time.dt, the control period [s]");
  command->add_option("--log-every", scene->log_every, "Override time.log_every [s]");
  command
      ->add_option("--set", scene->set,
                   "Override a scene key, KEY=VALUE (repeatable, applied in order): a dotted "
                   "key path with list indices or [*] for every entry, the value as YAML, "
                   "e.g. --set controller.k=6 --set 'followers[*].start.v=0' --set "
                   "'disturbance.v=2*sin(t)'")
      ->allow_extra_args(false)
      ->take_all();
  AddPluginOption(command, &scene->plugins);
  AddPythonLawOption(command, &scene->python_laws);
  command->footer(LawHelp());
}

// The threads of one run (run, compare).
void AddThreadsOption(CLI::App* command, int* threads) {
  command
      ->add_option("--threads", *threads,
                   "Threads for a large formation's robots (0 = one per core): the ideal "
                   "backend's law and plant, Bullet's worlds (one per 8 robots); the results "
                   "are the same bytes for any count")
      ->check(CLI::Range(0, kMaxThreads))
      ->capture_default_str();
}

// Frame image sequences: run --frames and render.
void AddFrameOptions(CLI::App* command, FramesOptions* frames) {
  command->add_option("--fps", frames->fps, "Frames per simulated second")->capture_default_str();
  command->add_option("--size", frames->size, "Frame size WIDTHxHEIGHT")->capture_default_str();
  command
      ->add_option("--camera", frames->camera,
                   "top (orthographic, whole formation), chase (behind the leader) or "
                   "fixed (the scene's render.camera)")
      ->capture_default_str();
  command->add_flag("--small-png", frames->small_png,
                    "Default PNG compression (smaller files, ~5x slower to write)");
  command
      ->add_option("--encoder-threads", frames->encoder_threads,
                   "PNG encoder threads (0 = one less than the cores); frames do not "
                   "depend on it")
      ->check(CLI::Range(0, 64));
  command
      ->add_option("--gl", frames->gl,
                   "OpenGL context: auto (OSMesa when installed, else EGL), osmesa, or egl "
                   "(Mesa's surfaceless platform; no display or GPU needed)")
      ->capture_default_str();
  command->add_option("--video", frames->video,
                      "Also assemble the frames into this .mp4 with ffmpeg (if installed)");
}

CLI::App* AddRunCommand(CLI::App* app, RunCommandOptions* options) {
  CLI::App* command = app->add_subcommand(
      "run",
      "Simulate a scene; writes trajectory.csv, summary.json and scene.yaml (resolved) "
      "into the run directory.");
  AddSceneOptions(command, &options->scene);
  command->add_option("--backend", options->backend, BackendHelp())
      ->capture_default_str()
      ->check(CLI::IsMember(BackendNameList()));
  command->add_option("--out", options->out_dir, "Run directory (default: runs/<scene file stem>)")
      ->check(kNotEmpty);
  command->add_flag("--force", options->force,
                    "Replace the run (or the unfinished run of a killed process) the directory "
                    "holds: exactly the files formation wrote there; any other file is refused");
  AddThreadsOption(command, &options->threads);
  command->add_flag("--report", options->report,
                    "Also write DIR/report.html at the end (as `formation report DIR`)");
  command->add_flag("-q,--quiet", options->quiet, "No progress bar, warnings or result line");
  command
      ->add_option("--frames", options->frames.directory,
                   "Render frame images (frame_00000.png, ...) into this directory while "
                   "the run goes")
      ->check(kNotEmpty);
  AddFrameOptions(command, &options->frames);
  return command;
}

CLI::App* AddCompareCommand(CLI::App* app, CompareCommandOptions* options) {
  CLI::App* command = app->add_subcommand(
      "compare",
      "Run a scene on two or more backends (by default ideal and bullet) and compare each with "
      "the first: writes DIR/<backend> for each, comparison.csv and comparison.json (the "
      "second against the first), comparison_<backend>.{csv,json} for any further one, prints "
      "a table and, in plain sentences, each way physics departs in kind from the first run "
      "(reversing, mirrored slots, settling, collisions, faults, saturation, direction "
      "chatter). With two physics engines or more (--backends ideal,bullet,ode) it also says "
      "which departures every engine shows (physics) and which only some do (the engine), "
      "and writes engines.json.");
  AddSceneOptions(command, &options->scene);
  command
      ->add_option("--backends", options->backends,
                   "Backends to run, comma-separated, the first the reference (" +
                       BackendNames() + ")")
      ->delimiter(',')
      ->capture_default_str();
  command
      ->add_option("--out", options->out_dir,
                   "Comparison directory (default: runs/<scene file stem>_compare)")
      ->check(kNotEmpty);
  command->add_flag("--force", options->force,
                        "Replace the comparison the directory holds (only the files formation "
                        "wrote there)");
  AddThreadsOption(command, &options->threads);
  command->add_flag("--report", options->report,
                        "Also write DIR/report.html at the end (as `formation report DIR`)");
  command->add_flag("-q,--quiet", options->quiet, "No progress bars or table");
  return command;
}

CLI::App* AddRenderCommand(CLI::App* app, RenderCommandOptions* options) {
  CLI::App* command = app->add_subcommand(
      "render",
      "Render the frames of a run (or of a comparison: its second backend solid, the reference "
      "faint, any further backend half translucent, the second of them darker, as the legend "
      "says) from its directory, without running it again.");
  command->add_option("run_dir", options->run_dir, "Run or comparison directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  command
      ->add_option("--out", options->frames.directory, "Frames directory (default: RUN_DIR/frames)")
      ->check(kNotEmpty);
  AddFrameOptions(command, &options->frames);
  command->add_flag("-q,--quiet", options->quiet, "No progress or result line");
  return command;
}

CLI::App* AddReportCommand(CLI::App* app, ReportCommandOptions* options) {
  CLI::App* command = app->add_subcommand(
      "report",
      "Write one self-contained HTML page (images embedded, nothing fetched) of a run, a "
      "comparison or a sweep directory: an interactive 3-D replay (three.js), results, tables, "
      "figures and a strip of frames. Draws the figures it needs with matplotlib.");
  command->add_option("dir", options->dir, "Run, comparison or sweep directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  command->add_option("--out", options->out, "The page (default: DIR/report.html)")
      ->check(kNotEmpty);
  command->add_option("--gl", options->gl, "OpenGL context for the frames: auto, osmesa or egl")
      ->capture_default_str();
  CLI::Option* open =
      command->add_flag("--open", options->open,
                        "Print the page's file:// URL and open it in the desktop's browser "
                        "(xdg-open) when there is one");
  command->add_option("--at", options->at,
                      "With --open: the moment to open the replay at [s] (the URL's #t=)")
      ->check(CLI::NonNegativeNumber)
      ->needs(open);
  command->add_flag("-q,--quiet", options->quiet, "No result line");
  return command;
}

CLI::App* AddValidateCommand(CLI::App* app, SceneOptions* options) {
  CLI::App* command = app->add_subcommand("validate",
                         "Check a scene file and print the formation it describes and the robot "
                         "models it uses (or a .urdf alone: the robot it describes).");
  AddSceneOptions(command, options);
  return command;
}

CLI::App* AddSweepCommand(CLI::App* app, SweepCommandOptions* options) {
  CLI::App* command = app->add_subcommand(
      "sweep",
      "Run every case of a sweep file (a grid of scene keys and variables, random draws per "
      "grid point, on one backend or more, each compared with the first) on all cores, or "
      "submit it to Slurm; writes DIR/cases/, results.csv (one row per case and backend, and "
      "per comparison) and points.csv (per grid "
      "point: success fraction and statistics). Stopped sweeps resume where they stopped.");
  command
      ->add_option("sweep", options->sweep_path,
                   "Sweep file (YAML), e.g. sweeps/disturbance_robustness.yaml")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out", options->out_dir, "Sweep directory (default: runs/<sweep file stem>)")
      ->check(kNotEmpty);
  command->add_option("--jobs,-j", options->jobs, "Cases at once (default: one per core)")
      ->check(CLI::Range(1, kMaxSweepJobs));
  command->add_option("--shard", options->shard,
                        "Run only shard I of N (cases c with c % N == I - 1), e.g. 2/8");
  command->add_flag("--dry-run", options->dry_run,
                      "Print the number of cases and the first resolved ones (with --slurm: "
                      "write the batch scripts without submitting)");
  command->add_flag("--force", options->force, "Replace a different sweep already in the directory");
  command->add_flag("--report", options->report,
                      "Also write DIR/report.html at the end (as `formation report DIR`)");
  command->add_flag("-q,--quiet", options->quiet, "No progress line or result line");
  command
      ->add_option("--set", options->set,
                   "Override a scene key for every case, KEY=VALUE (repeatable; after the "
                   "sweep file's set)")
      ->allow_extra_args(false)
      ->take_all();
  AddPluginOption(command, &options->plugins);
  AddPythonLawOption(command, &options->python_laws);
  command->add_flag("--slurm", options->slurm,
                      "Write DIR/slurm/sweep.sbatch (a job array, one shard per task) and "
                      "collect.sbatch (after the array) and submit both with sbatch");
  command->add_option("--shards", options->shards, "--slurm: array tasks (default: min(cases, 16))")
      ->check(CLI::Range(1, 100000));
  command->add_option("--partition", options->partition, "--slurm: the partition to submit to");
  command->add_option("--time", options->time_limit, "--slurm: time limit per task, e.g. 01:00:00");
  command
      ->add_option("--array-parallelism", options->array_parallelism,
                   "--slurm: at most this many tasks at once")
      ->check(CLI::Range(1, 100000));
  command
      ->add_option("--cpus-per-task", options->cpus_per_task,
                   "--slurm: CPUs (and jobs) per task (default: --jobs, else 1)")
      ->check(CLI::Range(1, kMaxSweepJobs));
  return command;
}

CLI::App* AddCollectCommand(CLI::App* app, CollectOptions* options) {
  CLI::App* command = app->add_subcommand(
      "collect",
      "Rebuild a sweep's results.csv, points.csv and timings.csv from the cases done so far "
      "(says how many are missing).");
  command->add_option("sweep_dir", options->dir, "Sweep directory written by `formation sweep`")
      ->required()
      ->check(CLI::ExistingDirectory);
  AddPluginOption(command, &options->plugins);
  AddPythonLawOption(command, &options->python_laws);
  return command;
}

CLI::App* AddIdentifyCommand(CLI::App* app, IdentifyCommandOptions* options) {
  CLI::App* command = app->add_subcommand(
      "identify",
      "Drive one robot alone through speed and heading steps on a backend and fit the paper's "
      "first-order lags (lambda_v, lambda_theta) and limits to what its body does; prints a "
      "robot:/controller: block for a scene and writes identify.{json,csv}, identified.yaml "
      "and identify.png.");
  command->add_option("model", options->model, "Robot model: a model file or a URDF")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--backend", options->backend, "The backend (" + BackendNames() + ")")
      ->capture_default_str();
  command
      ->add_option("--lambda-v", options->lambda_v,
                   "Drive it with this speed lag [1/s] (the ideal backend: the robot's own); "
                   "without it, lags climb from 1/s until the robot no longer follows");
  command->add_option("--lambda-theta", options->lambda_theta, "The heading lag, likewise");
  command->add_option("--out", options->out_dir,
                           "Output directory (default: runs/identify_<model file stem>)");
  command->add_flag("--force", options->force, "Replace an identification already in --out");
  command->add_flag("-q,--quiet", options->quiet, "No progress lines");
  return command;
}

CLI::App* AddPlotCommand(CLI::App* app, std::string* run_dir) {
  CLI::App* command = app->add_subcommand(
      "plot",
      "Draw a run's figures (trajectories, formation distances and angles, speed and "
      "heading commands, errors) as PNG files in the run directory; of a sweep directory, each "
      "metric against each grid key and the success heat map.");
  command->add_option("run_dir", *run_dir, "Run, comparison or sweep directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  return command;
}

// The folders a URDF's package://NAME/ meshes are looked for in: FORMATION_MODEL_PATH's, then
// --model-path's, which the processes a sweep starts (its Slurm tasks) inherit.
std::vector<std::string> ModelSearchPath(const std::vector<std::string>& model_path) {
  std::vector<std::string> search;
  if (const char* from_environment = std::getenv("FORMATION_MODEL_PATH")) {
    std::string folders = from_environment;
    for (size_t start = 0; start <= folders.size();) {
      const size_t colon = std::min(folders.find(':', start), folders.size());
      if (colon > start) search.push_back(folders.substr(start, colon - start));
      start = colon + 1;
    }
  }
  search.insert(search.end(), model_path.begin(), model_path.end());
  if (!model_path.empty()) {  // and for the processes a sweep starts (its Slurm tasks)
    std::string joined;
    for (const std::string& folder : search) joined += (joined.empty() ? "" : ":") + folder;
    setenv("FORMATION_MODEL_PATH", joined.c_str(), 1);
  }
  return search;
}


// Every command's options, and the subcommand that parses them.
struct Subcommands {
  RunCommandOptions run;
  CompareCommandOptions compare;
  RenderCommandOptions render;
  ReportCommandOptions report;
  SceneOptions validate;
  SweepCommandOptions sweep;
  CollectOptions collect;
  IdentifyCommandOptions identify;
  std::string plot_dir;
  CLI::App *run_app, *compare_app, *render_app, *report_app, *validate_app, *sweep_app,
      *collect_app, *identify_app, *plot_app;

  explicit Subcommands(CLI::App* app)
      : run_app(AddRunCommand(app, &run)),
        compare_app(AddCompareCommand(app, &compare)),
        render_app(AddRenderCommand(app, &render)),
        report_app(AddReportCommand(app, &report)),
        validate_app(AddValidateCommand(app, &validate)),
        sweep_app(AddSweepCommand(app, &sweep)),
        collect_app(AddCollectCommand(app, &collect)),
        identify_app(AddIdentifyCommand(app, &identify)),
        plot_app(AddPlotCommand(app, &plot_dir)) {}

  bool python_laws_given() const {
    return !run.scene.python_laws.empty() || !compare.scene.python_laws.empty() ||
           !validate.python_laws.empty() || !sweep.python_laws.empty() ||
           !collect.python_laws.empty();
  }

  // The Python front end's laws for the commands that take them.
  void UsePythonLaws(const CommandLineLaws& python) {
    run.scene.laws = compare.scene.laws = validate.laws = python.laws;
    run.scene.python_law_entries = compare.scene.python_law_entries =
        validate.python_law_entries = python.entries;
    sweep.laws = python.per_run;
    sweep.python_law_entries = python.entries;
  }

  // The request's package:// folders, for every command that reads robot models.
  void UseModelPath(const std::vector<std::string>& search) {
    run.scene.model_path = compare.scene.model_path = validate.model_path = search;
    render.model_path = report.model_path = sweep.model_path = identify.model_path = search;
  }

  // Commands that write results stop cleanly at their next check; validate and plot write
  // nothing of their own, so a signal ends them at once (the default action).
  void StopOnSignals() {
    if (*run_app || *compare_app || *render_app || *sweep_app || *report_app || *identify_app) {
      for (const int signal : {SIGINT, SIGTERM, SIGHUP}) StopOn(signal);
    }
    run.stop_requested = compare.stop_requested = render.stop_requested =
        report.stop_requested = sweep.stop_requested = identify.stop_requested =
            &g_stop_requested;
  }

  // The chosen command, its errors as messages and exit codes.
  int Run(const CommandLineLaws* python) {
    // A given lag is checked by identify itself, with the bounds of a scene's lags.
    identify.lambda_v_given = identify_app->count("--lambda-v") > 0;
    identify.lambda_theta_given = identify_app->count("--lambda-theta") > 0;
    try {
      if (*run_app) return RunCommand(run);
      if (*compare_app) return CompareCommand(compare);
      if (*render_app) return RenderCommand(render);
      if (*validate_app) return ValidateCommand(validate);
      if (*sweep_app) return SweepCommand(sweep);
      if (*collect_app) {
        return CollectCommand(collect.dir,
                              RequestLaws(collect.plugins, python ? python->entries
                                                                  : std::vector<LawSchema>()));
      }
      if (*plot_app) return PlotCommand(plot_dir);
      if (*report_app) return ReportCommand(report);
      if (*identify_app) return IdentifyCommand(identify);
    } catch (const InputError& error) {
      std::fprintf(stderr, "formation: error: %s\n", error.what());
      return kExitBadInput;
    } catch (const OutputError& error) {
      std::fprintf(stderr, "formation: error: %s\n", error.what());
      return kExitWriteFailed;
    } catch (const std::exception& error) {
      std::fprintf(stderr, "formation: error: %s\n", error.what());
      return kExitBadInput;
    }
    return kExitBadInput;
  }
};

// The rigid-body engines' names, for the program's description.
std::string EngineNames() {
  std::string names;
  for (const Backend& backend : Backends()) {
    if (backend.physics_engine) names += (names.empty() ? "" : ", ") + backend.name;
  }
  return names;
}

}  // namespace

int CommandLine(int argc, char** argv, const CommandLineLaws* python) {
  CLI::App app{
      "formation: leader-follower formation control testbed (sliding-mode law of "
      "\"Robust Distance-Angle Leader-Follower Formation Control of Non-Holonomic "
      "Mobile Robots\") on the paper's ideal model and on rigid-body physics (" +
      EngineNames() + ")."};
  app.set_version_flag("--version", kFormationVersion);
  app.require_subcommand(1);
  // URDF meshes named package://NAME/...: folders holding NAME/, given anywhere on the line.
  std::vector<std::string> model_path;
  app.add_option("--model-path", model_path,
                 "Folders searched for a URDF's package://NAME/ meshes (each holds NAME/; "
                 "repeatable, or colon-separated), after FORMATION_MODEL_PATH")
      ->delimiter(':')
      ->allow_extra_args(false);
  app.fallthrough();
  app.footer(
      "Exit codes: 0 ok, 1 bad input, 3 unstable run, 4 output not written, "
      "130 interrupted.\nExamples:\n  formation run scenes/paper_square.yaml && "
      "formation plot runs/paper_square\n  formation compare "
      "scenes/paper_square_limited.yaml --report   # then open its report.html\n"
      "  formation render runs/paper_square --camera chase");
  Subcommands commands(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // CLI11 prints the message (or --help); its own exit codes (105, ...) are not ours.
    return app.exit(error) == 0 ? kExitOk : kExitBadInput;
  }
  if (commands.python_laws_given() && python == nullptr) return RunUnderPython(argc, argv);
  if (python != nullptr) commands.UsePythonLaws(*python);
  commands.StopOnSignals();
  // Under `ulimit -f` a log that reaches the limit then fails with EFBIG, reported like a full
  // disk, instead of the process being killed with a core dump.
  std::signal(SIGXFSZ, SIG_IGN);
  commands.UseModelPath(ModelSearchPath(model_path));
  return commands.Run(python);
}

}  // namespace formation
