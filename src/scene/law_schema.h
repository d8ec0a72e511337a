#pragma once
// The scene keys of each formation law: what `controller:` may hold for a robot that uses it,
// with defaults and bounds. The scene reads and writes these; the laws themselves (and how to
// build them) are in formation/laws.h, which adds a law's schema here when it adds the law.
//
// Every law has the shared keys of ControllerParams (law, v_min, v_max, omega_max,
// direction). The sliding-mode law's own keys are ControllerParams' typed fields; any other
// law's are its schema's `keys`, read into ControllerParams::params in that order.

#include <memory>
#include <string>
#include <vector>

#include "formation/law_api.h"  // LawKey

namespace formation {

/// A law's name, description and keys.
struct LawSchema {
  std::string name;         ///< the value of controller.law
  std::string description;  ///< one line for --help
  std::vector<LawKey> keys;  ///< its own keys (empty for sliding_mode, whose keys are typed)
  LawOutput output = LawOutput::kHeading;  ///< θc, or a turn rate the seam converts
  bool follower_only = false;  ///< refused for the leader (a law that needs a robot to follow)
  bool built_in = true;      ///< false for laws added at run time (Python laws, plug-ins)
};

/// The law every robot uses unless its scene says otherwise: the paper's.
constexpr char kSlidingModeLaw[] = "sliding_mode";

/// The keys every law has, beside `law` itself.
const std::vector<std::string>& SharedLawKeys();
/// The sliding-mode law's own keys (ControllerParams' typed fields).
const std::vector<std::string>& SlidingModeKeys();

/// Every law's schema, built-in first, in the order --help lists them.
std::vector<LawSchema> LawSchemas();
/// The schema of law `name`, or null. Shared, so that a law removed meanwhile stays valid.
std::shared_ptr<const LawSchema> FindLawSchema(const std::string& name);
/// "sliding_mode, kanayama, ...".
std::string LawNames();

/// Adds (or replaces) a law added at run time. Throws InputError when `name` is a built-in
/// law's or is not a plain identifier, or when a key's default is outside its bounds.
void AddLawSchema(const LawSchema& schema);

/// Adds a built-in law's schema (formation/laws.cc does, for each built-in law's entry).
void AddBuiltInLawSchema(const LawSchema& schema);

/// "in (0, 1e6] 1/s" for `key`, as messages state a bound.
std::string LawKeyBounds(const LawKey& key);
/// True when `value` is within `key`'s bounds.
bool WithinBounds(const LawKey& key, double value);

}  // namespace formation
