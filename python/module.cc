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
#include "common/error.h"
#include "common/number_format.h"
#include "formation/formation_controller.h"
#include "formation/laws.h"
#include "model/model_cache.h"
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
  // A KeyboardInterrupt raised inside a Python law's compute (the signal arrived while Python
  // code ran): the run stops at its next step, as for one seen between steps. With the GIL.
  void RaisedInLaw(py::error_already_set&& error) {
    if (!interrupted) raised_in_law = std::make_unique<py::error_already_set>(std::move(error));
    interrupted = true;
    stop = true;
  }
  // After the run, with the GIL held: re-raises the KeyboardInterrupt Python recorded.
  void RaiseIfInterrupted() const {
    if (!interrupted) return;
    if (raised_in_law) raised_in_law->restore();
    throw py::error_already_set();
  }

 private:
  std::unique_ptr<py::error_already_set> raised_in_law;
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

// A Python object, released with the GIL held wherever its last owner lets go (runs drop
// their laws with the GIL released).
using SharedObject = std::shared_ptr<py::object>;

SharedObject Share(py::object object) {
  return SharedObject(new py::object(std::move(object)), [](py::object* owned) {
    py::gil_scoped_acquire gil;
    delete owned;
  });
}

// The Python traceback of the error being handled, as text.
std::string Traceback(py::error_already_set& error) {
  try {
    const py::object lines =
        py::module_::import("traceback")
            .attr("format_exception")(error.type(), error.value(), error.trace());
    std::string text;
    for (const py::handle line : lines) text += line.cast<std::string>();
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  } catch (...) {
    return error.what();
  }
}

// A law written in Python (formation/__init__.py: run(..., laws=...)): its compute(t, level)
// is called once per dependency level and control step, with NumPy arrays of the level's
// robots (LawInputs by name), filled again before each call.
class PythonLaw final : public Controller {
 public:
  PythonLaw(SharedObject law, std::string name, const Scene& scene, const std::vector<int>& robots,
            Interrupt* interrupt)
      : law_(std::move(law)), name_(std::move(name)), interrupt_(interrupt) {
    described_ = DescribeLawRobots(scene, robots);
    py::gil_scoped_acquire gil;
    schema_ = scene.laws->Find(name_);
    const std::shared_ptr<const LawSchema>& schema = schema_;
    turn_rate_ = schema && schema->output == LawOutput::kTurnRate;
    std::map<int, std::vector<size_t>> by_level;  // level -> positions in described_
    for (size_t r = 0; r < robots.size(); ++r) {
      by_level[scene.robots[static_cast<size_t>(robots[r])].level].push_back(r);
    }
    const py::module_ types = py::module_::import("types");
    for (const auto& [level, positions] : by_level) {
      Level& out = levels_[level];
      const size_t n = positions.size();
      py::dict attributes;
      attributes["index"] = level;
      py::array_t<long> indices(n);
      py::array_t<long> follows(n);
      py::list names;
      std::vector<std::pair<const char*, std::vector<double>>> constants = {
          {"lambda_v", {}}, {"lambda_theta", {}}, {"v_min", {}},
          {"v_max", {}},    {"omega_max", {}},    {"forward_only", {}}};
      for (size_t j = 0; j < n; ++j) {
        const LawRobot& robot = described_[positions[j]];
        out.robots.push_back(robot.index);
        indices.mutable_data()[j] = robot.index;
        follows.mutable_data()[j] = scene.robots[static_cast<size_t>(robot.index)].follows_index;
        names.append(robot.name);
        const double values[] = {robot.lambda_v,  robot.lambda_theta,
                                 robot.v_min,     robot.v_max,
                                 robot.omega_max, robot.forward_only ? 1.0 : 0.0};
        for (size_t c = 0; c < constants.size(); ++c) constants[c].second.push_back(values[c]);
      }
      attributes["robots"] = indices;
      attributes["follows"] = follows;
      attributes["names"] = names;
      for (auto& [key, values] : constants) attributes[key] = ToNumpy(std::move(values));
      py::dict params;
      if (schema) {
        for (size_t k = 0; k < schema->keys.size(); ++k) {
          std::vector<double> values;
          for (const size_t position : positions) values.push_back(described_[position].params[k]);
          params[py::str(schema->keys[k].name)] = ToNumpy(std::move(values));
        }
      }
      attributes["params"] = params;
      for (const char* field : kInputFields) {
        py::array_t<double> array(n);
        out.data.push_back(array.mutable_data());
        out.arrays.push_back(array);
        attributes[field] = array;
      }
      out.level = types.attr("SimpleNamespace")(**attributes);
    }
  }

