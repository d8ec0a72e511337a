#pragma once
// Laws written in Python (formation/__init__.py: run(..., laws=...)): the adapter that makes a
// Python object with compute(t, level) a formation::Law, the laws' catalog entries, and
// their factories for one run or for each of a sweep's runs.

#include <pybind11/pybind11.h>

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "arrays.h"
#include "formation/laws.h"
#include "scene/law_schema.h"

namespace formation {

/// The laws a Python call may use (formation/__init__.py's _laws): its request's catalog.
struct Laws {
  std::shared_ptr<const LawCatalog> laws;
};

/// A Python law's entry as formation/__init__.py's _law_entries gives it: name, description,
/// keys (name, default, low, high; bounds inclusive) and whether it returns a turn rate.
using DeclaredLaw =
    std::tuple<std::string, std::string, std::vector<std::tuple<std::string, double, double, double>>,
               bool>;

/// Its catalog entry (without a factory: the law object comes with each run).
LawSchema PythonLawEntry(const DeclaredLaw& declared);

/// Laws given to a run from Python: {"name": object with compute(t, level)}; a KeyboardInterrupt
/// inside compute goes to *interrupt (may be null).
std::map<std::string, LawFactory> PythonLaws(const py::dict& laws, Interrupt* interrupt);

/// Laws given to the runs of a sweep from Python: each run gets its own copy.deepcopy of the
/// law, since cases run at once must not share memory.
std::map<std::string, LawFactory> CopiedPythonLaws(const py::dict& laws);

}  // namespace formation
