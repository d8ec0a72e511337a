#include "backends/ode.h"
#include "physics/ode_plant.h"
#include "physics/rigid_backend.h"

namespace formation {

Backend OdeBackend() {
  return RigidBodyBackend<OdePlant>(
      "ode", "the same robots in the Open Dynamics Engine, driven by the same tracker",
      OdeKeys(), [](const PhysicsConfig& physics) {
        return static_cast<OdeSolver>(physics.param("ode", "ode_solver")) == OdeSolver::kQuick
                   ? "dWorldQuickStep, " + FormatNumber(physics.param("ode", "ode_iterations")) +
                         " iterations"
                   : std::string("dWorldStep");
      });
}

}  // namespace formation
