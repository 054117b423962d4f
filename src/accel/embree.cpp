// Intel Embree 3 behind tray's accelerator interface (see embree.h).
//
// The scene holds at most two Embree geometries: geomID 0, every triangle primitive (shape
// triangles and mesh triangles) in one indexed triangle mesh; geomID 1, every other shape and
// every object instance as a user primitive whose callbacks call SceneGeometry::intersect. Tables map Embree's primID back
// to tray's primitive number.
//
// Interval: tray's rays cover t in (0, t_max); Embree reports hits in (tnear, tfar]. So tnear = 0
// and tfar = the largest float below t_max. The user callbacks turn Embree's closed bound back
// into tray's open one with nextafter(tfar, +inf), which is t_max itself on the first call and
// the current closest t afterwards.
//
// Built with RTC_SCENE_FLAG_ROBUST (watertight triangle test and conservative box tests, as
// tray's own kernels; this Embree has no backface culling, so both sides hit) and
// RTC_BUILD_QUALITY_HIGH (SAH with spatial splits). Each accelerator owns its device, so the
// device's memory monitor counts exactly this accelerator's memory.
#include "accel/embree.h"

#include <bit>

#include <stdexcept>

#ifdef TRAY_HAVE_EMBREE
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>
#endif

namespace tray {

#ifdef TRAY_HAVE_EMBREE

namespace {

constexpr unsigned kTriangleGeometry = 0;
constexpr unsigned kUserGeometry = 1;

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "no error";
    case RTC_ERROR_UNKNOWN: return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
    case RTC_ERROR_CANCELLED: return "cancelled";
  }
  return "error";
}

// The tray ray for lane i of an Embree ray packet, with Embree's closed tfar made open again.
Ray lane_ray(RTCRayN* rays, unsigned n, unsigned i) {
  return Ray{Vec3(RTCRayN_org_x(rays, n, i), RTCRayN_org_y(rays, n, i), RTCRayN_org_z(rays, n, i)),
             Vec3(RTCRayN_dir_x(rays, n, i), RTCRayN_dir_y(rays, n, i), RTCRayN_dir_z(rays, n, i)),
             std::nextafter(RTCRayN_tfar(rays, n, i), kInfinity)};
}

void set_ray(RTCRay& r, const Ray& ray) {
  r.org_x = ray.o.x, r.org_y = ray.o.y, r.org_z = ray.o.z;
  r.dir_x = ray.d.x, r.dir_y = ray.d.y, r.dir_z = ray.d.z;
  r.tnear = 0;
  r.tfar = ray.t_max > 0 ? std::nextafter(ray.t_max, 0.0f) : 0.0f;  // (0, t_max) as (0, tfar]
  r.time = 0;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
}

}  // namespace

struct EmbreeAccel::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  SceneGeometry geometry;
  // primID in geometry 0 -> tray primitive, with the diagonal of the triangle's bounding box
  // (to judge the precision of Embree's t; in the same cache line as the id).
  struct TriangleRef {
    uint32_t prim;
    float size;
  };
  std::vector<TriangleRef> triangles;
  std::vector<uint32_t> user_prim;      // primID in geometry 1 -> tray primitive
  std::atomic<int64_t> embree_bytes{0};  // what the device holds now, from its memory monitor
  std::mutex error_mutex;
  std::string error;  // the first error the device reported

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  // Errors arrive through a C callback, where throwing is not allowed: they are kept here and
  // thrown after the call that caused them.
  void throw_if_failed(const char* what) {
    std::lock_guard lock(error_mutex);
    if (!error.empty()) throw std::runtime_error(std::string("embree: ") + what + ": " + error);
  }

  void add_triangles();
  void add_user_shapes();

  // Embree's callbacks; `user` is this Impl.
  static void on_error(void* user, RTCError code, const char* message);
  static bool on_memory(void* user, ssize_t bytes, bool post);
  static void user_bounds(const RTCBoundsFunctionArguments* args);
  static void user_intersect(const RTCIntersectFunctionNArguments* args);
  static void user_occluded(const RTCOccludedFunctionNArguments* args);
};

void EmbreeAccel::Impl::on_error(void* user, RTCError code, const char* message) {
  auto* impl = static_cast<Impl*>(user);
  std::lock_guard lock(impl->error_mutex);
  if (impl->error.empty()) impl->error = std::string(error_name(code)) + (message ? std::string(" (") + message + ")" : "");
}

bool EmbreeAccel::Impl::on_memory(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<Impl*>(user)->embree_bytes += int64_t(bytes);
  return true;  // never refuse an allocation
}

void EmbreeAccel::Impl::user_bounds(const RTCBoundsFunctionArguments* args) {
  auto* impl = static_cast<const Impl*>(args->geometryUserPtr);
  Bounds3 b = impl->geometry.bounds(impl->user_prim[args->primID]);
  RTCBounds& o = *args->bounds_o;
  o.lower_x = b.lo.x, o.lower_y = b.lo.y, o.lower_z = b.lo.z;
  o.upper_x = b.hi.x, o.upper_y = b.hi.y, o.upper_z = b.hi.z;
}

