#pragma once
// The Open Dynamics Engine's own scene keys (physics/ode_plant.h reads them).

#include "backends/backend_key.h"

namespace formation {

/// physics.ode_solver's words, in the order of their values.
enum class OdeSolver { kStep = 0, kQuick = 1 };

inline BackendKeys OdeKeys() {
  return {"ode",
          {BackendKey::Choice("ode_solver", {"step", "quick"}, 0,
                              "ODE's stepper: dWorldStep (a direct LCP solve) or dWorldQuickStep"),
           BackendKey::WholeNumber("ode_iterations", 20, 1, 1000,
                                   "dWorldQuickStep's SOR iterations per physics step (ode_solver: "
                                   "quick only)")}};
}

}  // namespace formation
