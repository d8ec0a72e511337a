#pragma once
// Reading and writing scene files (YAML). The format is documented in scenes/README.md.

#include <string>
#include <vector>

#include "scene/overrides.h"
#include "scene/scene.h"

namespace formation {

/// Reads and validates the scene file at `path`. Throws InputError naming the file, line,
/// key path, value and violated constraint.
/// `overrides` are applied in order to the file's keys first and validated as if the file had
/// said so (messages about them name their origin, e.g. "--set controller.k=-1").
Scene LoadSceneFile(const std::string& path, const std::vector<SceneOverride>& overrides = {});

/// Parses and validates scene text; `source_name` stands for the file name in messages.
Scene ParseScene(const std::string& yaml_text, const std::string& source_name,
                 const std::vector<SceneOverride>& overrides = {});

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
