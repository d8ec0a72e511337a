#include "scene/law_schema.h"

#include <algorithm>
#include <cmath>
#include <cctype>

#include "common/error.h"
#include "common/number_format.h"
#include "formation/built_in_laws.h"

namespace formation {
namespace {

// The entry of a law's definition.
LawSchema SchemaOf(const LawDefinition& definition, bool built_in, const std::string& origin) {
  LawSchema schema;
  schema.name = definition.name;
  schema.description = definition.description;
  schema.keys = definition.keys;
  schema.output = definition.output;
  schema.follower_only = definition.follower_only;
  schema.built_in = built_in;
  schema.origin = origin;
  schema.warnings = definition.warnings;
  schema.chatter_hint = definition.chatter_hint;
  schema.make = definition.make;
  return schema;
}

bool IsIdentifier(const std::string& name) {
  if (name.empty() || name.size() > 64 || std::isdigit(static_cast<unsigned char>(name[0]))) {
    return false;
  }
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

}  // namespace

const std::vector<std::string>& SharedLawKeys() {
  static const std::vector<std::string> keys = {"v_min", "v_max", "omega_max", "direction"};
  return keys;
}

std::shared_ptr<const LawCatalog> BuiltInLaws() {
  static const std::shared_ptr<const LawCatalog> catalog = [] {
    auto built_in = std::make_shared<LawCatalog>();
    for (const LawDefinition& definition : BuiltInLawDefinitions()) {
      built_in->laws_.push_back(
          std::make_shared<const LawSchema>(SchemaOf(definition, true, "built in")));
    }
    return built_in;
  }();
  return catalog;
}

std::shared_ptr<const LawSchema> LawCatalog::Find(const std::string& name) const {
  for (const auto& schema : laws_) {
    if (schema->name == name) return schema;
  }
  return nullptr;
}

std::string LawCatalog::Names() const {
  std::string names;
  for (const auto& schema : laws_) names += (names.empty() ? "" : ", ") + schema->name;
  return names;
}

namespace {

// Robot `robot` described, `followed` saying whether some robot follows it.
LawRobot Describe(const Scene& scene, int robot, bool followed) {
  const RobotSpec& spec = scene.robots[static_cast<size_t>(robot)];
  LawRobot described;
  described.index = robot;
  described.name = spec.name;
  described.key_path = spec.key_path;
  described.follows = spec.follows_index;
  described.followed = followed;
  described.start_x = spec.start.x, described.start_y = spec.start.y;
  described.start_v = spec.start.v, described.start_theta = spec.start.theta;
  described.lambda_v = spec.lag.lambda_v, described.lambda_theta = spec.lag.lambda_theta;
  described.v_min = spec.controller.v_min;
  described.v_max = spec.controller.v_max;
  described.omega_max = spec.controller.omega_max;
  described.forward_only = spec.controller.direction == Direction::kForward;
  described.params = spec.controller.params();
  // A scene made in code (identify's, a test's) may not have read the law's keys: its
  // defaults then.
  if (const std::shared_ptr<const LawSchema> law = scene.laws->Find(spec.controller.law);
      law && described.params.size() != law->keys.size()) {
    described.params.clear();
    for (const LawKey& key : law->keys) described.params.push_back(key.default_value);
  }
  return described;
}

}  // namespace

std::vector<LawRobot> DescribeLawRobots(const Scene& scene, const std::vector<int>& robots) {
  // Which robots are followed, in one pass (not one per robot described: 10⁴ robots).
  std::vector<bool> followed(scene.robots.size(), false);
  for (const RobotSpec& spec : scene.robots) {
    if (spec.follows_index >= 0) followed[static_cast<size_t>(spec.follows_index)] = true;
  }
  std::vector<LawRobot> described;
  described.reserve(robots.size());
  for (const int i : robots) {
    described.push_back(Describe(scene, i, followed[static_cast<size_t>(i)]));
  }
  return described;
}

LawRobot DescribeLawRobot(const Scene& scene, int robot) {
  return DescribeLawRobots(scene, {robot}).front();
}

std::vector<std::string> LawWarnings(const Scene& scene, const LawContext& context) {
  // Each law once, with its robots, in the order robots first name it.
  std::vector<std::pair<std::string, std::vector<int>>> laws;
  for (size_t i = 0; i < scene.robots.size(); ++i) {
    const std::string& law = scene.robots[i].controller.law;
    auto it = std::find_if(laws.begin(), laws.end(), [&](const auto& l) { return l.first == law; });
    if (it == laws.end()) it = laws.insert(laws.end(), {law, {}});
    it->second.push_back(static_cast<int>(i));
  }
  std::vector<std::string> warnings;
  for (const auto& [law, robots] : laws) {
    const std::shared_ptr<const LawSchema> schema = scene.laws->Find(law);
    if (!schema || !schema->warnings) continue;
    for (std::string& warning : schema->warnings(DescribeLawRobots(scene, robots), context)) {
      warnings.push_back(std::move(warning));
    }
  }
  return warnings;
}

std::string ChatterHint(const Scene& scene, int robot) {
  const std::shared_ptr<const LawSchema> schema =
      scene.laws->Find(scene.robots[static_cast<size_t>(robot)].controller.law);
  if (!schema || !schema->chatter_hint) return "";
  return schema->chatter_hint(DescribeLawRobot(scene, robot));
}

std::string LawKeyText(const LawKey& key, double value) {
  if (key.choices.empty()) return FormatNumber(value);
  const long index = std::lround(value);
  return index >= 0 && static_cast<size_t>(index) < key.choices.size()
             ? key.choices[static_cast<size_t>(index)]
             : FormatNumber(value);
}

std::string ChoiceList(const std::vector<std::string>& words) {
  std::string list;
  for (size_t i = 0; i < words.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i];
  }
  return list;
}

std::string LawKeyBounds(const LawKey& key) {
  if (!key.choices.empty()) return ChoiceList(key.choices);
  // 1e6 as the scene's other bounds write it, not 1e+06.
  const auto number = [](double value) {
    std::string text = FormatNumber(value);
    const size_t exponent = text.find("e+");
    if (exponent != std::string::npos) {
      size_t digits = exponent + 2;
      while (digits + 1 < text.size() && text[digits] == '0') ++digits;
      text = text.substr(0, exponent + 1) + text.substr(digits);
    }
    return text;
  };
  return std::string("in ") + (key.min_inclusive ? "[" : "(") + number(key.min) + ", " +
         number(key.max) + "]" + (key.unit.empty() ? "" : " " + key.unit);
}

bool WithinBounds(const LawKey& key, double value) {
  if (!key.choices.empty()) {
    return value >= 0.0 && value < static_cast<double>(key.choices.size()) &&
           value == std::floor(value);
  }
  return (key.min_inclusive ? value >= key.min : value > key.min) && value <= key.max;
}

LawSchema LawSchemaOf(const LawDefinition& definition, const std::string& origin) {
  return SchemaOf(definition, false, origin);
}

void LawCatalog::Add(LawSchema schema) {
  const std::string what = "law " + Quoted(schema.name);
  if (!IsIdentifier(schema.name)) {
    throw InputError(what + ": a law's name is a plain identifier (letters, digits, _; at most "
                            "64 characters)");
  }
  std::vector<std::string> names;
  for (const LawKey& key : schema.keys) {
    if (!IsIdentifier(key.name)) {
      throw InputError(what + ": key " + Quoted(key.name) + " is not a plain identifier");
    }
    const std::vector<std::string>& shared = SharedLawKeys();
    if (key.name == "law" || std::find(shared.begin(), shared.end(), key.name) != shared.end() ||
        std::find(names.begin(), names.end(), key.name) != names.end()) {
      throw InputError(what + ": key " + Quoted(key.name) +
                       " is given twice (law, v_min, v_max, omega_max and direction are every "
                       "law's)");
    }
    for (const std::string& word : key.choices) {
      if (!IsIdentifier(word)) {
        throw InputError(what + ": key " + key.name + "'s choice " + Quoted(word) +
                         " is not a plain identifier");
      }
    }
    if (!(key.min <= key.max) || !WithinBounds(key, key.default_value)) {
      throw InputError(what + ": key " + key.name + "'s default " +
                       FormatNumber(key.default_value) + " is not " + LawKeyBounds(key));
    }
    names.push_back(key.name);
  }
  schema.built_in = false;
  for (auto& existing : laws_) {
    if (existing->name != schema.name) continue;
    if (existing->built_in) throw InputError(what + ": a built-in law has that name");
    existing = std::make_shared<const LawSchema>(std::move(schema));
    return;
  }
  laws_.push_back(std::make_shared<const LawSchema>(std::move(schema)));
}

}  // namespace formation
