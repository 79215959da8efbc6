#include "sensors/mesh_file.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>

#include "sensors/config_error.h"

namespace cellwatch {

std::shared_ptr<TriangleMesh> load_mesh_file(const std::string& path, const Vec3& scale) {
  Assimp::Importer importer;
  // Coordinates as written (the ROS/URDF convention, Z-up worlds): assimp would otherwise rotate
  // COLLADA files whose <up_axis> is Z_UP into Y-up. Their <unit> scale is still applied.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (!scene) throw ConfigError(path + ": cannot read mesh: " + importer.GetErrorString());
  auto mesh = std::make_shared<TriangleMesh>();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const int base = static_cast<int>(mesh->vertices.size());
    for (unsigned i = 0; i < am->mNumVertices; ++i) {
      const aiVector3D& v = am->mVertices[i];
      mesh->vertices.push_back({v.x * scale.x, v.y * scale.y, v.z * scale.z});
    }
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      mesh->triangles.push_back({base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2])});
    }
  }
  if (mesh->triangles.empty()) throw ConfigError(path + ": mesh file holds no triangles");
  // A negative number of mirrored axes flips the winding; restore outward orientation.
  if (scale.x * scale.y * scale.z < 0)
    for (auto& t : mesh->triangles) std::swap(t[1], t[2]);
  return mesh;
}

}  // namespace cellwatch
