#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "epobvh/core/error.h"
#include "epobvh/metrics/epo.h"

namespace epobvh {

void write_epo_breakdown(const std::string& path, const Bvh& bvh, const EpoResult& result) {
  if (result.node_area.size() != bvh.nodes.size())
    throw InputError(fmt::format("{}: the EPO result is not of this tree", path));
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "w"),
                                                             &std::fclose);
  if (!file) throw InputError(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
  const std::vector<std::uint32_t> depth = depths(bvh);
  const double scale = result.surface_area > 0 ? 1.0 / result.surface_area : 0.0;
  fmt::print(file.get(), "node,depth,kind,lo_x,lo_y,lo_z,hi_x,hi_y,hi_z,c_n,area,contribution\n");
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i) {
    const BvhNode& n = bvh.nodes[i];
    const double c_n = epo_node_cost(n, result.cost);
    // {} prints the shortest text that reads back as the same number.
    fmt::print(file.get(), "{},{},{},{},{},{},{},{},{},{},{},{}\n", i, depth[i],
               n.is_leaf() ? "leaf" : "inner", n.bounds.lo.x, n.bounds.lo.y, n.bounds.lo.z,
               n.bounds.hi.x, n.bounds.hi.y, n.bounds.hi.z, c_n, result.node_area[i],
               c_n * result.node_area[i] * scale);
  }
  if (std::ferror(file.get()) || std::fflush(file.get()) != 0)
    throw InputError(fmt::format("{}: write failed: {}", path, std::strerror(errno)));
}

}  // namespace epobvh
