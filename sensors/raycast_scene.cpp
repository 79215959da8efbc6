#include "sensors/raycast_scene.h"

#include <embree3/rtcore.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sensors/config_error.h"
#include "sensors/number_text.h"
#include "sensors/shape.h"

namespace cellwatch {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- exact ray intervals of the analytic primitives (double precision, part frame) ----

// The ray o + t d meets a convex primitive in [t0, t1] (empty when t0 > t1). Only the range is
// needed for depth, so no surface normals are computed.
struct Interval {
  double t0 = kInf, t1 = -kInf;
  bool empty() const { return !(t0 <= t1); }
  void intersect(const Interval& o) {
    t0 = std::max(t0, o.t0);
    t1 = std::min(t1, o.t1);
  }
  // Valid when the union of the two intervals is an interval (parts of one convex solid).
  void unite(const Interval& o) {
    if (o.empty()) return;
    if (empty()) {
      *this = o;
      return;
    }
    t0 = std::min(t0, o.t0);
    t1 = std::max(t1, o.t1);
  }
};

constexpr Interval kAll{-kInf, kInf};

// Sphere of radius r at c. Closest-approach form: no cancellation for distant small spheres.
Interval sphere_interval(const Vec3& o, const Vec3& d, const Vec3& c, double r) {
  const double a = dot(d, d);
  const Vec3 oc = o - c;
  const double tc = -dot(oc, d) / a;
  const Vec3 q = oc + tc * d;
  const double h2 = dot(q, q);
  if (h2 > r * r) return {};
  const double half = std::sqrt((r * r - h2) / a);
  return {tc - half, tc + half};
}

// Slab |x| <= h along one axis (o, d: that coordinate of the ray).
Interval slab_interval(double o, double d, double h) {
  if (d == 0) return std::fabs(o) <= h ? kAll : Interval{};
  const double ta = (-h - o) / d, tb = (h - o) / d;
  return {std::min(ta, tb), std::max(ta, tb)};
}

// Infinite cylinder x^2 + y^2 <= r^2 around z.
Interval lateral_interval(const Vec3& o, const Vec3& d, double r) {
  const double a = d.x * d.x + d.y * d.y;
  if (a == 0) return o.x * o.x + o.y * o.y <= r * r ? kAll : Interval{};
  const double tc = -(o.x * d.x + o.y * d.y) / a;
  const double qx = o.x + tc * d.x, qy = o.y + tc * d.y;
  const double h2 = qx * qx + qy * qy;
  if (h2 > r * r) return {};
  const double half = std::sqrt((r * r - h2) / a);
  return {tc - half, tc + half};
}

Interval cylinder_interval(const Vec3& o, const Vec3& d, double r, double half_height) {
  Interval in = lateral_interval(o, d, r);
  in.intersect(slab_interval(o.z, d.z, half_height));
  return in;
}

enum class PrimitiveKind { box, sphere, cylinder, capsule };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::box;
  Vec3 half;  // box: half sizes
  double radius = 0;
  double half_length = 0;  // cylinder: half height; capsule: half segment length

  Interval interval(const Vec3& o, const Vec3& d) const {
    switch (kind) {
      case PrimitiveKind::box: {
        Interval in = slab_interval(o.x, d.x, half.x);
        in.intersect(slab_interval(o.y, d.y, half.y));
        in.intersect(slab_interval(o.z, d.z, half.z));
        return in;
      }
      case PrimitiveKind::sphere:
        return sphere_interval(o, d, {}, radius);
      case PrimitiveKind::cylinder:
        return cylinder_interval(o, d, radius, half_length);
      case PrimitiveKind::capsule: {
        // A convex union of a capped cylinder and two spheres: entry = earliest entry, exit =
        // latest exit.
        Interval in = cylinder_interval(o, d, radius, half_length);
        in.unite(sphere_interval(o, d, {0, 0, half_length}, radius));
        in.unite(sphere_interval(o, d, {0, 0, -half_length}, radius));
        return in;
      }
    }
    return {};
  }

