#include "sweep/sweep_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "common/error.h"
#include "common/hash.h"
#include "common/input_file.h"
#include "common/number_format.h"
#include "common/random.h"
#include "formation_version.h"
#include "input/yaml_reader.h"
#include "run/backends.h"
#include "scene/scene_loader.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

// More cases than this is a mistake in a sweep file (a grid key too many), not a study.
constexpr long kMaxCases = 1000000;
// Sweep files are short; anything larger is the wrong file.
constexpr std::uintmax_t kMaxSweepBytes = 4u << 20;
// Grid points whose first sample is resolved before anything runs, so that a value the scene
// rejects is reported up front; beyond this a bad value shows as that case's failure.
constexpr long kPointsCheckedUpFront = 1000;

bool IsVariableName(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

bool IsSceneKeyPath(const std::string& key_path) {
  const std::string first = key_path.substr(0, key_path.find_first_of(".["));
  const std::vector<std::string>& keys = SceneTopLevelKeys();
  return std::find(keys.begin(), keys.end(), first) != keys.end();
}

// The closest scene key to `name`, for "did you mean".
std::string ClosestSceneKey(const std::string& name) {
  const std::string first = name.substr(0, name.find_first_of(".["));
  std::string best;
  int best_distance = 3;
  for (const std::string& key : SceneTopLevelKeys()) {
    const int distance = EditDistance(first, key);
    if (distance < best_distance) best = key, best_distance = distance;
  }
  return best;
}

std::string ScalarText(const YamlReader& reader, const yaml::Node& node, const std::string& path) {
  if (!node.IsScalar()) {
    reader.Fail(node, path, "expected a number or a text value (a scalar)");
  }
  return node.Scalar();
}

// The scene key path written as `key_node` in `section` (set, template, random.draw), and in
// *origin where it is for messages. Throws InputError for a bad path or one that is no scene key.
std::string SceneKeyPath(const YamlReader& reader, const yaml::Node& key_node,
                         const std::string& section, std::string* origin) {
  const std::string key = reader.String(key_node, section);
  const std::string path = section + "." + key;
  *origin = reader.Where(key_node, path);
  ParseKeyPath(key, *origin);
  if (!IsSceneKeyPath(key)) {
    reader.Fail(
        key_node, path,
        "is not a scene key (a scene has " + NameList(SceneTopLevelKeys(), 11) + " at its top)");
  }
  return key;
}

// Overrides from a mapping of key paths to values (`set:`), in file order.
void ReadSet(const YamlReader& reader, const yaml::Node& node, std::vector<SceneOverride>* set) {
  reader.RequireMap(node, "set");
  for (const auto& entry : node) {
    SceneOverride change;
    change.key_path = SceneKeyPath(reader, entry.first, "set", &change.origin);
    change.value = yaml::FlowText(entry.second);
    set->push_back(change);
  }
}

void ReadGrid(const YamlReader& reader, const yaml::Node& node, std::vector<GridKey>* grid) {
  reader.RequireMap(node, "grid");
  if (node.size() == 0) reader.Fail(node, "grid", "is empty: give at least one key and values");
  std::set<std::string> seen;
  for (const auto& entry : node) {
    GridKey key;
    key.name = reader.String(entry.first, "grid");
    const std::string path = "grid." + key.name;
    key.origin = reader.Where(entry.first, path);
    if (!seen.insert(key.name).second) reader.Fail(entry.first, path, "duplicate key");
    key.is_scene_key = IsSceneKeyPath(key.name);
    if (key.is_scene_key) {
      ParseKeyPath(key.name, key.origin);
    } else if (!IsVariableName(key.name)) {
      const std::string closest = ClosestSceneKey(key.name);
      reader.Fail(entry.first, path,
                  "is neither a scene key" +
                      (closest.empty() ? std::string() : " (did you mean '" + closest + "'?)") +
                      " nor a variable name (letters, digits and _)");
    }
    if (!entry.second.IsSequence() || entry.second.size() == 0) {
      reader.Fail(entry.second, path, "expected a non-empty list of values");
    }
    for (size_t i = 0; i < entry.second.size(); ++i) {
      key.values.push_back(
          ScalarText(reader, entry.second[i], path + "[" + std::to_string(i) + "]"));
    }
    grid->push_back(key);
  }
}

void ReadTemplates(const YamlReader& reader, const yaml::Node& node,
                   const std::vector<GridKey>& grid, std::vector<TemplateKey>* templates) {
  reader.RequireMap(node, "template");
  for (const auto& entry : node) {
    TemplateKey key;
    key.key_path = SceneKeyPath(reader, entry.first, "template", &key.origin);
    const std::string path = "template." + key.key_path;
    key.text = ScalarText(reader, entry.second, path);
    for (size_t open = key.text.find('{'); open != std::string::npos;
         open = key.text.find('{', open + 1)) {
      const size_t close = key.text.find('}', open);
      if (close == std::string::npos) reader.Fail(entry.second, path, "a '{' without its '}'");
      const std::string name = key.text.substr(open + 1, close - open - 1);
      const bool known =
          std::any_of(grid.begin(), grid.end(), [&](const GridKey& g) { return g.name == name; });
      if (!known) {
        std::vector<std::string> names;
        for (const GridKey& g : grid) names.push_back(g.name);
        reader.Fail(entry.second, path,
                    "{" + name + "} names no grid key; the grid has " + NameList(names, 10));
      }
    }
    templates->push_back(key);
  }
}

void ReadRandom(const YamlReader& reader, const yaml::Node& node, Sweep* sweep) {
  reader.CheckKeys(node, "random", {"samples", "seed", "draw"});
  double samples = 1.0, seed = 0.0;
  reader.OptionalNumber(
      node, "random", "samples", &samples,
      [](double v) { return v >= 1.0 && v <= kMaxCases && v == std::floor(v); },
      "a whole number in [1, 1e6]");
  reader.OptionalNumber(
      node, "random", "seed", &seed,
      [](double v) { return v >= 0.0 && v < 9.007199254740992e15 && v == std::floor(v); },
      "a whole number in [0, 2^53)");
  sweep->samples = static_cast<long>(samples);
  sweep->seed = static_cast<std::uint64_t>(seed);
  const yaml::Node draw = node["draw"];
  if (!draw) return;
  reader.RequireMap(draw, "random.draw");
  for (const auto& entry : draw) {
    DrawKey key;
    key.pattern = SceneKeyPath(reader, entry.first, "random.draw", &key.origin);
    const std::string path = "random.draw." + key.pattern;
    reader.RequireMap(entry.second, path);
    if (entry.second.size() != 1) {
      reader.Fail(entry.second, path,
                  "expected one distribution: {uniform: [low, high]} or "
                  "{normal: [mean, std]}");
    }
    const std::string kind = reader.String(entry.second.begin()->first, path);
    const yaml::Node parameters = entry.second.begin()->second;
    const std::string parameters_path = path + "." + kind;
    if (kind != "uniform" && kind != "normal") {
      reader.Fail(entry.second.begin()->first, parameters_path,
                  "unknown distribution; expected uniform or normal");
    }
    key.kind = kind == "uniform" ? DrawKey::Kind::kUniform : DrawKey::Kind::kNormal;
    if (!parameters.IsSequence() || parameters.size() != 2) {
      reader.Fail(parameters, parameters_path,
                  kind == "uniform" ? "expected [low, high]" : "expected [mean, std]");
    }
    key.a = reader.Number(parameters[0], parameters_path + "[0]");
    key.b = reader.Number(parameters[1], parameters_path + "[1]");
    if (key.kind == DrawKey::Kind::kUniform && !(key.a < key.b)) {
      reader.Fail(parameters, parameters_path, "low must be below high");
    }
    if (key.kind == DrawKey::Kind::kNormal && !(key.b >= 0.0)) {
      reader.Fail(parameters, parameters_path, "std must be >= 0");
    }
    sweep->draws.push_back(key);
  }
}

std::string Substitute(const TemplateKey& key, const Sweep& sweep,
                       const std::vector<std::string>& point_values) {
  std::string text;
  for (size_t i = 0; i < key.text.size(); ++i) {
    if (key.text[i] != '{') {
      text += key.text[i];
      continue;
    }
    const size_t close = key.text.find('}', i);
    const std::string name = key.text.substr(i + 1, close - i - 1);
    for (size_t g = 0; g < sweep.grid.size(); ++g) {
      if (sweep.grid[g].name == name) text += point_values[g];
    }
    i = close;
  }
  return text;
}

// scene: the file (relative to the sweep's), its text, and the hash a resolved sweep checks.
void ReadSweepScene(const YamlReader& reader, const yaml::Node& root, const std::string& path,
                    Sweep* sweep) {
  const yaml::Node scene = reader.Require(root, "", "scene");
  fs::path scene_path = reader.String(scene, "scene");
  if (scene_path.is_relative()) scene_path = fs::path(path).parent_path() / scene_path;
  sweep->scene_path = fs::absolute(scene_path).lexically_normal().string();
  try {
    sweep->scene_text = ReadInputFile(sweep->scene_path, "scene file", 64u << 20);
  } catch (const InputError& error) {
    reader.Fail(scene, "scene", error.what());
  }
  sweep->scene_hash = Fnv1a64(sweep->scene_text);
  if (const yaml::Node hash = root["scene_hash"]) {
    // A resolved sweep (DIR/sweep->yaml) records the scene it was made for.
    if (reader.String(hash, "scene_hash") != sweep->scene_hash) {
      reader.Fail(hash, "scene_hash",
                  sweep->scene_path + " has changed since this sweep was made (now " +
                      sweep->scene_hash + "); its cases would not be comparable");
    }
  }
}

// backends: known names, each once.
void ReadSweepBackends(const YamlReader& reader, const yaml::Node& backends, Sweep* sweep) {
  if (!backends.IsSequence() || backends.size() == 0) {
    reader.Fail(backends, "backends", "expected a non-empty list, e.g. [ideal, bullet]");
  }
  sweep->backends.clear();
  for (size_t i = 0; i < backends.size(); ++i) {
    const std::string item_path = "backends[" + std::to_string(i) + "]";
    const std::string name = reader.String(backends[i], item_path);
    const std::vector<Backend>& known = Backends();
    if (std::none_of(known.begin(), known.end(),
                     [&](const Backend& backend) { return backend.name == name; })) {
      reader.Fail(backends[i], item_path,
                  "= " + Quoted(name) + ": unknown backend; available: " + BackendNames());
    }
    if (std::find(sweep->backends.begin(), sweep->backends.end(), name) != sweep->backends.end()) {
      reader.Fail(backends[i], item_path, "is listed twice");
    }
    sweep->backends.push_back(name);
  }
}

// Every grid variable changes something (a scene key, or a template that names it), and none
// takes the name of a column results.csv always has.
void CheckGridVariables(const Sweep& sweep) {
  for (const GridKey& key : sweep.grid) {
    // results.csv has columns of these names already: a variable of one would be a second
    // column of the same name.
    for (const char* column : {"case", "backend", "law", "status", "steps", "message"}) {
      if (key.name == column) {
        throw InputError(key.origin + ": the variable " + key.name +
                         " has the name of a column results.csv always has; call it "
                         "otherwise (e.g. follower_law or which_" +
                         key.name + ")");
      }
    }
    const bool used =
        key.is_scene_key ||
        std::any_of(sweep.templates.begin(), sweep.templates.end(), [&](const TemplateKey& t) {
          return t.text.find("{" + key.name + "}") != std::string::npos;
        });
    if (!used) {
      throw InputError(key.origin + ": the variable " + key.name +
                       " is no scene key and no template uses it, so it would change nothing");
    }
  }
}

// The number of grid points and cases, within the bound.
void CountCases(const YamlReader& reader, const yaml::Node& root, Sweep* sweep) {
  double points = 1.0;
  for (const GridKey& key : sweep->grid) points *= static_cast<double>(key.values.size());
  const double cases = points * static_cast<double>(sweep->samples);
  if (cases > kMaxCases) {
    reader.Fail(root["grid"] ? root["grid"] : root, root["grid"] ? "grid" : "random",
                "makes " + FormatNumber(cases) + " cases (" + FormatNumber(points) +
                    " grid points × " + std::to_string(sweep->samples) +
                    " samples); at most 1e6 are supported");
  }
  sweep->grid_points = static_cast<long>(points);
  sweep->cases = static_cast<long>(cases);
}

// Every key path and the values of the first grid points, checked before anything runs.
void CheckCasesUpFront(Sweep* sweep) {
  // Draws with [*] stand for one key per list entry of the scene (after `set`).
  for (DrawKey& key : sweep->draws) {
    key.paths = ExpandSceneKeyPath(sweep->scene_text, sweep->scene_path, sweep->set, key.pattern,
                                   key.origin);
  }
  const Scene first = ParseScene(sweep->scene_text, sweep->scene_path,
                                 ResolveCase(*sweep, 0).overrides, {}, sweep->laws);
  for (const RobotSpec& robot : first.robots) sweep->robots.push_back(robot.name);
  for (long point = 1; point < std::min(sweep->grid_points, kPointsCheckedUpFront); ++point) {
    ParseScene(sweep->scene_text, sweep->scene_path,
               ResolveCase(*sweep, point * sweep->samples).overrides, {}, sweep->laws);
  }
}

}  // namespace

