// `formation validate`: a scene checked, and what it holds.
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "app/command_support.h"
#include "app/commands.h"
#include "common/error.h"
#include "common/number_format.h"
#include "common/test_hold.h"
#include "formation/formation_controller.h"
#include "run/backends.h"
#include "run/identify.h"
#include "sim/simulator.h"

namespace formation {
namespace fs = std::filesystem;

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

// A URDF alone: what the physics backends would make of the robot.
int ValidateRobotModel(const SceneOptions& options) {
  const SharedRobotModel model = CachedRobotModel(options.scene_path, {}, options.model_path);
  std::printf("%s: robot model \"%s\" is valid (name it with model: in a scene):\n",
              options.scene_path.c_str(), model->name.c_str());
  for (const std::string& fact : ModelFacts(*model)) std::printf("  %s\n", fact.c_str());
  // What a run would refuse, validate refuses: the robot as each physics backend takes it.
  int refused = 0, engines = 0;
  for (const auto& [backend, why] : ModelRefusals(options.scene_path, {}, options.model_path)) {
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

// Each level of the formation, its robots and their slots.
void PrintLevels(const Scene& scene, const FormationController& controller) {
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
}

// The physics backend needs more than the ideal one: robot models and room for the bodies.
// A model that no physics backend can use is an error; a backend that refuses for another
// reason (bodies that would overlap) a warning.
int CheckBackends(const Scene& scene) {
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

}  // namespace

int ValidateCommand(const SceneOptions& options) {
  HoldForTest("validating");
  // A URDF alone: what the physics backends would make of the robot.
  if (IsUrdfPath(options.scene_path)) return ValidateRobotModel(options);
  const Scene scene = LoadSceneWithOverrides(options);
  const std::string& scene_path = options.scene_path;
  // Build what a run would build, so expression and graph errors surface here too.
  const FormationController controller(scene, options.laws);
  std::printf(
      "%s: scene \"%s\" is valid: %zu robots, %g s at dt = %g s (%ld steps), "
      "logged every %g s\n",
      scene_path.c_str(), scene.name.c_str(), scene.robots.size(), scene.time.duration,
      scene.time.dt, StepCount(scene.time), scene.time.log_every);
  PrintLevels(scene, controller);
  const std::string laws = LawsLine(scene);
  std::printf("  %s\n", laws.empty() ? "laws: sliding_mode (every robot)" : laws.c_str());
  PrintWarnings(scene);
  PrintModels(scene);
  return CheckBackends(scene);
}

}  // namespace formation
