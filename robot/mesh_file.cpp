#include "robot/mesh_file.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <filesystem>

#include "sensors/config_error.h"

namespace cellwatch {

namespace {

void append_node(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, const Vec3& scale,
                 TriangleMesh& out) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = X * mesh.mVertices[v];
      out.vertices.push_back({p.x * scale.x, p.y * scale.y, p.z * scale.z});
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left over after triangulation
      out.triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                               base + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) append_node(scene, *node.mChildren[c], X, scale, out);
}

}  // namespace

TriangleMesh load_mesh_file(const std::string& path, const Vec3& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw ConfigError(path + ": mesh file not found");
  Assimp::Importer importer;
  // ROS convention: geometry is Z-up as written; assimp would otherwise rotate Z_UP COLLADA files to Y-up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw ConfigError(path + ": cannot read mesh: " + importer.GetErrorString());
  TriangleMesh mesh;
  append_node(*scene, *scene->mRootNode, aiMatrix4x4(), scale, mesh);
  if (mesh.triangles.empty()) throw ConfigError(path + ": mesh file holds no triangles");
  for (const Vec3& v : mesh.vertices)
    if (!is_finite(v)) throw ConfigError(path + ": mesh has a non-finite vertex");
  // An odd number of mirrored axes flips the winding; keep triangles facing outwards.
  if (scale.x * scale.y * scale.z < 0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

}  // namespace cellwatch
