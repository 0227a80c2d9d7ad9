// The .bvh file format: round trips, the byte layout of docs/bvh-format.md, topology hashes, and
// every kind of damage a file can have.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <regex>

#include "epobvh/core/builtin_scenes.h"
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/error.h"
#include "epobvh/core/scene.h"
#include "hand_tree.h"
#include "test_support.h"

namespace epobvh {
namespace {

using test::hand_scene;
using test::hand_tree;

const std::string kBuilder = "hand-made";
constexpr std::size_t kNodesAt = 36 + 9;  // header + "hand-made"

std::vector<char> slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void spit(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

BvhFile hand_file() { return {hand_tree(), fingerprint(hand_scene()), kBuilder}; }

// The message of the InputError that reading `path` throws ("" when it reads fine).
std::string read_error(const std::string& path) {
  try {
    read_bvh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// FNV-1a 64 with the constants docs/bvh-format.md gives, written out independently.
std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < n; ++i) h = (h ^ std::uint8_t(p[i])) * 0x100000001b3ull;
  return h;
}

template <typename T>
T at(const std::vector<char>& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof v);
  return v;
}

TEST(BvhIo, RoundTripKeepsEverything) {
  test::TempDir dir;
  const BvhFile f = hand_file();
  write_bvh(dir.file("a.bvh"), f);
  const BvhFile g = read_bvh(dir.file("a.bvh"));
  EXPECT_EQ(g.bvh, f.bvh);
  EXPECT_EQ(g.scene_fingerprint, f.scene_fingerprint);
  EXPECT_EQ(g.builder, kBuilder);

  const std::vector<Triangle> tris = make_builtin({"soup", 3000, 2});
  const BvhFile big{test::index_tree(tris), fingerprint(tris), ""};
  write_bvh(dir.file("b.bvh"), big);
  const BvhFile h = read_bvh(dir.file("b.bvh"));
  EXPECT_EQ(h.bvh, big.bvh);
  EXPECT_EQ(h.bvh.nodes.size(), big.bvh.nodes.size());
  EXPECT_EQ(topology_hash(h.bvh), topology_hash(big.bvh));
}

TEST(BvhIo, LayoutIsTheDocumentedOne) {
  test::TempDir dir;
  const BvhFile f = hand_file();
  write_bvh(dir.file("a.bvh"), f);
  const std::vector<char> b = slurp(dir.file("a.bvh"));
  ASSERT_EQ(b.size(), kNodesAt + 5 * 32 + 3 * 4 + 8);
  EXPECT_EQ(std::string(b.data(), 8), std::string("EPOBVH\r\n"));
  EXPECT_EQ(at<std::uint32_t>(b, 8), 1u);
  EXPECT_EQ(at<std::uint32_t>(b, 12), 3u);
  EXPECT_EQ(at<std::uint64_t>(b, 16), f.scene_fingerprint);
  EXPECT_EQ(at<std::uint32_t>(b, 24), 5u);
  EXPECT_EQ(at<std::uint32_t>(b, 28), 3u);
  EXPECT_EQ(at<std::uint32_t>(b, 32), 9u);
  EXPECT_EQ(std::string(b.data() + 36, 9), kBuilder);
  // Node 2: lo (2,0,0), hi (3,3,1), index 3, count 0.
  const std::size_t n2 = kNodesAt + 2 * 32;
  EXPECT_EQ(at<float>(b, n2), 2.0f);
  EXPECT_EQ(at<float>(b, n2 + 16), 3.0f);
  EXPECT_EQ(at<float>(b, n2 + 20), 1.0f);
  EXPECT_EQ(at<std::uint32_t>(b, n2 + 24), 3u);
  EXPECT_EQ(at<std::uint32_t>(b, n2 + 28), 0u);
  EXPECT_EQ(at<std::uint32_t>(b, kNodesAt + 5 * 32 + 8), 2u);  // refs[2]
  EXPECT_EQ(at<std::uint64_t>(b, b.size() - 8), fnv1a(b.data(), b.size() - 8));
}

TEST(BvhIo, TopologyHashSeesEveryChange) {
  const Bvh a = hand_tree();
  EXPECT_EQ(topology_hash(a), topology_hash(hand_tree()));
  std::vector<Bvh> changed(5, a);
  changed[0].nodes[3].bounds.hi.z = std::nextafter(1.0f, 2.0f);
  std::swap(changed[1].refs[1], changed[1].refs[2]);
  changed[2].triangle_count = 4;
  changed[3].nodes[4].count = 2;
  changed[3].refs.push_back(0);
  std::swap(changed[4].nodes[3], changed[4].nodes[4]);  // the same leaves, the other order
  for (std::size_t i = 0; i < changed.size(); ++i) {
    EXPECT_NE(topology_hash(changed[i]), topology_hash(a)) << i;
    EXPECT_FALSE(changed[i] == a) << i;
  }
}

TEST(BvhIo, TruncationAtEveryOffsetIsReported) {
  test::TempDir dir;
  write_bvh(dir.file("a.bvh"), hand_file());
  const std::vector<char> bytes = slurp(dir.file("a.bvh"));
  const std::string path = dir.file("cut.bvh");
  const std::regex offset("byte [0-9]+");
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    spit(path, {bytes.begin(), bytes.begin() + std::ptrdiff_t(k)});
    const std::string msg = read_error(path);
    ASSERT_NE(msg.find(path), std::string::npos) << k << ": " << msg;
    ASSERT_TRUE(std::regex_search(msg, offset)) << k << ": " << msg;
  }
  // And a byte too many.
  std::vector<char> longer = bytes;
  longer.push_back(0);
  spit(path, longer);
  EXPECT_NE(read_error(path).find("byte 24"), std::string::npos) << read_error(path);
}

TEST(BvhIo, WrongMagicOrVersion) {
  test::TempDir dir;
  write_bvh(dir.file("a.bvh"), hand_file());
  std::vector<char> bytes = slurp(dir.file("a.bvh"));
  const std::string path = dir.file("bad.bvh");

  std::vector<char> magic = bytes;
  magic[6] = '\n';  // a text-mode transfer turning \r\n into \n\n
  spit(path, magic);
  EXPECT_NE(read_error(path).find("byte 0"), std::string::npos) << read_error(path);
  EXPECT_NE(read_error(path).find("not an epobvh"), std::string::npos) << read_error(path);

  std::vector<char> version = bytes;
  version[8] = 3;
  spit(path, version);
  EXPECT_NE(read_error(path).find("byte 8"), std::string::npos) << read_error(path);
  EXPECT_NE(read_error(path).find("version 3"), std::string::npos) << read_error(path);
}

TEST(BvhIo, EveryFlippedByteIsCaught) {
  test::TempDir dir;
  write_bvh(dir.file("a.bvh"), hand_file());
  const std::vector<char> bytes = slurp(dir.file("a.bvh"));
  const std::string path = dir.file("flip.bvh");
  const std::string checksum_at = fmt::format("byte {}", bytes.size() - 8);
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    std::vector<char> b = bytes;
    b[k] ^= 0x10;
    spit(path, b);
    const std::string msg = read_error(path);
    ASSERT_NE(msg.find(path), std::string::npos) << k << ": " << msg;
    // Magic, version and the counts are checked on their own; everything else by the checksum.
    if (k < 12) continue;
    const bool counts = k >= 24 && k < 36;
    EXPECT_NE(msg.find(counts ? "byte 24" : "checksum mismatch"), std::string::npos)
        << k << ": " << msg;
    if (k >= 36) {
      EXPECT_NE(msg.find(checksum_at), std::string::npos) << k << ": " << msg;
    }
  }
}

