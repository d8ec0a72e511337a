#pragma once
// Triangle meshes read from Wavefront OBJ files, shared by the physics backend (collision
// hulls) and the renderer (drawing).

#include <cstdint>
#include <string>
#include <vector>

namespace formation {

/// An indexed triangle mesh in its own frame [m].
struct Mesh {
  std::vector<float> positions;    ///< x, y, z per vertex
  std::vector<std::uint32_t> indices;  ///< three per triangle, counter-clockwise seen from outside

  int vertex_count() const { return static_cast<int>(positions.size() / 3); }
  int triangle_count() const { return static_cast<int>(indices.size() / 3); }
};

/// Reads an OBJ file, triangulating polygons, into one index buffer. Throws InputError naming
/// the file when it cannot be read, does not parse, or holds no triangles or a non-finite or
/// out-of-range vertex.
Mesh LoadObjMesh(const std::string& path);

}  // namespace formation
