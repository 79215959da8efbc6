// Convex polytopes in both representations at once: vertices with polygonal faces (V-rep, faces
// counter-clockwise seen from outside) and one outward plane per face (H-rep, n.p <= d inside).
// Storage is flat so that a polytope reused across cycles keeps its capacity: clear() and the
// builders allocate only when a polytope grows beyond anything it held before.
#pragma once

#include <array>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "kernels/aabb.h"
#include "kernels/pose.h"
#include "kernels/vec3.h"

namespace cellwatch {

// The geometry kernels' domain: coordinates up to this magnitude (metres). Beyond it, products in
// hull, clipping and distance computations overflow; hull and distance reject such input.
inline constexpr double kMaxCoordinate = 1e9;

struct Plane {
  Vec3 normal;    // unit, pointing out of the polytope
  double offset;  // inside: dot(normal, p) <= offset

  double signed_distance(const Vec3& p) const { return dot(normal, p) - offset; }
};

class ConvexPolytope {
 public:
  ConvexPolytope() = default;
  ConvexPolytope(const ConvexPolytope&) = default;
  ConvexPolytope(ConvexPolytope&&) noexcept = default;
  ConvexPolytope& operator=(ConvexPolytope&&) noexcept = default;
  // Keeps the capacity, and grows it with headroom when it must grow: a polytope reused across
  // cycles (a slot of a reused list) then stops allocating after a few cycles, instead of once per
  // new largest size it receives.
  ConvexPolytope& operator=(const ConvexPolytope& other);

  // The closed box [min, max]; empty when the box is.
  static ConvexPolytope box(const Aabb& box);
  // The same in place, within the capacity this polytope has (8 vertices, 6 faces, 24 indices).
  void set_box(const Aabb& box);
  // A box of edge lengths `size` centred at X_WB's origin, axes along X_WB's rotation.
  static ConvexPolytope box(const Pose& X_WB, const Vec3& size);

  bool empty() const { return vertices_.empty(); }
  std::span<const Vec3> vertices() const { return vertices_; }
  int face_count() const { return static_cast<int>(planes_.size()); }
  // Vertex indices of face f, counter-clockwise seen from outside.
  std::span<const int> face(int f) const {
    return std::span<const int>(face_indices_).subspan(face_begin_[f], face_begin_[f + 1] - face_begin_[f]);
  }
  // Every face's indices in one array, face f from face_begin(f) to face_begin(f + 1).
  std::span<const int> face_indices() const { return face_indices_; }
  int face_begin(int f) const { return face_begin_[f]; }
  const Plane& plane(int f) const { return planes_[f]; }
  std::span<const Plane> planes() const { return planes_; }
  // Fan triangulation of every face, outward winding (for export and rendering).
  void triangulate(std::vector<std::array<int, 3>>& out) const;
  std::vector<std::array<int, 3>> triangles() const;

  const Aabb& bounds() const { return bounds_; }
  double volume() const;
  Vec3 centroid() const;
  // Largest signed distance of p to the face planes: <= 0 inside, > 0 outside (an upper bound on
  // the Euclidean distance to the polytope). +inf for an empty polytope.
  double max_plane_distance(const Vec3& p) const;
  // True when p lies within `tolerance` of the inside of every face plane.
  // Stops at the first plane that excludes p (SIMD, kernels/plane_tests.h); the same answer as
  // max_plane_distance(p) <= tolerance.
  bool contains(const Vec3& p, double tolerance = 0) const;
  // True when every vertex of p is contained (above), so p itself is: the bounding boxes rule
  // most pairs out first. An empty p is contained in anything, nothing in an empty polytope.
  bool contains(const ConvexPolytope& p, double tolerance = 0) const;

  void transform(const Pose& X);
  ConvexPolytope transformed(const Pose& X) const;

  // Structural check for tests and debugging: every vertex inside every plane and every face's
  // vertices on its plane (both within `tolerance`), unit normals, faces with >= 3 vertices, each
  // directed edge used once and its reverse once (a closed, consistently oriented surface), Euler
  // characteristic 2, positive volume. Returns an empty string when valid, else what is wrong.
  std::string validate(double tolerance) const;

  // --- building (used by hull, clipping and shape constructors) ---
  void clear();
  // Like vector::reserve, with the same headroom as copy-assignment when a buffer must grow.
  void reserve(int vertices, int faces, int face_indices);
  int add_vertex(const Vec3& p);
  // Adds a face with a known outward plane.
  void add_face(std::span<const int> indices, const Plane& plane);
  // Adds a face and derives its plane from its vertices (Newell's method, robust for polygons).
  void add_face(std::span<const int> indices);
  void add_face(std::initializer_list<int> indices) { add_face(std::span<const int>(indices.begin(), indices.size())); }
  void add_face(std::initializer_list<int> indices, const Plane& plane) {
    add_face(std::span<const int>(indices.begin(), indices.size()), plane);
  }

 private:
  std::vector<Vec3> vertices_;
  std::vector<int> face_indices_;
  std::vector<int> face_begin_{0};  // face f uses face_indices_[face_begin_[f] .. face_begin_[f+1])
  std::vector<Plane> planes_;
  Aabb bounds_;
};

}  // namespace cellwatch