// A tree with a broken index, written with a valid checksum: read_bvh must reject it by
// the byte offset of the offending node or reference.
std::string error_for(Bvh bvh) {
  test::TempDir dir;
  const std::string path = dir.file("x.bvh");
  write_bvh(path, {std::move(bvh), 0, kBuilder});
  return read_error(path);
}

TEST(BvhIo, OutOfRangeIndicesAreReportedWithTheirOffset) {
  Bvh child = hand_tree();
  child.nodes[2].index = 4;  // children 4 and 5 of 5 nodes
  std::string msg = error_for(child);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 2 points out of range", kNodesAt + 64)),
            std::string::npos)
      << msg;

  Bvh last = hand_tree();
  last.nodes[2].index = 0xffffffffu;  // its right child would wrap to node 0
  msg = error_for(last);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 2 points out of range", kNodesAt + 64)),
            std::string::npos)
      << msg;

  Bvh backwards = hand_tree();
  backwards.nodes[2].index = 1;  // a cycle through node 1 and 2
  msg = error_for(backwards);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 2", kNodesAt + 64)), std::string::npos) << msg;

  Bvh leaf = hand_tree();
  leaf.nodes[4].count = 2;  // refs [2, 4) of 3
  msg = error_for(leaf);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 4", kNodesAt + 128)), std::string::npos) << msg;

  Bvh ref = hand_tree();
  ref.refs[1] = 3;
  msg = error_for(ref);
  EXPECT_NE(
      msg.find(fmt::format("byte {}: reference 1 names triangle 3 of 3", kNodesAt + 5 * 32 + 4)),
      std::string::npos)
      << msg;
}

