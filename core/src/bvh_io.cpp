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
constexpr std::uint32_t kBinaryVersion = 1, kWideVersion = 2;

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

void write_header(Writer& w, std::uint32_t version, std::uint32_t triangles, const BvhFile& file) {
  w.bytes(kMagic, sizeof kMagic);
  w.put(version);
  w.put(triangles);
  w.put(file.scene_fingerprint);
}

void write_binary(Writer& w, const BvhFile& file) {
  const Bvh& b = file.bvh;
  write_header(w, kBinaryVersion, b.triangle_count, file);
  w.put(std::uint32_t(b.nodes.size()));
  w.put(std::uint32_t(b.refs.size()));
  w.put(std::uint32_t(file.builder.size()));
  w.bytes(file.builder.data(), file.builder.size());
  w.bytes(b.nodes.data(), b.nodes.size() * sizeof(BvhNode));
  w.bytes(b.refs.data(), b.refs.size() * sizeof(std::uint32_t));
}

// Version 2 stores `width` slots per node, not the kMaxWidth of the layout in memory.
void write_wide(Writer& w, const BvhFile& file) {
  const WideBvh& b = *file.wide;
  write_header(w, kWideVersion, b.triangle_count, file);
  w.put(b.width);
  w.put(std::uint32_t(b.nodes.size()));
  w.put(std::uint32_t(b.refs.size()));
  w.put(std::uint32_t(file.builder.size()));
  w.bytes(file.builder.data(), file.builder.size());
  w.bytes(&b.bounds, sizeof b.bounds);
  for (const WideNode& n : b.nodes) {
    for (const auto* axes : {n.lo, n.hi})
      for (int a = 0; a < 3; ++a) w.bytes(axes[a], 4ull * b.width);
    w.bytes(n.child, 4ull * b.width);
    w.bytes(n.count, 4ull * b.width);
  }
  w.bytes(b.refs.data(), b.refs.size() * sizeof(std::uint32_t));
}

}  // namespace

void write_bvh(const std::string& path, const BvhFile& file) {
  if (file.wide && !valid_width(file.wide->width))
    throw InputError(
        fmt::format("{}: cannot write a wide tree of width {}", path, file.wide->width));
  Writer w;
  file.wide ? write_wide(w, file) : write_binary(w, file);
  w.put(checksum(w.buffer().data(), w.buffer().size()));

  std::ofstream out(path, std::ios::binary);
  out.write(w.buffer().data(), std::streamsize(w.buffer().size()));
  if (!out) throw InputError(fmt::format("{}: cannot write", path));
}

namespace {

// The checksum over everything before it; then the references, which end just before it.
void check_sum_and_refs(const BinaryReader& r, std::size_t sum_at, std::uint64_t sum,
                        const std::vector<std::uint32_t>& refs, std::uint32_t triangles) {
  if (sum != checksum(r.data().data(), sum_at))
    r.fail(sum_at, "checksum mismatch: the file is corrupt");
  for (std::size_t k = 0; k < refs.size(); ++k)
    if (refs[k] >= triangles)
      r.fail(sum_at - 4ull * (refs.size() - k),
             fmt::format("reference {} names triangle {} of {}", k, refs[k], triangles));
}

void read_binary(BinaryReader& r, BvhFile& f) {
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
  check_sum_and_refs(r, sum_at, r.get<std::uint64_t>("the checksum"), f.bvh.refs,
                     f.bvh.triangle_count);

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
}

void read_wide_nodes(BinaryReader& r, WideBvh& b) {
  for (WideNode& n : b.nodes) {
    for (auto* axes : {n.lo, n.hi})
      for (int a = 0; a < 3; ++a) r.bytes(axes[a], 4ull * b.width, "the nodes");
    r.bytes(n.child, 4ull * b.width, "the nodes");
    r.bytes(n.count, 4ull * b.width, "the nodes");
  }
}

void read_wide(BinaryReader& r, BvhFile& f) {
  WideBvh& b = f.wide.emplace();
  b.triangle_count = f.bvh.triangle_count;
  const std::size_t width_at = r.pos();
  b.width = r.get<std::uint32_t>("the width");
  if (!valid_width(b.width)) r.fail(width_at, fmt::format("width {} (4 or 8)", b.width));
  const std::size_t counts_at = r.pos();
  const auto nodes = r.get<std::uint32_t>("the node count");
  const auto refs = r.get<std::uint32_t>("the reference count");
  const auto name = r.get<std::uint32_t>("the builder name length");
  const std::uint64_t node_bytes = 32ull * b.width;
  const std::uint64_t need = std::uint64_t(name) + 24 + node_bytes * nodes + 4ull * refs + 8;
  if (nodes == 0 || need != r.remaining())
    r.fail(counts_at, fmt::format("{} nodes of width {}, {} references and a {}-byte name need {} "
                                  "more bytes, the file has {}",
                                  nodes, b.width, refs, name, need, r.remaining()));
  f.builder.resize(name);
  r.bytes(f.builder.data(), name, "the builder name");
  r.bytes(&b.bounds, sizeof b.bounds, "the root's box");
  const std::size_t nodes_at = r.pos();
  b.nodes.resize(nodes);
  read_wide_nodes(r, b);
  b.refs.resize(refs);
  r.bytes(b.refs.data(), std::size_t(refs) * 4, "the references");
  const std::size_t sum_at = r.pos();
  check_sum_and_refs(r, sum_at, r.get<std::uint64_t>("the checksum"), b.refs, b.triangle_count);
  if (const std::optional<WideFault> fault = wide_fault(b))
    r.fail(nodes_at + node_bytes * fault->node,
           fmt::format("node {}: {}", fault->node, fault->why));
  f.bvh = expand_to_binary(b).bvh;
}

}  // namespace

BvhFile read_bvh(const std::string& path) {
  BinaryReader r(path, "the tree file");
  char magic[8];
  r.bytes(magic, sizeof magic, "the magic number");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0) r.fail(0, "not an epobvh .bvh file");
  const auto version = r.get<std::uint32_t>("the version");
  if (version != kBinaryVersion && version != kWideVersion)
    r.fail(8, fmt::format("format version {} (this epobvh reads versions {} and {})", version,
                          kBinaryVersion, kWideVersion));
  BvhFile f;
  f.bvh.triangle_count = r.get<std::uint32_t>("the triangle count");
  f.scene_fingerprint = r.get<std::uint64_t>("the scene fingerprint");
  version == kBinaryVersion ? read_binary(r, f) : read_wide(r, f);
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
