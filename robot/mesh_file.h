// Triangle meshes from files (STL, DAE/COLLADA, OBJ and whatever else assimp reads), in metres.
#pragma once

#include <string>

#include "kernels/vec3.h"
#include "robot/link_geometry.h"

namespace cellwatch {

// Every mesh of the file's scene, with the node transforms applied (for COLLADA this includes the
// file's <unit> scale, as ROS tools do; its <up_axis> is ignored, so a Z_UP file stays Z-up), then
// multiplied per axis by `scale`. STL and OBJ have no units: their numbers are taken as metres.
// Throws ConfigError naming the file when it is missing, unreadable or holds no triangles.
TriangleMesh load_mesh_file(const std::string& path, const Vec3& scale = {1, 1, 1});

}  // namespace cellwatch
