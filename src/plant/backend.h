#pragma once
// A backend's registry entry: its name, description, own physics keys and how to build its
// plant. Each backend defines its entry in its own files (the ideal model's in
// run/ideal_backend.cc, each engine's beside its plant) and is listed by one line in
// src/CMakeLists.txt (formation_built_in_backend); run/backends.h looks them up by name.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "backends/backend_key.h"
#include "core/trajectory_sink.h"
#include "plant/plant.h"
#include "scene/scene.h"

namespace formation {

/// A plant built for one scene, with the logs of its own it writes beside trajectory.csv.
struct BuiltPlant {
  std::unique_ptr<Plant> plant;
  /// Opens the backend's own logs (e.g. tracker.csv) in `directory`; they record the same
  /// samples as trajectory.csv. Throws InputError when a file cannot be created.
  std::function<std::vector<std::unique_ptr<TrajectorySink>>(const std::string& directory)>
      open_logs;
  /// The same logs kept in memory, by name ("tracker"), for runs that write no directory.
  std::function<std::vector<std::pair<std::string, std::unique_ptr<LogTableSink>>>()> memory_logs;
};

/// One backend: how to build it and what it writes.
struct Backend {
  std::string name;         ///< "ideal", "bullet": the --backend value and summary.json's backend
  std::string description;  ///< one line for --help
  /// Its own keys in a scene's physics: section (backends/<name>.h; the scene reads them).
  std::vector<BackendKey> keys;
  /// A rigid-body physics engine: comparisons say which departures all engines show.
  bool physics_engine = false;
  /// Bytes of logs per robot and logged sample (trajectory.csv and its own logs), measured on
  /// the shipped scenes and rounded up: for refusing runs whose logs cannot fit on the disk.
  double log_bytes_per_row = 0.0;
  std::vector<std::string> log_files;  ///< the files of its own that open_logs writes
  /// Builds the plant for `scene` (which must outlive it). Throws InputError for what the
  /// backend cannot run (a bad model file, overlapping bodies).
  std::function<BuiltPlant(const Scene& scene)> build;
  /// What `build` checks, without building anything heavy (for `validate`). Throws InputError.
  std::function<void(const Scene& scene)> check;
  /// A line on how the backend would run `scene` (rates, disturbances), for `validate`.
  std::function<std::string(const Scene& scene)> describe;
  /// What a user should know before running `scene` on it (Plant::StartWarnings, unbuilt).
  std::function<std::vector<std::string>(const Scene& scene)> start_warnings;
};

}  // namespace formation
