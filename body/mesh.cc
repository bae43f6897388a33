#include "body/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <assimp/Importer.hpp>
#include <mutex>

#include "common/error.h"

namespace skiskill {
namespace {

// Metres per unit of u and v: for each triangle, the lengths of dp/du and dp/dv, weighted by the
// triangle's area.
Eigen::Vector2f EstimateUvExtent(const Mesh& mesh) {
  double weight = 0, extent_u = 0, extent_v = 0;
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const auto& p0 = mesh.positions_in_part[mesh.indices[t]];
    const auto& p1 = mesh.positions_in_part[mesh.indices[t + 1]];
    const auto& p2 = mesh.positions_in_part[mesh.indices[t + 2]];
    const Eigen::Vector2d d1 =
        (mesh.uvs[mesh.indices[t + 1]] - mesh.uvs[mesh.indices[t]]).cast<double>();
    const Eigen::Vector2d d2 =
        (mesh.uvs[mesh.indices[t + 2]] - mesh.uvs[mesh.indices[t]]).cast<double>();
    const double det = d1.x() * d2.y() - d2.x() * d1.y();
    if (std::abs(det) < 1e-12) continue;
    const Eigen::Vector3d e1 = (p1 - p0).cast<double>(), e2 = (p2 - p0).cast<double>();
    const Eigen::Vector3d dp_du = (e1 * d2.y() - e2 * d1.y()) / det;
    const Eigen::Vector3d dp_dv = (e2 * d1.x() - e1 * d2.x()) / det;
    const double area = 0.5 * e1.cross(e2).norm();
    extent_u += area * dp_du.norm();
    extent_v += area * dp_dv.norm();
    weight += area;
  }
  if (weight <= 0) return Eigen::Vector2f::Ones();
  return Eigen::Vector2f(static_cast<float>(extent_u / weight),
                         static_cast<float>(extent_v / weight));
}

}  // namespace

Mesh LoadMesh(const std::string& path) {
  // Assimp's importer shares globals of its library (DefaultIOSystem): two loads on two threads
  // race (ThreadSanitizer, `sweep --jobs 2`). Meshes load once per body model: one at a time.
  static std::mutex assimp_mutex;
  std::lock_guard<std::mutex> lock(assimp_mutex);
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                  aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    throw InputError(path, "", std::string("cannot read the mesh: ") + importer.GetErrorString());
  }
  Mesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(mesh.positions_in_part.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh.positions_in_part.emplace_back(p.x, p.y, p.z);
      const aiVector3D n = part->HasNormals() ? part->mNormals[v] : aiVector3D(0, 0, 1);
      mesh.normals_in_part.emplace_back(n.x, n.y, n.z);
      if (part->HasTextureCoords(0)) {
        mesh.uvs.emplace_back(part->mTextureCoords[0][v].x, part->mTextureCoords[0][v].y);
      } else {
        mesh.uvs.emplace_back(0.f, 0.f);
      }
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      for (int k = 0; k < 3; ++k) mesh.indices.push_back(base + face.mIndices[k]);
    }
  }
  if (mesh.indices.empty()) throw InputError(path, "", "the mesh holds no triangles");
  mesh.uv_extent_m = EstimateUvExtent(mesh);
  return mesh;
}

}  // namespace skiskill
