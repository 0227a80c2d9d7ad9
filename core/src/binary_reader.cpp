#include "epobvh/core/binary_reader.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>

#include "epobvh/core/error.h"

namespace epobvh {

BinaryReader::BinaryReader(std::string path, const char* what) : path_(std::move(path)) {
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open {}", path_, what));
  data_.assign(std::istreambuf_iterator<char>(in), {});
}

void BinaryReader::need(std::uint64_t n, const char* what) const {
  if (remaining() < n)
    throw InputError(fmt::format("{}: truncated at byte {}: {} needs {} bytes, {} remain", path_,
                                 pos_, what, n, remaining()));
}

void BinaryReader::bytes(void* p, std::size_t n, const char* what) {
  need(n, what);
  // An empty vector's data() may be null, and memcpy from or to null is undefined even for 0.
  if (n == 0) return;
  std::memcpy(p, data_.data() + pos_, n);
  pos_ += n;
}

void BinaryReader::fail(std::size_t at, const std::string& why) const {
  throw InputError(fmt::format("{}: byte {}: {}", path_, at, why));
}

}  // namespace epobvh