  Aabb bounds() const {
    switch (kind) {
      case PrimitiveKind::box:
        return {-half, half};
      case PrimitiveKind::sphere:
        return {-Vec3{radius, radius, radius}, Vec3{radius, radius, radius}};
      case PrimitiveKind::cylinder:
        return {-Vec3{radius, radius, half_length}, Vec3{radius, radius, half_length}};
      case PrimitiveKind::capsule: {
        const double hz = half_length + radius;
        return {-Vec3{radius, radius, hz}, Vec3{radius, radius, hz}};
      }
    }
    return {};
  }
};

void primitive_bounds(const RTCBoundsFunctionArguments* args) {
  const Aabb b = static_cast<const Primitive*>(args->geometryUserPtr)->bounds();
  RTCBounds* o = args->bounds_o;
  // Rounded outwards so that float bounds never cut the exact surface.
  o->lower_x = std::nextafter(static_cast<float>(b.min.x), -INFINITY);
  o->lower_y = std::nextafter(static_cast<float>(b.min.y), -INFINITY);
  o->lower_z = std::nextafter(static_cast<float>(b.min.z), -INFINITY);
  o->upper_x = std::nextafter(static_cast<float>(b.max.x), INFINITY);
  o->upper_y = std::nextafter(static_cast<float>(b.max.y), INFINITY);
  o->upper_z = std::nextafter(static_cast<float>(b.max.z), INFINITY);
}

void primitive_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* prim = static_cast<const Primitive*>(args->geometryUserPtr);
  const unsigned n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    const Vec3 o{RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i)};
    const Vec3 d{RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i)};
    const double tnear = RTCRayN_tnear(ray, n, i), tfar = RTCRayN_tfar(ray, n, i);
    const Interval in = prim->interval(o, d);
    if (in.empty()) continue;
    double t;
    if (in.t0 >= tnear && in.t0 <= tfar) {
      t = in.t0;
    } else if (in.t0 < tnear && in.t1 >= tnear && in.t1 <= tfar) {  // ray starts inside
      t = in.t1;
    } else {
      continue;
    }
    RTCRayN_tfar(ray, n, i) = static_cast<float>(t);
    // Normals are not computed (depth needs none): report the reversed ray direction.
    RTCHitN_Ng_x(hit, n, i) = static_cast<float>(-d.x);
    RTCHitN_Ng_y(hit, n, i) = static_cast<float>(-d.y);
    RTCHitN_Ng_z(hit, n, i) = static_cast<float>(-d.z);
    RTCHitN_u(hit, n, i) = 0;
    RTCHitN_v(hit, n, i) = 0;
    RTCHitN_primID(hit, n, i) = args->primID;
    RTCHitN_geomID(hit, n, i) = args->geomID;
    RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
  }
}

void require_positive(double x, const char* what) {
  if (!(std::isfinite(x) && x > 0))
    throw ConfigError(std::string("RaycastScene: ") + what + " must be positive, got " + number_text(x));
}

// Flush-to-zero and denormals-are-zero while tracing (Embree's advice), restoring the caller's mode.
class FlushDenormals {
 public:
  FlushDenormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~FlushDenormals() { _mm_setcsr(saved_); }
  FlushDenormals(const FlushDenormals&) = delete;
  FlushDenormals& operator=(const FlushDenormals&) = delete;

 private:
  unsigned saved_;
};

constexpr int kTile = 4;  // 4 x 4 pixels = one rtcIntersect16 packet

}  // namespace

struct RaycastScene::Impl {
  struct Part {
    int id = 0;
    Primitive primitive{};  // user data of analytic parts (address must stay stable)
    RTCScene child = nullptr;  // the part's geometry in its own frame, committed once
    Pose X_WP;
    bool enabled = true;
    Aabb bounds_P;
  };

  RTCDevice device = nullptr;
  std::vector<std::unique_ptr<Part>> parts;
  bool dirty = false;

