// Exact solid shapes in their own frame P (centred at the origin of P): the ground-truth geometry
// of simulated objects, and what RaycastScene renders. Conventions as in sensors/raycast_scene.h:
// box [-size/2, size/2]; sphere; cylinder axis z, z in [-length/2, length/2] (length = height);
// capsule axis z, hemisphere centres at z = +-length/2 (length = cylindrical part only, total
// extent length + 2 radius); mesh = closed triangle surface (vertices in P).
#pragma once

#include <array>
#include <memory>
#include <random>
#include <vector>

#include "kernels/aabb.h"
#include "kernels/pose.h"
#include "kernels/vec3.h"

namespace cellwatch {

class RaycastScene;

enum class ShapeType { box, sphere, cylinder, capsule, mesh };
const char* to_string(ShapeType type);

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;  // outward winding (counter-clockwise seen from outside)
};

// Volume centroid of a closed, outward-wound mesh (the centre of its bounding box when the volume
// is (nearly) zero, i.e. for an open or flat surface).
Vec3 volume_centroid(const TriangleMesh& mesh);

struct Shape {
  ShapeType type = ShapeType::sphere;
  Vec3 size;                                 // box edge lengths
  double radius = 0;                         // sphere, cylinder, capsule
  double length = 0;                         // cylinder height; capsule segment length (between hemisphere centres)
  std::shared_ptr<const TriangleMesh> mesh;  // mesh only

  static Shape box(const Vec3& size);
  static Shape sphere(double radius);
  static Shape cylinder(double radius, double height);
  static Shape capsule(double radius, double length);
  // Throws ConfigError for an empty mesh or bad indices.
  static Shape from_mesh(std::shared_ptr<const TriangleMesh> mesh);

  // Tight bounds in P.
  Aabb bounds() const;
  // Volume in m^3 (meshes: divergence theorem, needs a closed outward-wound surface).
  double volume() const;
  // Exact Euclidean signed distance from p_P to the surface: < 0 inside, > 0 outside. Meshes:
  // distance to the nearest triangle, sign from the generalised winding number (O(triangles)).
  double signed_distance(const Vec3& p_P) const;
  bool contains(const Vec3& p_P) const { return signed_distance(p_P) <= 0; }
  // Appends n points uniformly distributed in the solid (rejection sampling in bounds()); fewer
  // only for a (nearly) zero-volume mesh.
  void sample_interior(std::mt19937_64& rng, int n, std::vector<Vec3>& out_P) const;

  // Adds this shape as a part of `scene` (exact primitive or triangle mesh); returns the part index.
  int add_to(RaycastScene& scene, int id) const;
};

// A shape at a pose in the world: the exact ground-truth primitive (type, parameters, X_WP) from
// which distances can be computed.
struct PlacedShape {
  Shape shape;
  Pose X_WP;

  double signed_distance(const Vec3& p_W) const { return shape.signed_distance(X_WP.inverse() * p_W); }
  bool contains(const Vec3& p_W) const { return signed_distance(p_W) <= 0; }
  // The world box around shape.bounds() at X_WP.
  Aabb bounds_W() const;
};

// World box around the part-frame box `b_P` placed at X_WP (its 8 corners transformed).
Aabb transformed_bounds(const Aabb& b_P, const Pose& X_WP);

}  // namespace cellwatch
