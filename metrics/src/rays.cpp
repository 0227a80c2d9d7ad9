#include "epobvh/metrics/rays.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "epobvh/core/coordinate_range.h"
#include "epobvh/core/error.h"
#include "epobvh/core/parallel.h"
#include "epobvh/core/scene.h"
#include "epobvh/core/splitmix.h"

namespace epobvh {

const char* to_string(RayKind kind) {
  switch (kind) {
    case RayKind::primary:
      return "primary";
    case RayKind::diffuse:
      return "diffuse";
    case RayKind::ao:
      return "ao";
  }
  return "?";
}

namespace {

[[noreturn]] void bad_part(std::string_view spec, std::string_view part, std::string_view why) {
  throw InputError(fmt::format("--rays '{}': '{}' {} (expected diffuse:N, ao:N or primary:WxH)",
                               spec, part, why));
}

bool parse_count(std::string_view s, std::uint64_t& out) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size() && out > 0;
}

RaySetSpec parse_part(std::string_view spec, std::string_view part) {
  const std::size_t colon = part.find(':');
  if (colon == std::string_view::npos) bad_part(spec, part, "has no ':'");
  const std::string_view kind = part.substr(0, colon), value = part.substr(colon + 1);
  RaySetSpec s;
  if (kind == "primary") {
    s.kind = RayKind::primary;
    const std::size_t x = value.find('x');
    std::uint64_t w = 0, h = 0;
    if (x == std::string_view::npos || !parse_count(value.substr(0, x), w) ||
        !parse_count(value.substr(x + 1), h))
      bad_part(spec, part, "needs a resolution WxH of positive integers");
    if (w > kMaxImageSide || h > kMaxImageSide)
      bad_part(spec, part, fmt::format("is larger than {} pixels on a side", kMaxImageSide));
    s.width = std::uint32_t(w);
    s.height = std::uint32_t(h);
    s.count = w * h;
    return s;
  }
  if (kind == "diffuse")
    s.kind = RayKind::diffuse;
  else if (kind == "ao")
    s.kind = RayKind::ao;
  else
    bad_part(spec, part, "has an unknown ray kind");
  if (!parse_count(value, s.count)) bad_part(spec, part, "needs a positive integer ray count");
  if (s.count > kMaxRays) bad_part(spec, part, fmt::format("asks for more than {} rays", kMaxRays));
  return s;
}

// A counter-based generator (splitmix64): ray i draws from a stream keyed by (seed, kind, i),
// which is what makes a set independent of how the rays are split over threads. std::
// distributions are not used because their output is implementation-defined.
struct Rng {
  std::uint64_t s;
  Rng(std::uint64_t seed, RayKind kind, std::uint64_t index)
      : s(splitmix_mix(splitmix_mix(seed + kSplitMixGamma * (std::uint64_t(kind) + 1)) ^ index)) {}
  std::uint64_t next() { return splitmix_next(s); }
  double uniform() { return double(next() >> 11) * 0x1p-53; }  // [0, 1)
};

// Orthonormal basis around a unit normal (Duff et al., "Building an Orthonormal Basis,
// Revisited", JCGT 2017).
void basis(const Vec3d& n, Vec3d& t, Vec3d& b) {
  const double sign = std::copysign(1.0, n.z);
  const double a = -1.0 / (sign + n.z), c = n.x * n.y * a;
  t = {1.0 + sign * n.x * n.x * a, sign * c, -sign * n.x};
  b = {c, sign + n.y * n.y * a, -n.y};
}

struct SurfaceSampler {
  const std::vector<Triangle>& tris;
  std::vector<double> cdf;  // cdf[i] = area of triangles 0..i
  std::size_t last = 0;     // the last triangle of positive area
  double offset = 0, tmax = 0;

  std::size_t pick(double u) const {
    const auto it = std::upper_bound(cdf.begin(), cdf.end(), u * cdf.back());
    return std::min(std::size_t(it - cdf.begin()), last);
  }

