#pragma once
// Reading and writing scene files (YAML). The format is documented in scenes/README.md.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scene/overrides.h"
#include "scene/scene.h"

namespace formation {

/// The most followers a scene may list (the ideal backend steps ~1e7 robot-steps/s, so 1e5
/// robots already take 10 ms per control step). Counted while reading, before anything is
/// built.
constexpr size_t kMaxFollowers = 100000;

/// Time settings given outside the file (--duration, --dt, --log-every), which replace the
/// file's before anything that depends on them is checked (expressions over the run, links).
struct TimeOverride {
  std::optional<double> duration;   ///< [s]
  std::optional<double> dt;         ///< [s]; a log_every shorter than it becomes dt
  std::optional<double> log_every;  ///< [s]
  std::string origin;               ///< names them in messages, e.g. "--duration/--dt"
  bool empty() const { return !duration && !dt && !log_every; }
};

/// Reads and validates the scene file at `path`. Throws InputError naming the file, line,
/// key path, value and violated constraint.
/// `overrides` are applied in order to the file's keys first and validated as if the file had
/// said so (messages about them name their origin, e.g. "--set controller.k=-1"); `time`
/// then replaces the time settings. `laws` is the request's catalog (scene/law_schema.h): the
/// laws its robots may name, which the scene keeps.
Scene LoadSceneFile(const std::string& path, const std::vector<SceneOverride>& overrides = {},
                    const TimeOverride& time = {},
                    const std::shared_ptr<const LawCatalog>& laws = BuiltInLaws());

/// Reads a run directory's scene.yaml for drawing and reporting the run: as LoadSceneFile, but
/// a law the built-in catalog does not have (the run's Python or plug-in law) is kept by name
/// with its own keys unchecked. Such a scene cannot be run again without the law.
Scene LoadRunSceneFile(const std::string& path);

/// Parses and validates scene text; `source_name` stands for the file name in messages.
Scene ParseScene(const std::string& yaml_text, const std::string& source_name,
                 const std::vector<SceneOverride>& overrides = {}, const TimeOverride& time = {},
                 const std::shared_ptr<const LawCatalog>& laws = BuiltInLaws());

/// The concrete key paths `pattern` (with [*]) matches in the scene text after `overrides`
/// ("followers[*].start.theta" -> followers[0].start.theta, followers[1].start.theta, ...),
/// for draws made independently per list entry. Throws InputError naming `origin`.
std::vector<std::string> ExpandSceneKeyPath(const std::string& yaml_text,
                                            const std::string& source_name,
                                            const std::vector<SceneOverride>& overrides,
                                            const std::string& pattern, const std::string& origin);

/// Replaces the time settings (e.g. from --duration/--dt) and checks them again. `origin`
/// names where the new values came from in messages. Throws InputError.
void OverrideTime(const TimeConfig& time, const std::string& origin, Scene* scene);

/// The keys a scene file may have at its top level.
const std::vector<std::string>& SceneTopLevelKeys();

/// The scene with every default written out, in the same format; ParseScene reads it back to
/// an identical scene, so a run can be repeated from its directory.
std::string ResolvedSceneYaml(const Scene& scene);

/// "FILE:LINE:COL: KEY" of the `model` key that chose `robot`'s model, or the robot's key path
/// when it has the default model, for messages about that model file.
std::string ModelOrigin(const Scene& scene, const RobotSpec& robot);

}  // namespace formation
