#pragma once
// The formation laws a request may use, in one catalog: each law's scene keys (what
// `controller:` may hold for a robot that uses it, with defaults and bounds) and its factory.
// The scene reads and writes the keys; the formation layer builds the laws. The built-in laws
// are the catalog every request starts from; a request adds its plug-ins and Python laws to
// its own copy, which the scenes it reads keep (Scene::laws), so a law given to one request is
// unknown to the next.
//
// Every law has the shared keys of LawSettings (law, v_min, v_max, omega_max,
// direction); its own keys are its schema's `keys`, read into LawSettings::params in
// that order (the paper's law's like any other's).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formation/law_api.h"  // LawKey, LawRobot, LawContext
#include "scene/scene.h"

namespace formation {

/// A law's entry: its name, description, keys and factory.
struct LawSchema {
  std::string name;         ///< the value of controller.law
  std::string description;  ///< one line for --help
  std::vector<LawKey> keys;  ///< its own keys
  LawOutput output = LawOutput::kHeading;  ///< θc, or a turn rate the seam converts
  bool follower_only = false;  ///< refused for the leader (a law that needs a robot to follow)
  bool built_in = true;      ///< false for laws added at run time (Python laws, plug-ins)
  std::string origin = "built in";  ///< or "--plugin PATH", "Python": for --help and messages
  /// Builds the law for its robots; null for a law whose factory comes with each run (a
  /// Python law: RunRequest::laws).
  std::function<std::unique_ptr<Law>(const std::vector<LawRobot>& robots)> make;
  /// LawDefinition's optional warnings and chatter_hint (null when the law has none).
  std::function<std::vector<std::string>(const std::vector<LawRobot>&, const LawContext&)>
      warnings;
  std::function<std::string(const LawRobot&)> chatter_hint;
};

/// The law every robot uses unless its scene says otherwise: the paper's.
constexpr char kDefaultLaw[] = "sliding_mode";

/// The keys every law has, beside `law` itself.
const std::vector<std::string>& SharedLawKeys();

/// The laws a request may use, by name: the built-in laws first, in the order --help lists
/// them, then the ones it added.
class LawCatalog {
 public:
  /// Its laws, in order.
  const std::vector<std::shared_ptr<const LawSchema>>& laws() const { return laws_; }
  /// Law `name`, or null.
  std::shared_ptr<const LawSchema> Find(const std::string& name) const;
  /// "sliding_mode, kanayama, ...".
  std::string Names() const;
  /// Adds (or replaces) a law added at run time. Throws InputError when `name` is a built-in
  /// law's or is not a plain identifier, or when a key's default is outside its bounds.
  void Add(LawSchema schema);

 private:
  friend std::shared_ptr<const LawCatalog> BuiltInLaws();
  std::vector<std::shared_ptr<const LawSchema>> laws_;
};

/// The catalog of the built-in laws alone (laws/, listed in src/CMakeLists.txt); copy it to add
/// a request's laws.
std::shared_ptr<const LawCatalog> BuiltInLaws();

/// The entry of a law added at run time from its definition (a plug-in's), `origin` naming
/// where it came from.
LawSchema LawSchemaOf(const LawDefinition& definition, const std::string& origin);

/// What law `robot` of `scene` is told of itself (LawRobot), from the scene's catalog.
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

/// "tanh, sign or x": a choice key's words as messages list them.
std::string ChoiceList(const std::vector<std::string>& words);

/// "in (0, 1e6] 1/s" for `key`, as messages state a bound ("tanh or sign" for a choice).
std::string LawKeyBounds(const LawKey& key);
/// True when `value` is within `key`'s bounds.
bool WithinBounds(const LawKey& key, double value);

}  // namespace formation
