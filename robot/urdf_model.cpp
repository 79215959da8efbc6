#include "robot/urdf_model.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>
#include <utility>

#include "sensors/mesh_file.h"
#include "sensors/config_error.h"

namespace cellwatch {

namespace fs = std::filesystem;

namespace {

Pose to_pose(const urdf::Pose& p) {
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  Pose X;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.R.m[r][c] = R(r, c);
  X.t = {p.position.x, p.position.y, p.position.z};
  return X;
}

Vec3 to_vec3(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

CollisionShape to_shape(const urdf::Collision& c, const std::string& directory, const std::string& where) {
  const Pose X_LS = to_pose(c.origin);
  if (!c.geometry) throw ConfigError(where + ": collision without geometry");
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const Vec3 size = to_vec3(static_cast<const urdf::Box&>(*c.geometry).dim);
      if (!(size.x > 0 && size.y > 0 && size.z > 0))
        throw ConfigError(where + ": box size must be positive, got " + std::to_string(size.x) + " " +
                          std::to_string(size.y) + " " + std::to_string(size.z));
      return {Shape::box(size), X_LS, "box"};
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(*c.geometry);
      if (!(cyl.radius > 0 && cyl.length > 0))
        throw ConfigError(where + ": cylinder radius and length must be positive, got " +
                          std::to_string(cyl.radius) + " and " + std::to_string(cyl.length));
      return {Shape::cylinder(cyl.radius, cyl.length), X_LS, "cylinder"};
    }
    case urdf::Geometry::SPHERE: {
      const double r = static_cast<const urdf::Sphere&>(*c.geometry).radius;
      if (!(r > 0)) throw ConfigError(where + ": sphere radius must be positive, got " + std::to_string(r));
      return {Shape::sphere(r), X_LS, "sphere"};
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*c.geometry);
      const std::string file = resolve_mesh_filename(mesh.filename, directory);
      const std::string what = where + ": mesh '" + mesh.filename + "': ";
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) throw ConfigError(what + file + ": mesh file not found");
      try {
        return {Shape::from_mesh(load_mesh_file(file, to_vec3(mesh.scale))), X_LS, file};
      } catch (const ConfigError& e) {
        throw ConfigError(what + e.what());
      }
    }
  }
  throw ConfigError(where + ": unknown collision geometry type");
}

}  // namespace

std::string resolve_mesh_filename(const std::string& filename, const std::string& directory) {
  const std::string file_prefix = "file://", package_prefix = "package://";
  if (filename.rfind(file_prefix, 0) == 0) return filename.substr(file_prefix.size());
  if (filename.rfind(package_prefix, 0) == 0) {
    const std::string rest = filename.substr(package_prefix.size());
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    for (fs::path dir = fs::absolute(directory); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == package) return (dir / inside).string();
      if (dir == dir.parent_path()) break;
    }
    return (fs::path(directory) / inside).string();
  }
  const fs::path p(filename);
  return p.is_absolute() ? filename : (fs::path(directory) / p).string();
}

RobotModel load_urdf(const std::string& path, const std::string& tool_link) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open URDF file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_urdf(text.str(), fs::path(path).parent_path().string(), path, tool_link);
}

RobotModel parse_urdf(const std::string& xml, const std::string& directory, const std::string& source,
                      const std::string& tool_link) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw ConfigError(source + ": not a valid URDF (urdfdom rejected it; see its message above)");
  // urdfdom's links own their children (shared_ptr), so a URDF whose joints form a cycle (which
  // urdfdom accepts and RobotModel rejects) would leak its model: the child lists are cleared
  // however this function ends (found by fuzzing, LeakSanitizer).
  struct ReleaseChildren {
    const urdf::ModelInterface& m;
    ~ReleaseChildren() {
      for (const auto& [name, l] : m.links_)
        if (l) l->child_links.clear();
    }
  } release{*model};

  std::vector<Link> links;
  std::map<std::string, int> link_index;
  for (const auto& [name, l] : model->links_) {
    Link link;
    link.name = name;
    const std::string where = source + ": link '" + name + "'";
    for (const urdf::CollisionSharedPtr& c : l->collision_array)
      if (c) link.shapes.push_back(to_shape(*c, directory, where));
    link_index[name] = static_cast<int>(links.size());
    links.push_back(std::move(link));
  }

  std::vector<Joint> joints;
  for (const auto& [name, j] : model->joints_) {
    const std::string where = source + ": joint '" + name + "'";
    Joint joint;
    joint.name = name;
    switch (j->type) {
      case urdf::Joint::REVOLUTE: joint.type = JointType::revolute; break;
      case urdf::Joint::CONTINUOUS: joint.type = JointType::continuous; break;
      case urdf::Joint::PRISMATIC: joint.type = JointType::prismatic; break;
      case urdf::Joint::FIXED: joint.type = JointType::fixed; break;
      case urdf::Joint::FLOATING: throw ConfigError(where + ": floating joints are not supported");
      case urdf::Joint::PLANAR: throw ConfigError(where + ": planar joints are not supported");
      default: throw ConfigError(where + ": unknown joint type");
    }
    if (j->mimic) throw ConfigError(where + ": mimic joints are not supported");
    const auto parent = link_index.find(j->parent_link_name), child = link_index.find(j->child_link_name);
    if (parent == link_index.end()) throw ConfigError(where + ": unknown parent link '" + j->parent_link_name + "'");
    if (child == link_index.end()) throw ConfigError(where + ": unknown child link '" + j->child_link_name + "'");
    joint.parent_link = parent->second;
    joint.child_link = child->second;
    joint.origin = to_pose(j->parent_to_joint_origin_transform);
    joint.axis = to_vec3(j->axis);
    if (j->limits) {
      if (joint.type == JointType::revolute || joint.type == JointType::prismatic) {
        joint.lower = j->limits->lower;
        joint.upper = j->limits->upper;
      }
      if (j->limits->velocity > 0) joint.max_velocity = j->limits->velocity;
    } else if (joint.type == JointType::revolute || joint.type == JointType::prismatic) {
      throw ConfigError(where + ": " + to_string(joint.type) + " joint without <limit>");
    }
    joints.push_back(std::move(joint));
  }
  return RobotModel(model->getName(), source, std::move(links), std::move(joints), tool_link);
}

}  // namespace cellwatch
