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

void BinaryReader::bytes(void* p, std::size_t n, const char* what) {
  if (remaining() < n)
    throw InputError(fmt::format("{}: truncated at byte {}: {} needs {} bytes, {} remain", path_,
                                 pos_, what, n, remaining()));
  std::memcpy(p, data_.data() + pos_, n);
  pos_ += n;
}

void BinaryReader::fail(std::size_t at, const std::string& why) const {
  throw InputError(fmt::format("{}: byte {}: {}", path_, at, why));
}

}  // namespace epobvh