bool Sweep::compares() const { return backends.size() >= 2; }

std::vector<std::string> Sweep::compare_rows() const {
  std::vector<std::string> rows;
  for (size_t k = 1; k < backends.size(); ++k) {
    rows.push_back(k == 1 ? "compare" : "compare_" + backends[k]);
  }
  return rows;
}

std::vector<std::string> Sweep::value_columns() const {
  std::vector<std::string> columns;
  for (const GridKey& key : grid) columns.push_back(key.name);
  for (const DrawKey& key : draws)
    columns.insert(columns.end(), key.paths.begin(), key.paths.end());
  return columns;
}

std::vector<std::string> GridPointValues(const Sweep& sweep, long point) {
  std::vector<std::string> values(sweep.grid.size());
  for (size_t g = sweep.grid.size(); g-- > 0;) {
    const long size = static_cast<long>(sweep.grid[g].values.size());
    values[g] = sweep.grid[g].values[static_cast<size_t>(point % size)];
    point /= size;
  }
  return values;
}

SweepCase ResolveCase(const Sweep& sweep, long index) {
  FORMATION_DEMAND(index >= 0 && index < sweep.cases);
  SweepCase result;
  result.index = index;
  result.grid_point = index / sweep.samples;
  result.sample = index % sweep.samples;
  const std::vector<std::string> point = GridPointValues(sweep, result.grid_point);
  result.values = point;
  result.overrides = sweep.set;
  const std::string case_origin = " (case " + std::to_string(index) + ")";
  for (size_t g = 0; g < sweep.grid.size(); ++g) {
    if (!sweep.grid[g].is_scene_key) continue;
    result.overrides.push_back(
        {sweep.grid[g].name, point[g], sweep.grid[g].origin + " = " + point[g] + case_origin});
  }
  for (const TemplateKey& key : sweep.templates) {
    const std::string text = Substitute(key, sweep, point);
    // Quoted, so that the text stays one scalar whatever the values made of it.
    result.overrides.push_back(
        {key.key_path, JsonString(text), key.origin + " = " + Quoted(text) + case_origin});
  }
  // Each case's own stream: the same draws whichever shard or job runs it.
  SeededRandom random(sweep.seed, static_cast<std::uint64_t>(index));
  for (const DrawKey& key : sweep.draws) {
    for (const std::string& path : key.paths) {
      const double value = key.kind == DrawKey::Kind::kUniform
                               ? key.a + (key.b - key.a) * random.Uniform()
                               : key.a + key.b * random.Normal();
      const std::string text = FormatNumber(value);
      result.values.push_back(text);
      result.overrides.push_back(
          {path, text, key.origin + ": " + path + " = " + text + case_origin});
    }
  }
  return result;
}

