#include "run/backends.h"

#include "common/error.h"
#include "formation/built_in_backends.h"

namespace formation {

const std::vector<Backend>& Backends() {
  static const std::vector<Backend> backends = BuiltInBackends();
  return backends;
}

std::string BackendNames() {
  std::string names;
  for (const Backend& backend : Backends()) names += (names.empty() ? "" : ", ") + backend.name;
  return names;
}

const Backend& FindBackend(const std::string& name, const std::string& origin) {
  for (const Backend& backend : Backends()) {
    if (backend.name == name) return backend;
  }
  throw InputError(origin + " = " + Quoted(name) +
                   ": unknown backend; available: " + BackendNames());
}

}  // namespace formation
