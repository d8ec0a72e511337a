#include "model/mesh.h"

#include <tiny_obj_loader.h>

#include <cmath>
#include <fstream>

#include "common/error.h"
#include "common/input_file.h"

namespace formation {
namespace {

// A robot part beyond this is a unit error (millimetres read as metres), not a robot.
constexpr float kMaxCoordinate = 100.0f;  // [m]
// A robot's meshes are kilobytes to a few megabytes; past this it is the wrong file.
constexpr std::uintmax_t kMaxMeshBytes = 256u << 20;

}  // namespace

Mesh LoadObjMesh(const std::string& path) {
  const std::string text = ReadInputFile(path, "mesh file", kMaxMeshBytes);
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromString(text, "", config)) {
    throw InputError(path + ": not a valid OBJ mesh: " + reader.Error());
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  Mesh mesh;
  mesh.positions.assign(attrib.vertices.begin(), attrib.vertices.end());
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const float value = mesh.positions[i];
    if (!std::isfinite(value) || std::abs(value) > kMaxCoordinate) {
      throw InputError(path + ": vertex " + std::to_string(i / 3 + 1) +
                       " has a non-finite or out-of-range coordinate (limit ±100 m)");
    }
  }
  // One index buffer for all shapes; faces are triangles after triangulation.
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    for (const tinyobj::index_t& corner : shape.mesh.indices) {
      if (corner.vertex_index < 0 || corner.vertex_index >= mesh.vertex_count()) {
        throw InputError(path + ": face refers to vertex " +
                         std::to_string(corner.vertex_index + 1) + " which does not exist");
      }
      mesh.indices.push_back(static_cast<std::uint32_t>(corner.vertex_index));
    }
  }
  if (mesh.triangle_count() == 0) throw InputError(path + ": the mesh has no faces");
  return mesh;
}

}  // namespace formation
