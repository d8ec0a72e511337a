#include "scene/scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "formation/built_in_backend_keys.h"
#include "scene/law_schema.h"

namespace formation {

double LawSettings::param(const std::string& name, const std::string& of) const {
  const std::string& which = of.empty() ? law : of;
  // A built-in law's: a LawSettings does not know the catalog its scene was read with.
  const std::shared_ptr<const LawSchema> schema = BuiltInLaws()->Find(which);
  const auto values = law_params.find(which);
  for (size_t i = 0; schema && values != law_params.end() && i < schema->keys.size() &&
                     i < values->second.size();
       ++i) {
    if (schema->keys[i].name == name) return values->second[i];
  }
  throw std::out_of_range("law " + which + " has no key " + name + " here");
}

namespace {

// Backend `backend`'s declaration of key `name`, and its place among the backend's keys.
std::pair<const BackendKeys*, size_t> FindBackendKey(const std::string& backend,
                                                     const std::string& name) {
  static const std::vector<BackendKeys> declared = BuiltInBackendKeys();
  for (const BackendKeys& keys : declared) {
    if (keys.backend != backend) continue;
    for (size_t i = 0; i < keys.keys.size(); ++i) {
      if (keys.keys[i].name == name) return {&keys, i};
    }
  }
  throw std::out_of_range("backend " + backend + " has no key " + name);
}

}  // namespace

double PhysicsConfig::param(const std::string& backend, const std::string& name) const {
  const auto [keys, i] = FindBackendKey(backend, name);
  const auto values = backend_params.find(backend);
  if (values == backend_params.end() || values->second.size() != keys->keys.size()) {
    return keys->keys[i].default_value;
  }
  return values->second[i];
}

void PhysicsConfig::set_param(const std::string& backend, const std::string& name, double value) {
  const auto [keys, i] = FindBackendKey(backend, name);
  std::vector<double>& values = backend_params[backend];
  if (values.size() != keys->keys.size()) {
    values.clear();
    for (const BackendKey& key : keys->keys) values.push_back(key.default_value);
  }
  values[i] = value;
}

const char* PhysicsDisturbanceName(PhysicsDisturbance disturbance) {
  switch (disturbance) {
    case PhysicsDisturbance::kModel:
      return "model";
    case PhysicsDisturbance::kForce:
      return "force";
    case PhysicsDisturbance::kBoth:
      return "both";
  }
  return "model";
}


const char* DirectionName(Direction direction) {
  return direction == Direction::kBoth ? "both" : "forward";
}

long PhysicsStepsPerControl(const TimeConfig& time, const PhysicsConfig& physics) {
  // The automatic rate: the fewest steps per control period with a step of at most 10 ms, the
  // lowest rate of the measured table (`physics_envelope --rate-table`, docs/benchmarks-history.md) at
  // which step responses, kinematics and the wheel-target replay keep their tolerances.
  constexpr double kMinimumAutomaticRate = 100.0;  // [Hz]
  if (physics.rate > 0.0) return std::max(1L, std::lround(time.dt * physics.rate));
  return std::max(1L, static_cast<long>(std::ceil(time.dt * kMinimumAutomaticRate - 1e-9)));
}

}  // namespace formation