  Impl() {
    device = rtcNewDevice(nullptr);
    if (!device) throw std::runtime_error("RaycastScene: cannot create an Embree device");
  }
  ~Impl() {
    for (auto& p : parts) rtcReleaseScene(p->child);
    if (device) rtcReleaseDevice(device);
  }

  Part& new_part(int id, const Aabb& bounds_P) {
    auto p = std::make_unique<Part>();
    p->id = id;
    p->bounds_P = bounds_P;
    p->child = rtcNewScene(device);
    parts.push_back(std::move(p));
    return *parts.back();
  }

  // Commits the part's scene; the part index is its place in `parts`.
  int finish_part(Part& p) {
    rtcCommitScene(p.child);
    dirty = true;
    return static_cast<int>(parts.size() - 1);
  }

  int add_primitive(const Primitive& prim, int id) {
    Part& p = new_part(id, prim.bounds());
    p.primitive = prim;
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, 1);
    rtcSetGeometryUserData(g, &p.primitive);
    rtcSetGeometryBoundsFunction(g, primitive_bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, primitive_intersect);
    rtcCommitGeometry(g);
    rtcAttachGeometry(p.child, g);
    rtcReleaseGeometry(g);
    return finish_part(p);
  }

  const Part* find(int part) const {
    return part >= 0 && part < static_cast<int>(parts.size()) ? parts[static_cast<size_t>(part)].get() : nullptr;
  }
};

RaycastScene::RaycastScene() : impl_(std::make_unique<Impl>()) {}
RaycastScene::~RaycastScene() = default;
RaycastScene::RaycastScene(RaycastScene&&) noexcept = default;
RaycastScene& RaycastScene::operator=(RaycastScene&&) noexcept = default;

int RaycastScene::add_mesh(std::span<const Vec3> vertices_P, std::span<const std::array<int, 3>> triangles, int id) {
  if (vertices_P.empty() || triangles.empty()) throw ConfigError("RaycastScene: empty mesh");
  Aabb bounds;
  for (const Vec3& v : vertices_P) {
    if (!is_finite(v)) throw ConfigError("RaycastScene: mesh has a non-finite vertex");
    bounds.extend(v);
  }
  const int nv = static_cast<int>(vertices_P.size());
  for (const auto& t : triangles)
    for (int k : t)
      if (k < 0 || k >= nv)
        throw ConfigError("RaycastScene: mesh triangle index " + std::to_string(k) + " outside [0, " +
                          std::to_string(nv) + ")");
  Impl::Part& p = impl_->new_part(id, bounds);
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), vertices_P.size()));
  for (size_t i = 0; i < vertices_P.size(); ++i) {
    v[3 * i] = static_cast<float>(vertices_P[i].x);
    v[3 * i + 1] = static_cast<float>(vertices_P[i].y);
    v[3 * i + 2] = static_cast<float>(vertices_P[i].z);
  }
  auto* idx = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), triangles.size()));
  for (size_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(triangles[i][k]);
  rtcCommitGeometry(g);
  rtcAttachGeometry(p.child, g);
  rtcReleaseGeometry(g);
  return impl_->finish_part(p);
}

int RaycastScene::add_box(const Vec3& size, int id) {
  require_positive(size.x, "box size x");
  require_positive(size.y, "box size y");
  require_positive(size.z, "box size z");
  Primitive p;
  p.kind = PrimitiveKind::box;
  p.half = 0.5 * size;
  return impl_->add_primitive(p, id);
}

int RaycastScene::add_sphere(double radius, int id) {
  require_positive(radius, "sphere radius");
  Primitive p;
  p.kind = PrimitiveKind::sphere;
  p.radius = radius;
  return impl_->add_primitive(p, id);
}

int RaycastScene::add_cylinder(double radius, double height, int id) {
  require_positive(radius, "cylinder radius");
  require_positive(height, "cylinder height");
  Primitive p;
  p.kind = PrimitiveKind::cylinder;
  p.radius = radius;
  p.half_length = height / 2;
  return impl_->add_primitive(p, id);
}

