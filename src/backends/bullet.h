#pragma once
// Bullet's own scene keys (physics/bullet_plant.h reads them).

#include "backends/backend_key.h"

namespace formation {

inline BackendKeys BulletKeys() {
  // 10: the fewest of the measured rate table (`physics_envelope --rate-table`,
  // docs/benchmarks-history.md) that keep the step responses and the wheel-target replay within their
  // tests' tolerances at every automatic rate (5 drifts 0.44 %/m at 100 Hz); 1.6x the speed of
  // 20 on the paper scene.
  return {"bullet",
          {BackendKey::WholeNumber("solver_iterations", 10, 1, 1000,
                                   "Bullet's sequential-impulse iterations per physics step")}};
}

}  // namespace formation
