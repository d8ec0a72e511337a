#include "input/yaml_merge.h"

#include <string>
#include <unordered_set>
#include <vector>

#include "common/error.h"

namespace formation {
namespace {

// Nodes copied by merges at most: far beyond a scene of 1e5 robots with a base each, and far
// below what aliases nested a dozen deep would expand to.
constexpr long kMaxMergedNodes = 5'000'000;
// Mappings nested deeper than this are no scene (and would overflow the stack).
constexpr int kMaxDepth = 200;

std::string LineAndColumn(const yaml::Node& node) {
  return std::to_string(node.mark().line + 1) + ":" + std::to_string(node.mark().column + 1);
}

std::string Where(const std::string& source, const yaml::Node& node) {
  return source + ":" + LineAndColumn(node);
}

long NodeCount(const yaml::Node& node, long limit) {
  long count = 1;
  if (node.IsMap()) {
    for (const auto& entry : node) {
      count += NodeCount(entry.second, limit - count);
      if (count > limit) return count;
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      count += NodeCount(item, limit - count);
      if (count > limit) return count;
    }
  }
  return count;
}

struct Merging {
  const std::string& source;
  std::map<std::string, std::string>* origins;
  const std::string& bases_prefix;
  long merged = 0;  // nodes copied so far
  // Mappings and lists resolved already: an alias names its anchor's node, which is resolved
  // once, so that a chain of bases each merging the one before costs its output, not its
  // output times its length.
  std::unordered_set<const void*> resolved;
};

std::string Child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

void Resolve(yaml::Node node, const std::string& path, int depth, Merging* merging) {
  const std::string& source = merging->source;
  if (depth > kMaxDepth) {
    throw InputError(Where(source, node) + ": nested more than " + std::to_string(kMaxDepth) +
                     " levels deep");
  }
  if ((node.IsSequence() || node.IsMap()) && !merging->resolved.insert(node.identity()).second) {
    return;
  }
  if (node.IsSequence()) {
    size_t index = 0;
    for (yaml::Node item : node) {
      Resolve(item, path + "[" + std::to_string(index++) + "]", depth + 1, merging);
    }
    return;
  }
  if (!node.IsMap()) return;
  for (auto entry : node) {
    if (entry.first.IsScalar()) {
      Resolve(entry.second, Child(path, entry.first.Scalar()), depth + 1, merging);
    }
  }
  const yaml::Node merge = node["<<"];
  if (!merge) return;
  // The key's own line: an alias's node has the line of the anchor it names.
  yaml::Node merge_key;
  for (const auto& entry : node) {
    if (entry.first.IsScalar() && entry.first.Scalar() == "<<") merge_key = entry.first;
  }
  std::vector<yaml::Node> bases;
  if (merge.IsMap()) {
    bases.push_back(merge);
  } else if (merge.IsSequence()) {
    for (const yaml::Node& base : merge) bases.push_back(base);
  }
  for (const yaml::Node& base : bases) {
    if (!base.IsMap()) bases.clear();
  }
  if (bases.empty()) {
    throw InputError(Where(source, merge_key) +
                     ": <<: a merge key takes a mapping or a list of mappings (e.g. <<: *base "
                     "with base: &base {...})");
  }
  std::unordered_set<std::string> keys;
  for (const auto& entry : node) {
    if (entry.first.IsScalar()) keys.insert(entry.first.Scalar());
  }
  for (const yaml::Node& base : bases) {
    for (const auto& entry : base) {
      const std::string& key = entry.first.Scalar();
      if (key == "<<" || !keys.insert(key).second) continue;
      merging->merged += NodeCount(entry.second, kMaxMergedNodes);
      if (merging->merged > kMaxMergedNodes) {
        throw InputError(Where(source, merge_key) + ": merge keys expand to more than " +
                         std::to_string(kMaxMergedNodes) + " values");
      }
      node.Append(entry.first, entry.second.Clone());
      if (path.rfind(merging->bases_prefix, 0) != 0) {
        (*merging->origins)[Child(path, key)] =
            Where(source, entry.second) + ", merged at " + LineAndColumn(merge_key);
      }
    }
  }
  node.Remove("<<");
}

}  // namespace

void ResolveMergeKeys(yaml::Node root, const std::string& source,
                      std::map<std::string, std::string>* origins,
                      const std::string& bases_prefix) {
  FORMATION_DEMAND(!bases_prefix.empty());
  Merging merging{source, origins, bases_prefix, 0, {}};
  Resolve(root, "", 0, &merging);
}

}  // namespace formation