  ~PythonLaw() override {
    py::gil_scoped_acquire gil;
    levels_.clear();
  }

  bool thread_safe() const override { return false; }

  void Reset() override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(*law_, "reset")) return;
    py::list robots;
    const std::shared_ptr<const LawSchema>& schema = schema_;
    for (const LawRobot& robot : described_) {
      py::dict entry;
      entry["index"] = robot.index;
      entry["name"] = robot.name;
      entry["start"] =
          py::make_tuple(robot.start_x, robot.start_y, robot.start_v, robot.start_theta);
      entry["lambda_v"] = robot.lambda_v;
      entry["lambda_theta"] = robot.lambda_theta;
      entry["v_min"] = robot.v_min;
      entry["v_max"] = robot.v_max;
      entry["omega_max"] = robot.omega_max;
      entry["forward_only"] = robot.forward_only;
      py::dict params;
      for (size_t k = 0; schema && k < schema->keys.size(); ++k) {
        params[py::str(schema->keys[k].name)] = robot.params[k];
      }
      entry["params"] = params;
      robots.append(entry);
    }
    try {
      law_->attr("reset")(robots);
    } catch (py::error_already_set& error) {
      throw std::runtime_error("reset(robots) raised:\n" + Traceback(error));
    }
  }

  void Compute(const LawInputs& in, const int* robots, int count, double*,
               const LawOutputs& out) const override {
    py::gil_scoped_acquire gil;
    const auto found = levels_.find(in.level);
    FORMATION_DEMAND(found != levels_.end());
    const Level& level = found->second;
    FORMATION_DEMAND(static_cast<size_t>(count) == level.robots.size());
    const double* inputs[] = {in.x,
                              in.y,
                              in.v,
                              in.theta,
                              in.received_x,
                              in.received_y,
                              in.received_v,
                              in.received_theta,
                              in.received_v_cmd,
                              in.received_theta_cmd,
                              in.received_v_dot,
                              in.received_heading_rate,
                              in.target_x,
                              in.target_y,
                              in.target_vx,
                              in.target_vy,
                              in.target_ax,
                              in.target_ay,
                              in.slot_distance,
                              in.slot_angle,
                              in.slot_distance_rate,
                              in.slot_angle_rate};
    static_assert(sizeof(inputs) / sizeof(inputs[0]) == kInputFieldCount);
    for (size_t f = 0; f < kInputFieldCount; ++f) {
      double* data = level.data[f];
      for (int r = 0; r < count; ++r) data[r] = inputs[f][robots[r]];
    }
    // Which robots, for a message: only built when there is one.
    const auto which = [&] { return Robots(level, in.level); };
    py::object result;
    try {
      result = law_->attr("compute")(in.t, level.level);
    } catch (py::error_already_set& error) {
      // Ctrl-C is the user stopping the run, not the law failing: this step's commands hold
      // each robot's speed and heading, and the run ends as interrupted before the next.
      if (interrupt_ != nullptr && error.matches(PyExc_KeyboardInterrupt)) {
        interrupt_->RaisedInLaw(std::move(error));
        for (int r = 0; r < count; ++r) {
          out.v_cmd[robots[r]] = in.v[robots[r]];
          out.theta_cmd[robots[r]] = in.theta[robots[r]];
          out.turn_rate_cmd[robots[r]] = 0.0;
        }
        return;
      }
      throw std::runtime_error(which() + ": compute raised:\n" + Traceback(error));
    }
    if (!py::isinstance<py::sequence>(result) || py::isinstance<py::str>(result) ||
        py::isinstance<py::array>(result) || py::len(result) != 2) {
      throw std::runtime_error(which() + ": compute returned " +
                               py::str(py::type::of(result).attr("__name__")).cast<std::string>() +
                               "; expected a pair (v_cmd, " + (turn_rate_ ? "omega_cmd" : "theta_cmd") +
                               ") of arrays");
    }
    const char* names[2] = {"v_cmd", turn_rate_ ? "omega_cmd" : "theta_cmd"};
    double* targets[2] = {out.v_cmd, turn_rate_ ? out.turn_rate_cmd : out.theta_cmd};
    for (int c = 0; c < 2; ++c) {
      py::array_t<double, py::array::forcecast> array;
      try {
        // Real numbers only: a cast would drop a complex command's imaginary part with no more
        // than NumPy's ComplexWarning.
        const py::array raw = py::array::ensure(result[py::int_(c)]);
        if (raw && raw.dtype().kind() == 'c') {
          throw std::runtime_error(which() + ": compute returned a " + names[c] +
                                   " of complex numbers; expected real numbers");
        }
        if (raw && raw.dtype().kind() != 'f' && raw.dtype().kind() != 'i' &&
            raw.dtype().kind() != 'u') {
          PyErr_Clear();
          throw std::runtime_error(which() + ": compute returned a " + names[c] +
                                   " that is not numbers");
        }
        array = py::array_t<double, py::array::forcecast>::ensure(result[py::int_(c)]);
      } catch (py::error_already_set&) {
      }
      if (!array) {
        PyErr_Clear();
        throw std::runtime_error(which() + ": compute returned a " + names[c] +
                                 " that is not numbers");
      }
      const bool scalar_for_one = array.ndim() == 0 && count == 1;
      if (!scalar_for_one && (array.ndim() != 1 || array.shape(0) != count)) {
        std::string shape = "(";
        for (py::ssize_t d = 0; d < array.ndim(); ++d) {
          shape += (d ? ", " : "") + std::to_string(array.shape(d));
        }
        shape += array.ndim() == 1 ? ",)" : ")";
        throw std::runtime_error(which() + ": compute returned " + names[c] + " of shape " + shape +
                                 "; expected (" + std::to_string(count) + ",), one per robot");
      }
      const auto view = array.unchecked();
      for (int r = 0; r < count; ++r) {
        targets[c][robots[r]] = scalar_for_one ? *array.data() : view(r);
      }
    }
  }

 private:
  static constexpr const char* kInputFields[] = {"x",
                                                 "y",
                                                 "v",
                                                 "theta",
                                                 "received_x",
                                                 "received_y",
                                                 "received_v",
                                                 "received_theta",
                                                 "received_v_cmd",
                                                 "received_theta_cmd",
                                                 "received_v_dot",
                                                 "received_heading_rate",
                                                 "target_x",
                                                 "target_y",
                                                 "target_vx",
                                                 "target_vy",
                                                 "target_ax",
                                                 "target_ay",
                                                 "slot_distance",
                                                 "slot_angle",
                                                 "slot_distance_rate",
                                                 "slot_angle_rate"};
  static constexpr size_t kInputFieldCount = sizeof(kInputFields) / sizeof(kInputFields[0]);

  struct Level {
    std::vector<int> robots;
    py::object level;
    std::vector<py::array_t<double>> arrays;  // kInputFields, in order (filled in Compute)
    std::vector<double*> data;                // their buffers
  };

  // "robots f1, f2 (level 1)" for messages.
  static std::string Robots(const Level& level, int index) {
    py::list names = level.level.attr("names");
    std::string text = py::len(names) == 1 ? "robot " : "robots ";
    constexpr size_t kListed = 8;
    for (size_t i = 0; i < std::min(py::len(names), kListed); ++i) {
      text += (i ? ", " : "") + names[i].cast<std::string>();
    }
    if (py::len(names) > kListed) text += ", ...";
    return text + " (level " + std::to_string(index) + ")";
  }

  SharedObject law_;
  std::string name_;
  std::shared_ptr<const LawSchema> schema_;  // its entry in the scene's catalog
  bool turn_rate_ = false;  // output = "turn_rate": compute returns (v_cmd, omega_cmd)
  Interrupt* interrupt_;  // the run's, when its caller watches for Ctrl-C; else null
  std::vector<LawRobot> described_;
  std::map<int, Level> levels_;
};