// Indices in range are not enough: the nodes must form one tree.
TEST(BvhIo, SharedAndUnreachableNodesAreReportedWithTheirOffset) {
  Bvh shared = hand_tree();
  shared.nodes[1] = test::inner({0, 0, 0}, {3, 3, 1}, 3);  // nodes 1 and 2 share children 3, 4
  std::string msg = error_for(shared);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 3 is reached twice", kNodesAt + 64)),
            std::string::npos)
      << msg;

  Bvh extra = hand_tree();
  extra.nodes.push_back(extra.nodes[1]);
  msg = error_for(extra);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 5 is not reachable from the root", kNodesAt + 160)),
            std::string::npos)
      << msg;
}

TEST(BvhIo, MissingAndUnwritableFiles) {
  test::TempDir dir;
  const std::string missing = dir.file("none.bvh");
  EXPECT_NE(read_error(missing).find(missing), std::string::npos);
  const std::string bad = dir.file("no/such/dir/a.bvh");
  try {
    write_bvh(bad, hand_file());
    ADD_FAILURE() << "wrote " << bad;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

TEST(BvhIo, CheckForSceneRefusesAnotherSceneAndAnInvalidTree) {
  const Scene scene{"hand", hand_scene(), {}};
  EXPECT_NO_THROW(check_bvh_for(hand_file(), "t.bvh", scene));
  Scene other = scene;
  other.triangles.pop_back();
  try {
    check_bvh_for(hand_file(), "t.bvh", other);
    ADD_FAILURE() << "another scene accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.bvh: the tree was built for another scene"),
              std::string::npos)
        << e.what();
  }
  BvhFile broken = hand_file();
  broken.bvh.nodes[0].bounds.hi.x -= 1;
  try {
    check_bvh_for(broken, "t.bvh", scene);
    ADD_FAILURE() << "an invalid tree accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.bvh: invalid tree: "), std::string::npos) << e.what();
  }
}

// Version 2: the hand tree as a BVH4, the root over leaf 0 and an inner node over leaves 1, 2.
WideBvh hand_wide() {
  const Bvh b = hand_tree();
  WideBvh w;
  w.width = 4;
  w.triangle_count = 3;
  w.bounds = b.nodes[0].bounds;
  w.refs = {0, 1, 2};
  w.nodes.resize(2);
  w.nodes[0].set(0, b.nodes[1].bounds, 0, 1);
  w.nodes[0].set(1, b.nodes[2].bounds, 1, 0);
  w.nodes[1].set(0, b.nodes[3].bounds, 1, 1);
  w.nodes[1].set(1, b.nodes[4].bounds, 2, 1);
  return w;
}

BvhFile wide_file() {
  return {expand_to_binary(hand_wide()).bvh, fingerprint(hand_scene()), kBuilder, hand_wide()};
}

// header 40 + "hand-made" + the root's box 24; a node of width 4 is 128 bytes.
constexpr std::size_t kWideNodesAt = 40 + 9 + 24;

