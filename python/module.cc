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
#include <exception>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/error.h"
#include "common/number_format.h"
#include "model/robot_model.h"
#include "render/frame_scene.h"
#include "render/gl_rasterizer.h"
#include "run/run_scene.h"
#include "scene/overrides.h"
#include "scene/scene_loader.h"
#include "sim/comparison.h"
#include "sim/run_summary.h"
#include "sim/trajectory_csv.h"
#include "sweep/sweep_file.h"
#include "sweep/sweep_runner.h"

namespace py = pybind11;

namespace formation {
namespace {

// A std::vector handed to NumPy: the array owns the vector through a capsule, so nothing is
// copied.
template <typename T>
py::array_t<T> ToNumpy(std::vector<T>&& values) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule free_it(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({owned->size()}, {sizeof(T)}, owned->data(), free_it);
}

std::vector<SceneOverride> Overrides(const std::vector<std::string>& settings) {
  std::vector<SceneOverride> overrides;
  // The origin stays "--set KEY=VALUE": messages are the command line's for the same change.
  for (const std::string& setting : settings) overrides.push_back(ParseSetOption(setting));
  return overrides;
}

// Checks for Ctrl-C while a run has released the GIL: the progress callback takes the GIL for
// a moment and asks Python whether a signal arrived (only the main thread ever sees one).
struct Interrupt {
  std::atomic<bool> stop{false};
  bool interrupted = false;

  void Check() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop = true;
    }
  }
  // After the run, with the GIL held: re-raises the KeyboardInterrupt Python recorded.
  void RaiseIfInterrupted() const {
    if (interrupted) throw py::error_already_set();
  }
};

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
  const RobotModel model = LoadRobotModel(scene.robots[0].model);
  std::vector<std::vector<std::uint8_t>> images(times.size());
  {
    py::gil_scoped_release release;
    FrameScene frames(scene, model, options);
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
      frames.Observe(state, nullptr);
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
      .def("resolved_yaml", [](const Scene& s) { return ResolvedSceneYaml(s); });

  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& source,
         const std::vector<std::string>& settings) {
        return ParseScene(text, source, Overrides(settings));
      },
      py::arg("text"), py::arg("source"), py::arg("settings"));
  m.def(
      "load_scene_file",
      [](const std::string& path, const std::vector<std::string>& settings) {
        return LoadSceneFile(path, Overrides(settings));
      },
      py::arg("path"), py::arg("settings"));

  m.def(
      "run",
      [](const Scene& scene, const std::string& backend, const std::string& out, bool logs,
         bool overwrite, int threads) {
        Interrupt interrupt;
        TrajectoryColumns columns(scene);
        RunRequest request;
        request.scene = &scene;
        request.backend = backend;
        request.out_dir = out;
        request.threads = threads;
        request.outputs = logs ? RunOutputs::kLogs : RunOutputs::kSummary;
        request.overwrite = overwrite;
        if (logs) request.sinks = {&columns};
        request.keep_logs_in_memory = logs;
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
      py::arg("threads"));

  m.def(
      "compare",
      [](const Scene& scene, const std::string& out, bool logs, bool overwrite) {
        Interrupt interrupt;
        TrajectoryColumns ideal_columns(scene), bullet_columns(scene);
        CompareRequest request;
        request.scene = &scene;
        request.out_dir = out;
        if (logs) request.sinks = {{"ideal", {&ideal_columns}}, {"bullet", {&bullet_columns}}};
        request.keep_logs_in_memory = logs;
        request.outputs = logs ? RunOutputs::kLogs : RunOutputs::kSummary;
        request.overwrite = overwrite;
        request.progress = [&](const std::string&, double) { interrupt.Check(); };
        request.stop_requested = &interrupt.stop;
        CompareResult result;
        {
          py::gil_scoped_release release;
          result = CompareScene(request);
        }
        interrupt.RaiseIfInterrupted();
        py::dict outcome;
        outcome["status"] = RunStatusName(result.status);
        outcome["message"] = result.message;
        outcome["ideal"] = RunDict(std::move(result.ideal), logs ? &ideal_columns : nullptr);
        outcome["bullet"] = RunDict(std::move(result.bullet), logs ? &bullet_columns : nullptr);
        outcome["comparison_json"] =
            ComparisonJson(result.comparison, result.ideal.summary, result.bullet.summary);
        outcome["comparison_csv"] = result.comparison.csv;
        outcome["differences"] = result.comparison.differences;
        return outcome;
      },
      py::arg("scene"), py::arg("out"), py::arg("logs"), py::arg("overwrite"));

  m.def("render_frames", &RenderFrames, py::arg("scene"), py::arg("label"), py::arg("t"),
        py::arg("pose"), py::arg("camera"), py::arg("width"), py::arg("height"), py::arg("times"),
        py::arg("gl"));

  m.def(
      "sweep",
      [](const std::string& path, const std::string& out, int jobs, bool force,
         const std::vector<std::string>& settings) {
        const Sweep sweep = LoadSweepFile(path, Overrides(settings));
        PrepareSweepDirectory(sweep, out, force);
        SweepOptions options;
        options.out_dir = out;
        options.jobs = jobs;
        options.force = force;
        options.progress = false;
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
      py::arg("path"), py::arg("out"), py::arg("jobs"), py::arg("force"), py::arg("settings"));
}