// The laws a Python call may use (formation/__init__.py's _laws): its request's catalog.
struct Laws {
  std::shared_ptr<const LawCatalog> laws;
};

// A Python law's entry as formation/__init__.py's _law_entries gives it: name, description,
// keys (name, default, low, high; bounds inclusive) and whether it returns a turn rate.
using DeclaredLaw =
    std::tuple<std::string, std::string, std::vector<std::tuple<std::string, double, double, double>>,
               bool>;

LawSchema PythonLawEntry(const DeclaredLaw& declared) {
  const auto& [name, description, keys, turn_rate] = declared;
  LawSchema schema;
  schema.name = name;
  schema.description = description;
  schema.origin = "Python";
  schema.output = turn_rate ? LawOutput::kTurnRate : LawOutput::kHeading;
  for (const auto& [key, value, low, high] : keys) {
    LawKey law_key;
    law_key.name = key, law_key.default_value = value;
    law_key.min = low, law_key.max = high, law_key.min_inclusive = true;
    schema.keys.push_back(law_key);
  }
  return schema;
}

// Laws given to a run from Python: {"name": object with compute(t, level)}.
std::map<std::string, LawFactory> PythonLaws(const py::dict& laws, Interrupt* interrupt) {
  std::map<std::string, LawFactory> factories;
  for (const auto& [key, value] : laws) {
    const std::string name = key.cast<std::string>();
    const SharedObject law = Share(py::reinterpret_borrow<py::object>(value));
    factories[name] = [law, name, interrupt](
                          const Scene& scene,
                          const std::vector<int>& robots) -> std::unique_ptr<Controller> {
      return std::make_unique<PythonLaw>(law, name, scene, robots, interrupt);
    };
  }
  return factories;
}

