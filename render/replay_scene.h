#pragma once
// Stage 1 for the browser: what the report's interactive 3-D replay draws (report.py inlines
// it beside three.js), as one JSON document. The same shapes as the frames (each robot's own
// chassis and wheel meshes, obstacles, the leader's desired path, colours from RobotColor);
// the runs' poses as base64 little-endian float32 arrays, thinned to a budget so that a page
// of a thousand robots still opens.

#include <string>
#include <vector>

#include "model/model_cache.h"
#include "render/frame_scene.h"
#include "scene/scene.h"

namespace formation {

/// One backend's logged samples and how the replay draws it (as `formation render` does:
/// the first run solid, the others as ghosts).
struct ReplayRun {
  std::string name;   ///< "bullet"
  std::string label;  ///< "ideal model faint": which is which in the legend
  float opacity = 1.0f;
  float lightness = 0.0f;  ///< towards white (> 0) or black (< 0), as GhostState
  std::vector<FrameState> samples;
};

/// How much the replay may hold.
struct ReplayBudget {
  /// Robot-samples kept over all runs (each a pose of 3 float32, and 2 more for the solid
  /// run's desired positions): a run is thinned to every k-th logged sample to fit.
  long robot_samples = 500000;
  /// A mesh with more triangles is decimated (vertex clustering) to at most this many.
  int mesh_triangles = 20000;
  /// The chassis drawn for a crowd (the replay's choice) has at most this many.
  int crowd_mesh_triangles = 64;
};

/// What the replay shows of `runs` (the first drawn solid) of `scene`, whose robots have
/// `models` (one per robot). Throws std::invalid_argument when the runs do not match the
/// scene's robots.
std::string ReplayJson(const Scene& scene, const std::vector<SharedRobotModel>& models,
                       const std::vector<ReplayRun>& runs, const ReplayBudget& budget = {});

/// `mesh` with at most about `triangles` triangles: vertices merged on a grid, fine enough to
/// keep the outline, and the triangles that collapse dropped. Unchanged when small enough.
Mesh DecimatedMesh(const Mesh& mesh, int triangles);

/// RFC 4648 base64 of `size` bytes.
std::string Base64(const void* data, size_t size);

}  // namespace formation
