#include "epobvh/metrics/embree_reference.h"

#include <embree3/rtcore.h>

#include <chrono>
#include <cmath>
#include <cstring>

#include "epobvh/builder/embree_device.h"
#include "epobvh/core/parallel.h"

namespace epobvh {

struct EmbreeReference::Impl {
  detail::EmbreeDevice device;
  RTCScene scene = nullptr;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

EmbreeReference::EmbreeReference(const std::vector<Triangle>& triangles)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene = rtcNewScene(m.device.get());
  m.device.check("rtcNewScene");
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(m.device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  const std::size_t n = triangles.size();
  // Embree pads buffers it allocates itself so that its 16-byte loads stay inside them.
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, 3 * n));
  auto* idx = static_cast<std::uint32_t*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, n));
  m.device.check("rtcSetNewGeometryBuffer");
  for (std::size_t i = 0; i < n; ++i) {
    std::memcpy(v + 9 * i, &triangles[i], sizeof(Triangle));
    for (int k = 0; k < 3; ++k) idx[3 * i + k] = std::uint32_t(3 * i + k);
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(m.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(m.scene);
  m.device.check("rtcCommitScene");
}

EmbreeReference::~EmbreeReference() = default;

EmbreeReference::Result EmbreeReference::trace(const RaySet& rays) const {
  const std::size_t n = rays.rays.size();
  Result out;
  out.t.assign(n, 0.0f);
  out.triangle.assign(n, UINT32_MAX);
  const bool occlusion = any_hit(rays.kind);
  // Embree asserts on a ray it cannot trace, which ends the process.
  check_rays(rays, "Embree's rays");
  RTCScene scene = impl_->scene;
  const auto start = std::chrono::steady_clock::now();
  parallel_chunks(n, 1024, [&](std::size_t b, std::size_t e) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (std::size_t i = b; i < e; ++i) {
      const Ray& r = rays.rays[i];
      RTCRayHit rh;
      rh.ray = {r.org.x, r.org.y, r.org.z, r.tmin,      r.dir.x, r.dir.y,
                r.dir.z, 0.0f,    r.tmax,  0xFFFFFFFFu, 0,       0};
      constexpr float inf = std::numeric_limits<float>::infinity();
      if (occlusion) {
        rtcOccluded1(scene, &ctx, &rh.ray);
        out.t[i] = rh.ray.tfar == -inf ? 0.0f : inf;
        continue;
      }
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &ctx, &rh);
      const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
      out.t[i] = hit ? rh.ray.tfar : inf;
      out.triangle[i] = hit ? rh.hit.primID : UINT32_MAX;
    }
  });
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  impl_->device.check(occlusion ? "rtcOccluded1" : "rtcIntersect1");
  return out;
}

namespace {

float max_abs(const Vec3f& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

}  // namespace

bool agrees(RayKind kind, const Ray& ray, RayAnswer ours, RayAnswer embree, bool strict) {
  const bool a = std::isfinite(ours.t), b = std::isfinite(embree.t);
  if (a != b) return false;
  if (!a || any_hit(kind)) return true;
  double scale = std::max(std::fabs(double(ours.t)), std::fabs(double(embree.t)));
  if (!strict) {
    if (ours.triangle == embree.triangle && ours.triangle != UINT32_MAX) return true;
    const float coords = std::max(max_abs(ray.org), max_abs(ray.org + ray.dir * embree.t));
    scale = std::max(scale, 0.01 * double(coords));
  }
  return std::fabs(double(ours.t) - double(embree.t)) <= 1e-4 * scale;
}

double agreement(const RaySet& rays, const TraceCounts& ours, const EmbreeReference::Result& embree,
                 bool strict) {
  const std::size_t n = rays.rays.size();
  if (ours.t.size() != n || embree.t.size() != n || ours.triangle.size() != n ||
      embree.triangle.size() != n)
    throw std::invalid_argument("agreement: sizes differ");
  if (n == 0) return 1.0;
  std::size_t same = 0;
  for (std::size_t i = 0; i < n; ++i)
    same += agrees(rays.kind, rays.rays[i], {ours.t[i], ours.triangle[i]},
                   {embree.t[i], embree.triangle[i]}, strict);
  return double(same) / double(n);
}

}  // namespace epobvh