// Laws given to the runs of a sweep from Python: each run gets its own copy.deepcopy of the
// law, since cases run at once must not share memory.
std::map<std::string, LawFactory> CopiedPythonLaws(const py::dict& laws) {
  std::map<std::string, LawFactory> factories;
  const py::object deepcopy = py::module_::import("copy").attr("deepcopy");
  for (const auto& [key, value] : laws) {
    const std::string name = key.cast<std::string>();
    const SharedObject prototype = Share(py::reinterpret_borrow<py::object>(value));
    const SharedObject copier = Share(deepcopy);
    factories[name] = [prototype, copier, name](
                          const Scene& scene,
                          const std::vector<int>& robots) -> std::unique_ptr<Controller> {
      SharedObject copy;
      {
        py::gil_scoped_acquire gil;
        copy = Share((*copier)(*prototype));
      }
      return std::make_unique<PythonLaw>(copy, name, scene, robots, nullptr);
    };
  }
  return factories;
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
        throw InputError("commands[" + Quoted(name) + "] = " +
                         py::repr(value).cast<std::string>() +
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
      .def("resolved_yaml", [](const Scene& s) { return ResolvedSceneYaml(s); });

  m.def(
      "parse_scene",
      [](const std::string& text, const std::string& source,
         const std::vector<std::string>& settings, const Laws& laws) {
        return ParseScene(text, source, Overrides(settings), {}, laws.laws);
      },
      py::arg("text"), py::arg("source"), py::arg("settings"), py::arg("laws"));
  m.def(
      "load_scene_file",
      [](const std::string& path, const std::vector<std::string>& settings, const Laws& laws) {
        return LoadSceneFile(path, Overrides(settings), {}, laws.laws);
      },
      py::arg("path"), py::arg("settings"), py::arg("laws"));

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
        RunRequest request =
            PythonRunRequest(scene, backend, out, logs, overwrite, threads, laws, &columns,
                             &interrupt);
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
          runs.append(RunDict(std::move(result.runs[k]), logs ? columns[k].get() : nullptr));
        }
        outcome["runs"] = runs;
        return outcome;
      },
      py::arg("scene"), py::arg("backends"), py::arg("out"), py::arg("logs"), py::arg("overwrite"),
      py::arg("laws"));

  m.def(
      "identify",
      [](const std::string& model, const std::string& backend, double lambda_v,
         double lambda_theta) {
        IdentifyRequest request;
        request.model = model;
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
      py::arg("model"), py::arg("backend"), py::arg("lambda_v"), py::arg("lambda_theta"));

  m.def("render_frames", &RenderFrames, py::arg("scene"), py::arg("label"), py::arg("t"),
        py::arg("pose"), py::arg("camera"), py::arg("width"), py::arg("height"), py::arg("times"),
        py::arg("gl"));

  m.def(
      "sweep",
      [](const std::string& path, const std::string& out, int jobs, bool force,
         const std::vector<std::string>& settings, const py::dict& laws, const Laws& catalog) {
        const Sweep sweep = LoadSweepFile(path, Overrides(settings), catalog.laws);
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
      py::arg("laws"), py::arg("catalog"));
}
