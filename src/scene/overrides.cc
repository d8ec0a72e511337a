#include "scene/overrides.h"

#include <cctype>

#include "common/error.h"
#include "scene/yaml_overrides.h"

namespace formation {
namespace {

bool IsNameCharacter(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

std::string PartText(const KeyPathPart& part) {
  if (part.is_key()) return part.key;
  return part.index < 0 ? "[*]" : "[" + std::to_string(part.index) + "]";
}

std::string Joined(const std::string& path, const KeyPathPart& part) {
  return part.is_key() && !path.empty() ? path + "." + part.key : path + PartText(part);
}

yaml::Node ParseValue(const SceneOverride& change) {
  yaml::Node value;
  yaml::ParseError error;
  if (!yaml::Parse(change.value, &value, &error)) {
    throw InputError(change.origin + ": the value is not valid YAML: " + error.problem);
  }
  return value;
}

std::string Describe(const yaml::Node& node) {
  if (node.IsMap()) return "a mapping";
  if (node.IsSequence()) return "a list of " + std::to_string(node.size());
  if (node.IsNull()) return "nothing";
  return "the value " + Quoted(node.Scalar());
}

// Walks `parts` from `node` (at `path`), calling `reach(parent, part, path)` at the last part
// of every matching path. `make` creates missing mappings on the way.
template <typename Reach>
void Walk(yaml::Node node, const std::vector<KeyPathPart>& parts, size_t at,
          const std::string& path, const std::string& origin, bool make,
          std::map<std::string, std::string>* origins, const Reach& reach) {
  const KeyPathPart& part = parts[at];
  const bool last = at + 1 == parts.size();
  const std::string here = Joined(path, part);
  if (part.is_key()) {
    if (!node.IsMap()) {
      throw InputError(origin + ": " + here +
                       " matches nothing: " + (path.empty() ? std::string("the document") : path) +
                       " is " + Describe(node) + ", not a mapping of keys");
    }
    if (last) return reach(node, part, here);
    yaml::Node child = node[part.key];
    if (!child) {
      if (!make) return;
      child = yaml::Node::NewMap();
      node.Set(part.key, child);
      (*origins)[here] = origin;
    }
    return Walk(child, parts, at + 1, here, origin, make, origins, reach);
  }
  if (!node.IsSequence()) {
    throw InputError(origin + ": " + here + " matches nothing: " + path + " is " + Describe(node) +
                     ", not a list");
  }
  const long size = static_cast<long>(node.size());
  if (part.index >= size) {
    throw InputError(origin + ": " + here + " matches nothing: " + path + " has " +
                     std::to_string(size) + " entries, [0] to [" + std::to_string(size - 1) + "]");
  }
  if (part.index < 0 && size == 0) {
    throw InputError(origin + ": " + here + " matches nothing: " + path + " is empty");
  }
  const long begin = part.index < 0 ? 0 : part.index;
  const long end = part.index < 0 ? size : part.index + 1;
  for (long i = begin; i < end; ++i) {
    KeyPathPart entry;
    entry.index = i;
    const std::string entry_path = Joined(path, entry);
    if (last) {
      reach(node, entry, entry_path);
    } else {
      Walk(node[static_cast<size_t>(i)], parts, at + 1, entry_path, origin, make, origins, reach);
    }
  }
}

}  // namespace

std::vector<KeyPathPart> ParseKeyPath(const std::string& key_path, const std::string& origin) {
  const auto fail = [&](const std::string& problem) -> std::vector<KeyPathPart> {
    throw InputError(origin + ": key path " + Quoted(key_path) + ": " + problem +
                     " (key paths look like controller.k, followers[1].distance or "
                     "followers[*].start.v)");
  };
  std::vector<KeyPathPart> parts;
  size_t i = 0;
  while (i < key_path.size() || parts.empty()) {
    if (i < key_path.size() && key_path[i] == '[') {
      if (parts.empty()) return fail("starts with a list index");
      const size_t close = key_path.find(']', i);
      if (close == std::string::npos) return fail("a '[' without its ']'");
      const std::string inside = key_path.substr(i + 1, close - i - 1);
      KeyPathPart part;
      if (inside != "*") {
        if (inside.empty() || inside.size() > 9 ||
            inside.find_first_not_of("0123456789") != std::string::npos) {
          return fail("[" + inside + "]: expected a list index (0, 1, ...) or *");
        }
        part.index = std::stol(inside);
      }
      parts.push_back(part);
      i = close + 1;
      continue;
    }
    if (!parts.empty()) {
      if (i >= key_path.size()) break;
      if (key_path[i] != '.') return fail("expected '.' or '[' after " + PartText(parts.back()));
      ++i;
    }
    const size_t begin = i;
    while (i < key_path.size() && IsNameCharacter(key_path[i])) ++i;
    if (i == begin) return fail(begin >= key_path.size() ? "ends without a key" : "an empty key");
    KeyPathPart part;
    part.key = key_path.substr(begin, i - begin);
    parts.push_back(part);
  }
  return parts;
}

std::string KeyPathText(const std::vector<KeyPathPart>& parts) {
  std::string text;
  for (const KeyPathPart& part : parts) text = Joined(text, part);
  return text;
}

SceneOverride ParseSetOption(const std::string& text) {
  const size_t equals = text.find('=');
  if (equals == std::string::npos) {
    throw InputError("--set " + Quoted(text) + ": expected KEY=VALUE, e.g. controller.k=6");
  }
  // The resolved scene.yaml lists each --set on a comment line of its own, and a raw line
  // break would end the comment there; inside a YAML value a newline is written "\n" anyway.
  for (size_t at = 0; at < text.size(); ++at) {
    const unsigned char c = static_cast<unsigned char>(text[at]);
    if (c < 0x20 || c == 0x7f) {
      throw InputError("--set " + Quoted(text) + ": holds a control character (byte " +
                       std::to_string(c) + " at offset " + std::to_string(at) +
                       "); a --set is one line: write a newline in a value as \"\\n\" in "
                       "double quotes");
    }
  }
  SceneOverride change;
  change.key_path = text.substr(0, equals);
  change.value = text.substr(equals + 1);
  change.origin = "--set " + text;
  ParseKeyPath(change.key_path, change.origin);
  return change;
}

void ApplyOverrides(const std::vector<SceneOverride>& overrides, yaml::Node* root,
                    std::map<std::string, std::string>* origins) {
  for (const SceneOverride& change : overrides) {
    const std::vector<KeyPathPart> parts = ParseKeyPath(change.key_path, change.origin);
    if (!*root || root->IsNull()) *root = yaml::Node::NewMap();
    Walk(*root, parts, 0, "", change.origin, true, origins,
         [&](yaml::Node parent, const KeyPathPart& part, const std::string& path) {
           // A value of its own for every place, so that no two places share a node.
           if (part.is_key()) {
             parent.Set(part.key, ParseValue(change));
           } else {
             parent.SetItem(static_cast<size_t>(part.index), ParseValue(change));
           }
           (*origins)[path] = change.origin;
         });
  }
}

std::vector<std::string> ExpandKeyPath(const yaml::Node& root, const std::string& pattern,
                                       const std::string& origin) {
  std::vector<std::string> paths;
  std::map<std::string, std::string> unused;
  // Keys the document lacks are made in a copy, as applying the path would make them.
  Walk(root.Clone(), ParseKeyPath(pattern, origin), 0, "", origin, true, &unused,
       [&](yaml::Node, const KeyPathPart&, const std::string& path) { paths.push_back(path); });
  return paths;
}

}  // namespace formation
