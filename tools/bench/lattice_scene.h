#pragma once
// The lattice formation of the Bullet benchmarks (bullet_bench) and of physics_envelope's rate
// table: the same scene, so that their costs compare.

#include <cmath>
#include <string>

namespace formation {

// A leader on a straight line and `followers` robots on a lattice behind it, 1.2 m apart,
// each starting in its slot: the cost of physics, not of a transient.
inline std::string LatticeYaml(int followers, double duration, double dt) {
  std::string yaml = "name: lattice\ntime: {duration: " + std::to_string(duration) +
                     ", dt: " + std::to_string(dt) + ", log_every: " + std::to_string(dt) +
                     "}\ncontroller: {v_max: 3.0, omega_max: 20.0}\n"
                     "leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0},"
                     " path: {x: \"0.5*t\", y: \"0\"}}\nfollowers:\n";
  const int columns = 32;
  for (int i = 0; i < followers; ++i) {
    const double back = 1.2 * (1 + i / columns), side = 1.2 * (i % columns - columns / 2);
    const double distance = std::hypot(back, side), angle = std::atan2(-side, back);
    yaml += "  - {name: f" + std::to_string(i) + ", distance: " + std::to_string(distance) +
            ", angle: " + std::to_string(angle) + ", start: {x: " + std::to_string(-back) +
            ", y: " + std::to_string(side) + ", v: 0.5, theta: 0}}\n";
  }
  return yaml;
}

}  // namespace formation
