#pragma once
// A sweep file: one scene, the keys to vary over a grid and to draw at random, and the
// backends to run each case on (the format is in sweeps/README.md). A sweep is plain data,
// parsed and checked once; each case's scene is then a list of overrides of the scene file.
//
// Cases are numbered 0 … N−1: grid points in file order with the last grid key varying
// fastest, then the sample index. Case c is grid point c / samples, sample c % samples; its
// draws come from a generator seeded from the sweep's seed and c alone, so a case is the same
// whichever shard, job or machine runs it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scene/overrides.h"
#include "scene/scene.h"

namespace formation {

/// A grid key: a scene key path, or a variable (a plain name the templates use).
struct GridKey {
  std::string name;
  bool is_scene_key = false;
  std::vector<std::string> values;  ///< YAML scalar text, in file order
  std::string origin;               ///< "FILE:LINE:COL: grid.NAME"
};

/// A scene key built from variables: "{amp}*sin(t)".
struct TemplateKey {
  std::string key_path;
  std::string text;
  std::string origin;
};

/// A scene key drawn at random for each case; a [*] draws independently per list entry.
struct DrawKey {
  enum class Kind { kUniform, kNormal };
  std::string pattern;             ///< as written, e.g. "followers[*].start.theta"
  std::vector<std::string> paths;  ///< the concrete key paths it stands for
  Kind kind = Kind::kUniform;
  double a = 0.0;  ///< uniform: low; normal: mean
  double b = 1.0;  ///< uniform: high; normal: standard deviation
  std::string origin;
};

struct Sweep {
  std::string name;
  std::string source_path;  ///< the sweep file
  std::string scene_path;   ///< the scene file, absolute
  std::string scene_text;   ///< its bytes, read once
  std::string scene_hash;   ///< of scene_text
  std::vector<std::string> backends = {"ideal"};
  std::vector<SceneOverride> set;  ///< every case, in order (the file's, then --set)
  std::vector<GridKey> grid;
  std::vector<TemplateKey> templates;
  long samples = 1;
  std::uint64_t seed = 0;
  std::vector<DrawKey> draws;
  bool write_logs = false;          ///< outputs: logs
  std::vector<std::string> robots;  ///< the scene's robot names, in its order
  long grid_points = 1;
  long cases = 1;
  /// The laws its scene may name (its request's catalog: the built-in laws and its plug-ins
  /// and Python laws), with which every case's scene is read.
  std::shared_ptr<const LawCatalog> laws = BuiltInLaws();
  /// Every case's Scene::model_path (its request's package:// folders).
  std::vector<std::string> model_path;

  /// Two backends or more are listed: each case's runs are compared with the first's too.
  bool compares() const;
  /// The rows of those comparisons in results.csv: "compare" for the second backend against
  /// the first, "compare_<backend>" for each further one (as comparison.json and
  /// comparison_<backend>.json).
  std::vector<std::string> compare_rows() const;
  /// Column names of results.csv for the case's values: grid keys, then drawn key paths.
  std::vector<std::string> value_columns() const;
};

/// Reads, checks and resolves a sweep file; `extra_set` (--set) applies after its `set`.
/// Throws InputError naming the file, line and key for anything wrong, and for any key path
/// or value the scene rejects (the first case and the first sample of every grid point are
/// resolved here). `laws`: the request's catalog, which the sweep keeps.
Sweep LoadSweepFile(const std::string& path, const std::vector<SceneOverride>& extra_set = {},
                    const std::shared_ptr<const LawCatalog>& laws = BuiltInLaws());

/// The resolved sweep as YAML (DIR/sweep.yaml): every default written, the scene absolute
/// and its hash; LoadSweepFile reads it back to the same sweep.
std::string ResolvedSweepYaml(const Sweep& sweep);

/// One case: its grid point, sample, the values of value_columns() and its scene's overrides.
struct SweepCase {
  long index = 0;
  long grid_point = 0;
  long sample = 0;
  std::vector<std::string> values;  ///< text, like value_columns()
  std::vector<SceneOverride> overrides;
};

/// Case `index` of `sweep` (0 <= index < sweep.cases).
SweepCase ResolveCase(const Sweep& sweep, long index);

/// The grid values of grid point `point`, one per grid key.
std::vector<std::string> GridPointValues(const Sweep& sweep, long point);

}  // namespace formation
