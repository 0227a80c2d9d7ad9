#include "epobvh/metrics/watertight.h"

namespace epobvh {

WatertightRay::WatertightRay(const Ray& r) : org(r.org), dir(r.dir) {
  const Vec3f ad{std::fabs(r.dir.x), std::fabs(r.dir.y), std::fabs(r.dir.z)};
  kz = (ad.x >= ad.y && ad.x >= ad.z) ? 0 : (ad.y >= ad.z ? 1 : 2);
  kx = (kz + 1) % 3;
  ky = (kx + 1) % 3;
  if (detail::at(r.dir, kz) < 0) std::swap(kx, ky);
  const float dz = detail::at(r.dir, kz);
  sx = detail::at(r.dir, kx) / dz;
  sy = detail::at(r.dir, ky) / dz;
}

}  // namespace epobvh
