#include "tests/kernels/fcl_oracle.h"

#include <ccd/ccd.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk_libccd.h>

#include <cmath>

namespace cellwatch::testing {

namespace {

void support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto vertices = static_cast<const ConvexPolytope*>(obj)->vertices();
  const Vec3 d{dir->v[0], dir->v[1], dir->v[2]};
  size_t best = 0;
  for (size_t i = 1; i < vertices.size(); ++i)
    if (dot(vertices[i], d) > dot(vertices[best], d)) best = i;
  ccdVec3Set(out, vertices[best].x, vertices[best].y, vertices[best].z);
}

}  // namespace

bool ccd_gjk_intersect(const ConvexPolytope& a, const ConvexPolytope& b) {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = support;
  ccd.support2 = support;
  ccd.max_iterations = 200;
  return ccdGJKIntersect(&a, &b, &ccd) != 0;
}

FclDistance fcl_gjk_distance(const ConvexPolytope& a, const ConvexPolytope& b) {
  FclDistance r;
  double dist = -1;
  Eigen::Vector3d pa, pb;
  const bool separated = fcl::detail::GJKDistance<double>(const_cast<ConvexPolytope*>(&a), support,
                                                          const_cast<ConvexPolytope*>(&b), support, 200, 1e-12, &dist,
                                                          &pa, &pb);
  if (!separated || !std::isfinite(dist)) return r;
  r.separated = true;
  r.point_a = {pa.x(), pa.y(), pa.z()};
  r.point_b = {pb.x(), pb.y(), pb.z()};
  r.distance = norm(r.point_b - r.point_a);
  return r;
}

}  // namespace cellwatch::testing