void EmbreeAccel::Impl::user_intersect(const RTCIntersectFunctionNArguments* args) {
  auto* impl = static_cast<const Impl*>(args->geometryUserPtr);
  uint32_t prim = impl->user_prim[args->primID];
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  RTCHitN* hits = RTCRayHitN_HitN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    Hit hit;
    if (!impl->geometry.intersect(prim, lane_ray(rays, args->N, i), hit)) continue;
    RTCRayN_tfar(rays, args->N, i) = hit.t;
    // Tray computes normals from the primitive itself: Ng carries an instance's inner
    // primitive instead (its bits in x).
    RTCHitN_Ng_x(hits, args->N, i) = std::bit_cast<float>(hit.inner);
    RTCHitN_Ng_y(hits, args->N, i) = 0;
    RTCHitN_Ng_z(hits, args->N, i) = 0;
    RTCHitN_u(hits, args->N, i) = hit.uv.x;
    RTCHitN_v(hits, args->N, i) = hit.uv.y;
    RTCHitN_primID(hits, args->N, i) = args->primID;
    RTCHitN_geomID(hits, args->N, i) = args->geomID;
    RTCHitN_instID(hits, args->N, i, 0) = args->context->instID[0];
  }
}

void EmbreeAccel::Impl::user_occluded(const RTCOccludedFunctionNArguments* args) {
  auto* impl = static_cast<const Impl*>(args->geometryUserPtr);
  uint32_t prim = impl->user_prim[args->primID];
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    if (impl->geometry.occludes(prim, lane_ray(args->ray, args->N, i)))
      RTCRayN_tfar(args->ray, args->N, i) = -kInfinity;  // Embree's mark of an occluded ray
  }
}

void EmbreeAccel::Impl::add_triangles() {
  const uint32_t shapes = geometry.shape_count();
  size_t vertices = 0, triangles = 0;
  for (uint32_t i = 0; i < shapes; ++i)
    if (geometry.is_triangle(i)) vertices += 3, triangles += 1;
  for (const Mesh& mesh : geometry.meshes()) vertices += mesh.geom.positions.size();
  // Cut-out triangles are user primitives (add_user_shapes), which apply the alpha test.
  for (uint32_t i = shapes; i < geometry.count(); ++i) triangles += geometry.is_triangle(i);
  if (triangles == 0) return;
  if (vertices >= (size_t(1) << 32)) throw std::length_error("embree: more than 2^32 - 1 vertices");

  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  static_assert(sizeof(Vec3) == 3 * sizeof(float));
  auto* vb = static_cast<Vec3*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, sizeof(Vec3), vertices));
  auto* ib = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), triangles));
  if (!vb || !ib) {
    rtcReleaseGeometry(geom);
    throw_if_failed("allocating the triangle buffers");
    throw std::runtime_error("embree: cannot allocate the triangle buffers");
  }
  this->triangles.reserve(triangles);
  auto add = [&](uint32_t prim, Vec3 a, Vec3 b, Vec3 c) {
    this->triangles.push_back({prim, length(max(a, max(b, c)) - min(a, min(b, c)))});
  };
  uint32_t v = 0;
  for (uint32_t i = 0; i < shapes; ++i) {
    if (!geometry.is_triangle(i)) continue;
    geometry.triangle(i, vb[v], vb[v + 1], vb[v + 2]);
    add(i, vb[v], vb[v + 1], vb[v + 2]);
    for (int k = 0; k < 3; ++k) *ib++ = v++;
  }
  // Mesh triangles keep their shared vertices; they are numbered in mesh order after the shapes.
  uint32_t prim = shapes;
  for (const Mesh& mesh : geometry.meshes()) {
    const TriangleMesh& m = mesh.geom;
    if (!m.positions.empty()) std::memcpy(vb + v, m.positions.data(), m.positions.size() * sizeof(Vec3));
    for (size_t t = 0; t < m.triangle_count(); ++t, ++prim) {
      if (!geometry.is_triangle(prim)) continue;
      const uint32_t* i = &m.indices[3 * t];
      add(prim, m.positions[i[0]], m.positions[i[1]], m.positions[i[2]]);
      for (int k = 0; k < 3; ++k) *ib++ = v + i[k];
    }
    v += uint32_t(m.positions.size());
  }
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, kTriangleGeometry);
  rtcReleaseGeometry(geom);  // the scene keeps it
  throw_if_failed("adding the triangles");
}

