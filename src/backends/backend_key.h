#pragma once
// What a scene's `physics:` section may say to one backend alone, beside the keys every
// backend reads (rate, ground_friction, disturbance): Bullet's solver iterations, ODE's
// stepper. Each backend declares its keys in its own file here, listed by one line in
// src/CMakeLists.txt (formation_backend_keys); the scene reader reads, checks and writes them
// back from these declarations, knowing no backend by name. Plain data, standard library
// only, so that it sits below the scene reader.

#include <string>
#include <utility>
#include <vector>

namespace formation {

/// One key: a number within [min, max] (a whole number when `whole`), or one of `choices`,
/// whose value is the word's index.
struct BackendKey {
  std::string name;  ///< physics.<name>
  double default_value = 0.0;
  double min = 0.0, max = 0.0;  ///< inclusive
  bool whole = false;
  std::vector<std::string> choices;  ///< the words of a choice key; empty for a number
  std::string unit;                  ///< "" = none
  std::string description;           ///< one line for --help and scenes/README.md

  static BackendKey WholeNumber(std::string key, double default_value, double min, double max,
                                std::string description) {
    BackendKey made;
    made.name = std::move(key);
    made.default_value = default_value, made.min = min, made.max = max, made.whole = true;
    made.description = std::move(description);
    return made;
  }
  static BackendKey Choice(std::string key, std::vector<std::string> words, int default_index,
                           std::string description) {
    BackendKey made;
    made.name = std::move(key);
    made.default_value = default_index;
    made.choices = std::move(words);
    made.description = std::move(description);
    return made;
  }
};

/// A backend's own keys, in the order the resolved scene writes them.
struct BackendKeys {
  std::string backend;  ///< its --backend name
  std::vector<BackendKey> keys;
};

}  // namespace formation
