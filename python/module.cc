// formation._core: the run API (src/run/run_scene.h) and the sweep runner for Python, over the
// same libraries as the command line. Scenes are parsed here from YAML text with --set style
// overrides; runs release the GIL and stop on Ctrl-C; logged columns go to NumPy without a copy.
// The Pythonic layer is formation/__init__.py.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "app/command_line.h"
#include "arrays.h"
#include "common/error.h"
#include "common/number_format.h"
#include "formation/formation_controller.h"
#include "formation/laws.h"
#include "model/model_cache.h"
#include "python_law.h"
#include "render/frame_scene.h"
#include "render/gl_rasterizer.h"
#include "run/identify.h"
#include "run/run_scene.h"
#include "scene/law_schema.h"
#include "scene/overrides.h"
#include "scene/scene_loader.h"
#include "sim/comparison.h"
#include "sim/run_summary.h"
#include "sim/trajectory_csv.h"
#include "sweep/sweep_file.h"
#include "sweep/sweep_runner.h"

namespace formation {
namespace {

std::vector<SceneOverride> Overrides(const std::vector<std::string>& settings) {
  std::vector<SceneOverride> overrides;
  // The origin stays "--set KEY=VALUE": messages are the command line's for the same change.
  for (const std::string& setting : settings) overrides.push_back(ParseSetOption(setting));
  return overrides;
}

py::dict Columns(TrajectoryColumns&& columns) {
  py::dict out;
  out["t"] = ToNumpy(std::move(columns.t));
  out["robot"] = ToNumpy(std::move(columns.robot));
  const std::pair<const char*, std::vector<double>*> fields[] = {{"x", &columns.x},
                                                                 {"y", &columns.y},
                                                                 {"v", &columns.v},
                                                                 {"theta", &columns.theta},
                                                                 {"v_cmd", &columns.v_cmd},
                                                                 {"theta_cmd", &columns.theta_cmd},
                                                                 {"x_ref", &columns.x_ref},
                                                                 {"y_ref", &columns.y_ref},
                                                                 {"e_x", &columns.e_x},
                                                                 {"e_y", &columns.e_y},
                                                                 {"distance", &columns.distance},
                                                                 {"angle", &columns.angle}};
  for (const auto& [name, values] : fields) out[name] = ToNumpy(std::move(*values));
  return out;
}

py::dict LogDict(LogTable&& table) {
  py::dict out;
  out["t"] = ToNumpy(std::move(table.t));
  out["robot"] = ToNumpy(std::move(table.robot));
  for (size_t c = 0; c < table.names.size(); ++c) {
    out[py::str(table.names[c])] = ToNumpy(std::move(table.columns[c]));
  }
  return out;
}

py::dict RunDict(RunResult&& result, TrajectoryColumns* columns) {
  py::dict out;
  out["status"] = RunStatusName(result.summary.status);
  out["message"] = result.summary.message;
  out["summary_json"] = SummaryJson(result.summary);
  out["timing_json"] = TimingJson(result.summary);
  if (columns) out["columns"] = Columns(std::move(*columns));
  py::dict logs;
  for (auto& [name, table] : result.logs) logs[py::str(name)] = LogDict(std::move(table));
  out["logs"] = logs;
  return out;
}

// Frames of a logged run at the first samples at or after each of `times`, in their order, as
// height × width × 3 arrays. The frame scene sees every sample before them, so trails and wheel
// angles are those of a frame sequence.
std::vector<py::array_t<std::uint8_t>> RenderFrames(const Scene& scene, const std::string& label,
                                                    const py::array_t<double>& t,
                                                    const std::vector<py::array_t<double>>& pose,
                                                    const std::string& camera, int width,
                                                    int height, const std::vector<double>& times,
                                                    const std::string& gl) {
  const size_t robots = scene.robots.size();
  const size_t rows = static_cast<size_t>(t.size());
  if (rows == 0 || rows % robots != 0) throw InputError("the run has no whole logged sample");
  const size_t samples = rows / robots;
  const double* time = t.data();
  const double last = time[rows - 1];
  std::vector<size_t> order(times.size());
  for (size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
    if (!(times[i] >= 0.0 && times[i] <= last + 1e-9)) {
      throw InputError("frames: t = " + FormatNumber(times[i]) + " s is outside the run (0 to " +
                       FormatNumber(last) + " s)");
    }
  }
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return times[a] < times[b]; });
  RenderOptions options;
  options.width = width, options.height = height;
  options.camera = ParseCameraKind(camera, "camera");
  const GlBackend backend = ParseGlBackend(gl, "gl");
  std::vector<SharedRobotModel> models = SceneRobotModels(scene);
  std::vector<std::vector<std::uint8_t>> images(times.size());
  {
    py::gil_scoped_release release;
    FrameScene frames(scene, std::move(models), options);
    GlRasterizer rasterizer(width, height, frames.meshes(), backend);
    const double *x = pose[0].data(), *y = pose[1].data(), *theta = pose[2].data();
    const double *x_ref = pose[3].data(), *y_ref = pose[4].data();
    Image image;
    size_t next = 0;
    for (size_t sample = 0; sample < samples && next < order.size(); ++sample) {
      FrameState state;
      state.t = time[sample * robots];
      for (size_t i = sample * robots; i < (sample + 1) * robots; ++i) {
        state.robots.push_back({x[i], y[i], theta[i], x_ref[i], y_ref[i]});
      }
      frames.Observe(state);
      if (times[order[next]] > state.t + 1e-9) continue;
      rasterizer.Render(frames.Build(label), &image);
      std::vector<std::uint8_t> rgb(static_cast<size_t>(width) * height * 3);
      for (size_t p = 0; p < rgb.size() / 3; ++p) {
        for (int c = 0; c < 3; ++c) rgb[3 * p + c] = image.rgba[4 * p + c];
      }
      while (next < order.size() && times[order[next]] <= state.t + 1e-9) {
        images[order[next++]] = rgb;
      }
    }
  }
  std::vector<py::array_t<std::uint8_t>> arrays;
  for (std::vector<std::uint8_t>& rgb : images) {
    auto* owned = new std::vector<std::uint8_t>(std::move(rgb));
    py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
    arrays.push_back(py::array_t<std::uint8_t>(
        {static_cast<size_t>(height), static_cast<size_t>(width), size_t{3}},
        {static_cast<size_t>(width) * 3, size_t{3}, size_t{1}}, owned->data(), free_it));
  }
  return arrays;
}