int RaycastScene::add_capsule(double radius, double length, int id) {
  require_positive(radius, "capsule radius");
  if (!(std::isfinite(length) && length >= 0))
    throw ConfigError("RaycastScene: capsule length must be non-negative, got " + number_text(length));
  Primitive p;
  p.kind = PrimitiveKind::capsule;
  p.radius = radius;
  p.half_length = length / 2;
  return impl_->add_primitive(p, id);
}

bool RaycastScene::set_pose(int part, const Pose& X_WP) {
  const Impl::Part* found = impl_->find(part);
  if (!found || !is_finite(X_WP.t) || !(X_WP.R.orthonormality_error() <= Sensor::kMaxOrthonormalityError)) return false;
  impl_->parts[static_cast<size_t>(part)]->X_WP = X_WP;
  impl_->dirty = true;
  return true;
}

bool RaycastScene::set_enabled(int part, bool enabled) {
  if (!impl_->find(part)) return false;
  Impl::Part& p = *impl_->parts[static_cast<size_t>(part)];
  if (p.enabled == enabled) return true;
  p.enabled = enabled;
  impl_->dirty = true;
  return true;
}

void RaycastScene::commit() { impl_->dirty = false; }

int RaycastScene::part_count() const { return static_cast<int>(impl_->parts.size()); }
int RaycastScene::part_id(int part) const { return impl_->parts.at(static_cast<size_t>(part))->id; }
const Pose& RaycastScene::part_pose(int part) const { return impl_->parts.at(static_cast<size_t>(part))->X_WP; }
bool RaycastScene::part_enabled(int part) const { return impl_->parts.at(static_cast<size_t>(part))->enabled; }
Aabb RaycastScene::part_bounds_P(int part) const { return impl_->parts.at(static_cast<size_t>(part))->bounds_P; }

Aabb RaycastScene::part_bounds_W(int part) const {
  const Impl::Part& p = *impl_->parts.at(static_cast<size_t>(part));
  return transformed_bounds(p.bounds_P, p.X_WP);
}

namespace {
// Only touched without a caller's scratch: a thread_local's first use on a thread allocates.
RenderScratch& thread_scratch() {
  thread_local RenderScratch s;
  return s;
}
}  // namespace

