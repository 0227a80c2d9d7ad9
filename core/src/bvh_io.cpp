#include "epobvh/core/bvh_io.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <bit>
#include <cstring>
#include <fstream>

#include "epobvh/core/binary_reader.h"
#include "epobvh/core/error.h"
#include "epobvh/core/hash.h"
#include "epobvh/core/validate.h"
#include "epobvh/core/walk.h"

namespace epobvh {

static_assert(std::endian::native == std::endian::little,
              "the .bvh writer and reader assume a little-endian host");

namespace {

constexpr char kMagic[8] = {'E', 'P', 'O', 'B', 'V', 'H', '\r', '\n'};
constexpr std::uint32_t kVersion = 1;

class Writer {
 public:
  template <typename T>
  void put(const T& v) {
    bytes(&v, sizeof v);
  }
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const char*>(p);
    buf_.insert(buf_.end(), c, c + n);
  }
  std::vector<char>& buffer() { return buf_; }

 private:
  std::vector<char> buf_;
};

std::uint64_t checksum(const char* p, std::size_t n) {
  Fnv1a h;
  h.bytes(p, n);
  return h.h;
}

}  // namespace

void write_bvh(const std::string& path, const BvhFile& file) {
  const Bvh& b = file.bvh;
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.put(kVersion);
  w.put(b.triangle_count);
  w.put(file.scene_fingerprint);
  w.put(std::uint32_t(b.nodes.size()));
  w.put(std::uint32_t(b.refs.size()));
  w.put(std::uint32_t(file.builder.size()));
  w.bytes(file.builder.data(), file.builder.size());
  w.bytes(b.nodes.data(), b.nodes.size() * sizeof(BvhNode));
  w.bytes(b.refs.data(), b.refs.size() * sizeof(std::uint32_t));
  w.put(checksum(w.buffer().data(), w.buffer().size()));

  std::ofstream out(path, std::ios::binary);
  out.write(w.buffer().data(), std::streamsize(w.buffer().size()));
  if (!out) throw InputError(fmt::format("{}: cannot write", path));
}

BvhFile read_bvh(const std::string& path) {
  BinaryReader r(path, "the tree file");

  char magic[8];
  r.bytes(magic, sizeof magic, "the magic number");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) r.fail(0, "not an epobvh .bvh file");
  const auto version = r.get<std::uint32_t>("the version");
  if (version != kVersion)
    r.fail(8, fmt::format("format version {} (this epobvh reads version {})", version, kVersion));

  BvhFile f;
  f.bvh.triangle_count = r.get<std::uint32_t>("the triangle count");
  f.scene_fingerprint = r.get<std::uint64_t>("the scene fingerprint");
  const std::size_t counts_at = r.pos();
  const auto nodes = r.get<std::uint32_t>("the node count");
  const auto refs = r.get<std::uint32_t>("the reference count");
  const auto name = r.get<std::uint32_t>("the builder name length");
  const std::uint64_t need = std::uint64_t(name) + 32ull * nodes + 4ull * refs + 8;
  if (nodes == 0 || need != r.remaining())
    r.fail(counts_at, fmt::format("{} nodes, {} references and a {}-byte name need {} more bytes, "
                                  "the file has {}",
                                  nodes, refs, name, need, r.remaining()));
  f.builder.resize(name);
  r.bytes(f.builder.data(), name, "the builder name");
  f.bvh.nodes.resize(nodes);
  r.bytes(f.bvh.nodes.data(), std::size_t(nodes) * sizeof(BvhNode), "the nodes");
  f.bvh.refs.resize(refs);
  r.bytes(f.bvh.refs.data(), std::size_t(refs) * 4, "the references");
  const std::size_t sum_at = r.pos();
  if (r.get<std::uint64_t>("the checksum") != checksum(r.data().data(), sum_at))
    r.fail(sum_at, "checksum mismatch: the file is corrupt");

  // The structure is checked here so that a damaged (or hand-made) file cannot send a reader out
  // of bounds, or a walk round a shared subtree twice, later; geometric checks need the scene and
  // are validate()'s. A fault is reported at the node whose index is wrong.
  const std::size_t nodes_at = sum_at - 4ull * refs - 32ull * nodes;
  if (const std::optional<TreeFault> fault = walk_tree(f.bvh, [](const WalkNode&) {})) {
    const bool range =
        fault->kind == TreeFault::Kind::leaf_refs || fault->kind == TreeFault::Kind::children;
    r.fail(
        nodes_at + 32ull * fault->node,
        range ? fmt::format("node {} points out of range", fault->node) : describe(*fault, f.bvh));
  }
  for (std::uint32_t k = 0; k < refs; ++k)
    if (f.bvh.refs[k] >= f.bvh.triangle_count)
      r.fail(sum_at - 4ull * (refs - k), fmt::format("reference {} names triangle {} of {}", k,
                                                     f.bvh.refs[k], f.bvh.triangle_count));
  return f;
}

void check_bvh_for(const BvhFile& file, const std::string& path, const Scene& scene) {
  if (file.scene_fingerprint != fingerprint(scene.triangles))
    throw InputError(
        fmt::format("{}: the tree was built for another scene (or other load options) than {} ({} "
                    "triangles now, {} in the tree)",
                    path, scene.name, scene.triangles.size(), file.bvh.triangle_count));
  const auto errors = validate(file.bvh, scene.triangles);
  if (!errors.empty())
    throw InputError(fmt::format("{}: invalid tree: {}", path, fmt::join(errors, "; ")));
}

}  // namespace epobvh
