#pragma once
// Reading a little-endian binary file of ours (.bvh trees, ray files) with every error naming the
// file and the byte offset, as the brief's bad-input rule asks.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace epobvh {

class BinaryReader {
 public:
  // Reads the whole file; throws InputError "PATH: cannot open WHAT" when it cannot.
  BinaryReader(std::string path, const char* what);

  // Copies the next n bytes; throws InputError naming the offset and `what` when fewer remain.
  void bytes(void* p, std::size_t n, const char* what);
  // Throws the same error as bytes() when fewer than n bytes remain: called before allocating
  // for a count read from the file, so that a damaged count fails as a truncation, not as an
  // allocation of up to the count's range.
  void need(std::uint64_t n, const char* what) const;
  template <typename T>
  T get(const char* what) {
    T v;
    bytes(&v, sizeof v, what);
    return v;
  }

  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  const std::vector<char>& data() const { return data_; }
  // Throws InputError "PATH: byte AT: WHY".
  [[noreturn]] void fail(std::size_t at, const std::string& why) const;

 private:
  std::string path_;
  std::vector<char> data_;
  std::size_t pos_ = 0;
};

}  // namespace epobvh
