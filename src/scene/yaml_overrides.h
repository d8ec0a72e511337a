#pragma once
// Applying SceneOverrides to a parsed YAML document; internal to the scene library.

#include "input/yaml_tree.h"

#include <map>
#include <string>
#include <vector>

#include "scene/overrides.h"

namespace formation {

/// Puts each override's value at its key path in `root`, in order (a later one wins), making
/// the mappings a path needs on the way. Records in *origins, for each concrete key path
/// written or made, the override's origin. Throws InputError naming the override for a path
/// that matches nothing (an index beyond a list, [*] of no list, a key inside a value that is
/// not a mapping) or a value that is not YAML.
void ApplyOverrides(const std::vector<SceneOverride>& overrides, yaml::Node* root,
                    std::map<std::string, std::string>* origins);

/// The concrete key paths `pattern` matches in `root` ([*] expanded over the lists there).
/// Throws InputError like ApplyOverrides.
std::vector<std::string> ExpandKeyPath(const yaml::Node& root, const std::string& pattern,
                                       const std::string& origin);

}  // namespace formation
