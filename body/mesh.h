// A part's triangle mesh in the part's own frame (metres), UV-mapped, loaded with assimp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace skiskill {

struct Mesh {
  std::vector<Eigen::Vector3f> positions_in_part;  // metres
  std::vector<Eigen::Vector3f> normals_in_part;    // unit, one per vertex
  std::vector<Eigen::Vector2f> uvs;                // texture coordinates, u wraps around the part
  std::vector<std::uint32_t> indices;              // 3 per triangle
  // Metres of surface per unit of u and of v (area-weighted mean over the triangles), so that a
  // procedural texture can be given a physical feature size.
  Eigen::Vector2f uv_extent_m = Eigen::Vector2f::Ones();

  int num_triangles() const { return static_cast<int>(indices.size() / 3); }
};

// Loads every mesh of a file (OBJ, glTF, anything assimp reads) merged into one. Throws InputError
// naming the file when assimp cannot read it or it holds no triangles.
Mesh LoadMesh(const std::string& path);

}  // namespace skiskill
