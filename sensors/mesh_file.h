// Triangle meshes from files (STL, OBJ, COLLADA and whatever else assimp reads), for simulated objects
// and robot links. COLLADA: the file's <unit> scale is applied, its <up_axis> is not (coordinates
// stay as written, as ROS tools read them).
#pragma once

#include <memory>
#include <string>

#include "kernels/vec3.h"
#include "sensors/shape.h"

namespace cellwatch {

// All triangles of all meshes in the file (node transforms applied), vertices multiplied
// component-wise by `scale`. Throws ConfigError naming the file when it cannot be read or holds no
// triangles.
std::shared_ptr<TriangleMesh> load_mesh_file(const std::string& path, const Vec3& scale = {1, 1, 1});

}  // namespace cellwatch