// Rewrites the checksum after an edit, so that the reader meets the edit itself.
void reseal(std::vector<char>& bytes) {
  const std::uint64_t h = fnv1a(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
}

TEST(BvhIoWide, RoundTripKeepsEveryByteAndReadsTheExpansion) {
  test::TempDir dir;
  write_bvh(dir.file("w.bvh"), wide_file());
  const BvhFile f = read_bvh(dir.file("w.bvh"));
  ASSERT_TRUE(f.wide.has_value());
  EXPECT_EQ(*f.wide, hand_wide());
  EXPECT_EQ(f.builder, kBuilder);
  EXPECT_EQ(f.scene_fingerprint, fingerprint(hand_scene()));
  // The binary view of the wide tree is the hand tree itself: two slots need no chain node.
  EXPECT_EQ(f.bvh, hand_tree());
  const Scene scene{"hand", hand_scene(), {}};
  EXPECT_NO_THROW(check_bvh_for(f, "w.bvh", scene));
  // A binary tree is still written as version 1.
  write_bvh(dir.file("b.bvh"), hand_file());
  EXPECT_EQ(at<std::uint32_t>(slurp(dir.file("b.bvh")), 8), 1u);
  EXPECT_FALSE(read_bvh(dir.file("b.bvh")).wide.has_value());
}

TEST(BvhIoWide, ByteLayoutOfVersion2) {
  test::TempDir dir;
  write_bvh(dir.file("w.bvh"), wide_file());
  const std::vector<char> b = slurp(dir.file("w.bvh"));
  ASSERT_EQ(b.size(), kWideNodesAt + 2 * 128 + 3 * 4 + 8);
  EXPECT_EQ(at<std::uint32_t>(b, 8), 2u);   // version
  EXPECT_EQ(at<std::uint32_t>(b, 12), 3u);  // triangles
  EXPECT_EQ(at<std::uint32_t>(b, 24), 4u);  // width
  EXPECT_EQ(at<std::uint32_t>(b, 28), 2u);  // nodes
  EXPECT_EQ(at<std::uint32_t>(b, 32), 3u);  // references
  EXPECT_EQ(at<std::uint32_t>(b, 36), 9u);  // name length
  EXPECT_EQ(std::string(b.data() + 40, 9), kBuilder);
  EXPECT_EQ(at<float>(b, 49 + 12), 3.0f);  // the root's hi.x
  // Node 1: lo_x of its four slots, then lo_y, lo_z, hi_x, hi_y, hi_z, child, count.
  const std::size_t n1 = kWideNodesAt + 128;
  EXPECT_EQ(at<float>(b, n1 + 0), 2.0f);                       // slot 0 lo.x
  EXPECT_EQ(at<float>(b, n1 + 4 * 4 + 4), 2.0f);               // slot 1 lo.y
  EXPECT_EQ(at<float>(b, n1 + 4 * 16 + 4), 3.0f);              // slot 1 hi.y
  EXPECT_EQ(at<std::uint32_t>(b, n1 + 96 + 4), 2u);            // slot 1 child: reference 2
  EXPECT_EQ(at<std::uint32_t>(b, n1 + 112 + 4), 1u);           // slot 1 count
  EXPECT_EQ(at<std::uint32_t>(b, n1 + 96 + 8), kEmptySlot);    // slot 2 unused
  EXPECT_EQ(at<std::uint32_t>(b, kWideNodesAt + 96 + 4), 1u);  // root slot 1: node 1
  EXPECT_EQ(at<std::uint64_t>(b, b.size() - 8), fnv1a(b.data(), b.size() - 8));
}

TEST(BvhIoWide, TruncationAtEveryOffsetIsReported) {
  test::TempDir dir;
  write_bvh(dir.file("w.bvh"), wide_file());
  const std::vector<char> bytes = slurp(dir.file("w.bvh"));
  const std::string path = dir.file("cut.bvh");
  const std::regex offset("byte [0-9]+");
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    spit(path, {bytes.begin(), bytes.begin() + std::ptrdiff_t(k)});
    const std::string msg = read_error(path);
    ASSERT_NE(msg.find(path), std::string::npos) << k << ": " << msg;
    ASSERT_TRUE(std::regex_search(msg, offset)) << k << ": " << msg;
  }
}

