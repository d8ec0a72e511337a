#pragma once
// The plant backends a run can use, in one table (their entries, plant/backend.h, listed by
// src/CMakeLists.txt): the command line, the sweep runner and the Python bindings look a
// backend up here by name instead of knowing each one.

#include <string>
#include <vector>

#include "plant/backend.h"

namespace formation {

/// Every backend, in the order --help lists them.
const std::vector<Backend>& Backends();

/// The backend called `name`. Throws InputError naming `origin` (e.g. "--backend") and the
/// backends there are.
const Backend& FindBackend(const std::string& name, const std::string& origin);

/// "ideal, bullet".
std::string BackendNames();

}  // namespace formation
