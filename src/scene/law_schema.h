#pragma once
// The scene keys of each formation law: what `controller:` may hold for a robot that uses it,
// with defaults and bounds. The scene reads and writes these; the laws themselves (and how to
// build them) are in formation/laws.h, which adds a law's schema here when it adds the law.
//
// Every law has the shared keys of ControllerParams (law, v_min, v_max, omega_max,
// direction); its own keys are its schema's `keys`, read into ControllerParams::params in
// that order (the paper's law's like any other's).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formation/law_api.h"  // LawKey, LawRobot, LawContext
#include "scene/scene.h"

namespace formation {

/// A law's name, description and keys: its LawDefinition but the factory.
struct LawSchema {
  std::string name;         ///< the value of controller.law
  std::string description;  ///< one line for --help
  std::vector<LawKey> keys;  ///< its own keys
  LawOutput output = LawOutput::kHeading;  ///< θc, or a turn rate the seam converts
  bool follower_only = false;  ///< refused for the leader (a law that needs a robot to follow)
  bool built_in = true;      ///< false for laws added at run time (Python laws, plug-ins)
  /// LawDefinition's optional warnings and chatter_hint (null when the law has none).
  std::function<std::vector<std::string>(const std::vector<LawRobot>&, const LawContext&)>
      warnings;
  std::function<std::string(const LawRobot&)> chatter_hint;
};

/// The law every robot uses unless its scene says otherwise: the paper's.
constexpr char kDefaultLaw[] = "sliding_mode";

/// The keys every law has, beside `law` itself.
const std::vector<std::string>& SharedLawKeys();

/// Every law's schema, built-in first, in the order --help lists them.
std::vector<LawSchema> LawSchemas();
/// The schema of law `name`, or null. Shared, so that a law removed meanwhile stays valid.
std::shared_ptr<const LawSchema> FindLawSchema(const std::string& name);
/// "sliding_mode, kanayama, ...".
std::string LawNames();

/// Adds (or replaces) a law added at run time. Throws InputError when `name` is a built-in
/// law's or is not a plain identifier, or when a key's default is outside its bounds.
void AddLawSchema(const LawSchema& schema);

/// The schema of a law added at run time from its entry (a plug-in's).
LawSchema LawSchemaOf(const LawDefinition& definition);

/// What law `robot` of `scene` is told of itself (LawRobot).
LawRobot DescribeLawRobot(const Scene& scene, int robot);
/// The same for each of `robots`, in their order.
std::vector<LawRobot> DescribeLawRobots(const Scene& scene, const std::vector<int>& robots);

/// The warnings of every law of `scene` about its robots (LawSchema::warnings), law by law.
std::vector<std::string> LawWarnings(const Scene& scene, const LawContext& context);

/// What to add to robot `robot`'s chatter warning (LawSchema::chatter_hint), or "".
std::string ChatterHint(const Scene& scene, int robot);

/// The value of robot's own law key `key` as its word (a choice key) or number, for messages
/// and the resolved scene; "" when its law has no such key.
std::string LawKeyText(const LawKey& key, double value);

/// "in (0, 1e6] 1/s" for `key`, as messages state a bound ("tanh or sign" for a choice).
std::string LawKeyBounds(const LawKey& key);
/// True when `value` is within `key`'s bounds.
bool WithinBounds(const LawKey& key, double value);

}  // namespace formation
