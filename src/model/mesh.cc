#include "model/mesh.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "common/input_file.h"

namespace formation {
namespace {

// A robot part beyond this is a unit error (millimetres read as metres), not a robot.
constexpr float kMaxCoordinate = 100.0f;  // [m]
// A robot's meshes are kilobytes to a few megabytes; past this it is the wrong file.
constexpr std::uintmax_t kMaxMeshBytes = 256u << 20;

void CheckCoordinates(const std::string& path, const Mesh& mesh) {
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    const float value = mesh.positions[i];
    if (!std::isfinite(value) || std::abs(value) > kMaxCoordinate) {
      throw InputError(path + ": vertex " + std::to_string(i / 3 + 1) +
                       " has a non-finite or out-of-range coordinate (limit ±100 m)");
    }
  }
}

// Binary STL: an 80-byte header, a little-endian uint32 triangle count, then 50 bytes per
// triangle (normal, three corners, a 16-bit attribute).
bool ReadBinaryStl(const std::string& bytes, Mesh* mesh) {
  if (bytes.size() < 84) return false;
  std::uint32_t count = 0;
  for (int b = 3; b >= 0; --b) count = count << 8 | static_cast<unsigned char>(bytes[80 + b]);
  if (bytes.size() != 84 + 50 * static_cast<std::uint64_t>(count)) return false;
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = bytes.data() + 84 + 50 * static_cast<size_t>(t) + 12;
    for (int corner = 0; corner < 3; ++corner) {
      for (int axis = 0; axis < 3; ++axis) {
        std::uint32_t raw = 0;
        for (int b = 3; b >= 0; --b) {
          raw = raw << 8 | static_cast<unsigned char>(record[12 * corner + 4 * axis + b]);
        }
        float value;
        std::memcpy(&value, &raw, sizeof(value));
        mesh->positions.push_back(value);
      }
      mesh->indices.push_back(static_cast<std::uint32_t>(mesh->indices.size()));
    }
  }
  return true;
}

void ReadAsciiStl(const std::string& path, const std::string& text, Mesh* mesh) {
  std::istringstream in(text);
  std::string word;
  if (!(in >> word) || word != "solid") {
    throw InputError(path + ": not an STL mesh (neither binary, by its size, nor ASCII "
                            "beginning with \"solid\")");
  }
  int corners_in_facet = 0;
  while (in >> word) {
    if (word == "vertex") {
      float x, y, z;
      if (!(in >> x >> y >> z)) {
        throw InputError(path + ": an ASCII STL vertex without three numbers (vertex " +
                         std::to_string(mesh->vertex_count() + 1) + ")");
      }
      mesh->positions.insert(mesh->positions.end(), {x, y, z});
      ++corners_in_facet;
    } else if (word == "endloop") {
      if (corners_in_facet != 3) {
        throw InputError(path + ": an ASCII STL facet with " + std::to_string(corners_in_facet) +
                         " vertices; STL facets are triangles");
      }
      corners_in_facet = 0;
    }
  }
  for (int v = 0; v < mesh->vertex_count(); ++v) {
    mesh->indices.push_back(static_cast<std::uint32_t>(v));
  }
}

}  // namespace

Mesh LoadStlMesh(const std::string& path) {
  const std::string bytes = ReadInputFile(path, "mesh file", kMaxMeshBytes);
  Mesh mesh;
  if (!ReadBinaryStl(bytes, &mesh)) ReadAsciiStl(path, bytes, &mesh);
  CheckCoordinates(path, mesh);
  if (mesh.triangle_count() == 0) throw InputError(path + ": the mesh has no faces");
  return mesh;
}

std::string LowercaseExtension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

Mesh LoadMesh(const std::string& path) {
  const std::string extension = LowercaseExtension(path);
  if (extension == ".obj") return LoadObjMesh(path);
  if (extension == ".stl") return LoadStlMesh(path);
  throw InputError(path + ": meshes in " + (extension.empty() ? "files without an extension"
                                                              : "the " + extension + " format") +
                   " are not read; use OBJ (.obj) or STL (.stl)");
}

