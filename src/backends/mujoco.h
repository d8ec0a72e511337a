#pragma once
// MuJoCo's own scene keys (physics/mujoco_plant.h reads them).

#include <stdexcept>
#include <string>

#include "backends/backend_key.h"

namespace formation {

/// physics.mujoco_solver's words, in the order of their values.
enum class MujocoSolver { kNewton = 0, kCg = 1, kPgs = 2 };
/// physics.mujoco_cone's words.
enum class MujocoCone { kPyramidal = 0, kElliptic = 1 };

inline BackendKeys MujocoKeys() {
  return {"mujoco",
          {BackendKey::Choice("mujoco_solver", {"newton", "cg", "pgs"}, 0,
                              "MuJoCo's constraint solver: Newton (its default), conjugate "
                              "gradient, or projected Gauss-Seidel"),
           BackendKey::WholeNumber("mujoco_iterations", 100, 1, 10000,
                                   "the solver's iterations per physics step at most (MuJoCo's "
                                   "default 100; Newton usually converges in a few)"),
           BackendKey::Choice("mujoco_cone", {"pyramidal", "elliptic"}, 0,
                              "the friction cone: a pyramid (MuJoCo's default, as Bullet and "
                              "ODE approximate it) or the elliptic cone of Coulomb's law")}};
}

/// The word of choice key `key` (mujoco_solver, mujoco_cone) for its value.
inline const std::string& MujocoWord(const std::string& key, double value) {
  static const BackendKeys keys = MujocoKeys();
  const BackendKey* found = nullptr;
  for (const BackendKey& each : keys.keys) {
    if (each.name == key) found = &each;
  }
  if (found == nullptr || found->choices.empty()) {
    throw std::logic_error("MujocoWord: " + key + " is not one of MuJoCo's choice keys");
  }
  return found->choices.at(static_cast<size_t>(value));
}

}  // namespace formation