Sweep LoadSweepFile(const std::string& path, const std::vector<SceneOverride>& extra_set,
                    const std::shared_ptr<const LawCatalog>& laws) {
  const std::string text = ReadInputFile(path, "sweep file", kMaxSweepBytes);
  const yaml::Node root = LoadYaml(text, path);
  const YamlReader reader(path);
  if (!root || root.IsNull()) throw InputError(path + ": the sweep file is empty");
  reader.CheckKeys(
      root, "",
      {"name", "scene", "scene_hash", "backends", "set", "grid", "template", "random", "outputs"});
  Sweep sweep;
  sweep.laws = laws;
  sweep.source_path = path;
  sweep.name = root["name"] ? reader.String(root["name"], "name") : fs::path(path).stem().string();

  ReadSweepScene(reader, root, path, &sweep);

  if (const yaml::Node backends = root["backends"]) ReadSweepBackends(reader, backends, &sweep);
  if (const yaml::Node set = root["set"]) ReadSet(reader, set, &sweep.set);
  for (const SceneOverride& change : extra_set) {
    // A later setting of the same key replaces the earlier one, at the end of the order.
    sweep.set.erase(
        std::remove_if(sweep.set.begin(), sweep.set.end(),
                       [&](const SceneOverride& c) { return c.key_path == change.key_path; }),
        sweep.set.end());
    sweep.set.push_back(change);
  }
  if (const yaml::Node grid = root["grid"]) ReadGrid(reader, grid, &sweep.grid);
  if (const yaml::Node templates = root["template"]) {
    ReadTemplates(reader, templates, sweep.grid, &sweep.templates);
  }
  if (const yaml::Node random = root["random"]) ReadRandom(reader, random, &sweep);
  if (!root["grid"] && !root["random"]) {
    reader.Fail(root, "", "nothing to sweep: give a grid, a random section, or both");
  }
  CheckGridVariables(sweep);
  if (const yaml::Node outputs = root["outputs"]) {
    const std::string value = reader.String(outputs, "outputs");
    if (value != "summary" && value != "logs") {
      reader.Fail(outputs, "outputs", "= " + Quoted(value) + ": expected summary or logs");
    }
    sweep.write_logs = value == "logs";
  }

  CountCases(reader, root, &sweep);
  CheckCasesUpFront(&sweep);
  return sweep;
}