bool RaycastScene::render(const Sensor& sensor, DepthImage& depth, IdImage& ids, const RenderOptions& options,
                          RenderScratch* scratch) const {
  const int w = sensor.width(), h = sensor.height();
  depth.resize(w, h, kInvalidDepth);
  ids.resize(w, h, kNoId);
  if (impl_->dirty) return false;

  // Per tile, the enabled parts whose projected bounding rectangle overlaps it (flattened lists:
  // tile t's parts are tile_parts[tile_begin[t] .. tile_begin[t + 1])).
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  const size_t tiles = static_cast<size_t>(tiles_x) * static_cast<size_t>(tiles_y);
  RenderScratch& s = scratch ? *scratch : thread_scratch();
  using Rect = RenderScratch::Rect;
  std::vector<Rect>& rects = s.rects;
  std::vector<int>& tile_begin = s.tile_begin;
  std::vector<int>& tile_parts = s.tile_parts;
  rects.clear();
  for (int i = 0; i < part_count(); ++i) {
    if (!impl_->parts[static_cast<size_t>(i)]->enabled) continue;
    const Aabb b = part_bounds_W(i);
    const double near = b.distance(Aabb{sensor.origin_W(), sensor.origin_W()});
    const Rect all{i, 0, 0, tiles_x - 1, tiles_y - 1, static_cast<float>(near)};
    if (!options.restrict_to_parts) {
      rects.push_back(all);
      continue;
    }
    // Beyond the largest range any ray of this sensor can reach: invisible.
    if (near > sensor.max_ray_range()) continue;
    double u_lo = kInf, v_lo = kInf, u_hi = -kInf, v_hi = -kInf;
    int in_front = 0;
    for (int c = 0; c < 8; ++c) {
      const Vec3 p{(c & 1) ? b.max.x : b.min.x, (c & 2) ? b.max.y : b.min.y, (c & 4) ? b.max.z : b.min.z};
      double u, v, d;
      if (!sensor.project(p, u, v, d)) continue;
      ++in_front;
      u_lo = std::min(u_lo, u);
      u_hi = std::max(u_hi, u);
      v_lo = std::min(v_lo, v);
      v_hi = std::max(v_hi, v);
    }
    if (in_front == 0) continue;  // wholly behind the sensor plane
    if (in_front < 8) {           // straddles the sensor plane: its projection is unbounded
      rects.push_back(all);
      continue;
    }
    // Pixels whose centre lies in [u_lo, u_hi] x [v_lo, v_hi], one pixel of slack for rounding.
    const int u0 = static_cast<int>(std::clamp(std::floor(u_lo) - 1, 0.0, double(w)));
    const int u1 = static_cast<int>(std::clamp(std::ceil(u_hi) + 1, -1.0, double(w - 1)));
    const int v0 = static_cast<int>(std::clamp(std::floor(v_lo) - 1, 0.0, double(h)));
    const int v1 = static_cast<int>(std::clamp(std::ceil(v_hi) + 1, -1.0, double(h - 1)));
    if (u0 <= u1 && v0 <= v1) rects.push_back({i, u0 / kTile, v0 / kTile, u1 / kTile, v1 / kTile, all.near});
  }
  // Nearest first (the tiles' lists keep this order): a lane stops at the first part that starts
  // beyond its hit so far.
  std::sort(rects.begin(), rects.end(), [](const Rect& a, const Rect& b) { return a.near < b.near || (a.near == b.near && a.part < b.part); });
  std::vector<float>& part_near = s.part_near;
  part_near.resize(impl_->parts.size());
  for (const Rect& r : rects) part_near[static_cast<size_t>(r.part)] = r.near;
  tile_begin.assign(tiles + 1, 0);
  for (const Rect& r : rects)
    for (int ty = r.ty0; ty <= r.ty1; ++ty)
      for (int tx = r.tx0; tx <= r.tx1; ++tx) ++tile_begin[static_cast<size_t>(ty) * tiles_x + tx + 1];
  for (size_t t = 0; t < tiles; ++t) tile_begin[t + 1] += tile_begin[t];
  tile_parts.resize(static_cast<size_t>(tile_begin[tiles]));
  for (const Rect& r : rects)  // tile_begin[t] runs ahead while filling, then is shifted back
    for (int ty = r.ty0; ty <= r.ty1; ++ty)
      for (int tx = r.tx0; tx <= r.tx1; ++tx) tile_parts[static_cast<size_t>(tile_begin[static_cast<size_t>(ty) * tiles_x + tx]++)] = r.part;
  for (size_t t = tiles; t > 0; --t) tile_begin[t] = tile_begin[t - 1];
  tile_begin[0] = 0;

  // Each part is traced in its own frame (its scene never changes; moving a part costs nothing),
  // the nearest hit over the tile's parts wins.
  FlushDenormals flush;
  const RayGrid& rays = sensor.center_rays();
  const Vec3& o = sensor.origin_W();
  const float min_range = static_cast<float>(sensor.min_range()), max_range = static_cast<float>(sensor.max_range());
  const float pull = static_cast<float>(options.pull_towards_sensor);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 packet;
  // Every lane holds a well-formed ray, the inactive ones too: with 8-wide vectors Embree runs a
  // 16-ray packet as two halves and its checks read lanes the mask leaves out (garbage there aborts
  // Embree's assertions on such CPUs).
  for (int l = 0; l < 16; ++l) {
    packet.ray.org_x[l] = packet.ray.org_y[l] = packet.ray.org_z[l] = 0;
    packet.ray.dir_x[l] = packet.ray.dir_y[l] = 0;
    packet.ray.dir_z[l] = 1;
    packet.ray.tnear[l] = packet.ray.tfar[l] = packet.ray.time[l] = 0;
    packet.ray.mask[l] = 0xFFFFFFFFu;
    packet.ray.id[l] = static_cast<unsigned>(l);
    packet.ray.flags[l] = 0;
    packet.hit.geomID[l] = packet.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
  }
  alignas(64) int valid[16], tile_valid[16];
  float best[16];
  int best_part[16];
  for (int ty = 0; ty < tiles_y; ++ty) {
    for (int tx = 0; tx < tiles_x; ++tx) {
      const size_t t = static_cast<size_t>(ty) * tiles_x + tx;
      if (tile_begin[t] == tile_begin[t + 1]) continue;
      for (int l = 0; l < 16; ++l) {
        const int u = tx * kTile + l % kTile, v = ty * kTile + l / kTile;
        tile_valid[l] = u < w && v < h ? -1 : 0;
        best[l] = tile_valid[l] ? max_range * rays.range_factor[rays.index(u, v)] : 0;
        best_part[l] = -1;
      }
      for (int k = tile_begin[t]; k < tile_begin[t + 1]; ++k) {
        const int part = tile_parts[static_cast<size_t>(k)];
        const Impl::Part& p = *impl_->parts[static_cast<size_t>(part)];
        const Mat3 Rt = p.X_WP.R.transposed();  // rays into the part frame: x_P = R^T (x_W - t)
        const Vec3 o_P = Rt * (o - p.X_WP.t);
        const float near = part_near[static_cast<size_t>(part)];
        int lanes = 0;
        for (int l = 0; l < 16; ++l) {
          valid[l] = tile_valid[l] && near <= best[l] ? -1 : 0;
          if (!valid[l]) continue;
          ++lanes;
          const int u = tx * kTile + l % kTile, v = ty * kTile + l / kTile;
          const size_t i = rays.index(u, v);
          const Vec3 d_W{rays.x_W[i], rays.y_W[i], rays.z_W[i]};
          const Vec3 d_P = Rt * d_W;
          packet.ray.org_x[l] = static_cast<float>(o_P.x);
          packet.ray.org_y[l] = static_cast<float>(o_P.y);
          packet.ray.org_z[l] = static_cast<float>(o_P.z);
          packet.ray.dir_x[l] = static_cast<float>(d_P.x);
          packet.ray.dir_y[l] = static_cast<float>(d_P.y);
          packet.ray.dir_z[l] = static_cast<float>(d_P.z);
          packet.ray.tnear[l] = 0;
          packet.ray.tfar[l] = best[l];
          packet.ray.time[l] = 0;
          packet.ray.mask[l] = 0xFFFFFFFFu;
          packet.ray.id[l] = static_cast<unsigned>(l);
          packet.ray.flags[l] = 0;
          packet.hit.geomID[l] = RTC_INVALID_GEOMETRY_ID;
          packet.hit.instID[0][l] = RTC_INVALID_GEOMETRY_ID;
        }
        if (lanes == 0) break;  // every later part starts farther still
        rtcIntersect16(valid, p.child, &context, &packet);
        for (int l = 0; l < 16; ++l) {
          if (!valid[l] || packet.hit.geomID[l] == RTC_INVALID_GEOMETRY_ID) continue;
          best[l] = packet.ray.tfar[l];
          best_part[l] = part;
        }
      }
      for (int l = 0; l < 16; ++l) {
        if (best_part[l] < 0) continue;
        const int u = tx * kTile + l % kTile, v = ty * kTile + l / kTile;
        const size_t k = rays.index(u, v);
        const float range = best[l];
        const float factor = rays.range_factor[k];
        const float d = range / factor;
        if (!(d >= min_range && d <= max_range)) continue;
        depth.pixels[k] = std::max(range - pull, 0.0f) / factor;
        ids.pixels[k] = impl_->parts[static_cast<size_t>(best_part[l])]->id;
      }
    }
  }
  return true;
}

}  // namespace cellwatch
