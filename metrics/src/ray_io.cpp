// The ray file format of docs/traversal.md: a little-endian header, then each set's header and
// its rays as raw 32-byte records (org, tmin, dir, tmax as float32), then a checksum of it all.
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

#include "epobvh/core/binary_reader.h"
#include "epobvh/core/error.h"
#include "epobvh/core/hash.h"
#include "epobvh/metrics/rays.h"

namespace epobvh {

static_assert(std::endian::native == std::endian::little,
              "the ray file writer and reader assume a little-endian host");

namespace {

constexpr char kMagic[8] = {'E', 'P', 'O', 'R', 'A', 'Y', 'S', '\n'};
constexpr std::uint32_t kVersion = 2;

std::uint64_t checksum(const char* p, std::size_t n) {
  Fnv1a h;
  h.bytes(p, n);
  return h.h;
}

struct SetHeader {
  std::uint32_t kind, width, height, reserved;
  std::uint64_t seed, count;
};
static_assert(sizeof(SetHeader) == 32);

// `budget`: how many rays the sets before left of kMaxRays; checked before the rays are allocated.
RaySet read_set(BinaryReader& c, std::uint64_t budget) {
  const std::size_t at = c.pos();
  SetHeader h;
  c.bytes(&h, sizeof h, "a ray set header");
  if (h.kind > std::uint32_t(RayKind::ao)) c.fail(at, fmt::format("unknown ray kind {}", h.kind));
  if (h.kind == std::uint32_t(RayKind::primary) && std::uint64_t(h.width) * h.height != h.count)
    c.fail(at,
           fmt::format("primary set of {}x{} pixels holds {} rays", h.width, h.height, h.count));
  RaySet s;
  s.kind = RayKind(h.kind);
  s.width = h.width;
  s.height = h.height;
  s.seed = h.seed;
  if (h.count > budget)
    c.fail(at, fmt::format("{} rays is too many: at most {} in all the sets", h.count, kMaxRays));
  c.need(h.count * sizeof(Ray), "the rays");
  s.rays.resize(h.count);
  const std::size_t first = c.pos();
  c.bytes(s.rays.data(), h.count * sizeof(Ray), "the rays");
  for (std::size_t i = 0; i < s.rays.size(); ++i)
    if (!valid_ray(s.rays[i]))
      c.fail(first + i * sizeof(Ray),
             "ray with a non-finite or out-of-range (docs/formats.md) origin or direction, a "
             "direction too short to trace, or a bad interval");
  return s;
}

}  // namespace

void write_rays(const std::string& path, const RayFile& file) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(fmt::format("{}: cannot open for writing", path));
  Fnv1a sum;
  auto put = [&](const void* p, std::size_t n) {
    out.write(static_cast<const char*>(p), std::streamsize(n));
    sum.bytes(p, n);
  };
  const std::uint32_t sets = std::uint32_t(file.sets.size());
  put(kMagic, sizeof kMagic);
  put(&kVersion, 4);
  put(&sets, 4);
  put(&file.scene_fingerprint, 8);
  for (const RaySet& s : file.sets) {
    const SetHeader h{std::uint32_t(s.kind), s.width, s.height, 0, s.seed, s.rays.size()};
    put(&h, sizeof h);
    put(s.rays.data(), s.rays.size() * sizeof(Ray));
  }
  out.write(reinterpret_cast<const char*>(&sum.h), 8);
  if (!out) throw InputError(fmt::format("{}: write failed", path));
}

RayFile read_rays(const std::string& path) {
  BinaryReader c(path, "the ray file");
  char magic[8];
  c.bytes(magic, 8, "the magic number");
  if (std::memcmp(magic, kMagic, 8) != 0) c.fail(0, "not an epobvh ray file (bad magic)");
  std::uint32_t version = 0, sets = 0;
  c.bytes(&version, 4, "the version");
  if (version == 1)
    c.fail(8,
           "ray file version 1 has no checksum, so a damaged file could not be told from a "
           "good one: generate the rays again (--save-rays, or delete the experiment's rays/)");
  if (version != kVersion)
    c.fail(8,
           fmt::format("unsupported ray file version {} (this build reads {})", version, kVersion));
  c.bytes(&sets, 4, "the set count");
  RayFile f;
  c.bytes(&f.scene_fingerprint, 8, "the scene fingerprint");
  std::uint64_t budget = kMaxRays;
  for (std::uint32_t i = 0; i < sets; ++i) {
    f.sets.push_back(read_set(c, budget));
    budget -= f.sets.back().rays.size();
  }
  // Checked last, so that a ray that is invalid in itself is named by its offset.
  const std::size_t sum_at = c.pos();
  const auto sum = c.get<std::uint64_t>("the checksum");
  if (c.remaining() != 0)
    c.fail(c.pos(), fmt::format("{} trailing bytes after the checksum", c.remaining()));
  if (sum != checksum(c.data().data(), sum_at))
    c.fail(sum_at, "checksum mismatch: the file is damaged or was edited");
  return f;
}

}  // namespace epobvh