// The request of a run from Python: logged columns into *columns (when `logs`), Python laws.
RunRequest PythonRunRequest(const Scene& scene, const std::string& backend, const std::string& out,
                            bool logs, bool overwrite, int threads, const py::dict& laws,
                            TrajectoryColumns* columns, Interrupt* interrupt) {
  RunRequest request;
  request.scene = &scene;
  request.backend = backend;
  request.out_dir = out;
  request.threads = threads;
  request.outputs = logs ? RunOutputs::kLogs : RunOutputs::kSummary;
  request.overwrite = overwrite;
  if (logs) request.sinks = {columns};
  request.keep_logs_in_memory = logs;
  request.laws = PythonLaws(laws, interrupt);
  return request;
}

// A run stepped from Python (formation.Simulation): a SteppedRun with its scene and in-memory
// trajectory.
class Simulation {
 public:
  Simulation(const Scene& scene, const std::string& backend, const std::string& out, bool logs,
             bool overwrite, int threads, const py::dict& laws)
      : scene_(scene), columns_(scene_) {
    const RunRequest request =
        PythonRunRequest(scene_, backend, out, logs, overwrite, threads, laws, &columns_, nullptr);
    logs_ = logs;
    py::gil_scoped_release release;
    run_ = std::make_unique<SteppedRun>(request);
  }

  ~Simulation() {
    py::gil_scoped_release release;
    run_.reset();
  }