Mesh BoxMesh(float size_x, float size_y, float size_z) {
  Mesh mesh;
  for (int corner = 0; corner < 8; ++corner) {
    mesh.positions.insert(mesh.positions.end(), {(corner & 1) ? 0.5f * size_x : -0.5f * size_x,
                                                 (corner & 2) ? 0.5f * size_y : -0.5f * size_y,
                                                 (corner & 4) ? 0.5f * size_z : -0.5f * size_z});
  }
  // Two counter-clockwise triangles per face, seen from outside.
  mesh.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                  2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  return mesh;
}

Mesh CylinderMesh(float radius, float length, int sides) {
  Mesh mesh;
  for (int k = 0; k < sides; ++k) {
    const float angle = 2.0f * static_cast<float>(M_PI) * static_cast<float>(k) / static_cast<float>(sides);
    for (const float z : {-0.5f * length, 0.5f * length}) {
      mesh.positions.insert(mesh.positions.end(),
                            {radius * std::cos(angle), radius * std::sin(angle), z});
    }
  }
  mesh.positions.insert(mesh.positions.end(), {0, 0, -0.5f * length, 0, 0, 0.5f * length});
  const auto n = static_cast<std::uint32_t>(sides);
  const std::uint32_t bottom = 2 * n, top = bottom + 1;  // the caps' centres
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t next = (k + 1) % n;
    const std::uint32_t a = 2 * k, b = 2 * next;  // bottom ring; +1 is the top ring
    mesh.indices.insert(mesh.indices.end(),
                        {a, b, b + 1, a, b + 1, a + 1, bottom, b, a, top, a + 1, b + 1});
  }
  return mesh;
}

Mesh SphereMesh(float radius, int bands) {
  Mesh mesh;
  const int around = 2 * bands;
  for (int i = 0; i <= bands; ++i) {
    const float polar = static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(bands);
    for (int j = 0; j < around; ++j) {
      const float azimuth = 2.0f * static_cast<float>(M_PI) * static_cast<float>(j) / static_cast<float>(around);
      mesh.positions.insert(mesh.positions.end(),
                            {radius * std::sin(polar) * std::cos(azimuth),
                             radius * std::sin(polar) * std::sin(azimuth),
                             radius * std::cos(polar)});
    }
  }
  for (int i = 0; i < bands; ++i) {
    for (int j = 0; j < around; ++j) {
      const auto a = static_cast<std::uint32_t>(i * around + j);
      const auto b = static_cast<std::uint32_t>(i * around + (j + 1) % around);
      const auto c = a + static_cast<std::uint32_t>(around), d = b + static_cast<std::uint32_t>(around);
      mesh.indices.insert(mesh.indices.end(), {a, c, d, a, d, b});
    }
  }
  return mesh;
}

// tinyobjloader reads a coordinate it cannot parse ("nan", "inf") as 0: each vertex line's
// numbers are checked here first.
static void CheckObjVertices(const std::string& path, const std::string& text) {
  std::istringstream lines(text);
  long number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    if (line.rfind("v ", 0) != 0 && line.rfind("v\t", 0) != 0) continue;
    std::istringstream fields(line.substr(2));
    for (std::string field; fields >> field;) {
      char* end = nullptr;
      const double value = std::strtod(field.c_str(), &end);
      if (*end != '\0' || !std::isfinite(value) || std::abs(value) > kMaxCoordinate) {
        throw InputError(path + ":" + std::to_string(number) + ": vertex coordinate " +
                         Quoted(field) + " is not a finite number within ±100 m");
      }
    }
  }
}

Mesh LoadObjMesh(const std::string& path) {
  const std::string text = ReadInputFile(path, "mesh file", kMaxMeshBytes);
  CheckObjVertices(path, text);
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
  CheckCoordinates(path, mesh);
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
