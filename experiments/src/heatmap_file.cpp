#include "epobvh/experiments/heatmap_file.h"

#include <fmt/format.h>

#include <bit>
#include <cstdint>

#include "epobvh/experiments/results.h"

namespace epobvh {

void write_heatmap_npy(const std::string& path, const Heatmap& h) {
  static_assert(std::endian::native == std::endian::little, "the .npy header says '<f4'");
  // NPY format 1.0: magic, version, a little-endian header length, then a Python dict literal
  // padded with spaces so that the data starts at a multiple of 64 bytes.
  std::string header = fmt::format(
      "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}), }}", h.height, h.width);
  const std::size_t prefix = 10;
  header.append((64 - (prefix + header.size() + 1) % 64) % 64, ' ');
  header += '\n';
  std::string out = "\x93NUMPY";
  out += char(1);
  out += char(0);
  out += char(header.size() & 0xff);
  out += char(header.size() >> 8);
  out += header;
  out.append(reinterpret_cast<const char*>(h.cost.data()), h.cost.size() * sizeof(float));
  write_file_atomically(path, out);
}

}  // namespace epobvh
