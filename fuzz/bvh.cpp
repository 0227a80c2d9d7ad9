// The .bvh reader: a tree it returns can be walked from the root without leaving its arrays, and
// every reference names a triangle of the count the file states; a wide tree (version 2) is a
// proper wide tree whose binary expansion is the tree returned.
#include "epobvh/core/bvh_io.h"
#include "epobvh/core/walk.h"
#include "epobvh/core/wide_bvh.h"
#include "fuzz_support.h"

namespace {

void read(const std::string& path) {
  using namespace epobvh;
  fuzz::clear_error_or_valid([&] {
    const BvhFile f = read_bvh(path);
    fuzz::check(!walk_tree(f.bvh, [](const WalkNode&) {}).has_value(), "a tree with a fault");
    for (std::uint32_t r : f.bvh.refs) fuzz::check(r < f.bvh.triangle_count, "a bad reference");
    if (!f.wide) return;
    fuzz::check(!wide_fault(*f.wide).has_value(), "a wide tree with a fault");
    fuzz::check(expand_to_binary(*f.wide).bvh == f.bvh, "a wide tree read with another expansion");
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh::fuzz;
  read(write_input(text(data, size), "input.bvh"));
  read(write_input(with_checksum(text(data, size)), "fixed.bvh"));
  return 0;
}
