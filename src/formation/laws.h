#pragma once
// The laws a request adds to the built-in ones: plug-in laws loaded into its catalog
// (scene/law_schema.h), and the factories of laws given with each run (Python laws).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "formation/law_api.h"
#include "scene/law_schema.h"
#include "scene/scene.h"

namespace formation {

/// Builds a law for `robots` (robot indices of `scene` whose controller.law is its name): the
/// factory of a law given with a run (RunRequest::laws), whose catalog entry has no `make`.
using LawFactory =
    std::function<std::unique_ptr<Law>(const Scene& scene, const std::vector<int>& robots)>;

/// Loads the plug-in law at `path` (a shared library made with FORMATION_REGISTER_LAW) and adds
/// its law to *catalog; returns the law's name. Adding the same path again is a no-op. Throws
/// InputError naming the path and dlerror's text when it cannot be loaded or has no law, when
/// it was built against another law API, or when *catalog already has a law of that name.
std::string AddLawPlugin(const std::string& path, LawCatalog* catalog);

/// The built-in laws and those of the plug-ins at `paths`, in that order (the built-in
/// catalog itself when there are none).
std::shared_ptr<const LawCatalog> LawCatalogWith(const std::vector<std::string>& paths);

}  // namespace formation
