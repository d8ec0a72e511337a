#pragma once
// The formation laws a run can use, in one registry: the built-in laws, laws loaded from
// plug-ins (formation/law_api.h) and laws added at run time (Python laws). Every front end
// (the command line, sweeps, Python) looks a law up here by name; a law's scene keys are its
// schema (scene/law_schema.h), which adding a law adds.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formation/law_api.h"
#include "scene/law_schema.h"
#include "scene/scene.h"

namespace formation {

/// Builds a law for `robots` (robot indices of `scene` whose controller.law is its name).
using LawFactory =
    std::function<std::unique_ptr<Controller>(const Scene& scene, const std::vector<int>& robots)>;

/// A law's schema and factory.
struct Law {
  LawSchema schema;
  LawFactory build;  ///< null for a law only declared (a Python law, given with each run)
  std::string origin;  ///< "built in", or the plug-in's path, for --help and messages
};

/// Every law, built-in first, in the order --help lists them.
std::vector<Law> Laws();

/// The law called `name`. Throws InputError naming `origin` and the laws there are.
Law FindLaw(const std::string& name, const std::string& origin);

/// Adds (or replaces) a law defined outside the built-in ones; its robots get LawRobot
/// descriptions. Throws InputError for a clash with a built-in law or bad keys.
void AddLaw(const LawDefinition& definition, const std::string& origin);
/// Declares a law whose factory comes with each run (FormationController's `given`): scenes
/// may then name it. Throws InputError like AddLaw.
void DeclareLaw(const LawSchema& schema);

/// Loads a plug-in law (a shared library made with FORMATION_REGISTER_LAW) and adds its law;
/// returns its name. Loading the same path again is a no-op. Throws InputError naming the path
/// and dlerror's text when it cannot be loaded or has no law.
std::string LoadLawPlugin(const std::string& path);

}  // namespace formation
