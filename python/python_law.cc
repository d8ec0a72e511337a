#include "python_law.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <exception>
#include <utility>

#include "common/error.h"
#include "formation/formation_controller.h"

namespace formation {

namespace {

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
class PythonLaw final : public Law {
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
    CopyInputs(in, robots, count, level);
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
                               "; expected a pair (v_cmd, " +
                               (turn_rate_ ? "omega_cmd" : "theta_cmd") + ") of arrays");
    }
    const char* names[2] = {"v_cmd", turn_rate_ ? "omega_cmd" : "theta_cmd"};
    double* targets[2] = {out.v_cmd, turn_rate_ ? out.turn_rate_cmd : out.theta_cmd};
    for (int c = 0; c < 2; ++c) {
      const py::array_t<double, py::array::forcecast> array =
          CommandArray(result, c, names[c], count, which);
      const bool scalar_for_one = array.ndim() == 0 && count == 1;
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

  // The level's robots' inputs into the arrays the law reads.
  static void CopyInputs(const LawInputs& in, const int* robots, int count, const Level& level) {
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
  }

  // compute's command `c` (0: v_cmd, 1: the heading or turn rate) as real numbers, one per
  // robot (or one number for a level of one). Throws naming the robots, the command and what
  // was wrong.
  template <typename Which>
  static py::array_t<double, py::array::forcecast> CommandArray(const py::object& result, int c,
                                                                const char* name, int count,
                                                                const Which& which) {
    py::array_t<double, py::array::forcecast> array;
    try {
      // Real numbers only: a cast would drop a complex command's imaginary part with no more
      // than NumPy's ComplexWarning.
      const py::array raw = py::array::ensure(result[py::int_(c)]);
      if (raw && raw.dtype().kind() == 'c') {
        throw std::runtime_error(which() + ": compute returned a " + name +
                                 " of complex numbers; expected real numbers");
      }
      if (raw && raw.dtype().kind() != 'f' && raw.dtype().kind() != 'i' &&
          raw.dtype().kind() != 'u') {
        PyErr_Clear();
        throw std::runtime_error(which() + ": compute returned a " + name + " that is not numbers");
      }
      array = py::array_t<double, py::array::forcecast>::ensure(result[py::int_(c)]);
    } catch (py::error_already_set&) {
    }
    if (!array) {
      PyErr_Clear();
      throw std::runtime_error(which() + ": compute returned a " + name + " that is not numbers");
    }
    const bool scalar_for_one = array.ndim() == 0 && count == 1;
    if (!scalar_for_one && (array.ndim() != 1 || array.shape(0) != count)) {
      std::string shape = "(";
      for (py::ssize_t d = 0; d < array.ndim(); ++d) {
        shape += (d ? ", " : "") + std::to_string(array.shape(d));
      }
      shape += array.ndim() == 1 ? ",)" : ")";
      throw std::runtime_error(which() + ": compute returned " + name + " of shape " + shape +
                               "; expected (" + std::to_string(count) + ",), one per robot");
    }
    return array;
  }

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
  Interrupt* interrupt_;    // the run's, when its caller watches for Ctrl-C; else null
  std::vector<LawRobot> described_;
  std::map<int, Level> levels_;
};

}  // namespace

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

std::map<std::string, LawFactory> PythonLaws(const py::dict& laws, Interrupt* interrupt) {
  std::map<std::string, LawFactory> factories;
  for (const auto& [key, value] : laws) {
    const std::string name = key.cast<std::string>();
    const SharedObject law = Share(py::reinterpret_borrow<py::object>(value));
    factories[name] = [law, name, interrupt](
                          const Scene& scene,
                          const std::vector<int>& robots) -> std::unique_ptr<Law> {
      return std::make_unique<PythonLaw>(law, name, scene, robots, interrupt);
    };
  }
  return factories;
}

std::map<std::string, LawFactory> CopiedPythonLaws(const py::dict& laws) {
  std::map<std::string, LawFactory> factories;
  const py::object deepcopy = py::module_::import("copy").attr("deepcopy");
  for (const auto& [key, value] : laws) {
    const std::string name = key.cast<std::string>();
    const SharedObject prototype = Share(py::reinterpret_borrow<py::object>(value));
    const SharedObject copier = Share(deepcopy);
    factories[name] = [prototype, copier, name](
                          const Scene& scene,
                          const std::vector<int>& robots) -> std::unique_ptr<Law> {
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

}  // namespace formation
