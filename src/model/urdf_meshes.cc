#include "model/urdf_meshes.h"

#include <cmath>
#include <filesystem>

#include "common/error.h"
#include "common/number_format.h"
#include "model/urdf_tree.h"

namespace formation {
namespace {

namespace fs = std::filesystem;

// A mesh vertex beyond this is a unit error, as mesh.cc holds the file's own vertices.
constexpr float kMaxMeshCoordinate = 100.0f;  // [m]

}  // namespace

Shape ShapeOf(const urdf::GeometrySharedPtr& geometry, const std::string& owner,
              const MeshLookup& lookup) {
  Shape shape;
  switch (geometry->type) {
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
      shape.mesh = SphereMesh(static_cast<float>(sphere.radius));
      shape.is_sphere = true;
      shape.radius = sphere.radius;
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      shape.mesh = BoxMesh(static_cast<float>(box.dim.x), static_cast<float>(box.dim.y),
                           static_cast<float>(box.dim.z));
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
      shape.mesh =
          CylinderMesh(static_cast<float>(cylinder.radius), static_cast<float>(cylinder.length));
      shape.radius = cylinder.radius;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
      const std::string file = ResolveMesh(mesh.filename, owner, lookup);
      try {
        shape.mesh = LoadMesh(file);
      } catch (const InputError& error) {
        FailInUrdf(lookup.urdf_path,
                   owner + ": mesh " + Quote(mesh.filename) + ": " + error.what());
      }
      const Eigen::Vector3d scale = ToEigen(mesh.scale);
      for (size_t i = 0; i < shape.mesh.positions.size(); ++i) {
        shape.mesh.positions[i] *= static_cast<float>(scale[static_cast<Eigen::Index>(i % 3)]);
        // The mesh's own bound, on what the robot is made of: after the scale.
        if (!(std::abs(shape.mesh.positions[i]) <= kMaxMeshCoordinate)) {
          FailInUrdf(lookup.urdf_path,
                     owner + ": mesh " + Quote(mesh.filename) + " scaled by (" +
                         FormatNumber(scale.x()) + ", " + FormatNumber(scale.y()) + ", " +
                         FormatNumber(scale.z()) + "): vertex " + std::to_string(i / 3 + 1) +
                         " reaches " + FormatNumber(shape.mesh.positions[i]) + " m (limit ±100 m)");
        }
      }
      break;
    }
  }
  return shape;
}

std::string ResolveMesh(const std::string& uri, const std::string& owner,
                        const MeshLookup& lookup) {
  const fs::path folder = fs::absolute(fs::path(lookup.urdf_path)).parent_path();
  const std::string package_prefix = "package://", file_prefix = "file://";
  std::vector<fs::path> tried;
  if (uri.rfind(package_prefix, 0) == 0) {
    const std::string rest = uri.substr(package_prefix.size());
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    if (package.empty()) {
      FailInUrdf(lookup.urdf_path, owner + ": mesh " + Quote(uri) +
                                       ": package:// names no package (package://NAME/" +
                                       "PATH); for an absolute path write file:///PATH");
    }
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    for (fs::path up = folder; !up.empty(); up = up.parent_path()) {
      if (up.filename() == package) tried.push_back(up / inside);
      if (up == up.parent_path()) break;
    }
    for (const std::string& dir : lookup.search_path)
      tried.push_back(fs::path(dir) / package / inside);
    for (const fs::path& candidate : tried) {
      if (fs::is_regular_file(candidate)) return candidate.string();
    }
    std::string where;
    for (const fs::path& candidate : tried) where += "\n  " + candidate.string();
    FailInUrdf(
        lookup.urdf_path,
        owner + ": mesh " + Quote(uri) + " not found; package " + Quote(package) +
            " is neither a folder above the URDF nor in --model-path / FORMATION_MODEL_PATH" +
            (where.empty() ? std::string(" (both empty)") : "; looked in:" + where));
  }
  const fs::path file =
      uri.rfind(file_prefix, 0) == 0 ? fs::path(uri.substr(file_prefix.size())) : fs::path(uri);
  return (file.is_absolute() ? file : folder / file).lexically_normal().string();
}

void AppendMesh(const Mesh& mesh, const Eigen::Isometry3d& pose, Mesh* into) {
  const auto base = static_cast<std::uint32_t>(into->vertex_count());
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Eigen::Vector3d p =
        pose * Eigen::Vector3d(mesh.positions[3 * v], mesh.positions[3 * v + 1],
                               mesh.positions[3 * v + 2]);
    into->positions.insert(
        into->positions.end(),
        {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  for (const std::uint32_t index : mesh.indices) into->indices.push_back(base + index);
}

}  // namespace formation