  bool done() const { return closed_ || run_->done(); }

  double t() const {
    const RunState* state = run_->state();
    return state ? static_cast<double>(state->step) * scene_.time.dt : 0.0;
  }

  long steps_taken() const { return steps_taken_; }

  void Step(int n, const py::dict& commands) {
    if (closed_) throw InputError("step: the simulation is closed");
    if (n < 0) throw InputError("step: n = " + std::to_string(n) + ": must be ≥ 0");
    std::vector<std::tuple<int, double, double>> given;
    for (const auto& [key, value] : commands) {
      const std::string name = py::str(key).cast<std::string>();
      int index = -1;
      for (size_t i = 0; i < scene_.robots.size(); ++i) {
        if (scene_.robots[i].name == name) index = static_cast<int>(i);
      }
      if (index < 0) throw InputError("commands: no robot " + Quoted(name) + " in the scene");
      std::vector<double> pair;
      try {
        pair = value.cast<std::vector<double>>();
      } catch (const py::cast_error&) {  // a number, a string: no pair; said as below
      }
      if (pair.size() != 2 || !std::isfinite(pair[0]) || !std::isfinite(pair[1])) {
        throw InputError("commands[" + Quoted(name) + "] = " + py::repr(value).cast<std::string>() +
                         ": expected (v_cmd, theta_cmd), two finite numbers");
      }
      given.emplace_back(index, pair[0], pair[1]);
    }
    const CommandOverride override_commands = [&given](double, int begin, int end, Commands* out) {
      for (const auto& [i, v, theta] : given) {
        if (i >= begin && i < end) out->v_cmd[i] = v, out->theta_cmd[i] = theta;
      }
    };
    {
      py::gil_scoped_release release;
      for (int k = 0; k < n && !run_->done(); ++k) {
        run_->Step(given.empty() ? nullptr : override_commands);
        ++steps_taken_;
      }
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }

  // The columns of trajectory.csv now: each robot's pose and speed at t, the commands it holds
  // (from the last step; NaN before the first) and its true slot at t.
  py::dict State() const {
    const RunState* state = run_->state();
    const RobotStates* truth = run_->truth();
    if (!state || !truth) throw InputError("state: the run could not start (see close())");
    ControlOutput control = state->control;
    if (steps_taken_ == 0) {
      std::fill(control.commands.v_cmd.begin(), control.commands.v_cmd.end(), NAN);
      std::fill(control.commands.theta_cmd.begin(), control.commands.theta_cmd.end(), NAN);
    }
    run_->controller().TrueReferences(t(), *truth, &control);
    TrajectoryColumns columns(scene_);
    columns.Record(t(), *truth, control);
    return Columns(std::move(columns));
  }

  py::dict Close() {
    if (closed_) throw InputError("close: the simulation is closed already");
    closed_ = true;
    RunResult result;
    {
      py::gil_scoped_release release;
      if (!run_->done()) {
        run_->Stop(RunStatus::kInterrupted,
                   "closed at t = " + FormatTime(t()) + " s, before the end of the run");
      }
      result = run_->Finish();
    }
    return RunDict(std::move(result), logs_ ? &columns_ : nullptr);
  }

 private:
  Scene scene_;
  TrajectoryColumns columns_;
  std::unique_ptr<SteppedRun> run_;
  bool logs_ = true;
  bool closed_ = false;
  long steps_taken_ = 0;
};

// Scenes, the laws a call may use, the command line and the registry's names.
void BindScenesAndLaws(py::module_& m) {
  py::class_<Laws>(m, "Laws").def_property_readonly("names", [](const Laws& laws) {
    std::vector<std::string> names;
    for (const auto& law : laws.laws->laws()) names.push_back(law->name);
    return names;
  });
  py::class_<Scene>(m, "Scene")
      .def_property_readonly("name", [](const Scene& s) { return s.name; })
      .def_property_readonly("source", [](const Scene& s) { return s.source_path; })
      .def_property_readonly("robots",
                             [](const Scene& s) {
                               std::vector<std::string> names;
                               for (const RobotSpec& r : s.robots) names.push_back(r.name);
                               return names;
                             })
      .def_property_readonly("warnings", [](const Scene& s) { return s.warnings; })
      .def_property_readonly("laws", [](const Scene& s) { return Laws{s.laws}; })
      .def_property_readonly("model_path", [](const Scene& s) { return s.model_path; })
      .def("resolved_yaml", [](const Scene& s) { return ResolvedSceneYaml(s); });

  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& source,
         const std::vector<std::string>& settings, const Laws& laws,
         const std::vector<std::string>& model_path) {
        Scene scene = ParseScene(text, source, Overrides(settings), {}, laws.laws);
        scene.model_path = model_path;
        return scene;
      },
      py::arg("text"), py::arg("source"), py::arg("settings"), py::arg("laws"),
      py::arg("model_path"));
  m.def(
      "load_scene_file",
      [](const std::string& path, const std::vector<std::string>& settings, const Laws& laws,
         const std::vector<std::string>& model_path) {
        Scene scene = LoadSceneFile(path, Overrides(settings), {}, laws.laws);
        scene.model_path = model_path;
        return scene;
      },
      py::arg("path"), py::arg("settings"), py::arg("laws"), py::arg("model_path"));

  m.def(
      "law_catalog",
      [](const std::vector<std::string>& plugins, const std::vector<DeclaredLaw>& declared) {
        auto catalog = std::make_shared<LawCatalog>(*LawCatalogWith(plugins));
        for (const DeclaredLaw& law : declared) catalog->Add(PythonLawEntry(law));
        return Laws{catalog};
      },
      py::arg("plugins"), py::arg("declared"));
  // The command line given --python-law (formation/_cli.py): `arguments` as main's argv, the
  // laws made from the options. The command runs without the GIL, which the laws take.
  m.def(
      "command_line",
      [](const std::vector<std::string>& arguments, const py::dict& laws,
         const std::vector<DeclaredLaw>& declared) {
        CommandLineLaws given;
        given.laws = PythonLaws(laws, nullptr);
        given.per_run = CopiedPythonLaws(laws);
        for (const DeclaredLaw& law : declared) given.entries.push_back(PythonLawEntry(law));
        std::vector<std::string> copies = arguments;
        std::vector<char*> argv;
        for (std::string& argument : copies) argv.push_back(argument.data());
        argv.push_back(nullptr);
        py::gil_scoped_release release;
        return CommandLine(static_cast<int>(copies.size()), argv.data(), &given);
      },
      py::arg("arguments"), py::arg("laws"), py::arg("declared"));
  m.def(
      "load_plugin",
      [](const std::string& path) {
        LawCatalog scratch = *BuiltInLaws();  // loaded, and added to no request's laws
        return AddLawPlugin(path, &scratch);
      },
      py::arg("path"));
  m.def("backend_names", [] {
    std::vector<std::string> names;
    for (const Backend& backend : Backends()) names.push_back(backend.name);
    return names;
  });
}