TEST(BvhIoWide, EveryFlippedByteIsCaught) {
  test::TempDir dir;
  write_bvh(dir.file("w.bvh"), wide_file());
  const std::vector<char> bytes = slurp(dir.file("w.bvh"));
  const std::string path = dir.file("flip.bvh");
  for (std::size_t k = 0; k < bytes.size(); ++k) {
    std::vector<char> b = bytes;
    b[k] ^= 0x10;
    spit(path, b);
    const std::string msg = read_error(path);
    ASSERT_NE(msg.find(path), std::string::npos) << k << ": " << msg;
  }
}

TEST(BvhIoWide, MalformedTreesAreReportedWithTheirOffset) {
  test::TempDir dir;
  write_bvh(dir.file("w.bvh"), wide_file());
  const std::vector<char> bytes = slurp(dir.file("w.bvh"));
  const std::string path = dir.file("bad.bvh");
  auto edit = [&](std::size_t offset, std::uint32_t value) {
    std::vector<char> b = bytes;
    std::memcpy(b.data() + offset, &value, 4);
    reseal(b);
    spit(path, b);
    return read_error(path);
  };
  std::string msg = edit(24, 3);
  EXPECT_NE(msg.find("byte 24: width 3"), std::string::npos) << msg;
  // The root's slot 1 pointing at the root: a cycle.
  msg = edit(kWideNodesAt + 96 + 4, 0);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 0: slot 1", kWideNodesAt)), std::string::npos)
      << msg;
  // Node 1's slot 1 covering references [2, 4) of 3.
  msg = edit(kWideNodesAt + 128 + 112 + 4, 2);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 1: slot 1 points past", kWideNodesAt + 128)),
            std::string::npos)
      << msg;
  // A slot used after an empty one.
  msg = edit(kWideNodesAt + 128 + 112 + 12, 1);
  EXPECT_NE(msg.find(fmt::format("byte {}: node 1: slot 3 is used after", kWideNodesAt + 128)),
            std::string::npos)
      << msg;
  // A reference to a triangle the scene does not have.
  msg = edit(kWideNodesAt + 256 + 4, 7);
  EXPECT_NE(msg.find("reference 1 names triangle 7 of 3"), std::string::npos) << msg;
  // A node count that does not fit the file.
  msg = edit(28, 3);
  EXPECT_NE(msg.find("byte 28"), std::string::npos) << msg;
}

TEST(BvhIoWide, FaultsAndTheBinaryExpansion) {
  WideBvh w = hand_wide();
  EXPECT_FALSE(wide_fault(w).has_value());
  WideBvh one = w;
  one.nodes[1].set(1, Boxf(), kEmptySlot, 0);  // an inner node of one child
  ASSERT_TRUE(wide_fault(one).has_value());
  EXPECT_EQ(wide_fault(one)->node, 1u);
  WideBvh extra = w;
  extra.nodes.push_back(extra.nodes[1]);
  ASSERT_TRUE(wide_fault(extra).has_value());
  EXPECT_EQ(wide_fault(extra)->why, "not reached from the root");
  EXPECT_THROW(expand_to_binary(extra), InputError);
  // Four slots at the root: the binary view chains them, 0 | (1 | (2 | 3)).
  WideBvh four;
  four.width = 4;
  four.triangle_count = 4;
  four.refs = {0, 1, 2, 3};
  four.bounds = Boxf({0, 0, 0}, {4, 1, 1});
  four.nodes.resize(1);
  for (std::uint32_t s = 0; s < 4; ++s)
    four.nodes[0].set(s, Boxf({float(s), 0, 0}, {s + 1.0f, 1, 1}), s, 1);
  const BinaryExpansion x = expand_to_binary(four);
  ASSERT_EQ(x.bvh.nodes.size(), 7u);
  EXPECT_EQ(x.bvh.nodes[2].bounds, Boxf({1, 0, 0}, {4, 1, 1}));  // the chain over slots 1..3
  EXPECT_EQ(x.inner, (std::vector<std::uint8_t>{1, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(x.leaf_refs, (std::vector<std::uint32_t>{0, 1, 0, 1, 0, 1, 1}));
}

}  // namespace
}  // namespace epobvh
