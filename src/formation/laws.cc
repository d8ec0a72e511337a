#include "formation/laws.h"

#include <dlfcn.h>

#include <map>
#include <mutex>

#include "common/error.h"

namespace formation {
namespace {

// The entry of the plug-in at `path`, loaded once per process: a library once loaded stays
// loaded (its law's code may run in any later run), so loading it again gives the same entry.
const LawDefinition& LoadPlugin(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, const LawDefinition*> loaded;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto found = loaded.find(path); found != loaded.end()) return *found->second;
  if (path.empty()) throw InputError("--plugin \"\": no file named; give a plug-in's .so path");
  // A path without a slash would make dlopen search the library path; a plug-in is a file.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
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
  loaded[path] = definition;
  return *definition;
}

}  // namespace

std::string AddLawPlugin(const std::string& path, LawCatalog* catalog) {
  const LawDefinition& definition = LoadPlugin(path);
  const std::string origin = "--plugin " + path;
  if (definition.api_version != kLawApiVersion) {
    throw InputError(origin + ": law " + Quoted(definition.name) + " was built for law API " +
                     std::to_string(definition.api_version) + "; this formation has " +
                     std::to_string(kLawApiVersion) +
                     ": rebuild it against this formation's formation/law_api.h");
  }
  if (!definition.make) {
    throw InputError(origin + ": law " + Quoted(definition.name) + " has no factory");
  }
  if (const std::shared_ptr<const LawSchema> known = catalog->Find(definition.name);
      known && !known->built_in) {
    if (known->origin == origin) return definition.name;
    // Two libraries with one law's name: which would run is nobody's choice.
    throw InputError(origin + ": law " + Quoted(definition.name) + " is already defined by " +
                     known->origin + "; two plug-ins cannot give one law (rename one of them)");
  }
  try {
    catalog->Add(LawSchemaOf(definition, origin));
  } catch (const InputError& error) {
    throw InputError(origin + ": " + error.what());
  }
  return definition.name;
}

std::shared_ptr<const LawCatalog> LawCatalogWith(const std::vector<std::string>& paths) {
  if (paths.empty()) return BuiltInLaws();
  auto catalog = std::make_shared<LawCatalog>(*BuiltInLaws());
  for (const std::string& path : paths) AddLawPlugin(path, catalog.get());
  return catalog;
}

}  // namespace formation