void EmbreeAccel::Impl::add_user_shapes() {
  for (uint32_t i = 0; i < geometry.count(); ++i)
    if (!geometry.is_triangle(i)) user_prim.push_back(i);
  if (user_prim.empty()) return;
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geom, unsigned(user_prim.size()));
  rtcSetGeometryUserData(geom, this);
  rtcSetGeometryBoundsFunction(geom, user_bounds, this);
  rtcSetGeometryIntersectFunction(geom, user_intersect);
  rtcSetGeometryOccludedFunction(geom, user_occluded);
  rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
  rtcCommitGeometry(geom);
  rtcAttachGeometryByID(scene, geom, kUserGeometry);
  rtcReleaseGeometry(geom);
  throw_if_failed("adding the shapes");
}

EmbreeAccel::EmbreeAccel() = default;
EmbreeAccel::~EmbreeAccel() = default;
EmbreeAccel::EmbreeAccel(EmbreeAccel&&) noexcept = default;
EmbreeAccel& EmbreeAccel::operator=(EmbreeAccel&&) noexcept = default;

bool EmbreeAccel::available() { return true; }

void EmbreeAccel::build(const SceneGeometry& g) {
  auto impl = std::make_unique<Impl>();
  impl->geometry = g;
  impl->device = rtcNewDevice(nullptr);
  if (!impl->device)
    throw std::runtime_error(std::string("embree: cannot create a device: ") + error_name(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(impl->device, Impl::on_error, impl.get());
  rtcSetDeviceMemoryMonitorFunction(impl->device, Impl::on_memory, impl.get());
  impl->scene = rtcNewScene(impl->device);
  rtcSetSceneFlags(impl->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_HIGH);
  impl->throw_if_failed("creating the scene");
  impl->add_triangles();
  impl->add_user_shapes();
  rtcCommitScene(impl->scene);
  impl->throw_if_failed("building the scene");
  m = std::move(impl);
}

bool EmbreeAccel::intersect(const Ray& ray, Hit& hit) const {
  if (!m) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  set_ray(rh.ray, ray);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(m->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  if (rh.hit.geomID == kUserGeometry) {
    hit = {rh.ray.tfar, m->user_prim[rh.hit.primID], Vec2(rh.hit.u, rh.hit.v), std::bit_cast<uint32_t>(rh.hit.Ng_x)};
    return true;
  }
  // Embree's u, v are the barycentrics of vertices 1 and 2, as tray's. Its t comes from the
  // distance to the triangle's plane, dot(Ng, p0 - o) / dot(Ng, d), whose numerator cancels
  // when the origin is near the plane: t then has an absolute error of a few ulps of
  // |p0 - o| / cos, with |p0 - o| <= t |d| + size, which relative to a small t reaches 1e-5
  // (2.7e-5 at t = 3e-4 in the tests). Tray's watertight test interpolates the sheared
  // vertices' z instead, whose error stays relative to t. So when the bound
  // 4 eps (t |d| + size) / (t |d| cos) exceeds 32 eps (2e-6), the triangle is tested again with
  // tray's test and its t and uv are used, the same as every other accelerator's. On the
  // 1M-triangle benchmark mesh that is 1-2% of the hits; testing every hit again would cost 8%
  // (primary rays) to 28% (incoherent rays) of closest-hit throughput, for the extra index and
  // vertex loads.
  const Impl::TriangleRef& ref = m->triangles[rh.hit.primID];
  float t = rh.ray.tfar;
  Vec3 ng(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  hit = {t, ref.prim, Vec2(rh.hit.u, rh.hit.v)};
  if ((t * length(ray.d) + ref.size) * length(ng) > 8 * t * std::fabs(dot(ng, ray.d))) {
    // In the rare case where the two tests disagree right on an edge, Embree's result stays.
    m->geometry.intersect(ref.prim, ray, hit);
  }
  return true;
}

bool EmbreeAccel::occluded(const Ray& ray) const {
  if (!m) return false;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  set_ray(r, ray);
  rtcOccluded1(m->scene, &context, &r);
  return r.tfar == -kInfinity;
}

size_t EmbreeAccel::memory_bytes() const {
  if (!m) return 0;
  // The device's count covers Embree's vertex and index buffers and its BVH.
  int64_t embree = std::max<int64_t>(0, m->embree_bytes.load());
  return size_t(embree) + sizeof(Impl) + m->triangles.capacity() * sizeof(Impl::TriangleRef) +
         m->user_prim.capacity() * sizeof(uint32_t);
}

#else  // Embree not found at configure time

struct EmbreeAccel::Impl {};
EmbreeAccel::EmbreeAccel() = default;
EmbreeAccel::~EmbreeAccel() = default;
EmbreeAccel::EmbreeAccel(EmbreeAccel&&) noexcept = default;
EmbreeAccel& EmbreeAccel::operator=(EmbreeAccel&&) noexcept = default;
bool EmbreeAccel::available() { return false; }
void EmbreeAccel::build(const SceneGeometry&) { throw std::runtime_error("tray was built without Embree"); }
bool EmbreeAccel::intersect(const Ray&, Hit&) const { return false; }
bool EmbreeAccel::occluded(const Ray&) const { return false; }
size_t EmbreeAccel::memory_bytes() const { return 0; }

#endif

}  // namespace tray