// A comparison's outcome for Python: status, each comparison's JSON, CSV and differences, the
// engines' verdict, and each run (with its logs when `columns` holds them).
py::dict CompareDict(CompareResult result,
                     const std::vector<std::unique_ptr<TrajectoryColumns>>* columns) {
  py::dict outcome;
  outcome["status"] = RunStatusName(result.status);
  outcome["message"] = result.message;
  outcome["backends"] = result.backends;
  py::list comparisons;
  for (size_t k = 1; k < result.runs.size(); ++k) {
    const Comparison& comparison = result.comparisons[k - 1];
    py::dict one;
    one["json"] = ComparisonJson(comparison, result.runs[0].summary, result.runs[k].summary);
    one["csv"] = comparison.csv;
    one["differences"] = comparison.differences;
    comparisons.append(one);
  }
  outcome["comparisons"] = comparisons;
  outcome["engines_json"] =
      result.engines.engines.empty() ? std::string() : EnginesJson(result.engines);
  py::list runs;
  for (size_t k = 0; k < result.runs.size(); ++k) {
    runs.append(RunDict(std::move(result.runs[k]), columns ? (*columns)[k].get() : nullptr));
  }
  outcome["runs"] = runs;
  return outcome;
}

// Runs, comparisons and stepped simulations.
void BindRuns(py::module_& m) {
  py::class_<Simulation>(m, "Simulation")
      .def(py::init<const Scene&, const std::string&, const std::string&, bool, bool, int,
                    const py::dict&>(),
           py::arg("scene"), py::arg("backend"), py::arg("out"), py::arg("logs"),
           py::arg("overwrite"), py::arg("threads"), py::arg("laws"))
      .def_property_readonly("t", &Simulation::t)
      .def_property_readonly("done", &Simulation::done)
      .def_property_readonly("steps_taken", &Simulation::steps_taken)
      .def("step", &Simulation::Step, py::arg("n"), py::arg("commands"))
      .def("state", &Simulation::State)
      .def("close", &Simulation::Close);

  m.def(
      "run",
      [](const Scene& scene, const std::string& backend, const std::string& out, bool logs,
         bool overwrite, int threads, const py::dict& laws) {
        Interrupt interrupt;
        TrajectoryColumns columns(scene);
        RunRequest request = PythonRunRequest(scene, backend, out, logs, overwrite, threads, laws,
                                              &columns, &interrupt);
        request.progress = [&](double) { interrupt.Check(); };
        request.stop_requested = &interrupt.stop;
        RunResult result;
        {
          py::gil_scoped_release release;
          result = RunScene(request);
        }
        interrupt.RaiseIfInterrupted();
        return RunDict(std::move(result), logs ? &columns : nullptr);
      },
      py::arg("scene"), py::arg("backend"), py::arg("out"), py::arg("logs"), py::arg("overwrite"),
      py::arg("threads"), py::arg("laws"));

  m.def(
      "compare",
      [](const Scene& scene, const std::vector<std::string>& backends, const std::string& out,
         bool logs, bool overwrite, const py::dict& laws) {
        Interrupt interrupt;
        std::vector<std::unique_ptr<TrajectoryColumns>> columns;
        CompareRequest request;
        request.scene = &scene;
        request.backends = backends;
        request.out_dir = out;
        for (const std::string& backend : backends) {
          columns.push_back(std::make_unique<TrajectoryColumns>(scene));
          if (logs) request.sinks[backend] = {columns.back().get()};
        }
        request.keep_logs_in_memory = logs;
        request.outputs = logs ? RunOutputs::kLogs : RunOutputs::kSummary;
        request.overwrite = overwrite;
        request.progress = [&](const std::string&, double) { interrupt.Check(); };
        request.stop_requested = &interrupt.stop;
        request.laws = PythonLaws(laws, &interrupt);
        CompareResult result;
        {
          py::gil_scoped_release release;
          result = CompareScene(request);
        }
        interrupt.RaiseIfInterrupted();
        return CompareDict(std::move(result), logs ? &columns : nullptr);
      },
      py::arg("scene"), py::arg("backends"), py::arg("out"), py::arg("logs"), py::arg("overwrite"),
      py::arg("laws"));
}

