#include "formation/laws.h"

#include <dlfcn.h>

#include <map>
#include <mutex>

#include "common/error.h"
#include "formation/built_in_laws.h"

namespace formation {
namespace {

struct AddedLaw {
  LawFactory build;
  std::string origin;
};

// A law's factory from its entry: its robots get LawRobot descriptions.
LawFactory FactoryOf(const LawDefinition& definition) {
  const auto make = definition.make;
  return [make](const Scene& scene, const std::vector<int>& robots) -> std::unique_ptr<Controller> {
    const std::vector<LawRobot> described = DescribeLawRobots(scene, robots);
    std::unique_ptr<Controller> law;
    try {
      law = make(described);
    } catch (const std::exception&) {
      throw;
    } catch (...) {
      throw InputError("a law's factory threw something that is not a std::exception");
    }
    if (!law) throw InputError("a law's factory returned no law");
    return law;
  };
}

// The built-in laws' factories by name, laws added at run time, and the plug-ins loaded (by
// path: their law's name).
struct Registry {
  std::mutex mutex;
  std::map<std::string, LawFactory> built_in;
  std::map<std::string, AddedLaw> added;
  std::map<std::string, std::string> plugins;

  Registry() {
    for (const LawDefinition& definition : BuiltInLawDefinitions()) {
      built_in[definition.name] = FactoryOf(definition);
    }
  }
};

Registry& TheRegistry() {
  static Registry registry;
  return registry;
}

}  // namespace

std::vector<Law> Laws() {
  std::vector<Law> laws;
  Registry& registry = TheRegistry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  for (const LawSchema& schema : LawSchemas()) {
    Law law;
    law.schema = schema;
    if (schema.built_in) {
      law.build = registry.built_in.at(schema.name);
      law.origin = "built in";
    } else if (const auto added = registry.added.find(schema.name);
               added != registry.added.end()) {
      law.build = added->second.build;
      law.origin = added->second.origin;
    }
    laws.push_back(std::move(law));  // a declared law without a factory has no build
  }
  return laws;
}

Law FindLaw(const std::string& name, const std::string& origin) {
  for (Law& law : Laws()) {
    if (law.schema.name == name) return law;
  }
  throw InputError(origin + " = " + Quoted(name) + ": unknown law; available: " + LawNames());
}

void AddLaw(const LawDefinition& definition, const std::string& origin) {
  if (definition.api_version != kLawApiVersion) {
    throw InputError(origin + ": law " + Quoted(definition.name) + " was built for law API " +
                     std::to_string(definition.api_version) + "; this formation has " +
                     std::to_string(kLawApiVersion) +
                     ": rebuild it against this formation's formation/law_api.h");
  }
  if (!definition.make) throw InputError(origin + ": law " + Quoted(definition.name) + " has no factory");
  try {
    AddLawSchema(LawSchemaOf(definition));
  } catch (const InputError& error) {
    throw InputError(origin + ": " + error.what());
  }
  AddedLaw added;
  added.origin = origin;
  added.build = FactoryOf(definition);
  Registry& registry = TheRegistry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  registry.added[definition.name] = std::move(added);
}

void DeclareLaw(const LawSchema& schema) {
  AddLawSchema(schema);
  Registry& registry = TheRegistry();
  const std::lock_guard<std::mutex> lock(registry.mutex);
  registry.added.erase(schema.name);
}

std::string LoadLawPlugin(const std::string& path) {
  Registry& registry = TheRegistry();
  {
    const std::lock_guard<std::mutex> lock(registry.mutex);
    if (const auto loaded = registry.plugins.find(path); loaded != registry.plugins.end()) {
      return loaded->second;
    }
  }
  if (path.empty()) throw InputError("--plugin \"\": no file named; give a plug-in's .so path");
  // A path without a slash would make dlopen search the library path; a plug-in is a file.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  // Kept loaded for the life of the process: its law's code may run in any later run.
  void* library = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!library) {
    const char* error = dlerror();
    throw InputError("--plugin " + path + ": cannot load it: " +
                     (error ? std::string(error) : std::string("(no reason given)")));
  }
  using Entry = LawDefinition* (*)();
  dlerror();
  void* symbol = dlsym(library, "formation_law_plugin_v1");
  if (!symbol) {
    const char* error = dlerror();
    throw InputError("--plugin " + path +
                     ": not a formation law plug-in (no formation_law_plugin_v1, which "
                     "FORMATION_REGISTER_LAW defines): " +
                     (error ? std::string(error) : std::string("")));
  }
  const LawDefinition* definition = nullptr;
  try {
    definition = reinterpret_cast<Entry>(symbol)();
  } catch (...) {
    throw InputError("--plugin " + path + ": its entry point threw");
  }
  if (!definition) throw InputError("--plugin " + path + ": its entry point returned no law");
  {
    // Two libraries with one law's name: which would run is nobody's choice.
    const std::lock_guard<std::mutex> lock(registry.mutex);
    for (const auto& [loaded_path, name] : registry.plugins) {
      if (name == definition->name) {
        throw InputError("--plugin " + path + ": law " + Quoted(definition->name) +
                         " is already defined by --plugin " + loaded_path +
                         "; two plug-ins cannot give one law (rename one of them)");
      }
    }
  }
  AddLaw(*definition, "--plugin " + path);
  const std::lock_guard<std::mutex> lock(registry.mutex);
  registry.plugins[path] = definition->name;
  return definition->name;
}

}  // namespace formation
