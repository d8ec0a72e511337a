#include "scene/law_schema.h"

#include <algorithm>
#include <cctype>
#include <mutex>

#include "common/error.h"
#include "common/number_format.h"

namespace formation {
namespace {

// The paper's law, whose keys are ControllerParams' typed fields; the other built-in laws
// join with AddBuiltInLawSchema from their own files (formation/laws.cc).
std::vector<std::shared_ptr<const LawSchema>> BuiltInSchemas() {
  LawSchema sliding_mode;
  sliding_mode.name = kSlidingModeLaw;
  sliding_mode.description =
      "the paper's robust sliding-mode law (NOTES.md): lambda, k, switch, switch_slope, "
      "low_speed";
  return {std::make_shared<const LawSchema>(sliding_mode)};
}

struct Registry {
  std::mutex mutex;
  std::vector<std::shared_ptr<const LawSchema>> schemas = BuiltInSchemas();
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

bool IsIdentifier(const std::string& name) {
  if (name.empty() || name.size() > 64 || std::isdigit(static_cast<unsigned char>(name[0]))) {
    return false;
  }
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

void AddSchema(const LawSchema& schema, bool built_in);

}  // namespace

const std::vector<std::string>& SharedLawKeys() {
  static const std::vector<std::string> keys = {"v_min", "v_max", "omega_max", "direction"};
  return keys;
}

const std::vector<std::string>& SlidingModeKeys() {
  static const std::vector<std::string> keys = {"lambda", "k", "switch", "switch_slope",
                                                "low_speed"};
  return keys;
}

std::vector<LawSchema> LawSchemas() {
  Registry& registry = TheRegistry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  std::vector<LawSchema> schemas;
  for (const auto& schema : registry.schemas) schemas.push_back(*schema);
  return schemas;
}

std::shared_ptr<const LawSchema> FindLawSchema(const std::string& name) {
  Registry& registry = TheRegistry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  for (const auto& schema : registry.schemas) {
    if (schema->name == name) return schema;
  }
  return nullptr;
}

std::string LawNames() {
  std::string names;
  for (const LawSchema& schema : LawSchemas()) names += (names.empty() ? "" : ", ") + schema.name;
  return names;
}

std::string LawKeyBounds(const LawKey& key) {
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
  return (key.min_inclusive ? value >= key.min : value > key.min) && value <= key.max;
}

void AddLawSchema(const LawSchema& schema) { AddSchema(schema, false); }

void AddBuiltInLawSchema(const LawSchema& schema) { AddSchema(schema, true); }

namespace {

void AddSchema(const LawSchema& schema, bool built_in) {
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
    if (!(key.min <= key.max) || !WithinBounds(key, key.default_value)) {
      throw InputError(what + ": key " + key.name + "'s default " +
                       FormatNumber(key.default_value) + " is not " + LawKeyBounds(key));
    }
    names.push_back(key.name);
  }
  Registry& registry = TheRegistry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  for (auto& existing : registry.schemas) {
    if (existing->name != schema.name) continue;
    if (existing->built_in) throw InputError(what + ": a built-in law has that name");
    if (built_in) throw InputError(what + ": a law added at run time has that name");
    LawSchema added = schema;
    added.built_in = false;
    existing = std::make_shared<const LawSchema>(std::move(added));
    return;
  }
  LawSchema added = schema;
  added.built_in = built_in;
  registry.schemas.push_back(std::make_shared<const LawSchema>(std::move(added)));
}

}  // namespace

}  // namespace formation