// identify, and frames of a logged run.
void BindIdentifyAndFrames(py::module_& m) {
  m.def(
      "identify",
      [](const std::string& model, const std::string& backend, double lambda_v, double lambda_theta,
         const std::vector<std::string>& model_path) {
        IdentifyRequest request;
        request.model = model;
        request.model_path = model_path;
        request.backend = backend;
        request.lambda_v = lambda_v;
        request.lambda_theta = lambda_theta;
        Identification id;
        {
          py::gil_scoped_release release;
          id = IdentifyRobot(request);
        }
        py::dict out;
        out["model"] = id.model;
        out["model_name"] = id.model_name;
        out["backend"] = id.backend;
        out["lambda_v"] = id.lambda_v;
        out["lambda_theta"] = id.lambda_theta;
        out["request_v"] = id.request_v;
        out["request_theta"] = id.request_theta;
        out["v_max"] = id.v_max;
        out["omega_max"] = id.omega_max;
        out["largest_speed_step"] = id.largest_speed_step;
        out["largest_heading_step"] = id.largest_heading_step;
        out["scene_block"] = IdentifiedSceneBlock(id);
        py::list steps;
        for (const StepResponse& step : id.steps) {
          py::dict row;
          row["kind"] = step.heading ? "heading" : "speed";
          row["size"] = step.size;
          row["lambda_request"] = step.lambda_request;
          row["lambda_fit"] = step.lambda_fit;
          row["departure_from_fit"] = step.rms_fit;
          row["departure_from_request"] = step.rms_request;
          row["t"] = py::array_t<double>(static_cast<py::ssize_t>(step.t.size()), step.t.data());
          row["body"] =
              py::array_t<double>(static_cast<py::ssize_t>(step.body.size()), step.body.data());
          steps.append(row);
        }
        out["steps"] = steps;
        return out;
      },
      py::arg("model"), py::arg("backend"), py::arg("lambda_v"), py::arg("lambda_theta"),
      py::arg("model_path"));

  m.def("render_frames", &RenderFrames, py::arg("scene"), py::arg("label"), py::arg("t"),
        py::arg("pose"), py::arg("camera"), py::arg("width"), py::arg("height"), py::arg("times"),
        py::arg("gl"));
}

