#pragma once
// Triangle meshes read from Wavefront OBJ and STL files or made as primitives, shared by the
// physics backends (collision hulls) and the renderer (drawing).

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

/// Reads a binary or ASCII STL file (told apart by the binary header's triangle count, as
/// ASCII files may begin with "solid" either way). Throws InputError as LoadObjMesh.
Mesh LoadStlMesh(const std::string& path);

/// The extension of `path` in lower case, with its dot (".stl"), or "".
std::string LowercaseExtension(const std::string& path);

/// LoadObjMesh or LoadStlMesh by the file's extension (any case); any other format is refused
/// with the file and the format named.
Mesh LoadMesh(const std::string& path);

/// A box of `size` (x, y, z) centred on its origin [m].
Mesh BoxMesh(float size_x, float size_y, float size_z);
/// A cylinder about the z axis, centred on its origin, as a `sides`-sided prism with caps [m].
Mesh CylinderMesh(float radius, float length, int sides = 32);
/// A sphere centred on its origin, as latitude-longitude bands [m].
Mesh SphereMesh(float radius, int bands = 12);

}  // namespace formation
