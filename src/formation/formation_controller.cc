#include "formation/formation_controller.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/number_format.h"
#include "formation/laws.h"

namespace formation {

namespace {
// A law of the user's may throw anything (`throw 42;`); the seam turns it into the run's error
// rather than letting it end the process.
constexpr const char* kNotAnException =
    "it threw something that is not a std::exception (the law's own type or a value)";

// Law `schema` built by its factory for `robots`.
std::unique_ptr<Law> Make(const LawSchema& schema, const std::vector<LawRobot>& robots) {
  std::unique_ptr<Law> law;
  try {
    law = schema.make(robots);
  } catch (const std::exception&) {
    throw;
  } catch (...) {
    throw InputError("law " + schema.name + ": its factory threw something that is not a "
                     "std::exception");
  }
  return law;
}

}  // namespace


FormationController::FormationController(const Scene& scene,
                                         const std::map<std::string, LawFactory>& given)
    : targets_(scene) {
  const int count = static_cast<int>(scene.robots.size());
  law_of_.assign(count, 0);
  for (int i = 0; i < count; ++i) {
    const std::string& name = scene.robots[i].controller.law;
    names_.push_back(scene.robots[i].name);
    follows_.push_back(targets_.follows(i));
    lambda_theta_.push_back(scene.robots[i].lag.lambda_theta);
    auto it = std::find_if(laws_.begin(), laws_.end(),
                           [&](const LawInUse& law) { return law.name == name; });
    if (it == laws_.end()) {
      LawInUse law;
      law.name = name;
      law.robots_of_level.resize(levels().size());
      laws_.push_back(std::move(law));
      it = laws_.end() - 1;
    }
    law_of_[i] = static_cast<int>(it - laws_.begin());
    it->robots_of_level[static_cast<size_t>(scene.robots[i].level)].push_back(i);
  }
  for (LawInUse& use : laws_) {
    std::vector<int> robots;
    for (const std::vector<int>& level : use.robots_of_level) {
      robots.insert(robots.end(), level.begin(), level.end());
    }
    const std::shared_ptr<const LawSchema> schema = scene.laws->Find(use.name);
    if (!schema) {
      throw InputError(scene.source_path + ": controller.law = " + Quoted(use.name) +
                       ": unknown law; available: " + scene.laws->Names());
    }
    use.turn_rate = schema->output == LawOutput::kTurnRate;
    use.built_in = schema->built_in;
    use.origin = schema->origin;
    if (const auto passed = given.find(use.name); passed != given.end()) {
      use.built_in = false;
      use.origin = "Python";
      use.law = passed->second(scene, robots);
    } else if (schema->make) {
      use.law = Make(*schema, DescribeLawRobots(scene, robots));
    } else {
      throw InputError("robot " + scene.robots[static_cast<size_t>(robots[0])].name +
                       ": law " + use.name +
                       " was declared but not given to this run (a Python law: pass it "
                       "with laws={\"" + use.name + "\": ...})");
    }
    if (!use.law) throw InputError("law " + use.name + ": its factory built no law");
    use.width = use.law->memory_width();
    if (use.width < 0 || use.width > 1024) {
      throw InputError("law " + use.name + ": memory_width() = " + std::to_string(use.width) +
                       "; a law keeps 0 to 1024 doubles per robot");
    }
    thread_safe_ = thread_safe_ && use.law->thread_safe();
  }
}

ControllerMemory FormationController::InitialMemory() const {
  ControllerMemory memory;
  const size_t count = law_of_.size();
  for (const LawInUse& use : laws_) {
    std::vector<double> values(count * static_cast<size_t>(use.width), 0.0);
    try {
      use.law->Reset();
      if (use.width > 0) {
        for (const std::vector<int>& level : use.robots_of_level) {
          for (const int i : level) {
            use.law->InitialMemory(i, values.data() + static_cast<size_t>(i) * use.width);
          }
        }
      }
    } catch (const std::exception& error) {
      throw LawError("law " + use.name + " failed to start: " + error.what());
    } catch (...) {
      throw LawError("law " + use.name + " failed to start: " + kNotAnException);
    }
    memory.laws.push_back(std::move(values));
  }
  return memory;
}

void FormationController::ComputeRobots(int level, int begin, int end, double t,
                                        const RobotStates& states, ControllerMemory* memory,
                                        ControlOutput* out) const {
  targets_.Compute(level, begin, end, t, out);
  LawInputs in;
  in.t = t;
  in.level = level;
  in.x = states.x.data(), in.y = states.y.data();
  in.v = states.v.data(), in.theta = states.theta.data();
  const FollowedStates& f = out->followed;
  in.received_x = f.x.data(), in.received_y = f.y.data();
  in.received_v = f.v.data(), in.received_theta = f.theta.data();
  in.received_v_cmd = f.v_cmd.data(), in.received_theta_cmd = f.theta_cmd.data();
  in.received_v_dot = f.v_dot.data(), in.received_heading_rate = f.heading_rate.data();
  const SlotTargets& targets = out->targets;
  in.target_x = out->x_ref.data(), in.target_y = out->y_ref.data();
  in.target_vx = targets.vx.data(), in.target_vy = targets.vy.data();
  in.target_ax = targets.ax.data(), in.target_ay = targets.ay.data();
  in.follows = follows_.data();
  in.slot_distance = targets.distance.data(), in.slot_angle = targets.angle.data();
  in.slot_distance_rate = targets.distance_rate.data();
  in.slot_angle_rate = targets.angle_rate.data();
  LawOutputs law_out;
  law_out.v_cmd = out->commands.v_cmd.data();
  law_out.theta_cmd = out->commands.theta_cmd.data();
  law_out.turn_rate_cmd = out->turn_rate_cmd.data();
  law_out.vbar_sign = out->vbar_sign.data();
  for (size_t l = 0; l < laws_.size(); ++l) {
    const LawInUse& use = laws_[l];
    const std::vector<int>& robots = use.robots_of_level[static_cast<size_t>(level)];
    // This part's robots of the law: a slice of the level's ascending list.
    const auto first = std::lower_bound(robots.begin(), robots.end(), begin);
    const auto last = std::lower_bound(first, robots.end(), end);
    if (first == last) continue;
    const int* part = &*first;
    const int part_count = static_cast<int>(last - first);
    double* law_memory = memory->laws[l].data();
    // θc = θ + ω_c/λθ, with θ the heading the law was given.
    const auto to_heading = [&] {
      if (!use.turn_rate) return;
      for (int r = 0; r < part_count; ++r) {
        const int i = part[r];
        law_out.theta_cmd[i] = in.theta[i] + law_out.turn_rate_cmd[i] / lambda_theta_[i];
      }
    };
    if (use.built_in) {
      use.law->Compute(in, part, part_count, law_memory, law_out);
      to_heading();
      continue;
    }
    for (int r = 0; r < part_count; ++r) law_out.vbar_sign[part[r]] = 1.0;
    try {
      use.law->Compute(in, part, part_count, law_memory, law_out);
    } catch (const LawError&) {
      throw;
    } catch (const std::exception& error) {
      throw LawError("law " + use.name + " failed at t = " + FormatTime(t) + " s: " + error.what());
    } catch (...) {
      throw LawError("law " + use.name + " failed at t = " + FormatTime(t) + " s: " +
                     kNotAnException);
    }
    to_heading();
    // A law of the user's that gives a non-finite command has a bug; the built-in ones going
    // non-finite is numerical (status unstable, from the step loop's check).
    for (int r = 0; r < part_count; ++r) {
      const int i = part[r];
      const double v = law_out.v_cmd[i], theta = law_out.theta_cmd[i];
      if (!std::isfinite(v) || !std::isfinite(theta)) {
        const std::string second =
            use.turn_rate ? "turn_rate_cmd = " + FormatNumber(law_out.turn_rate_cmd[i])
                          : "theta_cmd = " + FormatNumber(theta);
        throw LawError("law " + use.name + " gave robot " + names_[static_cast<size_t>(i)] +
                       " a non-finite command at t = " + FormatTime(t) +
                       " s: v_cmd = " + FormatNumber(v) + ", " + second);
      }
    }
  }
}

}  // namespace formation
