// Robot models from URDF (urdfdom) with collision geometry: meshes through assimp (STL, DAE, ...)
// with their `scale`, and box, cylinder and sphere primitives. Joints: revolute, continuous,
// prismatic and fixed; floating, planar and mimic joints are rejected. Visual elements are ignored.
//
// Mesh file names: relative names are relative to the URDF's directory; "file://" names are
// absolute; "package://PKG/REST" resolves to DIR/REST for the nearest directory DIR named PKG that
// contains the URDF, else to REST relative to the URDF's directory.
#pragma once

#include <string>

#include "robot/robot_model.h"

namespace cellwatch {

// Throws ConfigError naming the file and the link, joint or mesh at fault. `tool_link` as in RobotModel.
RobotModel load_urdf(const std::string& path, const std::string& tool_link = "");
// `directory` resolves relative mesh names; `source` names the text in messages.
RobotModel parse_urdf(const std::string& xml, const std::string& directory, const std::string& source,
                      const std::string& tool_link = "");

// The file a URDF mesh name refers to (see above); no existence check.
std::string resolve_mesh_filename(const std::string& filename, const std::string& directory);

}  // namespace cellwatch
