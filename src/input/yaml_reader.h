#pragma once
// Reading YAML input files (scenes, robot models, sweeps) with messages that name the file, line,
// column, key path, value and the violated constraint. Internal to the libraries that parse
// YAML; nothing outside them sees the YAML tree (input/yaml_tree.h).

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/number_format.h"
#include "input/expression.h"
#include "input/yaml_tree.h"

namespace formation {

/// Levenshtein distance, for "did you mean" suggestions.
inline int EditDistance(const std::string& a, const std::string& b) {
  std::vector<int> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (size_t j = 1; j <= b.size(); ++j) {
      const int above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// The first document of `text` (read from `source`). Throws InputError
/// ("SOURCE:LINE:COL: not valid YAML: ...") for text that is not YAML or passes `limits`.
inline yaml::Node LoadYaml(const std::string& text, const std::string& source,
                           const yaml::Limits* limits = nullptr) {
  yaml::Node root;
  yaml::ParseError error;
  if (!yaml::Parse(text, &root, &error, limits)) {
    throw InputError(source + ":" + std::to_string(error.mark.line + 1) + ":" +
                     std::to_string(error.mark.column + 1) + ": " +
                     (error.limit ? "" : "not valid YAML: ") + error.problem);
  }
  return root;
}

/// Reads one YAML document, carrying the file name so every message can say where it is.
class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}
  /// `override_origins`: for each key path that a SceneOverride wrote or made, its origin;
  /// messages about it or anything below it name that origin instead of a line of the file.
  YamlReader(std::string source, std::map<std::string, std::string> override_origins)
      : source_(std::move(source)), override_origins_(std::move(override_origins)) {}

  // "file:line:col: key_path" for messages about `node`, or "origin: key_path" when an
  // override put it there.
  std::string Where(const yaml::Node& node, const std::string& key_path) const {
    if (const std::string* origin = OverrideOrigin(key_path)) return *origin + ": " + key_path;
    const yaml::Mark mark = node.mark();
    std::string where = source_;
    if (mark.line >= 0) {
      where += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
    }
    return where + ": " + (key_path.empty() ? std::string("(top level)") : key_path);
  }

  [[noreturn]] void Fail(const yaml::Node& node, const std::string& key_path,
                         const std::string& problem) const {
    throw InputError(Where(node, key_path) + ": " + problem);
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  void RequireMap(const yaml::Node& node, const std::string& path) const {
    if (!node.IsMap()) Fail(node, path, "expected a mapping of keys, got " + Describe(node));
  }

  // Every key of `node` must be one of `allowed`; unknown keys usually are typos.
  void CheckKeys(const yaml::Node& node, const std::string& path,
                 const std::vector<std::string>& allowed) const {
    RequireMap(node, path);
    const std::vector<yaml::Entry>& entries = node.entries();
    for (size_t i = 0; i < entries.size(); ++i) {
      const yaml::Node& key_node = entries[i].first;
      if (!key_node.IsScalar()) Fail(key_node, path, "keys must be plain names");
      const std::string& key = key_node.Scalar();
      // Mappings are a handful of keys: a scan of the earlier ones costs less than a set, which
      // a scene of 10^4 robots notices.
      for (size_t j = 0; j < i; ++j) {
        if (entries[j].first.Scalar() == key) Fail(key_node, Join(path, key), "duplicate key");
      }
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string best;
      int best_distance = 3;
      for (const std::string& candidate : allowed) {
        const int distance = EditDistance(key, candidate);
        if (distance < best_distance) best = candidate, best_distance = distance;
      }
      std::string known;
      for (const std::string& candidate : allowed) known += (known.empty() ? "" : ", ") + candidate;
      Fail(key_node, Join(path, key),
           "unknown key" + (best.empty() ? "" : " (did you mean '" + best + "'?)") +
               "; allowed here: " + known);
    }
  }

  yaml::Node Require(const yaml::Node& map, const std::string& path, const std::string& key) const {
    const yaml::Node child = map[key];
    if (!child) Fail(map, path, "missing required key '" + key + "'");
    return child;
  }

  static bool DecodeNumber(const yaml::Node& node, double* value) {
    return yaml::DecodeNumber(node.Scalar(), value);
  }

  double Number(const yaml::Node& node, const std::string& path) const {
    if (!node.IsScalar()) Fail(node, path, "expected a number, got " + Describe(node));
    const std::string& text = node.Scalar();
    double value = 0.0;
    if (!DecodeNumber(node, &value)) {
      // A constant expression such as "pi/4" reads better than 0.7853981634.
      std::optional<double> constant = ConstantExpression(text);
      if (!constant) {
        double ignored = 0.0;
        const auto parsed = std::from_chars(text.data(), text.data() + text.size(), ignored);
        if (parsed.ec == std::errc::result_out_of_range) {
          Fail(node, path, "= " + text + ": beyond the range of a double (about 1.8e308)");
        }
        Fail(node, path, "= " + Quoted(text) + ": expected a number");
      }
      value = *constant;
    }
    if (!std::isfinite(value)) Fail(node, path, "= " + text + ": must be a finite number");
    return value;
  }

  // Reads `key` of `map` into *value when present, checking `constraint` (text shown when the
  // check fails, e.g. "> 0").
  void OptionalNumber(const yaml::Node& map, const std::string& path, const std::string& key,
                      double* value, const std::function<bool(double)>& check = nullptr,
                      const std::string& constraint = "") const {
    const yaml::Node child = map[key];
    if (!child) return;
    const std::string child_path = Join(path, key);
    const double read = Number(child, child_path);
    if (check && !check(read)) {
      Fail(child, child_path,
           "= " + child.Scalar() + ". Violated constraint: " + key + " " + constraint);
    }
    *value = read;
  }

  std::string String(const yaml::Node& node, const std::string& path) const {
    if (!node.IsScalar()) Fail(node, path, "expected a text value, got " + Describe(node));
    return node.Scalar();
  }

  // Reads `key` of `map` into *value when present: one of the named `choices`.
  template <typename Enum>
  void OptionalChoice(const yaml::Node& map, const std::string& path, const std::string& key,
                      const std::vector<std::pair<std::string, Enum>>& choices, Enum* value) const {
    const yaml::Node child = map[key];
    if (!child) return;
    const std::string child_path = Join(path, key);
    const std::string text = String(child, child_path);
    std::string names;
    for (size_t i = 0; i < choices.size(); ++i) {
      if (choices[i].first == text) {
        *value = choices[i].second;
        return;
      }
      names += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i].first;
    }
    Fail(child, child_path, "= " + Quoted(text) + ": expected " + names);
  }

  // Reads `key` of `map` when present: a number (or constant expression) into *value, checked
  // like OptionalNumber, or an expression in t into *expression with its value at t = 0 into
  // *value (checked the same; the caller checks the rest of the run).
  void OptionalNumberOrExpression(const yaml::Node& map, const std::string& path,
                                  const std::string& key, double* value, std::string* expression,
                                  const std::function<bool(double)>& check,
                                  const std::string& constraint) const {
    const yaml::Node child = map[key];
    if (!child) return;
    const std::string child_path = Join(path, key);
    double ignored = 0.0;
    if (!child.IsScalar() || DecodeNumber(child, &ignored) ||
        ConstantExpression(child.Scalar())) {
      expression->clear();
      OptionalNumber(map, path, key, value, check, constraint);
      return;
    }
    const std::string text = child.Scalar();
    if (const std::string error = ExpressionError(text); !error.empty()) {
      Fail(child, child_path,
           "= " + Quoted(text) + ": expected a number or an expression in t (" + error + ")");
    }
    const Expression compiled(text, Where(child, child_path));
    const double at_start = compiled.Evaluate(0.0);
    if (!std::isfinite(at_start) || (check && !check(at_start))) {
      Fail(child, child_path,
           "= " + Quoted(text) + " is " + FormatNumber(at_start) +
               " at t = 0. Violated constraint: " + key + " " + constraint);
    }
    *value = at_start;
    *expression = text;
    expression_origins_.emplace(text, Where(child, child_path));
  }

  // An expression in t, given as text or as a plain number.
  void OptionalExpression(const yaml::Node& map, const std::string& path, const std::string& key,
                          std::string* text) const {
    const yaml::Node child = map[key];
    if (!child) return;
    const std::string child_path = Join(path, key);
    *text = String(child, child_path);
    CheckExpression(*text, Where(child, child_path));
    expression_origins_.emplace(*text, Where(child, child_path));
  }

  const std::string& source() const { return source_; }
  /// "FILE:LINE:COL: KEY" of each expression text's first occurrence, for errors found later
  /// (an expression that is finite when parsed but not at some t of the run).
  const std::map<std::string, std::string>& expression_origins() const {
    return expression_origins_;
  }

 private:
  // The origin of the override that wrote `key_path` or the nearest path above it.
  const std::string* OverrideOrigin(std::string key_path) const {
    if (override_origins_.empty()) return nullptr;
    while (!key_path.empty()) {
      const auto found = override_origins_.find(key_path);
      if (found != override_origins_.end()) return &found->second;
      const size_t cut = key_path.find_last_of(".[");
      key_path.resize(cut == std::string::npos ? 0 : cut);
    }
    return nullptr;
  }

  static std::string Describe(const yaml::Node& node) {
    if (node.IsMap()) return "a mapping";
    if (node.IsSequence()) return "a list";
    if (node.IsNull()) return "nothing (null)";
    return Quoted(node.Scalar());
  }

  static std::optional<double> ConstantExpression(const std::string& text) {
    try {
      Expression expression(text, "");
      if (!expression.is_constant()) return std::nullopt;
      return expression.Evaluate(0.0);
    } catch (const InputError&) {
      return std::nullopt;
    }
  }

  std::string source_;
  std::map<std::string, std::string> override_origins_;
  // Filled while reading; a record of where things were, not state the reading depends on.
  mutable std::map<std::string, std::string> expression_origins_;
};

}  // namespace formation