std::string ResolvedSweepYaml(const Sweep& sweep) {
  YAML::Emitter out;
  out << YAML::Comment("Resolved sweep (formation " + std::string(kFormationVersion) +
                       "): " + std::to_string(sweep.cases) +
                       " cases = " + std::to_string(sweep.grid_points) + " grid points x " +
                       std::to_string(sweep.samples) + " samples");
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << sweep.name;
  out << YAML::Key << "scene" << YAML::Value << YAML::DoubleQuoted << sweep.scene_path;
  out << YAML::Key << "scene_hash" << YAML::Value << sweep.scene_hash;
  out << YAML::Key << "backends" << YAML::Value << YAML::Flow << sweep.backends;
  if (!sweep.set.empty()) {
    out << YAML::Key << "set" << YAML::Value << YAML::BeginMap;
    for (const SceneOverride& change : sweep.set) {
      out << YAML::Key << change.key_path << YAML::Value << YAML::Load(change.value);
    }
    out << YAML::EndMap;
  }
  if (!sweep.grid.empty()) {
    out << YAML::Key << "grid" << YAML::Value << YAML::BeginMap;
    for (const GridKey& key : sweep.grid) {
      out << YAML::Key << key.name << YAML::Value << YAML::Flow << key.values;
    }
    out << YAML::EndMap;
  }
  if (!sweep.templates.empty()) {
    out << YAML::Key << "template" << YAML::Value << YAML::BeginMap;
    for (const TemplateKey& key : sweep.templates) {
      out << YAML::Key << key.key_path << YAML::Value << YAML::DoubleQuoted << key.text;
    }
    out << YAML::EndMap;
  }
  out << YAML::Key << "random" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "samples" << YAML::Value << sweep.samples;
  out << YAML::Key << "seed" << YAML::Value << sweep.seed;
  if (!sweep.draws.empty()) {
    out << YAML::Key << "draw" << YAML::Value << YAML::BeginMap;
    for (const DrawKey& key : sweep.draws) {
      out << YAML::Key << key.pattern << YAML::Value << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << (key.kind == DrawKey::Kind::kUniform ? "uniform" : "normal")
          << YAML::Value << YAML::Flow << YAML::BeginSeq << FormatNumber(key.a)
          << FormatNumber(key.b) << YAML::EndSeq << YAML::EndMap;
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "outputs" << YAML::Value << (sweep.write_logs ? "logs" : "summary");
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace formation
