#pragma once
// The shapes of a URDF's <visual> and <collision> elements as meshes: boxes, cylinders and
// spheres made, mesh files found (package://, file://, relative) and read.

#include <urdf_model/link.h>

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "model/mesh.h"

namespace formation {

/// Where a URDF's mesh files are looked for.
struct MeshLookup {
  std::string urdf_path;  ///< relative paths and package://NAME/ above it start from here
  /// Folders holding NAME/ folders, searched for package://NAME/ after the URDF's ancestors.
  std::vector<std::string> search_path;
};

/// A geometry's mesh in its own frame, and its radius when it is a sphere or cylinder.
struct Shape {
  Mesh mesh;
  bool is_sphere = false;
  double radius = 0.0;  ///< sphere or cylinder
};

/// The shape of `geometry`, which belongs to `owner` ("link 'base'", for messages). Throws
/// InputError naming the URDF, the owner and the mesh when a mesh is missing, unreadable or
/// scaled beyond ±100 m.
Shape ShapeOf(const urdf::GeometrySharedPtr& geometry, const std::string& owner,
              const MeshLookup& lookup);

/// The file a mesh URI names: package://NAME/REST in an ancestor folder of the URDF called
/// NAME, else NAME/REST in a folder of the search path; file://ABSOLUTE; a path relative to the
/// URDF's folder. Throws InputError listing where it looked when a package's mesh is not found.
std::string ResolveMesh(const std::string& uri, const std::string& owner, const MeshLookup& lookup);

/// Appends `mesh` placed by `pose` (mesh frame to target frame) to `into`.
void AppendMesh(const Mesh& mesh, const Eigen::Isometry3d& pose, Mesh* into);

}  // namespace formation
