#pragma once
// YAML merge keys (`<<: *base`, `<<: [*a, *b]`), which the parser reads as a plain key "<<":
// each is replaced by the keys of the mapping(s) it names that the mapping does not set
// itself (the first of a list wins), as YAML 1.1's merge type defines them.

#include <map>
#include <string>

#include "input/yaml_tree.h"

namespace formation {

/// Resolves every merge key under `root` in place; merged values are copies, so that changing
/// one place (an override) never changes another. A copy has no line of its own, so for each
/// merged key path (followers[0].distance) `origins` gets where its value is written
/// ("scene.yaml:2:24, merged at 5:5"), as YamlReader takes them. Throws InputError naming
/// `source` and the line for a merge key whose value is not a mapping or a list of mappings,
/// and for merges that would expand beyond a sane size (a "billion laughs" document).
void ResolveMergeKeys(yaml::Node root, const std::string& source,
                      std::map<std::string, std::string>* origins);

}  // namespace formation
