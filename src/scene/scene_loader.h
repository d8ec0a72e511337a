#pragma once
// Reading and writing scene files (YAML). The format is documented in scenes/README.md.

#include <string>

#include "scene/scene.h"

namespace formation {

/// Reads and validates the scene file at `path`. Throws InputError naming the file, line,
/// key path, value and violated constraint.
Scene LoadSceneFile(const std::string& path);

/// Parses and validates scene text; `source_name` stands for the file name in messages.
Scene ParseScene(const std::string& yaml_text, const std::string& source_name);

/// Replaces the time settings (e.g. from --duration/--dt) and checks them again. `origin`
/// names where the new values came from in messages. Throws InputError.
void OverrideTime(const TimeConfig& time, const std::string& origin, Scene* scene);

/// The scene with every default written out, in the same format; ParseScene reads it back to
/// an identical scene, so a run can be repeated from its directory.
std::string ResolvedSceneYaml(const Scene& scene);

}  // namespace formation
