#include "loader_source.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "epobvh/core/error.h"

namespace epobvh::detail {

void SourceFile::fail_line(std::uint64_t line, std::string_view why) const {
  throw InputError(fmt::format("{}: line {}: {}", path, line, why));
}

void SourceFile::fail_byte(std::uint64_t offset, std::string_view why) const {
  throw InputError(fmt::format("{}: {}: {}", path, byte_location(offset), why));
}

void SourceFile::fail(std::string_view why) const {
  throw InputError(fmt::format("{}: {}", path, why));
}

std::string SourceFile::byte_location(std::uint64_t offset) const {
  return gzipped ? fmt::format("byte {} of the decompressed data", offset)
                 : fmt::format("byte {}", offset);
}

namespace {

bool is_gzip(const std::string& raw) {
  return raw.size() >= 2 && static_cast<unsigned char>(raw[0]) == 0x1f &&
         static_cast<unsigned char>(raw[1]) == 0x8b;
}

// The last four bytes of a gzip member are its uncompressed size mod 2^32: a good first guess for
// the output buffer, which grows anyway if the guess is wrong. A truncated file ends in arbitrary
// bytes, so the guess is capped by deflate's largest possible ratio (about 1032:1).
std::size_t size_hint(const std::string& raw) {
  if (raw.size() < 4) return 64;
  const auto* p = reinterpret_cast<const unsigned char*>(raw.data() + raw.size() - 4);
  const std::size_t isize = p[0] | (p[1] << 8) | (p[2] << 16) | (std::size_t(p[3]) << 24);
  return std::min(isize, raw.size() * 1032) + 64;
}

std::string gunzip(const std::string& path, const std::string& raw) {
  z_stream z{};
  // 16 + MAX_WBITS: gzip framing only; a zlib or raw deflate stream is an error.
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw InputError(path + ": zlib init failed");
  std::string out(size_hint(raw), '\0');
  std::size_t used = 0;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  z.avail_in = 0;
  std::size_t fed = 0;
  int rc = Z_OK;
  for (;;) {
    if (z.avail_in == 0 && fed < raw.size()) {
      const std::size_t n = std::min<std::size_t>(raw.size() - fed, 1u << 30);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data() + fed));
      z.avail_in = static_cast<uInt>(n);
      fed += n;
    }
    if (used == out.size()) out.resize(out.size() * 2);
    const std::size_t room = std::min<std::size_t>(out.size() - used, 1u << 30);
    z.next_out = reinterpret_cast<Bytef*>(out.data() + used);
    z.avail_out = static_cast<uInt>(room);
    rc = inflate(&z, Z_NO_FLUSH);
    used += room - z.avail_out;
    const std::size_t consumed = fed - z.avail_in;
    if (rc == Z_STREAM_END) {
      // Concatenated members form one stream (gzip -c a b > c); trailing zero padding is allowed.
      const bool more = std::any_of(raw.begin() + consumed, raw.end(), [](char c) { return c; });
      if (!more) break;
      inflateReset(&z);
      continue;
    }
    if (rc == Z_BUF_ERROR && fed == raw.size() && z.avail_in == 0) {
      inflateEnd(&z);
      throw InputError(fmt::format(
          "{}: truncated gzip data: the compressed stream ends at byte {} without its trailer "
          "({} bytes decompressed so far)",
          path, raw.size(), used));
    }
    if (rc != Z_OK && rc != Z_BUF_ERROR) {
      const std::string msg = z.msg ? z.msg : "error " + std::to_string(rc);
      inflateEnd(&z);
      throw InputError(
          fmt::format("{}: corrupt gzip data near compressed byte {}: {}", path, consumed, msg));
    }
  }
  inflateEnd(&z);
  out.resize(used);
  return out;
}

std::string read_all(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open for reading");
  std::string raw;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size > 0) {
    raw.resize(static_cast<std::size_t>(size));
    in.seekg(0);
    in.read(raw.data(), size);
  }
  if (!in) throw InputError(path + ": read error");
  return raw;
}

}  // namespace

SourceFile read_source(const std::string& path) {
  SourceFile src;
  src.path = path;
  src.bytes = read_all(path);
  if (src.bytes.empty()) throw InputError(path + ": empty file");
  if (is_gzip(src.bytes)) {
    src.gzipped = true;
    src.bytes = gunzip(path, src.bytes);
    if (src.bytes.empty()) throw InputError(path + ": empty file (after gzip decompression)");
  }
  return src;
}

std::string format_extension(const std::string& path) {
  std::filesystem::path p(path);
  std::string ext = p.extension().string();
  auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
  };
  if (lower(ext) == ".gz") ext = p.stem().extension().string();
  ext = lower(ext);
  return ext.empty() ? ext : ext.substr(1);
}

}  // namespace epobvh::detail
