#pragma once
// Sweep files for the sweep and Slurm tests.

#include <filesystem>
#include <fstream>
#include <string>

#include "test_util.h"

namespace formation::testing {

inline const std::string kSweepScene =
    std::string(FORMATION_SOURCE_DIR) + "/scenes/paper_square_limited.yaml";

/// A sweep file of the limited paper scene in a fresh directory; returns its path.
inline std::filesystem::path WriteSweep(const std::string& name, const std::string& body) {
  const std::filesystem::path dir = FreshTempDirectory("sweep_" + name);
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / (name + ".yaml");
  std::ofstream(path) << "name: " << name << "\nscene: " << kSweepScene << "\n" << body;
  return path;
}

/// 2 x 2 grid points (k, low_speed) x `samples` draws of a `duration` s ideal run.
inline std::string SmallSweep(int duration, int samples) {
  return "set: {time.duration: " + std::to_string(duration) +
         "}\ngrid:\n  controller.k: [1, 4]\n  controller.low_speed: [paper, hysteresis]\n"
         "random:\n  samples: " +
         std::to_string(samples) +
         "\n  seed: 3\n  draw:\n    followers[*].start.theta: {uniform: [-3.14159, 3.14159]}\n"
         "    leader.start.x: {normal: [4.0, 0.5]}\n";
}

}  // namespace formation::testing
