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
/// Under top-level keys that start with `bases_prefix` (non-empty; "x-" in a scene, as in
/// Docker Compose files), which hold the bases and which the caller drops, no origins are
/// recorded: a chain of N bases each merging the one before would otherwise record N²/2.
/// Time and memory grow with the merged document's size.
void ResolveMergeKeys(yaml::Node root, const std::string& source,
                      std::map<std::string, std::string>* origins,
                      const std::string& bases_prefix);

}  // namespace formation