  Ray sample(Rng& rng) const {
    const Triangle& t = tris[pick(rng.uniform())];
    const Vec3d a(t.v0), b(t.v1), c(t.v2);
    const double su = std::sqrt(rng.uniform()), u2 = rng.uniform();
    const Vec3d p = a * (1.0 - su) + b * (su * (1.0 - u2)) + c * (su * u2);
    Vec3d n = normalize(cross(b - a, c - a));
    if (rng.uniform() < 0.5) n = -n;
    // Cosine-distributed direction: a uniform point on the disc projected up (Malley).
    const double r2 = rng.uniform(), phi = 2.0 * std::numbers::pi * rng.uniform();
    const double r = std::sqrt(r2);
    Vec3d tx, ty;
    basis(n, tx, ty);
    const Vec3d d = tx * (r * std::cos(phi)) + ty * (r * std::sin(phi)) + n * std::sqrt(1.0 - r2);
    Ray ray;
    ray.org = Vec3f(p + n * offset);
    ray.dir = Vec3f(normalize(d));
    ray.tmin = 0;
    ray.tmax = float(tmax);
    return ray;
  }
};

Boxf bounds_of(const std::vector<Triangle>& triangles) {
  Boxf b;
  for (const Triangle& t : triangles) b.extend(t.bounds());
  return b;
}

// The origins are lifted by `offset` along the normal and then rounded to float: where floats
// are farther apart than that, the lift is lost and the rays start on (or behind) their surface.
void check_lift(const Boxf& bounds, double offset, RayKind kind) {
  const double far = std::max(max_abs(bounds.lo), max_abs(bounds.hi));
  const double spacing = float_spacing(far);
  if (offset >= spacing) return;
  throw InputError(fmt::format(
      "{} rays: the scene reaches {:g}, where floats are {:g} apart, more than the rays' lift off "
      "the surface ({:g}, 1e-05 of the scene diagonal): the origins would stay on the surface. "
      "Move the scene nearer the origin (docs/traversal.md, \"Float resolution\")",
      to_string(kind), far, spacing, offset));
}

constexpr std::size_t kChunk = 4096;

RaySet surface_rays(const std::vector<Triangle>& triangles, const RaySetSpec& spec,
                    const RayOptions& o) {
  SurfaceSampler s{triangles, {}, 0, 0, 0};
  s.cdf.resize(triangles.size());
  double sum = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const double a = triangles[i].area();
    if (a > 0 && std::isfinite(a)) s.last = i, sum += a;
    s.cdf[i] = sum;
  }
  if (!(sum > 0))
    throw InputError(fmt::format("{} rays need a scene of positive area", to_string(spec.kind)));
  const Boxf bounds = bounds_of(triangles);
  const double diag = length(Vec3d(bounds.extent()));
  s.offset = o.offset * diag;
  check_lift(bounds, s.offset, spec.kind);
  s.tmax = spec.kind == RayKind::ao ? o.ao_distance * diag
                                    : double(std::numeric_limits<float>::infinity());
  RaySet set;
  set.kind = spec.kind;
  set.seed = o.seed;
  set.rays.resize(spec.count);
  parallel_chunks(spec.count, kChunk, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Rng rng(o.seed, spec.kind, i);
      set.rays[i] = s.sample(rng);
    }
  });
  return set;
}

RaySet primary_rays(const std::vector<Triangle>& triangles, const RaySetSpec& spec,
                    const RayOptions& o) {
  const Camera cam = o.has_camera ? o.camera : default_camera(bounds_of(triangles));
  CameraFrame f;
  try {
    f = frame(cam, spec.width, spec.height);
  } catch (const InputError& e) {
    throw InputError(
        fmt::format("primary rays: the {}camera: {}", o.has_camera ? "" : "default ", e.what()));
  }
  RaySet set;
  set.kind = RayKind::primary;
  set.width = spec.width;
  set.height = spec.height;
  set.seed = o.seed;
  set.rays.resize(std::size_t(spec.width) * spec.height);
  parallel_chunks(set.rays.size(), kChunk, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      Ray& r = set.rays[i];
      r.org = cam.eye;
      r.dir = f.direction(std::uint32_t(i % spec.width), std::uint32_t(i / spec.width));
      r.tmin = 0;
      r.tmax = std::numeric_limits<float>::infinity();
    }
  });
  return set;
}

}  // namespace

bool valid_ray(const Ray& r) {
  return within(r.org, kMaxRayCoordinate) && within(r.dir, kMaxRayCoordinate) &&
         max_abs(r.dir) >= kMinRayDirection && r.tmin >= 0 && !std::isnan(r.tmax) &&
         r.tmax >= r.tmin;
}

void check_rays(const RaySet& set, std::string_view what) {
  for (std::size_t i = 0; i < set.rays.size(); ++i) {
    const Ray& r = set.rays[i];
    if (valid_ray(r)) continue;
    throw InputError(fmt::format(
        "{}: ray {} (origin {}, direction {}, t in [{:g}, {:g}]) cannot be traced: origin and "
        "direction must be finite and within +-{:g}, the direction's largest component at least "
        "{:g}, 0 <= tmin <= tmax",
        what, i, point_text(r.org), point_text(r.dir), r.tmin, r.tmax, kMaxRayCoordinate,
        kMinRayDirection));
  }
}

std::vector<RaySetSpec> parse_ray_spec(std::string_view spec) {
  std::vector<RaySetSpec> out;
  std::uint64_t total = 0;
  std::size_t start = 0;
  while (start <= spec.size()) {
    std::size_t comma = spec.find(',', start);
    if (comma == std::string_view::npos) comma = spec.size();
    const std::string_view part = spec.substr(start, comma - start);
    if (part.empty()) bad_part(spec, part, "is empty");
    const RaySetSpec s = parse_part(spec, part);
    for (const RaySetSpec& o : out)
      if (o.kind == s.kind) bad_part(spec, part, "repeats a ray kind");
    total += s.count;
    if (total > kMaxRays)
      throw InputError(
          fmt::format("--rays '{}': more than {} rays in all (docs/traversal.md)", spec, kMaxRays));
    out.push_back(s);
    start = comma + 1;
  }
  return out;
}

RaySet generate_rays(const std::vector<Triangle>& triangles, const RaySetSpec& spec,
                     const RayOptions& options) {
  if (triangles.empty()) throw InputError("cannot generate rays for an empty scene");
  return spec.kind == RayKind::primary ? primary_rays(triangles, spec, options)
                                       : surface_rays(triangles, spec, options);
}

std::vector<RaySet> generate_rays(const std::vector<Triangle>& triangles,
                                  const std::vector<RaySetSpec>& specs, const RayOptions& options) {
  std::vector<RaySet> sets;
  for (const RaySetSpec& s : specs) sets.push_back(generate_rays(triangles, s, options));
  return sets;
}

}  // namespace epobvh
