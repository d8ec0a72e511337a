#pragma once
// Changes to a scene given outside its file: `--set KEY=VALUE` on the command line and the
// keys a sweep varies. A key path names scene keys with dots, list entries with [N] and every
// entry of a list with [*]: controller.k, followers[1].distance, followers[*].start.v.

#include <string>
#include <vector>

namespace formation {

/// One change: the value (YAML text) to put at a key path, and where the change came from.
struct SceneOverride {
  std::string key_path;  ///< e.g. "followers[*].start.v"
  std::string value;     ///< YAML text, e.g. "0", "2*sin(t)", "{x: 1, y: 2}"
  std::string origin;    ///< names it in messages, e.g. "--set followers[*].start.v=0"
};

/// One part of a key path: a mapping key, or a list entry (index ≥ 0, or every entry).
struct KeyPathPart {
  std::string key;  ///< "" for a list entry
  long index = -1;  ///< the entry; −1 with an empty key = every entry ([*])
  bool is_key() const { return !key.empty(); }
};

/// Splits "followers[*].start.v" into its parts. Throws InputError naming `origin`.
std::vector<KeyPathPart> ParseKeyPath(const std::string& key_path, const std::string& origin);

/// The key path again from its parts ("followers[1].start.v").
std::string KeyPathText(const std::vector<KeyPathPart>& parts);

/// Reads `--set` text "KEY=VALUE". Throws InputError for a missing '=' or a bad key path.
SceneOverride ParseSetOption(const std::string& text);

}  // namespace formation