// Sweeps, on their own thread while this one watches for Ctrl-C.
void BindSweep(py::module_& m) {
  m.def(
      "sweep",
      [](const std::string& path, const std::string& out, int jobs, bool force,
         const std::vector<std::string>& settings, const py::dict& laws, const Laws& catalog,
         const std::vector<std::string>& model_path) {
        Sweep sweep = LoadSweepFile(path, Overrides(settings), catalog.laws);
        sweep.model_path = model_path;
        PrepareSweepDirectory(sweep, out, force);
        SweepOptions options;
        options.out_dir = out;
        options.jobs = jobs;
        options.force = force;
        options.progress = false;
        options.laws = CopiedPythonLaws(laws);
        // The sweep runs on its own thread; this one watches for Ctrl-C meanwhile.
        Interrupt interrupt;
        options.stop_requested = &interrupt.stop;
        SweepOutcome outcome;
        std::exception_ptr failure;
        std::atomic<bool> done{false};
        {
          py::gil_scoped_release release;
          std::thread runner([&] {
            try {
              outcome = RunSweep(sweep, options);
            } catch (...) {
              failure = std::current_exception();
            }
            done = true;
          });
          while (!done) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            if (!interrupt.stop) interrupt.Check();
          }
          runner.join();
        }
        if (failure) std::rethrow_exception(failure);
        interrupt.RaiseIfInterrupted();
        py::dict result;
        result["out"] = outcome.out_dir;
        result["ran"] = outcome.ran;
        result["failed"] = outcome.failed;
        result["missing"] = outcome.missing;
        return result;
      },
      py::arg("path"), py::arg("out"), py::arg("jobs"), py::arg("force"), py::arg("settings"),
      py::arg("laws"), py::arg("catalog"), py::arg("model_path"));
}

}  // namespace
}  // namespace formation

PYBIND11_MODULE(_core, m) {
  using namespace formation;
  m.doc() = "The formation testbed's C++ core (use the formation package, not this module).";
  // Bad input: the command line's message, as a ValueError subclass.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.attr("max_threads") = kMaxThreads;
  m.attr("max_jobs") = kMaxSweepJobs;
  m.attr("max_followers") = kMaxFollowers;

  BindScenesAndLaws(m);
  BindRuns(m);
  BindIdentifyAndFrames(m);
  BindSweep(m);
}
